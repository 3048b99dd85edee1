//! The arc judge against a brute-force reference that shares none of its
//! geometry: poses by fine midpoint integration of `(v, ω)` (not the
//! closed form), distances by clamping to every blocked square.

use super::*;
use crate::grid::OccupancyGrid;
use crate::math::wrap_angle;
use crate::obstacles::PathMode;
use proptest::prelude::*;

/// Samples along the step for the reference.
const SAMPLES: usize = 1500;

/// Integration substeps per sample.
const SUBSTEPS: usize = 6;

/// The reference's poses: `SAMPLES + 1` centres at equal times, integrated.
fn reference_path(start: Pose, v: Real, w: Real, duration: Real) -> Vec<Point> {
    let dt = duration / (SAMPLES * SUBSTEPS) as Real;
    let (mut x, mut y, mut th) = (start.x, start.y, start.theta);
    let mut out = vec![Point::new(x, y)];
    for _ in 0..SAMPLES {
        for _ in 0..SUBSTEPS {
            let mid = th + 0.5 * w * dt;
            x += v * dt * mid.cos();
            y += v * dt * mid.sin();
            th += w * dt;
        }
        out.push(Point::new(x, y));
    }
    out
}

/// Distance from `p` to the nearest blocked square or the outside.
fn reference_distance(grid: &OccupancyGrid, p: Point) -> Real {
    let (w, h) = (grid.width() as Real, grid.height() as Real);
    if p.x <= 0.0 || p.y <= 0.0 || p.x >= w || p.y >= h {
        return 0.0;
    }
    let mut best = p.x.min(w - p.x).min(p.y).min(h - p.y);
    for row in 0..grid.height() {
        for col in 0..grid.width() {
            if grid.is_blocked(col, row) {
                let (x0, y0) = (col as Real, row as Real);
                let dx = (x0 - p.x).max(p.x - x0 - 1.0).max(0.0);
                let dy = (y0 - p.y).max(p.y - y0 - 1.0).max(0.0);
                best = best.min((dx * dx + dy * dy).sqrt());
            }
        }
    }
    best
}

fn grid_from(width: usize, height: usize, bits: &[bool]) -> OccupancyGrid {
    let cells = (0..width * height).map(|i| u8::from(bits[i % bits.len()])).collect();
    OccupancyGrid::from_cells(width, height, cells).unwrap()
}

fn coordinate(max: u32) -> impl Strategy<Value = Real> {
    prop_oneof![
        2 => (1..max).prop_map(Real::from),
        2 => (2..2 * max - 1).prop_map(|h| Real::from(h) * 0.5),
        3 => 0.5..Real::from(max) - 0.5,
    ]
}

fn heading() -> impl Strategy<Value = Real> {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    prop_oneof![
        1 => prop::sample::select(vec![0.0, FRAC_PI_2, PI, -FRAC_PI_2, FRAC_PI_4, -3.0 * FRAC_PI_4]),
        3 => -PI..PI,
    ]
}

fn omega() -> impl Strategy<Value = Real> {
    prop_oneof![
        1 => Just(0.0),
        1 => -1e-7..1e-7f64,
        4 => -3.0..3.0f64,
        1 => prop::sample::select(vec![std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, 6.0, -6.0]),
    ]
}

fn radius() -> impl Strategy<Value = Real> {
    prop_oneof![
        2 => Just(0.0),
        2 => prop::sample::select(vec![0.25, 0.5, 1.0, 1.5]),
        3 => 0.0..2.0f64,
    ]
}

