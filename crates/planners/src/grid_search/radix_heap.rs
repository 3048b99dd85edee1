//! A monotone min-priority queue over `u64` keys (a radix heap, Ahuja,
//! Mehlhorn, Orlin & Tarjan 1990): for searches whose pushed keys are never
//! below the last popped one, as A\*'s `f` with a consistent heuristic.
//!
//! Entries sit in bucket `i` when their key first differs from the last
//! popped key at bit `i − 1` (bucket 0: equal to it). A pop takes bucket 0;
//! when that is empty, the first non-empty bucket's smallest key becomes
//! the last popped key and the bucket's entries move to lower buckets. Each
//! entry moves at most 64 times, in practice once or twice, and no entry is
//! compared with more than its own bucket.

/// Buckets: one for keys equal to the last popped key and one per bit.
const BUCKETS: usize = 65;

/// The queue (module docs) of `(key, item)` entries. Equal keys pop in no
/// particular order.
#[derive(Debug)]
pub(crate) struct RadixHeap<T> {
    last: u64,
    len: usize,
    /// Bit `i − 1` set exactly when bucket `i ≥ 1` is non-empty.
    occupied: u64,
    buckets: [Vec<(u64, T)>; BUCKETS],
}

impl<T> Default for RadixHeap<T> {
    fn default() -> Self {
        Self { last: 0, len: 0, occupied: 0, buckets: std::array::from_fn(|_| Vec::new()) }
    }
}

impl<T: Copy> RadixHeap<T> {
    /// Empties the queue, keeping its memory; any key may be pushed next.
    pub(crate) fn clear(&mut self) {
        self.buckets.iter_mut().for_each(Vec::clear);
        (self.last, self.len, self.occupied) = (0, 0, 0);
    }

    /// The bucket of `key` (not below the last popped key).
    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (u64::BITS - (key ^ self.last).leading_zeros()) as usize
    }

    /// Adds `item` with `key`, which must not be below the last popped key
    /// (a key below it is queued as equal to it).
    #[inline]
    pub(crate) fn push(&mut self, key: u64, item: T) {
        debug_assert!(key >= self.last, "radix heap keys are monotone");
        let key = key.max(self.last);
        let b = self.bucket(key);
        self.put(b, key, item);
        self.len += 1;
    }

    /// Puts an entry into bucket `b`.
    #[inline]
    fn put(&mut self, b: usize, key: u64, item: T) {
        self.buckets[b].push((key, item));
        if b > 0 {
            self.occupied |= 1 << (b - 1);
        }
    }

    /// Removes every entry of the smallest key, passing each to `take`, and
    /// returns that key (`None` when empty).
    pub(crate) fn pop_all_smallest(&mut self, mut take: impl FnMut(T)) -> Option<u64> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            self.refill();
        }
        self.len -= self.buckets[0].len();
        self.buckets[0].drain(..).for_each(|(_, item)| take(item));
        Some(self.last)
    }

    /// Removes and returns an entry of the smallest key.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(u64, T)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            self.refill();
        }
        self.len -= 1;
        self.buckets[0].pop()
    }

    /// Moves the first non-empty bucket's entries down, its smallest key
    /// becoming the last popped one (so at least one lands in bucket 0).
    fn refill(&mut self) {
        if self.occupied == 0 {
            return;
        }
        let i = self.occupied.trailing_zeros() as usize + 1;
        self.occupied &= self.occupied - 1;
        let mut moving = std::mem::take(&mut self.buckets[i]);
        self.last = moving.iter().map(|&(k, _)| k).min().unwrap_or(self.last);
        for &(k, item) in &moving {
            self.put(self.bucket(k), k, item);
        }
        moving.clear();
        self.buckets[i] = moving;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Pops come out in key order when every push is at least the last
        /// pop, as a sorted reference says.
        #[test]
        fn pops_are_sorted_under_monotone_pushes(
            ops in proptest::collection::vec((0u64..1 << 40, any::<bool>()), 1..300),
        ) {
            let mut heap = RadixHeap::default();
            let mut reference: Vec<u64> = Vec::new();
            let mut last = 0u64;
            for (i, &(delta, pop)) in ops.iter().enumerate() {
                if pop && !reference.is_empty() {
                    reference.sort_unstable();
                    let expected = reference.remove(0);
                    let (key, _) = heap.pop().expect("not empty");
                    prop_assert_eq!(key, expected);
                    last = key;
                } else {
                    heap.push(last + delta % (1 << (i % 41)), i);
                    reference.push(last + delta % (1 << (i % 41)));
                }
            }
            reference.sort_unstable();
            for expected in reference {
                prop_assert_eq!(heap.pop().map(|(k, _)| k), Some(expected));
            }
            prop_assert_eq!(heap.pop(), None);
        }
    }

    #[test]
    fn clear_allows_smaller_keys_again() {
        let mut heap = RadixHeap::default();
        heap.push(100, 1);
        heap.push(7, 2);
        assert_eq!(heap.pop(), Some((7, 2)));
        heap.clear();
        heap.push(3, 4);
        assert_eq!(heap.pop(), Some((3, 4)));
        assert_eq!(heap.pop(), None);
    }
}
