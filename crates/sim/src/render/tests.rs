//! Unit tests of the mission picture layers.

use super::*;
use crate::trace::Trace;
use indoorsim_core::{CellState, MoverShape, PathMode};
use indoorsim_planners::TreeSnapshot;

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

/// The scene of [`scene_parts`]: start left, goal right, radius 0.4, no
/// tree, beams or movers, at t = 0.
fn scene<'a>(global: &'a OccupancyGrid, local: &'a LocalMap, trace: &'a Trace) -> MissionScene<'a> {
    MissionScene {
        global,
        local_map: local,
        poses: &trace.poses,
        routes: &trace.routes,
        tree: None,
        beams: None,
        movers: &[],
        people: &[],
        start: Point::new(1.5, 4.5),
        goal: Point::new(18.5, 4.5),
        robot_radius: 0.4,
        time_s: 0.0,
        stops: &trace.stops,
    }
}

#[test]
fn layers_have_their_colours_where_expected() {
    let (global, local, trace) = scene_parts();
    let scene = scene(&global, &local, &trace);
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
    let scene = MissionScene { robot_radius: 0.0, ..scene(&global, &local, &trace) };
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
    let scene = MissionScene { movers: &movers, time_s: 2.0, ..scene(&global, &local, &trace) };
    let image = render_mission(&scene, 10.0).unwrap();
    let at = movers[0].state_at(2.0).center;
    let body = *image.get_pixel((at.x * 10.0) as u32, (at.y * 10.0) as u32);
    assert_ne!(body, FREE_COLOUR);
    assert!(body.0[2] > body.0[1], "violet body: {body:?}");
}

#[test]
fn rendering_does_not_change_the_mission() {
    let plain_scenario = crate::PreparedScenario::load("B").unwrap();
    let mut recorded_scenario = crate::PreparedScenario::load("B").unwrap();
    recorded_scenario.config_mut().record_trees = true;
    for planner in ["rrt-star", "rrt-connect"] {
        let choice = crate::PlannerChoice::named(planner);
        for mut observer in [RenderObserver::new(), RenderObserver::animated()] {
            let mut drawn = recorded_scenario.run(&choice, 0, 5, &mut observer).unwrap();
            let mut plain = plain_scenario.run(&choice, 0, 5, &mut crate::NoObserver).unwrap();
            for record in [&mut drawn, &mut plain] {
                record.wall_time_s = 0.0;
                record.planning_time_s = 0.0;
                record.map_update_time_s = 0.0;
            }
            assert_eq!(drawn, plain, "{planner}: same record with and without rendering (time fields aside)");
            assert_eq!(observer.trace().routes.len() as u64, drawn.plans);
        }
    }
}

#[test]
fn the_tree_layer_tints_free_cells_lightly() {
    let (global, local, mut trace) = scene_parts();
    trace.poses.clear();
    trace.routes.clear();
    let tree = TreeSnapshot { edges: vec![(Point::new(1.0, 0.5), Point::new(7.0, 0.5))] };
    let scene = MissionScene {
        tree: Some(&tree),
        start: Point::new(18.5, 4.5),
        goal: Point::new(18.5, 1.5),
        ..scene(&global, &local, &trace)
    };
    let image = render_mission(&scene, 10.0).unwrap();
    let on_edge = *image.get_pixel(40, 5);
    assert_ne!(on_edge, FREE_COLOUR, "the edge is drawn");
    assert!(on_edge.0.iter().all(|c| *c > 100), "light: {on_edge:?}");
    assert!(on_edge.0[1] > on_edge.0[0], "greenish: {on_edge:?}");
    assert_eq!(*image.get_pixel(40, 20), FREE_COLOUR, "thin");
}

#[test]
fn pictures_have_a_footer_with_caption_and_legend() {
    let (global, local, trace) = scene_parts();
    let scene = scene(&global, &local, &trace);
    let map = render_mission(&scene, 20.0).unwrap();
    let picture = render_picture(&scene, 20.0, "scenario T · rrt · seed 1").unwrap();
    let footer = caption::footer_height(400, "scenario T · rrt · seed 1", &scene).unwrap();
    assert_eq!(picture.dimensions(), (400, 120 + footer));
    assert!(footer >= 30, "caption and legend rows: {footer}");
    let top = image::imageops::crop_imm(&picture, 0, 0, 400, 120).to_image();
    assert_eq!(top, map, "the map part is the plain rendering");
    let labels = caption::legend_for(&scene);
    assert!(labels.iter().any(|e| e.label == "start") && !labels.iter().any(|e| e.label == "movers"));
    for entry in labels.iter().filter(|e| e.colour != FREE_COLOUR) {
        assert!(picture.pixels().skip(400 * 121).any(|p| *p == entry.colour), "swatch of {}", entry.label);
    }
}

#[test]
fn bad_scales_and_sizes_are_errors() {
    assert!(picture_size(10, 10, Real::NAN).unwrap_err().to_string().contains("NaN"));
    assert!(matches!(picture_size(10, 10, -1.0), Err(RenderError::BadScale(_))));
    assert!(matches!(picture_size(10, 10, 0.01), Err(RenderError::BadSize { .. })));
    assert!(matches!(picture_size(100_000, 100_000, 1.0), Err(RenderError::BadSize { .. })));
    assert_eq!(picture_size(3, 2, 1.0), Ok((3, 2)));
}

