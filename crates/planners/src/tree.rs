//! The arena search tree shared by every planner: vertices in flat arrays
//! (point, parent index, cost-to-come), children as intrusive sibling lists,
//! and a [`NearestIndex`] beside them. Nothing allocates per sample once the
//! buffers have grown (they are kept across `plan()` calls).

use indoorsim_core::{Point, Real};

use crate::nearest::NearestIndex;
use crate::planner::{Bounds, TreeSnapshot};

/// Marker for "no vertex" in the index arrays (the root's parent, list ends).
pub(crate) const NONE: u32 = u32::MAX;

/// Vertices the arrays hold before their first reallocation: 64 keeps every
/// first allocation of a fresh planner small (at most 1 KiB per array, the
/// allocator's per-thread cache). On short RRT-Connect queries with a fresh
/// planner (`cargo bench --bench planners -- rrt-connect-short`, callgrind)
/// the two trees' `reset` cost 9.7 k instructions per call with 512 and
/// 5.3 k with 64 (of about 200 k; collision checks are 61 %). Larger trees
/// grow by doubling, once per planner (buffers are kept between calls).
const INITIAL_CAPACITY: usize = 64;

/// Outcome of `extend` (`crate::grow::extend`) toward a target, for
/// every variant (OMPL RRT-Connect's `GrowState`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Extend {
    /// The edge toward the target is blocked (or the step does not move);
    /// nothing was added.
    Trapped,
    /// A new vertex (the given index) was added, short of the end point.
    Advanced(usize),
    /// The end point (the goal, or RRT-Connect's target) is within λ and the
    /// edge to it is free; the given index is the vertex it connects from
    /// (the end point is not added).
    Reached(usize),
}

/// Vertices with parent indices and costs-to-come (cells, or seconds for
/// RRT-Dynamic). Vertex 0 is the root.
#[derive(Debug, Default)]
pub(crate) struct Tree {
    points: Vec<Point>,
    parent: Vec<u32>,
    cost: Vec<Real>,
    first_child: Vec<u32>,
    next_sibling: Vec<u32>,
    index: NearestIndex,
    stack: Vec<u32>,
}

impl Tree {
    /// Empties the tree and adds `root` (cost 0). Buckets of the nearest
    /// index are sized for queries of radius about `range` over `bounds`.
    pub(crate) fn reset(&mut self, root: Point, bounds: &Bounds, range: Real) {
        for v in [&mut self.parent, &mut self.first_child, &mut self.next_sibling] {
            v.clear();
        }
        self.points.clear();
        self.cost.clear();
        for v in [&mut self.parent, &mut self.first_child, &mut self.next_sibling] {
            v.reserve(INITIAL_CAPACITY);
        }
        self.points.reserve(INITIAL_CAPACITY);
        self.cost.reserve(INITIAL_CAPACITY);
        self.index.reset(bounds.min, bounds.max, range);
        self.push(root, NONE, 0.0);
    }

    fn push(&mut self, p: Point, parent: u32, cost: Real) -> usize {
        let i = self.points.len();
        self.points.push(p);
        self.parent.push(parent);
        self.cost.push(cost);
        self.first_child.push(NONE);
        self.next_sibling.push(NONE);
        self.index.insert(p);
        if parent != NONE {
            self.next_sibling[i] = self.first_child[parent as usize];
            self.first_child[parent as usize] = i as u32;
        }
        i
    }

    /// Number of vertices.
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// Position of vertex `i`, cells.
    pub(crate) fn point(&self, i: usize) -> Point {
        self.points[i]
    }

    /// Cost-to-come of vertex `i`.
    pub(crate) fn cost(&self, i: usize) -> Real {
        self.cost[i]
    }

    /// Sets the cost-to-come of vertex `i` (descendants untouched).
    pub(crate) fn set_cost(&mut self, i: usize, cost: Real) {
        self.cost[i] = cost;
    }

    /// Parent of vertex `i`, `None` for the root.
    pub(crate) fn parent(&self, i: usize) -> Option<usize> {
        let p = self.parent[i];
        (p != NONE).then_some(p as usize)
    }

    /// Adds a vertex at `p` under `parent` with cost-to-come `cost`.
    pub(crate) fn add(&mut self, p: Point, parent: usize, cost: Real) -> usize {
        self.push(p, parent as u32, cost)
    }

    /// The vertex nearest to `q`.
    pub(crate) fn nearest(&self, q: Point) -> usize {
        // The tree always holds its root, so the index is never empty.
        self.index.nearest(q).unwrap_or(0)
    }

    /// Fills `out` with the vertices within `radius` of `q`, by index.
    pub(crate) fn near(&mut self, q: Point, radius: Real, out: &mut Vec<u32>) {
        self.index.within(q, radius, out);
    }

