//! A seeded stream of integers for fixtures.

use indoorsim_sim::run_seed;

/// The SplitMix64 sequence seeded with `seed`: draw `k` is
/// [`run_seed`]`(seed, k)`, so fixtures share the simulator's one SplitMix64.
///
/// ```
/// let mut draws = indoorsim_testkit::Draws::new(0);
/// assert_eq!(draws.next_u64(), indoorsim_sim::run_seed(0, 0));
/// assert_eq!(draws.next_u64(), indoorsim_sim::run_seed(0, 1));
/// ```
#[derive(Debug, Clone)]
pub struct Draws {
    seed: u64,
    index: u64,
}

impl Draws {
    /// The stream of `seed`, at its first draw.
    pub fn new(seed: u64) -> Self {
        Self { seed, index: 0 }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let value = run_seed(self.seed, self.index);
        self.index += 1;
        value
    }

    /// An integer in `lo..hi` (`hi > lo`), by remainder (a slight bias is
    /// fine for fixtures).
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo) as u64) as usize
    }

    /// A float in `[0, 1)` from the top 53 bits of a draw.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
