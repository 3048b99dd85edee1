//! A picture of the final state of one mission (`indoorsim render`).
//!
//! [`RenderObserver`] attaches to a mission through the observer hooks and
//! only records (it wraps a [`TraceObserver`]), so observing never changes the
//! mission. [`render_mission`] then draws a [`MissionScene`] into an RGB
//! image, `scale` pixels per cell. Pixel `(px, py)` covers the world square
//! `[px / scale, (px + 1) / scale] × [py / scale, (py + 1) / scale]` in
//! continuous cells (origin top-left, x = column, y = row down), so the
//! picture has the orientation of the map image.
//!
//! Layers, bottom to top: global map (light grey obstacles on white), the
//! inflated margin of the local map (faint rose), the local map (black),
//! moving-obstacle paths (thin violet) and their footprints at the final time
//! (violet), every planned route (blue, older ones fainter), the control
//! points of every route (cyan dots), the driven trajectory (solid green),
//! the robot footprint and heading at the end (orange), start (red) and goal
//! (yellow). No caption is drawn (that would need a font).

use image::{Rgb, RgbImage};
use indoorsim_core::{LocalMap, MoverShape, MovingObstacle, Occupancy, OccupancyGrid, Point, Real};

use crate::observer::{MissionEvent, MissionObserver};
use crate::trace::{Trace, TraceObserver};

/// Largest picture [`render_mission`] draws, pixels (width × height).
pub const MAX_RENDER_PIXELS: u64 = 64 * 1024 * 1024;

/// Background (free cells of the global map).
pub const FREE_COLOUR: Rgb<u8> = Rgb([255, 255, 255]);
/// Occupied cells of the global map.
pub const GLOBAL_COLOUR: Rgb<u8> = Rgb([205, 205, 205]);
/// Unknown cells of the global map.
pub const UNKNOWN_COLOUR: Rgb<u8> = Rgb([225, 225, 232]);
/// The inflated margin of the local map (blended faintly over the map).
pub const INFLATED_COLOUR: Rgb<u8> = Rgb([230, 120, 120]);
/// Occupied cells of the local map (what the robot has seen).
pub const LOCAL_COLOUR: Rgb<u8> = Rgb([0, 0, 0]);
/// Planned routes (the newest opaque, older ones fainter).
pub const ROUTE_COLOUR: Rgb<u8> = Rgb([40, 90, 230]);
/// Control points of the routes.
pub const CONTROL_POINT_COLOUR: Rgb<u8> = Rgb([0, 220, 230]);
/// The driven trajectory.
pub const TRAJECTORY_COLOUR: Rgb<u8> = Rgb([0, 150, 40]);
/// The robot footprint and heading at the end.
pub const ROBOT_COLOUR: Rgb<u8> = Rgb([255, 130, 0]);
/// Moving obstacles and their paths.
pub const MOVER_COLOUR: Rgb<u8> = Rgb([150, 60, 200]);
/// The start position.
pub const START_COLOUR: Rgb<u8> = Rgb([255, 0, 0]);
/// The goal position.
pub const GOAL_COLOUR: Rgb<u8> = Rgb([255, 255, 0]);

/// Why a mission picture cannot be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The scale is not a positive finite number.
    #[error("render scale {0}: must be a positive finite number of pixels per cell")]
    BadScale(Real),
    /// The picture would be empty or larger than [`MAX_RENDER_PIXELS`].
    #[error("render size {width}x{height} pixels: must be between 1x1 and {max} pixels in all")]
    BadSize {
        /// Picture width, pixels.
        width: u64,
        /// Picture height, pixels.
        height: u64,
        /// The pixel limit.
        max: u64,
    },
}

/// A [`MissionObserver`] that records what [`render_mission`] draws: the
/// trace (poses, routes) of the mission. It only reads the events.
#[derive(Debug, Default, Clone)]
pub struct RenderObserver {
    trace: TraceObserver,
}

impl RenderObserver {
    /// An empty recorder.
    pub fn new() -> Self {
        Self::default()
    }

    /// The trace recorded so far.
    pub fn trace(&self) -> &Trace {
        self.trace.trace()
    }

    /// The finished trace.
    pub fn into_trace(self) -> Trace {
        self.trace.into_trace()
    }
}

impl MissionObserver for RenderObserver {
    fn on_event(&mut self, event: &MissionEvent<'_>) {
        self.trace.on_event(event);
    }
}

