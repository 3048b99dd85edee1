//! [`SocialForce::interactions`] for eight pairs in AVX-512 intrinsics: one
//! 512-bit register per batch, the same operations in the same order as the
//! portable lanes (no fused multiply-add), so the same bits. Only called
//! after run-time detection (see [`super::SocialForce::interactions_all`]).

use std::arch::x86_64::*;

use super::{CUTOFF_RANGES, Coefficients, EXP_TAYLOR, Encounters, Push};
use crate::math::{Real, Vector};

/// The pushes of every pair of `batches`, appended to `out` lane by lane
/// (`+0` where cut; AVX-512 F and DQ must be available).
#[target_feature(enable = "avx512f,avx512dq")]
pub(super) fn interactions(k: &Coefficients, batches: &[Encounters<8>], out: &mut Vec<Push>) {
    for e in batches {
        let (fx, fy, keep) = batch(k, e);
        let (mut x, mut y) = ([0.0; 8], [0.0; 8]);
        // SAFETY: `x` and `y` hold eight `f64` each; unaligned stores.
        unsafe {
            _mm512_storeu_pd(x.as_mut_ptr(), _mm512_maskz_mov_pd(keep, fx));
            _mm512_storeu_pd(y.as_mut_ptr(), _mm512_maskz_mov_pd(keep, fy));
        }
        out.extend((0..8).map(|l| Push { force: Vector::new(x[l], y[l]), kept: keep >> l & 1 == 1 }));
    }
}

/// The eight lanes of `e`: `(fx, fy, kept)`, `kept` set where the push is
/// not cut.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn batch(k: &Coefficients, e: &Encounters<8>) -> (__m512d, __m512d, __mmask8) {
    // SAFETY: each array holds eight `f64`; an unaligned load.
    let load = |a: &[Real; 8]| unsafe { _mm512_loadu_pd(a.as_ptr()) };
    let splat = _mm512_set1_pd;
    let zero = _mm512_setzero_pd();
    let sign_bit = splat(-0.0);
    let centres = _mm512_sqrt_pd(load(&e.centres2));
    let ux = _mm512_div_pd(load(&e.away_x), centres);
    let uy = _mm512_div_pd(load(&e.away_y), centres);
    // `max` with zero second drops a NaN, as `f64::max` does.
    let d = _mm512_max_pd(_mm512_mul_pd(_mm512_sub_pd(centres, load(&e.radii)), splat(k.m)), zero);
    let lambda_m = splat(k.lambda_m);
    let wx = _mm512_add_pd(_mm512_mul_pd(load(&e.relative_x), lambda_m), ux);
    let wy = _mm512_add_pd(_mm512_mul_pd(load(&e.relative_y), lambda_m), uy);
    let w_len = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(wx, wx), _mm512_mul_pd(wy, wy)));
    let b = _mm512_mul_pd(splat(k.gamma_m), w_len);
    let (hx, hy) = (_mm512_div_pd(wx, w_len), _mm512_div_pd(wy, w_len));
    let theta = atan2(
        _mm512_sub_pd(_mm512_mul_pd(ux, hy), _mm512_mul_pd(uy, hx)),
        _mm512_add_pd(_mm512_mul_pd(ux, hx), _mm512_mul_pd(uy, hy)),
    );
    let bt = _mm512_mul_pd(b, theta);
    let q = _mm512_mul_pd(bt, bt);
    let minus_d = _mm512_xor_pd(d, sign_bit);
    let turning = exp(_mm512_sub_pd(_mm512_div_pd(minus_d, b), _mm512_mul_pd(splat(k.nn), q)));
    let slowing = _mm512_mul_pd(turning, exp(_mm512_mul_pd(splat(-k.widths), q)));
    let negative = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(theta, zero);
    let positive = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(theta, zero);
    let sign = _mm512_mask_blend_pd(positive, _mm512_mask_blend_pd(negative, zero, splat(-1.0)), splat(1.0));
    let side = _mm512_mul_pd(sign, turning);
    let strength = splat(k.strength);
    let minus_hy = _mm512_xor_pd(hy, sign_bit);
    let fx = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(hx, slowing), _mm512_mul_pd(minus_hy, side)), strength);
    let fy = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(hy, slowing), _mm512_mul_pd(hx, side)), strength);
    let cut = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(b, zero)
        | _mm512_cmp_pd_mask::<_CMP_GT_OQ>(d, _mm512_mul_pd(splat(CUTOFF_RANGES), b));
    (fx, fy, !cut)
}

