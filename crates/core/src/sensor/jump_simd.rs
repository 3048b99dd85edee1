//! The SIMD jump phase of the beams sensor (phase 1 in [`super::beams`]):
//! sphere tracing of every beam on the chessboard distance field, eight
//! beams at a time in `f32`, in two kernels that give the same bits — AVX2
//! intrinsics with a gather, and portable code that the compiler vectorises
//! for the build's baseline target (SSE2 on x86-64). `jump_beams` is the one
//! dispatch between them; [`jump_path`] picks the default path once per
//! process: AVX2 when the CPU has it, unless the environment variable
//! [`FORCE_PORTABLE_ENV`] is `1`.

use std::sync::LazyLock;

use super::READINGS;
use super::beams::Beam;
use super::distance_field::DistanceField;
use crate::math::{Point, Real};

/// Margin (cells) kept by the `f32` SIMD jumps against rounding.
const SIMD_MARGIN: f32 = 0.05;
/// Beams per SIMD vector.
const LANES: usize = 8;

/// The environment variable that forces the portable kernels when set to
/// `1` (CI runs the tests once that way, so the portable path is tested as
/// the default path too on a CPU with AVX2).
pub const FORCE_PORTABLE_ENV: &str = "INDOORSIM_FORCE_PORTABLE";

/// The instruction set the jump phase runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimdPath {
    /// 256-bit AVX2 (x86-64, detected at run time).
    Avx2,
    /// Portable code for the build's baseline target (SSE2 on x86-64).
    Portable,
}

impl SimdPath {
    /// The paths this CPU can run: `Portable`, and `Avx2` first when the CPU
    /// has it. Tests of "every path" iterate over these and say which ran.
    ///
    /// ```
    /// use indoorsim_core::sensor::jump_simd::SimdPath;
    /// assert!(SimdPath::supported().contains(&SimdPath::Portable));
    /// ```
    pub fn supported() -> &'static [SimdPath] {
        if avx2_available() { &[SimdPath::Avx2, SimdPath::Portable] } else { &[SimdPath::Portable] }
    }
}

/// Whether [`FORCE_PORTABLE_ENV`] is set to `1` in this process's
/// environment (read on every call).
pub fn portable_forced() -> bool {
    std::env::var_os(FORCE_PORTABLE_ENV).is_some_and(|v| v == "1")
}

/// Whether this CPU runs AVX2 (the standard library caches the detection).
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        return true;
    }
    false
}

/// The path [`super::BeamSensor::sweep`] jumps on in this process: AVX2 when
/// the CPU has it and [`FORCE_PORTABLE_ENV`] is not `1`, else portable.
/// Decided on the first call.
///
/// ```
/// use indoorsim_core::sensor::jump_simd::{SimdPath, jump_path, portable_forced};
/// let path = jump_path();
/// assert!(path == SimdPath::Portable || cfg!(target_arch = "x86_64"));
/// assert!(!portable_forced() || path == SimdPath::Portable);
/// ```
pub fn jump_path() -> SimdPath {
    static PATH: LazyLock<SimdPath> =
        LazyLock::new(|| if avx2_available() && !portable_forced() { SimdPath::Avx2 } else { SimdPath::Portable });
    *PATH
}

/// Phase 1 of a sweep: sphere tracing of every live beam on the distance
/// field, [`LANES`] beams at a time; a lane whose beam stops (near a blocked
/// cell, or past its end) takes the next beam at once, so no lane idles
/// while the slowest beam of a group finishes. Sets each beam's `t_land` and
/// `open`; returns the number of field look-ups.
///
/// Runs the AVX2 kernel when `path` asks for it and the CPU has it, else the
/// portable kernel (so [`SimdPath::Avx2`] on a CPU without AVX2 runs the
/// portable code: check [`SimdPath::supported`]). Both give the same bits:
/// the same operations in the same order, no fused multiply-add.
pub(super) fn jump_beams(path: SimdPath, field: &DistanceField, origin: Point, beams: &mut [Beam; READINGS]) -> u64 {
    #[cfg(target_arch = "x86_64")]
    if path == SimdPath::Avx2 && avx2_available() {
        // SAFETY: `avx2_available` found AVX2 on this CPU.
        return unsafe { jump_beams_avx2(field, origin, beams) };
    }
    jump_kernel(field, origin, beams)
}

