//! The map layers of a mission picture, each drawn by one function, bottom
//! to top in the order [`draw_scene`] calls them.

use image::RgbImage;
use indoorsim_core::{MoverShape, Point, Real};

use super::knowledge;
use super::mask::Mask;
use super::{
    BEAM_COLOUR, CONTROL_POINT_COLOUR, GLOBAL_COLOUR, GOAL_COLOUR, INFLATED_COLOUR, LOCAL_COLOUR, MOVER_COLOUR,
    MissionScene, ROBOT_COLOUR, ROUTE_COLOUR, START_COLOUR, TRAJECTORY_COLOUR, TREE_COLOUR, UNKNOWN_COLOUR,
};

/// Picture geometry shared by the layers: size, scale and line widths.
struct Pen {
    width: u32,
    height: u32,
    scale: Real,
    /// Half-width of thin lines (routes, paths), pixels.
    thin: Real,
    /// Half-width of the trajectory, pixels.
    thick: Real,
}

impl Pen {
    fn mask(&self) -> Mask {
        Mask::new(self.width, self.height, self.scale)
    }
}

/// Draws every layer of `scene` into `image` (already the map's size at
/// `scale`, filled with the free colour).
pub(super) fn draw_scene(image: &mut RgbImage, scene: &MissionScene<'_>, scale: Real) {
    let pen = Pen {
        width: image.width(),
        height: image.height(),
        scale,
        // At least half a pixel, thicker when zoomed.
        thin: (0.15 * scale).max(0.5),
        thick: (0.3 * scale).max(0.75),
    };
    maps(image, &pen, scene);
    tree(image, &pen, scene);
    movers(image, &pen, scene);
    super::people::draw_people(image, scale, scene);
    beams(image, &pen, scene);
    routes(image, &pen, scene);
    trajectory(image, &pen, scene);
    knowledge::stops(image, || pen.mask(), scene, scale);
    robot(image, &pen, scene);
    markers(image, &pen, scene);
}

/// Global map (grey, unknown bluish), the local map's inflated margin
/// (faint rose) and the local map (black; a log-odds map in three tones,
/// [`knowledge::unknown_and_free`], [`knowledge::occupied`]).
fn maps(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let mut layer = pen.mask();
    layer.cells(scene.global, |v| v == 1 || v > 2);
    layer.paint(image, GLOBAL_COLOUR, 1.0);
    let mut layer = pen.mask();
    layer.cells(scene.global, |v| v == 2);
    layer.paint(image, UNKNOWN_COLOUR, 1.0);
    // A log-odds map shows its three states under the margin.
    let tri_state = knowledge::unknown_and_free(image, || pen.mask(), scene);
    let mut layer = pen.mask();
    layer.cells(scene.local_map.inflated(), |v| v != 0);
    layer.paint(image, INFLATED_COLOUR, 0.3);
    if tri_state {
        knowledge::occupied(image, || pen.mask(), scene);
    } else {
        let mut layer = pen.mask();
        layer.cells(scene.local_map.raw(), |v| v != 0);
        layer.paint(image, LOCAL_COLOUR, 1.0);
    }
}

/// The last planner tree: thinnest lines, light.
fn tree(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let Some(tree) = scene.tree else { return };
    let mut layer = pen.mask();
    for (a, b) in &tree.edges {
        layer.segment(*a, *b, 0.5);
    }
    layer.paint(image, TREE_COLOUR, 0.6);
}

/// Mover paths (thin, faint) and bodies at the scene's time.
fn movers(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    for mover in scene.movers {
        let mut path = pen.mask();
        path.polyline(mover.waypoints(), pen.thin);
        path.paint(image, MOVER_COLOUR, 0.45);
        let state = mover.state_at(scene.time_s);
        let mut body = pen.mask();
        match state.shape {
            MoverShape::Disc { radius } => body.disc(state.center, (radius * pen.scale).max(1.0)),
            MoverShape::Box { half_width, half_height } => body.rect(
                state.center.x - half_width,
                state.center.x + half_width,
                state.center.y - half_height,
                state.center.y + half_height,
            ),
        }
        body.paint(image, MOVER_COLOUR, 0.85);
    }
}

/// The sensor beams of the latest scan, faint, from the sensor position.
fn beams(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let Some(beams) = scene.beams else { return };
    let mut layer = pen.mask();
    for end in &beams.ends {
        layer.segment(beams.origin, *end, 0.5);
    }
    layer.paint(image, BEAM_COLOUR, 0.25);
}

/// Every planned route (older ones fainter) and their control points.
fn routes(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let routes = scene.routes;
    for (i, route) in routes.iter().enumerate() {
        // Oldest 0.25 opaque, newest fully opaque.
        let alpha = if routes.len() > 1 { 0.25 + 0.75 * i as Real / (routes.len() - 1) as Real } else { 1.0 };
        let points: Vec<Point> = route.points.iter().map(|p| Point::new(p[0], p[1])).collect();
        let mut line = pen.mask();
        line.polyline(&points, pen.thin);
        line.paint(image, ROUTE_COLOUR, alpha);
    }
    let mut dots = pen.mask();
    for route in routes {
        for p in &route.points {
            dots.disc(Point::new(p[0], p[1]), (0.5 * pen.scale).max(1.5));
        }
    }
    dots.paint(image, CONTROL_POINT_COLOUR, 1.0);
}

/// The driven trajectory, a solid line.
fn trajectory(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let poses: Vec<Point> = scene.poses.iter().map(|p| Point::new(p.x, p.y)).collect();
    let mut line = pen.mask();
    line.polyline(&poses, pen.thick);
    line.paint(image, TRAJECTORY_COLOUR, 1.0);
}

/// The robot footprint (a ring) and its heading at the last pose.
fn robot(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let Some(end) = scene.poses.last() else { return };
    let centre = Point::new(end.x, end.y);
    let radius_px = (scene.robot_radius * pen.scale).max(3.0);
    let mut robot = pen.mask();
    robot.ring(centre, radius_px, pen.thin);
    let reach = radius_px / pen.scale * 1.6;
    let tip = Point::new(end.x + reach * end.theta.cos(), end.y + reach * end.theta.sin());
    robot.segment(centre, tip, pen.thin);
    robot.paint(image, ROBOT_COLOUR, 1.0);
}

/// Start (red) and goal (yellow) discs, on top of everything.
fn markers(image: &mut RgbImage, pen: &Pen, scene: &MissionScene<'_>) {
    let marker = (0.8 * pen.scale).max(3.0);
    let mut start = pen.mask();
    start.disc(scene.start, marker);
    start.paint(image, START_COLOUR, 1.0);
    let mut goal = pen.mask();
    goal.disc(scene.goal, marker);
    goal.paint(image, GOAL_COLOUR, 1.0);
}