/// Everything one mission picture shows. Positions in continuous cells.
#[derive(Debug, Clone, Copy)]
pub struct MissionScene<'a> {
    /// The ground-truth global map.
    pub global: &'a OccupancyGrid,
    /// The robot's local map at the end (same size as `global`).
    pub local_map: &'a LocalMap,
    /// Poses and routes of the mission.
    pub trace: &'a Trace,
    /// The moving obstacles of the world (drawn at [`MissionScene::end_time_s`]).
    pub movers: &'a [MovingObstacle],
    /// Start position, cells.
    pub start: Point,
    /// Goal position, cells.
    pub goal: Point,
    /// Robot footprint radius, cells.
    pub robot_radius: Real,
    /// Simulated time of the final state, seconds.
    pub end_time_s: Real,
}

/// Picture size in pixels for a `width × height` cell map at `scale`
/// pixels per cell: each side is `round(cells × scale)`.
///
/// ```
/// use indoorsim_sim::render::picture_size;
/// assert_eq!(picture_size(40, 30, 2.0), Ok((80, 60)));
/// assert!(picture_size(40, 30, 0.0).is_err());
/// ```
pub fn picture_size(width: usize, height: usize, scale: Real) -> Result<(u32, u32), RenderError> {
    if !scale.is_finite() || scale <= 0.0 {
        return Err(RenderError::BadScale(scale));
    }
    let w = (width as Real * scale).round();
    let h = (height as Real * scale).round();
    let bad = || RenderError::BadSize { width: w as u64, height: h as u64, max: MAX_RENDER_PIXELS };
    if w < 1.0 || h < 1.0 || w * h > MAX_RENDER_PIXELS as Real {
        return Err(bad());
    }
    Ok((w as u32, h as u32))
}

/// A pixel mask: which pixels a shape covers, composited later with one
/// colour and one opacity (so overlapping strokes of one shape do not darken).
struct Mask {
    width: u32,
    height: u32,
    scale: Real,
    bits: Vec<bool>,
}

impl Mask {
    fn new(width: u32, height: u32, scale: Real) -> Self {
        Self { width, height, scale, bits: vec![false; width as usize * height as usize] }
    }

    /// Pixel index range whose centres may lie within `reach` pixels of the
    /// world interval `[lo, hi]` along one axis of `size` pixels.
    fn span(&self, lo: Real, hi: Real, reach: Real, size: u32) -> std::ops::Range<u32> {
        let a = ((lo * self.scale - reach - 0.5).floor().max(0.0)) as u32;
        let b = ((hi * self.scale + reach + 0.5).ceil().max(0.0) as u32).min(size);
        a.min(b)..b
    }

    /// Sets every pixel whose centre satisfies `inside` (given in pixel
    /// coordinates), within the world box `[x0, x1] × [y0, y1]` widened by `reach` pixels.
    fn fill_where(&mut self, x0: Real, x1: Real, y0: Real, y1: Real, reach: Real, inside: impl Fn(Real, Real) -> bool) {
        for py in self.span(y0, y1, reach, self.height) {
            for px in self.span(x0, x1, reach, self.width) {
                if inside(px as Real + 0.5, py as Real + 0.5) {
                    self.bits[py as usize * self.width as usize + px as usize] = true;
                }
            }
        }
    }

    /// A segment from `a` to `b` (cells), `half_px` pixels either side.
    fn segment(&mut self, a: Point, b: Point, half_px: Real) {
        let s = self.scale;
        // Long segments in short pieces, so each bounding box stays small.
        let pieces = (((b - a).norm() * s) / 16.0).ceil().max(1.0) as usize;
        for i in 0..pieces {
            let p = a + (b - a) * (i as Real / pieces as Real);
            let q = a + (b - a) * ((i + 1) as Real / pieces as Real);
            let (px, py, qx, qy) = (p.x * s, p.y * s, q.x * s, q.y * s);
            self.fill_where(p.x.min(q.x), p.x.max(q.x), p.y.min(q.y), p.y.max(q.y), half_px, |x, y| {
                point_segment_distance(x, y, px, py, qx, qy) <= half_px
            });
        }
    }

    /// A polyline through `points` (cells).
    fn polyline(&mut self, points: &[Point], half_px: Real) {
        if let [only] = points {
            self.disc(*only, half_px);
        }
        for w in points.windows(2) {
            self.segment(w[0], w[1], half_px);
        }
    }

    /// A filled disc around `c` (cells) of `radius_px` pixels.
    fn disc(&mut self, c: Point, radius_px: Real) {
        let (cx, cy) = (c.x * self.scale, c.y * self.scale);
        self.fill_where(c.x, c.x, c.y, c.y, radius_px, |x, y| {
            (x - cx).powi(2) + (y - cy).powi(2) <= radius_px * radius_px
        });
    }