/// [`jump_kernel`] in AVX2 intrinsics: the same arithmetic in the same order
/// (so the same bits), with the eight look-ups as one gather.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn jump_beams_avx2(field: &DistanceField, origin: Point, beams: &mut [Beam; READINGS]) -> u64 {
    use std::arch::x86_64::*;
    let (w, h) = (field.width() as i32, field.height() as i32);
    let cells = field.padded();
    let ox = _mm256_set1_ps(origin.x as f32);
    let oy = _mm256_set1_ps(origin.y as f32);
    let zero = _mm256_setzero_ps();
    let max_c = _mm256_set1_ps((w - 1) as f32);
    let max_r = _mm256_set1_ps((h - 1) as f32);
    let width = _mm256_set1_epi32(w);
    let low_byte = _mm256_set1_epi32(0xFF);
    let two = _mm256_set1_ps(2.0);
    let back = _mm256_set1_ps(1.0 + SIMD_MARGIN);
    let mut lanes = Lanes::default();
    let mut next = 0;
    let mut active = 0u32;
    for l in 0..LANES {
        if lanes.load(l, beams, &mut next) {
            active |= 1 << l;
        }
    }
    let regs = |lanes: &Lanes| {
        let v = |a: &[f32; LANES]| _mm256_setr_ps(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
        (v(&lanes.t), v(&lanes.dx), v(&lanes.dy), v(&lanes.inv_maxc), v(&lanes.t_end))
    };
    let (mut t, mut dx, mut dy, mut inv_maxc, mut t_end) = regs(&lanes);
    let mut lookups = 0u64;
    while active != 0 {
        lookups += u64::from(active.count_ones());
        // `max` with zero second drops a NaN, as `f32::max` does.
        let x = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(ox, _mm256_mul_ps(t, dx)), zero), max_c);
        let y = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(oy, _mm256_mul_ps(t, dy)), zero), max_r);
        let idx = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(y), width), _mm256_cvttps_epi32(x));
        // SAFETY: every index is below `w · h` (clamped above) and `cells`
        // has `GATHER_PAD` bytes more, so each 4-byte read stays inside it.
        let words = unsafe { _mm256_i32gather_epi32::<1>(cells.as_ptr().cast(), idx) };
        let k = _mm256_cvtepi32_ps(_mm256_and_si256(words, low_byte));
        let jump = _mm256_cmp_ps::<_CMP_GE_OQ>(k, two);
        let t_next = _mm256_add_ps(t, _mm256_mul_ps(_mm256_sub_ps(k, back), inv_maxc));
        let beyond = _mm256_cmp_ps::<_CMP_GE_OQ>(t_next, t_end);
        let step = _mm256_andnot_ps(beyond, jump);
        t = _mm256_blendv_ps(t, t_next, step);
        let mut done = !(_mm256_movemask_ps(step) as u32) & active;
        if done == 0 {
            continue;
        }
        let past = _mm256_movemask_ps(_mm256_and_ps(jump, beyond)) as u32;
        // SAFETY: `lanes.t` holds exactly eight `f32`.
        unsafe { _mm256_storeu_ps(lanes.t.as_mut_ptr(), t) };
        while done != 0 {
            let l = done.trailing_zeros() as usize;
            done &= done - 1;
            let beam = &mut beams[lanes.beam[l]];
            beam.open = past & (1 << l) != 0;
            beam.t_land = Real::from(lanes.t[l]).clamp(beam.t_in, beam.t_out);
            if !lanes.load(l, beams, &mut next) {
                active &= !(1 << l);
            }
        }
        (t, dx, dy, inv_maxc, t_end) = regs(&lanes);
    }
    lookups
}

