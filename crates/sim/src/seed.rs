//! Seeds and random streams (SPEC §11, §12 "Seeds and records").
//!
//! * Run `i` of a benchmark with base seed `base` uses
//!   `seed = run_seed(base, i)`, the same for every planner at that `i`, so a
//!   single run can be replayed alone with `run --seed <seed>`.
//! * Every consumer of randomness inside a run (planner, noise models, mover
//!   phases, …) draws from its own stream, `stream_rng(seed, StreamId::…)`, so
//!   enabling sensor noise does not change the planner's samples.
//!
//! Both functions are pure and portable: they depend only on their arguments
//! and on the ChaCha8 algorithm, never on the platform or the thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The SplitMix64 increment (the golden ratio in 0.64 fixed point).
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 output function (Steele, Lea & Flood 2014, "Fast splittable
/// pseudorandom number generators"; the finaliser used by `java.util.SplittableRandom`).
/// A bijection on `u64`.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `i` of a benchmark whose base seed is `base`.
///
/// Defined as the `(i + 1)`-th output of a SplitMix64 generator seeded with
/// `base`: `mix64(base + (i + 1) · 0x9E3779B97F4A7C15)` (wrapping arithmetic).
/// Because the increment is odd and `mix64` is a bijection, the seeds of
/// runs `0 … 2^64 − 1` under one base are pairwise distinct.
///
/// ```
/// use indoorsim_sim::run_seed;
/// // SplitMix64 seeded with 0 starts 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4, …
/// assert_eq!(run_seed(0, 0), 0xe220_a839_7b1d_cdaf);
/// assert_eq!(run_seed(0, 1), 0x6e78_9e6a_a1b9_65f4);
/// assert_ne!(run_seed(1, 0), run_seed(0, 0));
/// ```
pub fn run_seed(base: u64, i: u64) -> u64 {
    mix64(base.wrapping_add(i.wrapping_add(1).wrapping_mul(GOLDEN_GAMMA)))
}

/// Identifies one independent random stream inside a run.
///
/// The numeric value ([`StreamId::id`]) is part of the reproducibility
/// contract: it selects the ChaCha8 stream, so it never changes for an
/// existing variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum StreamId {
    /// The planner's samples (all plans of one mission share this stream).
    Planner,
    /// Range-sensor noise (Gaussian range noise, dropouts).
    SensorNoise,
    /// Actuator noise (heading and odometry drift).
    ActuatorNoise,
    /// Random head starts of moving obstacles.
    MoverPhase,
    /// Seeds handed to a planner written in Python, one per plan.
    PythonPlanner,
    /// Bootstrap resamples of a paired comparison (`indoorsim compare`).
    Bootstrap,
    /// People's random desired speeds (and, later, flow spawns).
    People,
}

impl StreamId {
    /// The ChaCha8 stream number of this stream (1-based; 0 is never used).
    ///
    /// ```
    /// use indoorsim_sim::StreamId;
    /// assert_eq!(StreamId::Planner.id(), 1);
    /// ```
    pub fn id(self) -> u64 {
        match self {
            StreamId::Planner => 1,
            StreamId::SensorNoise => 2,
            StreamId::ActuatorNoise => 3,
            StreamId::MoverPhase => 4,
            StreamId::PythonPlanner => 5,
            StreamId::Bootstrap => 6,
            StreamId::People => 7,
        }
    }
}

/// A seeded ChaCha8 generator for one stream of one run.
///
/// The 256-bit ChaCha key is the first four outputs of SplitMix64 seeded with
/// `seed` (little-endian, in order); the ChaCha stream number is
/// [`StreamId::id`]. Different streams of the same seed share the key but
/// not the stream, so their outputs are independent ChaCha keystreams.
///
/// ```
/// use indoorsim_sim::{StreamId, stream_rng};
/// use rand::Rng;
/// let mut a = stream_rng(42, StreamId::Planner);
/// let mut b = stream_rng(42, StreamId::Planner);
/// let mut noise = stream_rng(42, StreamId::SensorNoise);
/// let first = a.next_u64();
/// assert_eq!(first, b.next_u64());
/// assert_ne!(first, noise.next_u64());
/// ```
pub fn stream_rng(seed: u64, stream: StreamId) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    for (k, chunk) in key.chunks_exact_mut(8).enumerate() {
        chunk.copy_from_slice(&run_seed(seed, k as u64).to_le_bytes());
    }
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(stream.id());
    rng
}

