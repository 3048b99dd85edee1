//! [`SocialForce::interactions`] for eight pairs in AVX2 intrinsics: four
//! lanes per 256-bit register, two registers side by side, the same
//! operations in the same order as the portable lanes (no fused
//! multiply-add), so the same bits. Only called after run-time detection
//! (see [`super::SocialForce::interactions_all`]).

use std::arch::x86_64::*;

use super::{CUTOFF_RANGES, Coefficients, EXP_TAYLOR, Encounters, Push};
use crate::math::{Real, Vector};

/// The pushes of every pair of `batches`, appended to `out` lane by lane
/// (`+0` where cut; AVX2 must be available). One loop over groups of four lanes, so the
/// processor overlaps the long chains of consecutive groups.
#[target_feature(enable = "avx2")]
pub(super) fn interactions(k: &Coefficients, batches: &[Encounters<8>], out: &mut Vec<Push>) {
    for g in 0..2 * batches.len() {
        let (fx, fy, keep) = half(k, &batches[g / 2], 4 * (g % 2));
        let (mut x, mut y) = ([0.0; 4], [0.0; 4]);
        // SAFETY: `x` and `y` hold four `f64` each; unaligned stores.
        unsafe {
            _mm256_storeu_pd(x.as_mut_ptr(), _mm256_and_pd(fx, keep));
            _mm256_storeu_pd(y.as_mut_ptr(), _mm256_and_pd(fy, keep));
        }
        let keep = _mm256_movemask_pd(keep);
        out.extend((0..4).map(|l| Push { force: Vector::new(x[l], y[l]), kept: keep >> l & 1 == 1 }));
    }
}

/// Lanes `o..o + 4` of `e`: `(fx, fy, kept)`, `kept` all ones where the
/// push is not cut.
#[inline]
#[target_feature(enable = "avx2")]
fn half(k: &Coefficients, e: &Encounters<8>, o: usize) -> (__m256d, __m256d, __m256d) {
    let load = |a: &[Real; 8]| {
        let four = &a[o..o + 4];
        // SAFETY: `four` holds four `f64`; an unaligned load.
        unsafe { _mm256_loadu_pd(four.as_ptr()) }
    };
    let splat = _mm256_set1_pd;
    let zero = _mm256_setzero_pd();
    let centres = _mm256_sqrt_pd(load(&e.centres2));
    let ux = _mm256_div_pd(load(&e.away_x), centres);
    let uy = _mm256_div_pd(load(&e.away_y), centres);
    // `max` with zero second drops a NaN, as `f64::max` does.
    let d = _mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(centres, load(&e.radii)), splat(k.m)), zero);
    let lambda_m = splat(k.lambda_m);
    let wx = _mm256_add_pd(_mm256_mul_pd(load(&e.relative_x), lambda_m), ux);
    let wy = _mm256_add_pd(_mm256_mul_pd(load(&e.relative_y), lambda_m), uy);
    let w_len = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(wx, wx), _mm256_mul_pd(wy, wy)));
    let b = _mm256_mul_pd(splat(k.gamma_m), w_len);
    let (hx, hy) = (_mm256_div_pd(wx, w_len), _mm256_div_pd(wy, w_len));
    let theta = atan2(
        _mm256_sub_pd(_mm256_mul_pd(ux, hy), _mm256_mul_pd(uy, hx)),
        _mm256_add_pd(_mm256_mul_pd(ux, hx), _mm256_mul_pd(uy, hy)),
    );
    let bt = _mm256_mul_pd(b, theta);
    let q = _mm256_mul_pd(bt, bt);
    let minus_d = _mm256_xor_pd(d, splat(-0.0));
    let turning = exp(_mm256_sub_pd(_mm256_div_pd(minus_d, b), _mm256_mul_pd(splat(k.nn), q)));
    let slowing = _mm256_mul_pd(turning, exp(_mm256_mul_pd(splat(-k.widths), q)));
    let sign = _mm256_blendv_pd(
        _mm256_blendv_pd(zero, splat(-1.0), _mm256_cmp_pd::<_CMP_LT_OQ>(theta, zero)),
        splat(1.0),
        _mm256_cmp_pd::<_CMP_GT_OQ>(theta, zero),
    );
    let side = _mm256_mul_pd(sign, turning);
    let strength = splat(k.strength);
    let minus_hy = _mm256_xor_pd(hy, splat(-0.0));
    let fx = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(hx, slowing), _mm256_mul_pd(minus_hy, side)), strength);
    let fy = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(hy, slowing), _mm256_mul_pd(hx, side)), strength);
    let cut = _mm256_or_pd(
        _mm256_cmp_pd::<_CMP_LE_OQ>(b, zero),
        _mm256_cmp_pd::<_CMP_GT_OQ>(d, _mm256_mul_pd(splat(CUTOFF_RANGES), b)),
    );
    (fx, fy, _mm256_xor_pd(cut, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))))
}