/// The portable kernel of [`jump_beams`], written lane by lane over fixed-size arrays
/// so that the compiler vectorises it for whatever instruction set the
/// caller enables.
#[inline(always)]
fn jump_kernel(field: &DistanceField, origin: Point, beams: &mut [Beam; READINGS]) -> u64 {
    let (w, h) = (field.width() as i32, field.height() as i32);
    // Largest column and row as `f32` (exact: the caller checked < 2^16).
    let (max_c, max_r) = ((w - 1) as f32, (h - 1) as f32);
    let cells = field.as_slice();
    let (ox, oy) = (origin.x as f32, origin.y as f32);
    let back = 1.0 + SIMD_MARGIN;
    let mut lanes = Lanes::default();
    let mut next = 0;
    let mut active = 0u32;
    for l in 0..LANES {
        if lanes.load(l, beams, &mut next) {
            active |= 1 << l;
        }
    }
    let mut lookups = 0u64;
    while active != 0 {
        lookups += u64::from(active.count_ones());
        let Lanes { t, dx, dy, inv_maxc, t_end, .. } = &mut lanes;
        let mut idx = [0usize; LANES];
        for l in 0..LANES {
            // Clamped to the map, then truncated: the floor, as the clamped
            // value is not negative.
            let x = (ox + t[l] * dx[l]).max(0.0).min(max_c);
            let y = (oy + t[l] * dy[l]).max(0.0).min(max_r);
            // SAFETY: `x` and `y` are finite (`max` drops a NaN) and in
            // `0..2^16`, so they fit an `i32`.
            let (col, row): (i32, i32) = unsafe { (x.to_int_unchecked(), y.to_int_unchecked()) };
            idx[l] = (row * w + col) as usize;
        }
        let mut k = [0f32; LANES];
        for l in 0..LANES {
            k[l] = f32::from(cells.get(idx[l]).copied().unwrap_or(0));
        }
        let (mut done, mut past) = (0u32, 0u32);
        for l in 0..LANES {
            let jump = k[l] >= 2.0;
            let t_next = t[l] + (k[l] - back) * inv_maxc[l];
            let beyond = t_next >= t_end[l];
            t[l] = if jump && !beyond { t_next } else { t[l] };
            done |= u32::from(!jump || beyond) << l;
            past |= u32::from(jump && beyond) << l;
        }
        done &= active;
        while done != 0 {
            let l = done.trailing_zeros() as usize;
            done &= done - 1;
            let beam = &mut beams[lanes.beam[l]];
            beam.open = past & (1 << l) != 0;
            beam.t_land = Real::from(lanes.t[l]).clamp(beam.t_in, beam.t_out);
            if !lanes.load(l, beams, &mut next) {
                active &= !(1 << l);
            }
        }
    }
    lookups
}

/// The beams in flight in [`jump_kernel`], one per lane, as `f32`
/// (structure of arrays). A lane with no beam left keeps its last state and
/// is masked out.
#[derive(Debug, Default)]
struct Lanes {
    /// Distance along the beam reached so far, cells.
    t: [f32; LANES],
    dx: [f32; LANES],
    dy: [f32; LANES],
    /// `1 / max(|dx|, |dy|)`: the distance that moves one cell along the
    /// beam's longer axis.
    inv_maxc: [f32; LANES],
    /// `t_out` rounded down.
    t_end: [f32; LANES],
    /// Index of the lane's beam in the sweep.
    beam: [usize; LANES],
}

impl Lanes {
    /// Loads the first live beam at or after `*next` into lane `l` and moves
    /// `*next` past it; `false` when none is left.
    #[inline(always)]
    fn load(&mut self, l: usize, beams: &[Beam; READINGS], next: &mut usize) -> bool {
        while *next < READINGS && !beams[*next].live {
            *next += 1;
        }
        let Some(beam) = beams.get(*next) else { return false };
        // Rounding `t_in` down keeps every skipped stretch after `t_in`.
        self.t[l] = round_down(beam.t_in);
        self.dx[l] = beam.dir.x as f32;
        self.dy[l] = beam.dir.y as f32;
        self.inv_maxc[l] = 1.0 / (beam.dir.x.abs().max(beam.dir.y.abs()) as f32);
        self.t_end[l] = round_down(beam.t_out);
        self.beam[l] = *next;
        *next += 1;
        true
    }
}

/// `v` as the largest `f32` not above it.
fn round_down(v: Real) -> f32 {
    let f = v as f32;
    if Real::from(f) > v { f.next_down() } else { f }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_jump_path_is_reported_and_honours_the_override() {
        let path = jump_path();
        eprintln!(
            "beams jump phase: default {path:?} ({FORCE_PORTABLE_ENV}={}); paths tested here: {:?}",
            std::env::var(FORCE_PORTABLE_ENV).unwrap_or_default(),
            SimdPath::supported()
        );
        if portable_forced() {
            assert_eq!(path, SimdPath::Portable);
        } else {
            assert_eq!(path, SimdPath::supported()[0]);
        }
    }
}