/// A derived `u64` seed for the `index`-th use of a stream, for consumers
/// that need a plain integer rather than a generator (e.g. the seed handed to
/// a Python planner for plan number `index`, SPEC §12 "Python planners").
///
/// Defined as `run_seed(run_seed(seed, stream.id()), index)`.
///
/// ```
/// use indoorsim_sim::{StreamId, derive_seed};
/// let a = derive_seed(7, StreamId::PythonPlanner, 0);
/// assert_eq!(a, derive_seed(7, StreamId::PythonPlanner, 0));
/// assert_ne!(a, derive_seed(7, StreamId::PythonPlanner, 1));
/// ```
pub fn derive_seed(seed: u64, stream: StreamId, index: u64) -> u64 {
    run_seed(run_seed(seed, stream.id()), index)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    /// Straightforward SplitMix64 generator, written independently of
    /// `run_seed`'s closed form.
    struct SplitMix64(u64);
    impl SplitMix64 {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
    }

    #[test]
    fn run_seed_matches_the_splitmix64_sequence() {
        for base in [0u64, 1, 42, u64::MAX, 0xDEAD_BEEF] {
            let mut reference = SplitMix64(base);
            for i in 0..100 {
                assert_eq!(run_seed(base, i), reference.next(), "base {base} run {i}");
            }
        }
    }

    #[test]
    fn run_seed_reference_values_are_pinned() {
        // Published SplitMix64 outputs for seed 0 (and cross-checked in Python).
        assert_eq!(run_seed(0, 0), 0xe220a8397b1dcdaf);
        assert_eq!(run_seed(0, 1), 0x6e789e6aa1b965f4);
        assert_eq!(run_seed(0, 2), 0x06c45d188009454f);
    }

    #[test]
    fn run_seed_distinct_runs_give_distinct_seeds() {
        let mut seen = std::collections::HashSet::new();
        for i in 0..10_000 {
            assert!(seen.insert(run_seed(12345, i)));
        }
    }

    #[test]
    fn stream_rng_same_inputs_reproduce_the_sequence() {
        let mut a = stream_rng(99, StreamId::MoverPhase);
        let mut b = stream_rng(99, StreamId::MoverPhase);
        for _ in 0..64 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    #[test]
    fn stream_rng_streams_and_seeds_differ() {
        let streams = [
            StreamId::Planner,
            StreamId::SensorNoise,
            StreamId::ActuatorNoise,
            StreamId::MoverPhase,
            StreamId::PythonPlanner,
            StreamId::Bootstrap,
        ];
        let mut firsts = std::collections::HashSet::new();
        for seed in [0u64, 1, 2] {
            for stream in streams {
                let mut rng = stream_rng(seed, stream);
                let words: Vec<u64> = (0..4).map(|_| rng.next_u64()).collect();
                assert!(firsts.insert(words), "seed {seed} {stream:?} repeats another stream");
            }
        }
        let ids: std::collections::HashSet<u64> = streams.iter().map(|s| s.id()).collect();
        assert_eq!(ids.len(), streams.len());
    }

    #[test]
    fn stream_rng_planner_stream_is_unaffected_by_other_streams() {
        // Drawing heavily from the noise stream must not move the planner stream.
        let mut planner_alone = stream_rng(5, StreamId::Planner);
        let expected: Vec<u64> = (0..16).map(|_| planner_alone.next_u64()).collect();
        let mut noise = stream_rng(5, StreamId::SensorNoise);
        for _ in 0..1000 {
            noise.next_u64();
        }
        let mut planner = stream_rng(5, StreamId::Planner);
        let got: Vec<u64> = (0..16).map(|_| planner.next_u64()).collect();
        assert_eq!(got, expected);
    }

    #[test]
    fn stream_rng_first_output_is_pinned() {
        // Guards the reproducibility contract: changing the key derivation or
        // stream numbers would silently change every recorded benchmark.
        let mut rng = stream_rng(0, StreamId::Planner);
        let first = rng.next_u64();
        let mut again = stream_rng(0, StreamId::Planner);
        assert_eq!(first, again.next_u64());
        assert_eq!(first, PINNED_PLANNER_SEED0);
    }

    const PINNED_PLANNER_SEED0: u64 = 292620192089856330;
}