/// [`super::fast_atan2`] on four lanes.
#[inline]
#[target_feature(enable = "avx2")]
fn atan2(y: __m256d, x: __m256d) -> __m256d {
    use std::f64::consts::{FRAC_PI_2, PI};
    let splat = _mm256_set1_pd;
    let sign_bit = splat(-0.0);
    let zero = _mm256_setzero_pd();
    let (ax, ay) = (_mm256_andnot_pd(sign_bit, x), _mm256_andnot_pd(sign_bit, y));
    let a = _mm256_div_pd(_mm256_min_pd(ax, ay), _mm256_max_pd(ax, ay));
    let s = _mm256_mul_pd(a, a);
    let mut r = _mm256_add_pd(_mm256_mul_pd(splat(-0.0117212), s), splat(0.05265332));
    r = _mm256_sub_pd(_mm256_mul_pd(r, s), splat(0.11643287));
    r = _mm256_add_pd(_mm256_mul_pd(r, s), splat(0.19354346));
    r = _mm256_sub_pd(_mm256_mul_pd(r, s), splat(0.33262347));
    r = _mm256_add_pd(_mm256_mul_pd(r, s), splat(0.99997726));
    r = _mm256_mul_pd(r, a);
    r = _mm256_blendv_pd(r, _mm256_sub_pd(splat(FRAC_PI_2), r), _mm256_cmp_pd::<_CMP_GT_OQ>(ay, ax));
    r = _mm256_blendv_pd(r, _mm256_sub_pd(splat(PI), r), _mm256_cmp_pd::<_CMP_LT_OQ>(x, zero));
    r = _mm256_blendv_pd(r, _mm256_xor_pd(r, sign_bit), _mm256_cmp_pd::<_CMP_LT_OQ>(y, zero));
    let origin = _mm256_and_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(ax, zero), _mm256_cmp_pd::<_CMP_EQ_OQ>(ay, zero));
    _mm256_blendv_pd(r, zero, origin)
}

/// [`super::fast_exp`] on four lanes.
///
/// The rounding of `x·log₂e` is done in `f64` (truncation is exact, and so
/// are the small integers added): the same `k` as the integer rounding,
/// except that `−0.0` may stand for `k = 0`, which changes no result
/// (`x − (−0)·ln 2` and `x − 0·ln 2` differ at most in the sign of a zero
/// `r`, and `p·r + 1/8!` drops it). `2ᵏ` is `k + 1023` in the exponent
/// field: `k + 1023 + 2⁵²` holds `k + 1023` in its low mantissa bits
/// (exact for `|k| < 2⁵¹`), shifted up by 52.
#[inline]
#[target_feature(enable = "avx2")]
fn exp(x: __m256d) -> __m256d {
    let splat = _mm256_set1_pd;
    let underflow = _mm256_cmp_pd::<_CMP_LT_OQ>(x, splat(-700.0));
    let x = _mm256_blendv_pd(x, splat(-700.0), underflow);
    let y = _mm256_mul_pd(x, splat(std::f64::consts::LOG2_E));
    let sign_bit = splat(-0.0);
    let magnitude = _mm256_andnot_pd(sign_bit, y);
    let whole = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(magnitude);
    let up = _mm256_cmp_pd::<_CMP_GE_OQ>(_mm256_sub_pd(magnitude, whole), splat(0.5));
    let rounded = _mm256_add_pd(whole, _mm256_and_pd(up, splat(1.0)));
    let k = _mm256_blendv_pd(
        rounded,
        _mm256_xor_pd(rounded, sign_bit),
        _mm256_cmp_pd::<_CMP_LT_OQ>(y, _mm256_setzero_pd()),
    );
    let r = _mm256_sub_pd(x, _mm256_mul_pd(k, splat(std::f64::consts::LN_2)));
    let mut p = splat(EXP_TAYLOR[0]);
    for &c in &EXP_TAYLOR[1..] {
        p = _mm256_add_pd(_mm256_mul_pd(p, r), splat(c));
    }
    let biased = _mm256_castpd_si256(_mm256_add_pd(k, splat(1023.0 + 4_503_599_627_370_496.0)));
    let scale = _mm256_castsi256_pd(_mm256_slli_epi64::<52>(biased));
    _mm256_andnot_pd(underflow, _mm256_mul_pd(p, scale))
}
