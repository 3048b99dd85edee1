//! The people layer (SPEC §13 "People"): every person at the scene's time as
//! a filled disc, with a short trail of where it walked during the last
//! [`TRAIL_S`] seconds, from the people the trace recorded at each scan.

use image::RgbImage;
use indoorsim_core::{Point, Real};

use super::mask::Mask;
use super::{MissionScene, PERSON_COLOUR};
use crate::trace::TracedPeople;

/// Length of a person's trail, simulated seconds.
pub(super) const TRAIL_S: Real = 2.0;

/// The snapshots a scene at `time_s` shows: the latest one at or before
/// `time_s` (where people are drawn) and those of the [`TRAIL_S`] seconds
/// before it, oldest first.
fn recent(people: &[TracedPeople], time_s: Real) -> &[TracedPeople] {
    let end = people.partition_point(|p| p.t_s <= time_s + 1e-9);
    let Some(latest) = end.checked_sub(1).map(|i| people[i].t_s) else { return &[] };
    let start = people[..end].partition_point(|p| p.t_s < latest - TRAIL_S);
    &people[start..end]
}

/// Draws the people of `scene` (trails thin and faint, bodies solid) into
/// `image` at `scale` pixels per cell.
pub(super) fn draw_people(image: &mut RgbImage, scale: Real, scene: &MissionScene<'_>) {
    let shown = recent(scene.people, scene.time_s);
    let Some(now) = shown.last() else { return };
    let (width, height) = image.dimensions();
    let mut trails = Mask::new(width, height, scale);
    let mut bodies = Mask::new(width, height, scale);
    for person in &now.people {
        let trail: Vec<Point> = shown
            .iter()
            .filter_map(|s| s.people.iter().find(|p| p.id == person.id))
            .map(|p| Point::new(p.x, p.y))
            .collect();
        trails.polyline(&trail, (0.2 * scale).max(0.5));
        bodies.disc(Point::new(person.x, person.y), (person.radius * scale).max(1.0));
    }
    trails.paint(image, PERSON_COLOUR, 0.45);
    bodies.paint(image, PERSON_COLOUR, 0.9);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::TracedPerson;

    fn at(t_s: Real, x: Real) -> TracedPeople {
        TracedPeople { t_s, people: vec![TracedPerson { id: 4, x, y: 1.0, radius: 0.5 }] }
    }

    #[test]
    fn recent_keeps_the_trail_up_to_the_scene_time() {
        let people: Vec<TracedPeople> = (0..10).map(|k| at(k as Real * 0.5, k as Real)).collect();
        let shown = recent(&people, 3.2);
        let times: Vec<Real> = shown.iter().map(|s| s.t_s).collect();
        assert_eq!(times, [1.0, 1.5, 2.0, 2.5, 3.0]);
        assert!(recent(&people, -1.0).is_empty());
        let last: Vec<Real> = recent(&people, 100.0).iter().map(|s| s.t_s).collect();
        assert_eq!(last, [2.5, 3.0, 3.5, 4.0, 4.5], "the last snapshot and its trail");
    }
}