    /// A ring around `c` (cells): radius `radius_px`, `half_px` either side.
    fn ring(&mut self, c: Point, radius_px: Real, half_px: Real) {
        let (cx, cy) = (c.x * self.scale, c.y * self.scale);
        self.fill_where(c.x, c.x, c.y, c.y, radius_px + half_px, |x, y| {
            ((x - cx).hypot(y - cy) - radius_px).abs() <= half_px
        });
    }

    /// A filled axis-aligned box, world `[x0, x1] × [y0, y1]` (cells).
    fn rect(&mut self, x0: Real, x1: Real, y0: Real, y1: Real) {
        let s = self.scale;
        self.fill_where(x0, x1, y0, y1, 0.0, |x, y| x >= x0 * s && x <= x1 * s && y >= y0 * s && y <= y1 * s);
    }

    /// Every pixel whose centre lies in a cell of `grid` for which `pick` holds.
    fn cells(&mut self, grid: &OccupancyGrid, pick: impl Fn(u8) -> bool) {
        let (gw, gh) = (Occupancy::width(grid), Occupancy::height(grid));
        for py in 0..self.height {
            let row = (((py as Real + 0.5) / self.scale) as usize).min(gh.saturating_sub(1));
            for px in 0..self.width {
                let col = (((px as Real + 0.5) / self.scale) as usize).min(gw.saturating_sub(1));
                if pick(grid.cells()[row * gw + col]) {
                    self.bits[py as usize * self.width as usize + px as usize] = true;
                }
            }
        }
    }

    /// Paints the covered pixels of `image` with `colour` at opacity `alpha` (0–1).
    fn paint(&self, image: &mut RgbImage, colour: Rgb<u8>, alpha: Real) {
        let alpha = alpha.clamp(0.0, 1.0);
        for (i, _) in self.bits.iter().enumerate().filter(|(_, b)| **b) {
            let (x, y) = ((i % self.width as usize) as u32, (i / self.width as usize) as u32);
            let pixel = image.get_pixel_mut(x, y);
            for k in 0..3 {
                let mixed = pixel.0[k] as Real * (1.0 - alpha) + colour.0[k] as Real * alpha;
                pixel.0[k] = mixed.round().clamp(0.0, 255.0) as u8;
            }
        }
    }
}