prop_compose! {
    fn arc_case()(w in 4usize..11, h in 4usize..11, bits in prop::collection::vec(prop::bool::weighted(0.15), 1..120))
        (x in coordinate(w as u32), y in coordinate(h as u32), theta in heading(), v in 0.0..8.0f64,
         omega in omega(), duration in 0.0..1.5f64, r in radius(), w in Just(w), h in Just(h), bits in Just(bits))
        -> (OccupancyGrid, Pose, Real, Real, Real, Real)
    {
        (grid_from(w, h, &bits), Pose::new(x, y, theta), v, omega, duration, r)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10_000))]

    /// Contact yes/no and the first contact time agree with the sampled
    /// reference; grazing contacts (within 1e-6 of `r`) may go either way.
    #[test]
    fn static_arc_judge_matches_brute_force((grid, start, v, omega, duration, r) in arc_case()) {
        let path = reference_path(start, v, omega, duration);
        let gaps: Vec<Real> = path.iter().map(|&p| reference_distance(&grid, p) - r).collect();
        let judged = first_static_contact_arc(&grid, start, v, omega, duration, r);
        let dt = duration / SAMPLES as Real;
        match judged {
            None => {
                let worst = gaps.iter().copied().fold(Real::INFINITY, Real::min);
                prop_assert!(worst >= -1e-6, "missed a contact: gap {worst}");
            }
            Some(tau) => {
                prop_assert!((0.0..=duration).contains(&tau), "time {tau} outside [0, {duration}]");
                let at = if duration > 0.0 { ((tau / dt).round() as usize).min(SAMPLES) } else { 0 };
                // The sample nearest the reported time is within one sample spacing of contact.
                let spacing = v * dt;
                prop_assert!(gaps[at] <= spacing + 1e-6, "no contact at {tau}: gap {}", gaps[at]);
                // No sample clearly before it touches.
                for (k, g) in gaps.iter().enumerate() {
                    if (k as Real) * dt < tau - 2.0 * dt {
                        prop_assert!(*g >= -1e-6, "earlier contact at sample {k} (gap {g}) than {tau}");
                    }
                }
            }
        }
    }

    /// The mover judge along an arc against dense sampling of both motions.
    #[test]
    fn mover_arc_judge_matches_dense_sampling(
        waypoints in prop::collection::vec((0.0..20.0f64, 0.0..20.0f64), 1..4),
        speed in prop_oneof![Just(0.0), 0.1..6.0f64],
        ping_pong in any::<bool>(),
        is_box in any::<bool>(),
        size in (0.2..2.0f64, 0.2..2.0f64),
        x in 2.0..18.0f64, y in 2.0..18.0f64, theta in heading(),
        v in 0.0..10.0f64, w in omega(), t0 in -3.0..3.0f64, duration in 0.0..2.0f64, r in radius(),
    ) {
        let waypoints: Vec<Point> = waypoints.iter().map(|&(x, y)| Point::new(x, y)).collect();
        let mode = if ping_pong { PathMode::PingPong } else { PathMode::Loop };
        let shape = if is_box {
            MoverShape::Box { half_width: size.0, half_height: size.1 }
        } else {
            MoverShape::Disc { radius: size.0 }
        };
        let mover = MovingObstacle::new(0, shape, waypoints, speed, mode).unwrap();
        let start = Pose::new(x, y, theta);
        let segment = MotionSegment::Arc { start, speed: v, omega: w, start_s: t0, duration_s: duration };
        let path = reference_path(start, v, w, duration);
        let gap = |k: usize| {
            let t = t0 + duration * k as Real / SAMPLES as Real;
            let c = mover.state_at(t).center;
            let p = path[k];
            match shape {
                MoverShape::Disc { radius } => (p - c).norm() - radius - r,
                MoverShape::Box { half_width, half_height } => {
                    let dx = ((p.x - c.x).abs() - half_width).max(0.0);
                    let dy = ((p.y - c.y).abs() - half_height).max(0.0);
                    (dx * dx + dy * dy).sqrt() - r
                }
            }
        };
        let judged = first_mover_contact_on(&mover, r, &segment);
        let dt = duration / SAMPLES as Real;
        let relative_speed = v + speed;
        match judged {
            None => {
                for k in 0..=SAMPLES {
                    prop_assert!(gap(k) >= -1e-6, "missed contact at sample {k}: gap {}", gap(k));
                }
            }
            Some(t) => {
                prop_assert!(t >= t0 - 1e-12 && t <= t0 + duration + 1e-12, "time {t} outside the step");
                let at = if duration > 0.0 { (((t - t0) / dt).round() as usize).min(SAMPLES) } else { 0 };
                prop_assert!(gap(at) <= relative_speed * dt + 1e-6, "no contact at {t}: gap {}", gap(at));
                for k in 0..=SAMPLES {
                    if t0 + (k as Real) * dt < t - 2.0 * dt {
                        prop_assert!(gap(k) >= -1e-6, "earlier contact at sample {k} than {t}");
                    }
                }
            }
        }
    }
}

