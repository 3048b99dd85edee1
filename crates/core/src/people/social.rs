//! Social metrics of a mission among people (SPEC §13): how close the robot
//! came to people and for how long, accumulated exactly over the crowd's
//! linear steps.
//!
//! Within one step the robot and every person move at constant velocity, so
//! for one person the edge distance is `|p + v·t| − (r_robot + r_person)`:
//! its minimum over the step, the time it spends below a threshold (one
//! interval, the roots of a quadratic) and the constant-velocity time to
//! contact (which falls linearly along the step, so its minimum is at the
//! step's end) are all closed form. Time in personal (intimate) space is the
//! length of the union of those intervals over all people.

use crate::collision_judge::disc_entry;
use crate::math::{Real, Vector};

/// Running social metrics of one mission.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SocialTally {
    /// Smallest edge-to-edge distance between the robot and a person, cells
    /// (`None` while no person has been in the world).
    pub min_person_distance: Option<Real>,
    /// Time with some person within the personal-space distance (edge to edge), s.
    pub personal_space_time_s: Real,
    /// Time with some person within the intimate-space distance, s.
    pub intimate_space_time_s: Real,
    /// Smallest constant-velocity time to contact, s (`None` if never on a
    /// collision course).
    pub min_time_to_collision_s: Option<Real>,
}

/// One person relative to the robot during a piece of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Relative {
    /// Robot centre minus person centre at the piece's start, cells.
    pub(crate) position: Vector,
    /// Robot velocity minus person velocity, cells/s.
    pub(crate) velocity: Vector,
    /// Sum of the two radii, cells.
    pub(crate) radii: Real,
}

impl SocialTally {
    /// Nothing measured yet.
    pub fn new() -> Self {
        Self {
            min_person_distance: None,
            personal_space_time_s: 0.0,
            intimate_space_time_s: 0.0,
            min_time_to_collision_s: None,
        }
    }

    /// Adds a piece of `duration` seconds with the people `relative`, for
    /// the `personal` and `intimate` distances (cells, edge to edge).
    pub(crate) fn add(&mut self, relative: &[Relative], duration: Real, personal: Real, intimate: Real) {
        if relative.is_empty() {
            return;
        }
        let mut personal_spans = Vec::with_capacity(relative.len());
        let mut intimate_spans = Vec::with_capacity(relative.len());
        for r in relative {
            let gap = min_norm(r.position, r.velocity, duration) - r.radii;
            self.min_person_distance = Some(self.min_person_distance.map_or(gap.max(0.0), |m| m.min(gap.max(0.0))));
            personal_spans.extend(inside(r.position, r.velocity, duration, r.radii + personal));
            intimate_spans.extend(inside(r.position, r.velocity, duration, r.radii + intimate));
            // On a collision course the time to contact falls linearly along
            // the piece (which ends at a contact at the latest): its minimum
            // is at the piece's end.
            let end = r.position + r.velocity * duration;
            if let Some(ttc) = disc_entry(end, r.velocity, Real::INFINITY, r.radii) {
                self.min_time_to_collision_s = Some(self.min_time_to_collision_s.map_or(ttc, |m| m.min(ttc)));
            }
        }
        self.personal_space_time_s += union_length(&mut personal_spans);
        self.intimate_space_time_s += union_length(&mut intimate_spans);
    }
}

impl Default for SocialTally {
    fn default() -> Self {
        Self::new()
    }
}

/// `min over τ ∈ [0, tmax]` of `|p + v·τ|`.
fn min_norm(p: Vector, v: Vector, tmax: Real) -> Real {
    let a = v.norm_squared();
    let tau = if a > 0.0 { (-p.dot(&v) / a).clamp(0.0, tmax) } else { 0.0 };
    (p + v * tau).norm()
}

/// The sub-interval of `[0, tmax]` on which `|p + v·τ| < rho`, if any.
fn inside(p: Vector, v: Vector, tmax: Real, rho: Real) -> Option<(Real, Real)> {
    let a = v.norm_squared();
    let half_b = p.dot(&v);
    let c = p.norm_squared() - rho * rho;
    if a == 0.0 {
        return (c < 0.0 && tmax > 0.0).then_some((0.0, tmax));
    }
    let disc = half_b * half_b - a * c;
    if disc <= 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let (lo, hi) = (((-half_b - root) / a).max(0.0), ((-half_b + root) / a).min(tmax));
    (lo < hi).then_some((lo, hi))
}

/// Length of the union of `spans` (sorted in place).
fn union_length(spans: &mut [(Real, Real)]) -> Real {
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    let mut current: Option<(Real, Real)> = None;
    for &(lo, hi) in spans.iter() {
        current = match current {
            Some((a, b)) if lo <= b => Some((a, b.max(hi))),
            Some((a, b)) => {
                total += b - a;
                Some((lo, hi))
            }
            None => Some((lo, hi)),
        };
    }
    total + current.map_or(0.0, |(a, b)| b - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_length_merges_overlaps() {
        let mut spans = [(0.3, 0.5), (0.0, 0.1), (0.05, 0.2), (0.5, 0.6)];
        assert!((union_length(&mut spans) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn a_person_passing_by_is_measured_in_closed_form() {
        // The person 10 cells to the side, the robot passing at 10 cells/s
        // from x = −10 to x = 10: edge distance 10 − 2, within 9 cells of
        // the edge (|p| < 11) for |x| < √21, i.e. 2√21 / 10 s.
        let r = Relative { position: Vector::new(-10.0, 10.0), velocity: Vector::new(10.0, 0.0), radii: 2.0 };
        let mut tally = SocialTally::new();
        tally.add(&[r], 2.0, 9.0, 1.0);
        assert!((tally.min_person_distance.unwrap() - 8.0).abs() < 1e-12);
        assert!((tally.personal_space_time_s - 2.0 * 21.0_f64.sqrt() / 10.0).abs() < 1e-12);
        assert_eq!(tally.intimate_space_time_s, 0.0);
        assert_eq!(tally.min_time_to_collision_s, None, "never on a collision course");
    }
}