/// Distance from `(x, y)` to the segment `(ax, ay)`–`(bx, by)`.
fn point_segment_distance(x: Real, y: Real, ax: Real, ay: Real, bx: Real, by: Real) -> Real {
    let (dx, dy) = (bx - ax, by - ay);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 { (((x - ax) * dx + (y - ay) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (x - (ax + t * dx)).hypot(y - (ay + t * dy))
}

/// Draws `scene` at `scale` pixels per cell (see the module doc for the
/// layers and colours). The picture is `round(width × scale) ×
/// round(height × scale)` pixels.
///
/// Errors: a scale that is not positive and finite, or a picture that would
/// be empty or exceed [`MAX_RENDER_PIXELS`].
pub fn render_mission(scene: &MissionScene<'_>, scale: Real) -> Result<RgbImage, RenderError> {
    let (width, height) = picture_size(Occupancy::width(scene.global), Occupancy::height(scene.global), scale)?;
    let mut image = RgbImage::from_pixel(width, height, FREE_COLOUR);
    let mask = || Mask::new(width, height, scale);
    // Line half-widths in pixels: at least half a pixel, thicker when zoomed.
    let thin = (0.15 * scale).max(0.5);
    let thick = (0.3 * scale).max(0.75);

    let mut layer = mask();
    layer.cells(scene.global, |v| v == 1 || v > 2);
    layer.paint(&mut image, GLOBAL_COLOUR, 1.0);
    let mut layer = mask();
    layer.cells(scene.global, |v| v == 2);
    layer.paint(&mut image, UNKNOWN_COLOUR, 1.0);
    let mut layer = mask();
    layer.cells(scene.local_map.inflated(), |v| v != 0);
    layer.paint(&mut image, INFLATED_COLOUR, 0.3);
    let mut layer = mask();
    layer.cells(scene.local_map.raw(), |v| v != 0);
    layer.paint(&mut image, LOCAL_COLOUR, 1.0);

    for mover in scene.movers {
        let mut path = mask();
        path.polyline(mover.waypoints(), thin);
        path.paint(&mut image, MOVER_COLOUR, 0.45);
        let state = mover.state_at(scene.end_time_s);
        let mut body = mask();
        match state.shape {
            MoverShape::Disc { radius } => body.disc(state.center, (radius * scale).max(1.0)),
            MoverShape::Box { half_width, half_height } => body.rect(
                state.center.x - half_width,
                state.center.x + half_width,
                state.center.y - half_height,
                state.center.y + half_height,
            ),
        }
        body.paint(&mut image, MOVER_COLOUR, 0.85);
    }

    let routes = &scene.trace.routes;
    for (i, route) in routes.iter().enumerate() {
        // Oldest 0.25 opaque, newest fully opaque.
        let alpha = if routes.len() > 1 { 0.25 + 0.75 * i as Real / (routes.len() - 1) as Real } else { 1.0 };
        let points: Vec<Point> = route.points.iter().map(|p| Point::new(p[0], p[1])).collect();
        let mut line = mask();
        line.polyline(&points, thin);
        line.paint(&mut image, ROUTE_COLOUR, alpha);
    }
    let mut dots = mask();
    for route in routes {
        for p in &route.points {
            dots.disc(Point::new(p[0], p[1]), (0.5 * scale).max(1.5));
        }
    }
    dots.paint(&mut image, CONTROL_POINT_COLOUR, 1.0);

    let poses: Vec<Point> = scene.trace.poses.iter().map(|p| Point::new(p.x, p.y)).collect();
    let mut line = mask();
    line.polyline(&poses, thick);
    line.paint(&mut image, TRAJECTORY_COLOUR, 1.0);

    if let Some(end) = scene.trace.poses.last() {
        let centre = Point::new(end.x, end.y);
        let radius_px = (scene.robot_radius * scale).max(3.0);
        let mut robot = mask();
        robot.ring(centre, radius_px, thin);
        let reach = radius_px / scale * 1.6;
        let tip = Point::new(end.x + reach * end.theta.cos(), end.y + reach * end.theta.sin());
        robot.segment(centre, tip, thin);
        robot.paint(&mut image, ROBOT_COLOUR, 1.0);
    }

    let marker = (0.8 * scale).max(3.0);
    let mut start = mask();
    start.disc(scene.start, marker);
    start.paint(&mut image, START_COLOUR, 1.0);
    let mut goal = mask();
    goal.disc(scene.goal, marker);
    goal.paint(&mut image, GOAL_COLOUR, 1.0);
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{TimedPose, TracedRoute};
    use indoorsim_core::PathMode;

    fn pose(x: Real, y: Real) -> TimedPose {
        TimedPose { t_s: 0.0, x, y, theta: 0.0 }
    }

    fn pixel_of(p: Point, scale: Real) -> (u32, u32) {
        ((p.x * scale) as u32, (p.y * scale) as u32)
    }

    fn scene_parts() -> (OccupancyGrid, LocalMap, Trace) {
        let global = OccupancyGrid::from_ascii(concat!(
            "....................\n",
            "....................\n",
            "........####........\n",
            "........####........\n",
            "....................\n",
            "....................\n",
        ))
        .unwrap();
        let mut local = LocalMap::new(20, 6, 1.0).unwrap();
        local.insert_hits([(8, 2), (9, 2)]);
        let trace = Trace {
            poses: vec![pose(1.5, 4.5), pose(18.5, 4.5)],
            routes: vec![
                TracedRoute { t_s: 0.0, points: vec![[1.5, 4.5], [10.0, 0.5], [18.5, 4.5]], length: 0.0 },
                TracedRoute { t_s: 1.0, points: vec![[1.5, 4.5], [18.5, 4.5]], length: 0.0 },
            ],
            ..Trace::default()
        };
        (global, local, trace)
    }

    #[test]
    fn layers_have_their_colours_where_expected() {
        let (global, local, trace) = scene_parts();
        let scene = MissionScene {
            global: &global,
            local_map: &local,
            trace: &trace,
            movers: &[],
            start: Point::new(1.5, 4.5),
            goal: Point::new(18.5, 4.5),
            robot_radius: 0.4,
            end_time_s: 0.0,
        };
        let scale = 10.0;
        let image = render_mission(&scene, scale).unwrap();
        assert_eq!(image.dimensions(), (200, 60));
        assert_eq!(*image.get_pixel(5, 5), FREE_COLOUR);
        assert_eq!(*image.get_pixel(85, 25), LOCAL_COLOUR, "seen obstacle is black");
        assert_eq!(*image.get_pixel(115, 35), GLOBAL_COLOUR, "unseen obstacle is grey");
        let (sx, sy) = pixel_of(scene.start, scale);
        assert_eq!(*image.get_pixel(sx, sy), START_COLOUR);
        assert_eq!(*image.get_pixel(185, 45), GOAL_COLOUR);
        assert_eq!(*image.get_pixel(100, 45), TRAJECTORY_COLOUR);
        assert_eq!(*image.get_pixel(100, 5), CONTROL_POINT_COLOUR, "control point of the old route");
        // The inflated margin (radius 1 around the hits) tints the grey faintly.
        let margin = *image.get_pixel(105, 25);
        assert_ne!(margin, GLOBAL_COLOUR);
        assert!(margin.0[0] > 200, "faint, not dark: {margin:?}");
    }

    #[test]
    fn older_routes_are_fainter_than_newer_ones() {
        let (global, local, mut trace) = scene_parts();
        trace.poses.clear();
        let scene = MissionScene {
            global: &global,
            local_map: &local,
            trace: &trace,
            movers: &[],
            start: Point::new(1.5, 4.5),
            goal: Point::new(18.5, 4.5),
            robot_radius: 0.0,
            end_time_s: 0.0,
        };
        let image = render_mission(&scene, 10.0).unwrap();
        assert_eq!(*image.get_pixel(100, 45), ROUTE_COLOUR, "newest route is opaque");
        // A point on the old route's first leg, away from the dots.
        let old = *image.get_pixel(55, 28);
        assert_ne!(old, ROUTE_COLOUR);
        assert!(old.0[0] > ROUTE_COLOUR.0[0], "old route is lighter: {old:?}");
    }

    #[test]
    fn movers_are_drawn_at_the_final_time() {
        let (global, local, trace) = scene_parts();
        let mover = MovingObstacle::new(
            0,
            MoverShape::Disc { radius: 0.5 },
            vec![Point::new(2.5, 0.5), Point::new(6.5, 0.5)],
            1.0,
            PathMode::PingPong,
        )
        .unwrap();
        let movers = [mover];
        let scene = MissionScene {
            global: &global,
            local_map: &local,
            trace: &trace,
            movers: &movers,
            start: Point::new(1.5, 4.5),
            goal: Point::new(18.5, 4.5),
            robot_radius: 0.4,
            end_time_s: 2.0,
        };
        let image = render_mission(&scene, 10.0).unwrap();
        let at = movers[0].state_at(2.0).center;
        let body = *image.get_pixel((at.x * 10.0) as u32, (at.y * 10.0) as u32);
        assert_ne!(body, FREE_COLOUR);
        assert!(body.0[2] > body.0[1], "violet body: {body:?}");
    }

    #[test]
    fn rendering_does_not_change_the_mission() {
        let scenario = crate::PreparedScenario::load("B").unwrap();
        let choice = crate::PlannerChoice::named("rrt-star");
        let mut observer = RenderObserver::new();
        let mut drawn = scenario.run(&choice, 0, 5, &mut observer).unwrap();
        let mut plain = scenario.run(&choice, 0, 5, &mut crate::NoObserver).unwrap();
        for record in [&mut drawn, &mut plain] {
            record.wall_time_s = 0.0;
            record.planning_time_s = 0.0;
            record.map_update_time_s = 0.0;
        }
        assert_eq!(drawn, plain, "the record is the same with and without rendering (time fields aside)");
        assert_eq!(observer.trace().routes.len() as u64, drawn.plans);
    }

    #[test]
    fn bad_scales_and_sizes_are_errors() {
        assert!(picture_size(10, 10, Real::NAN).unwrap_err().to_string().contains("NaN"));
        assert!(matches!(picture_size(10, 10, -1.0), Err(RenderError::BadScale(_))));
        assert!(matches!(picture_size(10, 10, 0.01), Err(RenderError::BadSize { .. })));
        assert!(matches!(picture_size(100_000, 100_000, 1.0), Err(RenderError::BadSize { .. })));
        assert_eq!(picture_size(3, 2, 1.0), Ok((3, 2)));
    }

    #[test]
    fn segment_distance_matches_brute_force_sampling() {
        let (ax, ay, bx, by) = (1.0, 2.0, 7.0, -1.0);
        for &(x, y) in &[(0.0, 0.0), (4.0, 4.0), (9.0, -3.0), (3.0, 1.0)] {
            let brute = (0..=10_000)
                .map(|i| {
                    let t = i as Real / 10_000.0;
                    (x - (ax + t * (bx - ax))).hypot(y - (ay + t * (by - ay)))
                })
                .fold(Real::INFINITY, Real::min);
            assert!((point_segment_distance(x, y, ax, ay, bx, by) - brute).abs() < 1e-3);
        }
    }
}