#[test]
fn quarter_arc_hand_computed_contact_time() {
    // Point robot on the circle of radius 4 about (5, 9): from (5, 5) facing
    // +x, turning toward +y at 1 rad/s. The blocked square [8, 9] × [7, 8]:
    // the path enters it through its top edge y = 7 where
    // 9 − 4·cos ψ = 7, i.e. at ψ = π/3 (x = 5 + 4 sin π/3 = 8.46 ∈ [8, 9]).
    let mut grid = OccupancyGrid::new_free(20, 20);
    grid.cells_mut()[7 * 20 + 8] = 1;
    let start = Pose::new(5.0, 5.0, 0.0);
    let tau = first_static_contact_arc(&grid, start, 4.0, 1.0, 2.0, 0.0).unwrap();
    assert!((tau - std::f64::consts::FRAC_PI_3).abs() < 1e-12, "{tau}");
    // A disc of radius 0.5 touches y = 6.5 first: cos ψ = 2.5 / 4.
    let tau = first_static_contact_arc(&grid, start, 4.0, 1.0, 2.0, 0.5).unwrap();
    let x = 5.0 + 4.0 * (2.5f64 / 4.0).acos().sin();
    assert!((8.0..=9.0).contains(&x));
    assert!((tau - (2.5f64 / 4.0).acos()).abs() < 1e-12, "{tau}");
    // Stopping before it: no contact.
    assert_eq!(first_static_contact_arc(&grid, start, 4.0, 1.0, 0.5, 0.5), None);
    let end = crate::kinematics::arc::pose_after(start, 4.0, 1.0, 1.0);
    assert!(wrap_angle(end.theta - 1.0).abs() < 1e-12);
}

#[test]
fn judge_dispatches_arcs_and_stops_at_a_person_like_disc() {
    let mover =
        MovingObstacle::new(2, MoverShape::Disc { radius: 1.0 }, vec![Point::new(9.0, 9.0)], 0.0, PathMode::Loop)
            .unwrap();
    let world = crate::world::World::new(OccupancyGrid::new_free(20, 20), vec![mover]);
    let judge = super::super::CollisionJudge::new(0.0).unwrap();
    // The quarter circle about (5, 9) from (5, 5) reaches (9, 9) at ψ = π/2;
    // the disc of radius 1 about it is touched at the chord distance 1 from it.
    let arc =
        MotionSegment::Arc { start: Pose::new(5.0, 5.0, 0.0), speed: 4.0, omega: 1.0, start_s: 10.0, duration_s: 2.0 };
    let hit = judge.first_collision(&world, &arc).unwrap();
    assert_eq!(hit.with, CollisionWith::Mover { id: 2 });
    // Distance from (5 + 4 sin ψ, 9 − 4 cos ψ) to (9, 9) is 1 at 2·4·sin((π/2 − ψ)/2) = 1.
    let psi = std::f64::consts::FRAC_PI_2 - 2.0 * (1.0f64 / 8.0).asin();
    assert!((hit.time_s - (10.0 + psi)).abs() < 1e-8, "{hit:?}");
}
