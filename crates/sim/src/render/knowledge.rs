//! The layers of SPEC §13's models: the tri-state local map of a log-odds
//! mission (unknown, free, occupied in three tones) and the points where
//! sensing while moving stopped the robot to replan. Both are drawn only
//! when the scene has them, so a seed-mode picture is unchanged.

use image::{Rgb, RgbImage};
use indoorsim_core::{CellState, Point, Real};

use super::MissionScene;
use super::mask::Mask;

/// Cells a log-odds map does not know yet: a grey wash over the map.
pub const KNOWN_UNKNOWN_COLOUR: Rgb<u8> = Rgb([150, 150, 165]);
/// Cells a log-odds map knows to be free: a pale green.
pub const KNOWN_FREE_COLOUR: Rgb<u8> = Rgb([222, 245, 222]);
/// Opacity of the unknown wash (the ground truth shows through).
pub const KNOWN_UNKNOWN_ALPHA: Real = 0.45;
/// Cells a log-odds map knows to be occupied: the seed's "seen" black.
pub const KNOWN_OCCUPIED_COLOUR: Rgb<u8> = super::LOCAL_COLOUR;
/// Mid-segment stops (sensing while moving): magenta rings.
pub const STOP_COLOUR: Rgb<u8> = Rgb([230, 0, 160]);

/// The unknown and free cells of a log-odds local map (under the inflated
/// margin); returns whether it drew (the map is a log-odds one). Unknown
/// cells get a translucent grey (the ground truth shows through), free
/// cells a pale green.
pub(super) fn unknown_and_free(image: &mut RgbImage, mask: impl Fn() -> Mask, scene: &MissionScene<'_>) -> bool {
    let Some(known) = scene.local_map.knowledge() else {
        return false;
    };
    for (state, colour, alpha) in
        [(CellState::Unknown, KNOWN_UNKNOWN_COLOUR, KNOWN_UNKNOWN_ALPHA), (CellState::Free, KNOWN_FREE_COLOUR, 1.0)]
    {
        let mut layer = mask();
        layer.cells(known, |v| CellState::from_u8(v) == state);
        layer.paint(image, colour, alpha);
    }
    true
}

/// The occupied cells of a log-odds local map, black (over the margin, as
/// the seed's hit cells are).
pub(super) fn occupied(image: &mut RgbImage, mask: impl Fn() -> Mask, scene: &MissionScene<'_>) {
    if let Some(known) = scene.local_map.knowledge() {
        let mut layer = mask();
        layer.cells(known, |v| CellState::from_u8(v) == CellState::Occupied);
        layer.paint(image, KNOWN_OCCUPIED_COLOUR, 1.0);
    }
}

/// A ring at every stop of the scene (none without sensing while moving).
pub(super) fn stops(image: &mut RgbImage, mask: impl Fn() -> Mask, scene: &MissionScene<'_>, scale: Real) {
    if scene.stops.is_empty() {
        return;
    }
    let radius = (0.9 * scale).max(3.0);
    let width = (0.2 * scale).max(0.75);
    let mut layer = mask();
    for stop in scene.stops {
        layer.ring(Point::new(stop.x, stop.y), radius, width);
    }
    layer.paint(image, STOP_COLOUR, 1.0);
}
