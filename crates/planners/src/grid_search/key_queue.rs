//! D\* Lite's open list: a min-priority queue of `([k1, k2], vertex)`
//! entries in the exact order of `(k1, k2, vertex)`, cheaper than a binary
//! heap over the whole triple because D\* Lite's `k1` hardly ever goes below
//! the last popped one (within one `compute_shortest_path` its pops are
//! monotone; only a repair's first updates and the keys a moved start makes
//! stale fall below).
//!
//! The entries whose `k1` is above the last popped `k1` wait in a
//! [`RadixHeap`] over `k1`; the entries equal to it — the ones that pop
//! next — form a binary heap over `(k2, vertex)`, refilled with the radix
//! heap's whole smallest group when it runs dry. Entries below it go to a
//! binary heap of their own, which pops first (all its `k1` are smaller).
//! So any sequence of pushes pops exactly in the order of one binary heap
//! over the triple.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::RadixHeap;

/// A D\* Lite key `[k1, k2]`.
pub(crate) type Key = (u64, u64);

/// The queue (module docs).
#[derive(Debug, Default)]
pub(crate) struct KeyQueue {
    /// The last popped `k1` outside `below`.
    last: u64,
    /// Entries of `k1 = last`, by `(k2, vertex)`.
    equal: BinaryHeap<Reverse<(u64, u32)>>,
    /// Entries of `k1 > last`: `(k2, vertex)` under key `k1`.
    above: RadixHeap<(u64, u32)>,
    /// Entries of `k1 < last`, by the whole triple.
    below: BinaryHeap<Reverse<(Key, u32)>>,
}

impl KeyQueue {
    /// Empties the queue, keeping its memory.
    pub(crate) fn clear(&mut self) {
        self.above.clear();
        self.equal.clear();
        self.below.clear();
        self.last = 0;
    }

    /// Adds vertex `v` with `key`.
    #[inline]
    pub(crate) fn push(&mut self, key: Key, v: usize) {
        let v = v as u32;
        match key.0.cmp(&self.last) {
            std::cmp::Ordering::Less => self.below.push(Reverse((key, v))),
            std::cmp::Ordering::Equal => self.equal.push(Reverse((key.1, v))),
            std::cmp::Ordering::Greater => self.above.push(key.0, (key.1, v)),
        }
    }

    /// The smallest entry, without removing it (it may move between heaps).
    #[inline]
    pub(crate) fn peek(&mut self) -> Option<(Key, usize)> {
        if let Some(&Reverse((key, v))) = self.below.peek() {
            return Some((key, v as usize));
        }
        if self.equal.is_empty() {
            let equal = &mut self.equal;
            if let Some(k1) = self.above.pop_all_smallest(|entry| equal.push(Reverse(entry))) {
                self.last = k1;
            }
        }
        self.equal.peek().map(|&Reverse((k2, v))| ((self.last, k2), v as usize))
    }

    /// Removes the smallest entry (the one [`KeyQueue::peek`] returns).
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(Key, usize)> {
        let top = self.peek()?;
        if self.below.pop().is_none() {
            self.equal.pop();
        }
        Some(top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A push (`k1` offset from the last pop, possibly below it; `k2`) or a
    /// pop.
    #[derive(Debug, Clone)]
    enum Op {
        Push(i64, u64, u32),
        Pop,
    }

    fn op() -> impl Strategy<Value = Op> {
        prop_oneof![
            3 => (-8i64..64, 0u64..4, 0u32..16).prop_map(|(d, k2, v)| Op::Push(d, k2, v)),
            3 => (-(1i64 << 40)..1 << 40, any::<u64>(), any::<u32>()).prop_map(|(d, k2, v)| Op::Push(d, k2, v)),
            4 => Just(Op::Pop),
        ]
    }

    proptest! {
        /// Any pushes, monotone or not, with many equal `k1` and `k2`, pop
        /// exactly as one binary heap over `(k1, k2, vertex)`.
        #[test]
        fn pops_as_a_binary_heap_over_the_triple(ops in proptest::collection::vec(op(), 1..400)) {
            let mut queue = KeyQueue::default();
            let mut reference = BinaryHeap::new();
            let mut last = 1u64 << 50;
            for op in ops {
                match op {
                    Op::Push(d, k2, v) => {
                        let key = (last.saturating_add_signed(d), k2);
                        queue.push(key, v as usize);
                        reference.push(Reverse((key, v as usize)));
                    }
                    Op::Pop => {
                        let expected = reference.pop().map(|Reverse(e)| e);
                        prop_assert_eq!(queue.peek(), expected);
                        prop_assert_eq!(queue.pop(), expected);
                        if let Some(((k1, _), _)) = expected {
                            last = k1;
                        }
                    }
                }
            }
            while let Some(Reverse(expected)) = reference.pop() {
                prop_assert_eq!(queue.pop(), Some(expected));
            }
            prop_assert_eq!(queue.pop(), None);
        }
    }

    #[test]
    fn clear_empties_and_allows_any_key() {
        let mut queue = KeyQueue::default();
        queue.push((100, 0), 1);
        queue.push((7, 3), 2);
        queue.push((7, 1), 3);
        assert_eq!(queue.pop(), Some(((7, 1), 3)));
        queue.clear();
        assert_eq!(queue.peek(), None);
        queue.push((3, 9), 4);
        assert_eq!(queue.pop(), Some(((3, 9), 4)));
        assert_eq!(queue.pop(), None);
    }
}