    /// Moves vertex `node` (not the root) under `new_parent` with cost
    /// `new_cost`. Descendants keep their costs; see
    /// [`Tree::propagate_lengths`].
    pub(crate) fn reparent(&mut self, node: usize, new_parent: usize, new_cost: Real) {
        let old = self.parent[node];
        if old != NONE {
            let o = old as usize;
            if self.first_child[o] == node as u32 {
                self.first_child[o] = self.next_sibling[node];
            } else {
                let mut c = self.first_child[o];
                while c != NONE {
                    let next = self.next_sibling[c as usize];
                    if next == node as u32 {
                        self.next_sibling[c as usize] = self.next_sibling[node];
                        break;
                    }
                    c = next;
                }
            }
        }
        self.parent[node] = new_parent as u32;
        self.next_sibling[node] = self.first_child[new_parent];
        self.first_child[new_parent] = node as u32;
        self.cost[node] = new_cost;
    }

    /// Fills `out` with the children of `node`.
    pub(crate) fn children(&self, node: usize, out: &mut Vec<u32>) {
        out.clear();
        let mut c = self.first_child[node];
        while c != NONE {
            out.push(c);
            c = self.next_sibling[c as usize];
        }
    }

    /// Fills `out` with the descendants of `node` (not `node`), every vertex
    /// after its parent.
    pub(crate) fn descendants(&self, node: usize, out: &mut Vec<u32>) {
        out.clear();
        let mut c = self.first_child[node];
        while c != NONE {
            out.push(c);
            c = self.next_sibling[c as usize];
        }
        let mut k = 0;
        while k < out.len() {
            let mut c = self.first_child[out[k] as usize];
            while c != NONE {
                out.push(c);
                c = self.next_sibling[c as usize];
            }
            k += 1;
        }
    }

    /// Re-derives the cost of every descendant of `node` as its parent's cost
    /// plus the edge length (RRT* cost = path length).
    pub(crate) fn propagate_lengths(&mut self, node: usize) {
        let mut stack = std::mem::take(&mut self.stack);
        self.descendants(node, &mut stack);
        for &d in &stack {
            let d = d as usize;
            let p = self.parent[d] as usize;
            self.cost[d] = self.cost[p] + (self.points[d] - self.points[p]).norm();
        }
        self.stack = stack;
    }

    /// Writes the points from the root to `node` into `out` (cleared first).
    pub(crate) fn path_to(&self, node: usize, out: &mut Vec<Point>) {
        out.clear();
        let mut i = node as u32;
        while i != NONE {
            out.push(self.points[i as usize]);
            i = self.parent[i as usize];
        }
        out.reverse();
    }

    /// Appends every edge `(parent, child)` to `snapshot`.
    pub(crate) fn append_edges(&self, snapshot: &mut TreeSnapshot) {
        for (i, &p) in self.parent.iter().enumerate() {
            if p != NONE {
                snapshot.edges.push((self.points[p as usize], self.points[i]));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Bounds {
        Bounds::of_map(100, 100)
    }

    #[test]
    fn reparent_moves_subtree_and_propagates_lengths() {
        let mut t = Tree::default();
        t.reset(Point::new(0.0, 0.0), &bounds(), 50.0);
        let a = t.add(Point::new(10.0, 0.0), 0, 10.0);
        let b = t.add(Point::new(10.0, 10.0), a, 20.0);
        let c = t.add(Point::new(20.0, 10.0), b, 30.0);
        let d = t.add(Point::new(0.0, 10.0), 0, 10.0);
        t.reparent(b, d, 20.0);
        t.propagate_lengths(b);
        assert_eq!(t.parent(b), Some(d));
        assert_eq!(t.cost(c), 30.0);
        let mut out = Vec::new();
        t.descendants(a, &mut out);
        assert!(out.is_empty());
        t.descendants(0, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![1, 2, 3, 4]);
        t.reparent(b, 0, (t.point(b) - t.point(0)).norm());
        t.propagate_lengths(b);
        assert!((t.cost(c) - (200.0f64.sqrt() + 10.0)).abs() < 1e-12);
        let mut path = Vec::new();
        t.path_to(c, &mut path);
        assert_eq!(path, vec![Point::new(0.0, 0.0), Point::new(10.0, 10.0), Point::new(20.0, 10.0)]);
    }

    #[test]
    fn reparent_of_middle_sibling_keeps_other_children() {
        let mut t = Tree::default();
        t.reset(Point::new(0.0, 0.0), &bounds(), 50.0);
        let kids: Vec<usize> = (1..=3).map(|i| t.add(Point::new(i as Real, 0.0), 0, i as Real)).collect();
        let other = t.add(Point::new(0.0, 5.0), 0, 5.0);
        t.reparent(kids[1], other, 6.0);
        let mut out = Vec::new();
        t.descendants(other, &mut out);
        assert_eq!(out, vec![kids[1] as u32]);
        t.descendants(0, &mut out);
        assert_eq!(out.len(), 4);
        let mut snap = TreeSnapshot::default();
        t.append_edges(&mut snap);
        assert_eq!(snap.edges.len(), 4);
    }
}
