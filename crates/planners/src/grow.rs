//! The skeleton every RRT variant shares, in the papers' words: `extend`
//! one tree toward a target (`nearest` → `steer` → check → add), one
//! iteration toward the goal ([`grow`]), the route to the exact goal, and
//! the end of a call ([`finish`]: route, tree snapshot, statistics). What a
//! variant changes is how a steered point joins the tree ([`Join`]): RRT
//! adds it under the nearest vertex; RRT* chooses its parent and rewires;
//! RRT-Dynamic does the same with arrival times and timed edge checks.

use indoorsim_core::{Point, Real};

use crate::planner::{Plan, PlanRequest, PlanStats, TreeSnapshot};
use crate::steer::{Checks, Stopwatch, push_goal, steer};
use crate::tree::{Extend, Tree};

/// How a steered point joins a tree: the step of `extend` after `steer`.
/// The defaults are RRT's: the static edge check, and the new vertex under
/// the nearest one at cost-to-come + edge length.
pub(crate) trait Join {
    /// Whether the edge from vertex `i` to `q` is free.
    fn edge_free(&mut self, checks: &mut Checks<'_>, tree: &Tree, i: usize, q: Point) -> bool {
        checks.segment(tree.point(i), q)
    }

    /// Adds `new`, steered from vertex `nearest`, to `tree`; `None` when no
    /// free edge joins it.
    fn join(&mut self, checks: &mut Checks<'_>, tree: &mut Tree, nearest: usize, new: Point) -> Option<usize> {
        let from = tree.point(nearest);
        self.edge_free(checks, tree, nearest, new)
            .then(|| tree.add(new, nearest, tree.cost(nearest) + (new - from).norm()))
    }
}

/// RRT's (and RRT-Connect's) [`Join`]: the defaults.
#[derive(Debug)]
pub(crate) struct Plain;

impl Join for Plain {}

/// `extend` `tree` toward `target`: see [`extend_from`], from the vertex
/// nearest to `target`.
pub(crate) fn extend(
    tree: &mut Tree,
    checks: &mut Checks<'_>,
    join: &mut impl Join,
    target: Point,
    range: Real,
    end: Point,
) -> Extend {
    let nearest = tree.nearest(target);
    extend_from(tree, checks, join, nearest, target, range, end)
}

/// `extend` `tree` from vertex `nearest` toward `target`: `steer` at most
/// `range`; a steered point equal to `end` (the goal, or RRT-Connect's
/// target) is never added — `Reached` names the vertex with a free edge to
/// it; any other point is joined ([`Join::join`], `Advanced`) or the edge is
/// blocked (`Trapped`). A step that does not move is `Reached` when it
/// stands on `end`, else `Trapped`.
pub(crate) fn extend_from(
    tree: &mut Tree,
    checks: &mut Checks<'_>,
    join: &mut impl Join,
    nearest: usize,
    target: Point,
    range: Real,
    end: Point,
) -> Extend {
    let from = tree.point(nearest);
    let new = steer(from, target, range);
    if new == from {
        return if new == end { Extend::Reached(nearest) } else { Extend::Trapped };
    }
    if new == end {
        return if join.edge_free(checks, tree, nearest, new) { Extend::Reached(nearest) } else { Extend::Trapped };
    }
    join.join(checks, tree, nearest, new).map_or(Extend::Trapped, Extend::Advanced)
}

/// One iteration of a single-tree planner after sampling `target`: extend
/// toward it, then, if the new vertex lies within `min(goal_tolerance, λ)`
/// of the goal, try its goal edge. Returns the vertex whose goal edge is
/// free, if any.
pub(crate) fn grow(
    tree: &mut Tree,
    checks: &mut Checks<'_>,
    join: &mut impl Join,
    req: &PlanRequest<'_>,
    target: Point,
) -> Option<usize> {
    match extend(tree, checks, join, target, req.range, req.goal) {
        Extend::Trapped => None,
        Extend::Reached(v) => Some(v),
        Extend::Advanced(v) => {
            let p = tree.point(v);
            ((req.goal - p).norm() <= req.goal_try_radius() && join.edge_free(checks, tree, v, req.goal)).then_some(v)
        }
    }
}

/// Whether the goal is within `min(goal_tolerance, λ)` of the start and the
/// root's goal edge is free (step 2 of RRT's module doc).
pub(crate) fn goal_from_start(
    tree: &Tree,
    checks: &mut Checks<'_>,
    join: &mut impl Join,
    req: &PlanRequest<'_>,
) -> bool {
    (req.goal - req.start).norm() <= req.goal_try_radius() && join.edge_free(checks, tree, 0, req.goal)
}

/// The route root → … → vertex `last` → the exact goal.
pub(crate) fn route_to(tree: &Tree, last: usize, goal: Point) -> Vec<Point> {
    let mut route = Vec::with_capacity(32);
    tree.path_to(last, &mut route);
    push_goal(&mut route, goal);
    route
}

/// The successful end of a call: the route, the trees' edges when
/// `record_tree` is on, and the statistics.
pub(crate) fn finish(
    route: Vec<Point>,
    trees: &[&Tree],
    record_tree: bool,
    iterations: u64,
    checks: &Checks<'_>,
    watch: &Stopwatch,
) -> Plan {
    let tree = record_tree.then(|| {
        let mut s = TreeSnapshot::default();
        trees.iter().for_each(|t| t.append_edges(&mut s));
        s
    });
    let stats = PlanStats {
        iterations,
        tree_size: trees.iter().map(|t| t.len()).sum(),
        collision_checks: checks.count,
        time_s: watch.elapsed_s(),
    };
    Plan { route, stats, tree }
}

/// The `impl Planner` of a tree planner, written once: `$ty` has the fields
/// `params` and `record_tree` and a method `search(&mut self, req, rng)`.
macro_rules! tree_planner {
    ($ty:ty, $name:literal, $summary:literal, $reference:literal $(, predicts_movers: $predicts:literal)?) => {
        impl $crate::planner::Planner for $ty {
            fn name(&self) -> &'static str {
                $name
            }

            fn info(&self) -> $crate::planner::PlannerInfo {
                use $crate::params::Params as _;
                $crate::planner::PlannerInfo {
                    name: $name,
                    summary: $summary,
                    reference: $reference,
                    params: self.params.describe(),
                }
            }

            fn set_record_tree(&mut self, on: bool) {
                self.record_tree = on;
            }

            $(fn predicts_movers(&self) -> bool {
                $predicts
            })?

            fn plan(
                &mut self,
                req: &$crate::planner::PlanRequest<'_>,
                rng: &mut dyn rand::Rng,
            ) -> Result<$crate::planner::Plan, $crate::planner::PlanError> {
                self.search(req, rng)
            }
        }
    };
}
pub(crate) use tree_planner;