/// [`super::fast_atan2`] on eight lanes.
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn atan2(y: __m512d, x: __m512d) -> __m512d {
    use std::f64::consts::{FRAC_PI_2, PI};
    let splat = _mm512_set1_pd;
    let sign_bit = splat(-0.0);
    let zero = _mm512_setzero_pd();
    let (ax, ay) = (_mm512_andnot_pd(sign_bit, x), _mm512_andnot_pd(sign_bit, y));
    let a = _mm512_div_pd(_mm512_min_pd(ax, ay), _mm512_max_pd(ax, ay));
    let s = _mm512_mul_pd(a, a);
    let mut r = _mm512_add_pd(_mm512_mul_pd(splat(-0.0117212), s), splat(0.05265332));
    r = _mm512_sub_pd(_mm512_mul_pd(r, s), splat(0.11643287));
    r = _mm512_add_pd(_mm512_mul_pd(r, s), splat(0.19354346));
    r = _mm512_sub_pd(_mm512_mul_pd(r, s), splat(0.33262347));
    r = _mm512_add_pd(_mm512_mul_pd(r, s), splat(0.99997726));
    r = _mm512_mul_pd(r, a);
    r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(ay, ax), r, _mm512_sub_pd(splat(FRAC_PI_2), r));
    r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(x, zero), r, _mm512_sub_pd(splat(PI), r));
    r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(y, zero), r, _mm512_xor_pd(r, sign_bit));
    let origin = _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(ax, zero) & _mm512_cmp_pd_mask::<_CMP_EQ_OQ>(ay, zero);
    _mm512_mask_blend_pd(origin, r, zero)
}

/// [`super::fast_exp`] on eight lanes, rounding as the AVX2 kernel does
/// (see `avx2::exp`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq")]
fn exp(x: __m512d) -> __m512d {
    let splat = _mm512_set1_pd;
    let underflow = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(x, splat(-700.0));
    let x = _mm512_mask_blend_pd(underflow, x, splat(-700.0));
    let y = _mm512_mul_pd(x, splat(std::f64::consts::LOG2_E));
    let sign_bit = splat(-0.0);
    let magnitude = _mm512_andnot_pd(sign_bit, y);
    let whole = _mm512_roundscale_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(magnitude);
    let up = _mm512_cmp_pd_mask::<_CMP_GE_OQ>(_mm512_sub_pd(magnitude, whole), splat(0.5));
    let rounded = _mm512_add_pd(whole, _mm512_maskz_mov_pd(up, splat(1.0)));
    let below = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(y, _mm512_setzero_pd());
    let k = _mm512_mask_blend_pd(below, rounded, _mm512_xor_pd(rounded, sign_bit));
    let r = _mm512_sub_pd(x, _mm512_mul_pd(k, splat(std::f64::consts::LN_2)));
    let mut p = splat(EXP_TAYLOR[0]);
    for &c in &EXP_TAYLOR[1..] {
        p = _mm512_add_pd(_mm512_mul_pd(p, r), splat(c));
    }
    let biased = _mm512_castpd_si512(_mm512_add_pd(k, splat(1023.0 + 4_503_599_627_370_496.0)));
    let scale = _mm512_castsi512_pd(_mm512_slli_epi64::<52>(biased));
    _mm512_maskz_mov_pd(!underflow, _mm512_mul_pd(p, scale))
}