/// The final-state scene of a recorded mission of `prepared` (what the CLI
/// hands [`animation::render_gif`]): its maps, movers and markers.
pub(super) fn final_base<'a>(
    prepared: &'a crate::PreparedScenario,
    local: &'a LocalMap,
    time_s: Real,
) -> MissionScene<'a> {
    let world = prepared.world();
    MissionScene {
        global: world.grid(),
        local_map: local,
        poses: &[],
        routes: &[],
        tree: None,
        beams: None,
        movers: world.movers(),
        people: &[],
        start: prepared.scenario().start,
        goal: prepared.scenario().goal,
        robot_radius: prepared.scenario().robot.radius,
        time_s,
        stops: &[],
    }
}

fn gif_frame_count(bytes: &[u8]) -> usize {
    use image::AnimationDecoder;
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes)).unwrap();
    decoder.into_frames().collect_frames().unwrap().len()
}

#[test]
fn issue_13_an_animation_of_one_frame_encodes() {
    let prepared = crate::PreparedScenario::load("B").unwrap();
    let mut observer = RenderObserver::animated();
    let planner = prepared.planner(&crate::PlannerChoice::named("rrt")).unwrap();
    let (record, local) = prepared.run_planner(planner, "rrt", 0, 4, &mut observer).unwrap();
    let base = final_base(&prepared, &local, record.mission_time_s);
    // `render --every K` with K at least the motion commands: one frame.
    for every in [observer.motion_commands(), observer.motion_commands() + 15] {
        let animation = animation::render_gif(&observer, base, 1.0, "one frame", every).unwrap();
        assert_eq!((animation.frames, gif_frame_count(&animation.bytes)), (1, 1), "every {every}");
    }
    // A mission that never moved (e.g. the planner failed at once): one frame of the final state.
    let still = RenderObserver::animated();
    let animation = animation::render_gif(&still, base, 1.0, "no motion", 1).unwrap();
    assert_eq!((animation.frames, gif_frame_count(&animation.bytes)), (1, 1));
}

#[test]
fn people_are_drawn_at_the_scene_time_with_a_trail() {
    use crate::trace::{TracedPeople, TracedPerson};
    let (global, local, trace) = scene_parts();
    let walk: Vec<TracedPeople> = (0..5)
        .map(|k| TracedPeople {
            t_s: k as f64 * 0.5,
            people: vec![TracedPerson { id: 3, x: 11.0 + k as f64 * 1.5, y: 1.0, radius: 0.6 }],
        })
        .collect();
    let scene = MissionScene { people: &walk, time_s: 1.2, ..scene(&global, &local, &trace) };
    let image = render_mission(&scene, 10.0).unwrap();
    // At t = 1.2 s the person stands where the snapshot of t = 1.0 s put it, x = 14.
    let body = *image.get_pixel(140, 10);
    assert!(body.0[0] > 150 && body.0[1] < 120, "a person's body: {body:?}");
    let trail = *image.get_pixel(125, 10);
    assert!(trail != FREE_COLOUR && trail.0[1] > body.0[1], "a fainter trail behind it: {trail:?}");
    assert_eq!(*image.get_pixel(172, 10), FREE_COLOUR, "not yet where it walks later");
    assert!(caption::legend_for(&scene).iter().any(|e| e.label == "people"));
}

#[test]
fn a_log_odds_map_is_drawn_in_three_tones_with_the_stops() {
    use indoorsim_core::sensor::{RangeSensor, Scan, SensorModel};
    use indoorsim_core::{LocalMapModel, Pose, UnknownCells};
    let (global, _, mut trace) = scene_parts();
    let sensor = RangeSensor::new(&global, 100.0, SensorModel::Beams).unwrap();
    let mut scan = Scan::new();
    sensor.sweep(Pose::new(1.5, 4.5, 0.0), &[], &mut scan);
    let mut local = LocalMap::with_model(20, 6, 0.0, LocalMapModel::LogOdds { unknown: UnknownCells::Free }).unwrap();
    local.update(&scan);
    trace.poses.clear();
    trace.routes.clear();
    trace.stops.push(crate::trace::TracedStop { t_s: 0.5, x: 15.0, y: 1.5 });
    let scene = scene(&global, &local, &trace);
    let image = render_mission(&scene, 10.0).unwrap();
    let known = local.knowledge().unwrap();
    // Free in front of the wall, occupied on its face, unknown behind it.
    assert_eq!(
        (known.state(5, 3), known.state(8, 3), known.state(12, 2)),
        (CellState::Free, CellState::Occupied, CellState::Unknown)
    );
    assert_eq!(*image.get_pixel(55, 35), KNOWN_FREE_COLOUR);
    assert_eq!(*image.get_pixel(85, 35), KNOWN_OCCUPIED_COLOUR);
    let unknown = *image.get_pixel(125, 25);
    assert!(unknown.0[0] < 230 && unknown.0[2] > unknown.0[0], "grey wash behind the wall: {unknown:?}");
    assert_eq!(*image.get_pixel(159, 15), STOP_COLOUR, "the stop's ring");
    let legend: Vec<&str> = caption::legend_for(&scene).iter().map(|e| e.label).collect();
    for label in ["occupied", "free", "unknown", "stops"] {
        assert!(legend.contains(&label), "legend {legend:?} lacks {label}");
    }
    assert!(!legend.contains(&"seen"));
}
