//! Tests of the `log_odds` model: the reference-counted inflated view
//! against a from-scratch inflation, change lists in both directions,
//! phantoms cleared by carving, unknown cells blocked within reach.

use std::collections::BTreeSet;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::inflation::inflate_grid;
use crate::math::Pose;
use crate::sensor::{RangeSensor, SensorModel, SensorNoise};

fn blocked_set(grid: &OccupancyGrid) -> BTreeSet<(usize, usize)> {
    (0..grid.height())
        .flat_map(|r| (0..grid.width()).map(move |c| (c, r)))
        .filter(|&(c, r)| grid.is_blocked(c, r))
        .collect()
}

fn log_odds(unknown: UnknownCells) -> LocalMapModel {
    LocalMapModel::LogOdds { unknown }
}

/// A 40 × 9 corridor with walls all round, scanned from its left end.
fn corridor() -> (OccupancyGrid, RangeSensor) {
    let mut rows = vec!["#".repeat(40)];
    rows.extend((0..7).map(|_| format!("#{}#", ".".repeat(38))));
    rows.push("#".repeat(40));
    let grid = OccupancyGrid::from_ascii(&rows.join("\n")).unwrap();
    let sensor = RangeSensor::new(&grid, 60.0, SensorModel::Beams).unwrap();
    (grid, sensor)
}

#[test]
fn update_phantoms_in_free_space_are_cleared_by_later_scans() {
    let (grid, sensor) = corridor();
    let pose = Pose::new(3.5, 4.5, 0.0);
    let mut scan = Scan::new();
    let mut map = LocalMap::with_model(40, 9, 0.5, log_odds(UnknownCells::Free)).unwrap();
    sensor.sweep(pose, &[], &mut scan);
    map.update(&scan);
    // Every reading a spurious return somewhere in front of the true hit.
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    SensorNoise::new(0.0, 0.0, 1.0).unwrap().apply(&mut scan, 40, 9, &mut rng);
    map.update(&scan);
    let known = map.knowledge().unwrap();
    let phantoms = blocked_set(known).into_iter().filter(|&(c, r)| !grid.is_blocked(c, r)).count();
    assert!(phantoms > 20, "the false hits are in the map: {phantoms}");
    // Each clean scan carves every phantom cell with at least the beams
    // that marked it: three scans outweigh one hit per beam (3 × 0.4 > 0.85).
    for _ in 0..3 {
        sensor.sweep(pose, &[], &mut scan);
        map.update(&scan);
    }
    let known = map.knowledge().unwrap();
    for (c, r) in blocked_set(known) {
        assert!(grid.is_blocked(c, r), "phantom at ({c}, {r}) left");
    }
    assert_eq!(map.inflated(), &inflate_grid(map.raw(), 0.5));
}

#[test]
fn update_clears_phantoms_under_the_robot_at_once() {
    let (_, sensor) = corridor();
    let pose = Pose::new(10.5, 4.5, 0.0);
    let mut scan = Scan::new();
    let mut map = LocalMap::with_model(40, 9, 2.0, log_odds(UnknownCells::Free)).unwrap();
    sensor.sweep(pose, &[], &mut scan);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    // Spurious returns everywhere, many of them within the robot's disc.
    SensorNoise::new(0.0, 0.0, 1.0).unwrap().apply(&mut scan, 40, 9, &mut rng);
    map.update(&scan);
    map.update(&scan);
    let known = map.knowledge().unwrap();
    assert!(blocked_set(known).iter().any(|&(c, r)| c.abs_diff(10) <= 3 && r.abs_diff(4) <= 3), "phantoms near");
    for (c, r) in (8..=12).flat_map(|c| (3..=5).map(move |r| (c, r))) {
        assert_eq!(known.state(c, r), CellState::Free, "({c}, {r}) meets the disc of radius 2 around (10.5, 4.5)");
    }
}

#[test]
fn update_unknown_blocked_blocks_reached_unknown_cells_only() {
    let (grid, sensor) = corridor();
    let mut scan = Scan::new();
    let mut map = LocalMap::with_model(40, 9, 0.0, log_odds(UnknownCells::Blocked)).unwrap();
    // The goal cell is allowed although it stays unknown.
    map.allow_unknown(&[(38, 7)]);
    sensor.sweep(Pose::new(3.5, 4.5, 0.0), &[], &mut scan);
    map.update(&scan);
    let known = map.knowledge().unwrap();
    for (c, r) in (0..9).flat_map(|r| (0..40).map(move |c| (c, r))) {
        let state = known.state(c, r);
        if state == CellState::Occupied {
            assert!(map.raw().is_blocked(c, r));
        } else if state == CellState::Free {
            assert!(!map.raw().is_blocked(c, r), "free ({c}, {r}) blocked");
        }
        if grid.is_blocked(c, r) || (c, r) == (38, 7) {
            continue;
        }
        // The whole corridor is within reach (57) and in view from (3.5, 4.5).
        assert_eq!(state, CellState::Free, "({c}, {r}) not carved");
    }
    assert!(!map.raw().is_blocked(38, 7));
    // Unknown cells beyond the reach stay free for planning.
    let mut wide = LocalMap::with_model(200, 9, 0.0, log_odds(UnknownCells::Blocked)).unwrap();
    wide.update(&scan);
    assert_eq!(wide.knowledge().unwrap().state(150, 4), CellState::Unknown);
    assert!(!wide.raw().is_blocked(150, 4));
    assert!(wide.raw().is_blocked(45, 4), "unknown within reach");
}

#[test]
fn update_with_hits_is_insert_hits() {
    let (_, sensor) = corridor();
    let mut scan = Scan::new();
    sensor.sweep(Pose::new(3.5, 4.5, 0.0), &[], &mut scan);
    let mut by_update = LocalMap::new(40, 9, 1.0).unwrap();
    let mut by_hits = by_update.clone();
    assert_eq!(by_update.update(&scan), by_hits.insert_hits(scan.static_cells()));
    assert_eq!(by_update, by_hits);
    assert_eq!(by_update.model(), LocalMapModel::Hits);
    assert!(by_update.knowledge().is_none() && by_update.log_odds_at(0, 0).is_none());
}

#[test]
fn clear_forgets_the_knowledge_but_keeps_the_allowed_cells() {
    let (_, sensor) = corridor();
    let mut scan = Scan::new();
    sensor.sweep(Pose::new(3.5, 4.5, 0.0), &[], &mut scan);
    let mut map = LocalMap::with_model(40, 9, 1.0, log_odds(UnknownCells::Blocked)).unwrap();
    map.allow_unknown(&[(20, 4)]);
    let fresh = map.clone();
    map.update(&scan);
    map.clear();
    assert_eq!(map, fresh);
}

/// Random static maps (walls as a scatter of cells), scanned from random
/// free poses with noise.
fn case() -> impl Strategy<Value = (OccupancyGrid, Vec<(f64, f64, f64)>)> {
    (6usize..30, 6usize..30).prop_flat_map(|(w, h)| {
        let cells = prop::collection::vec(prop_oneof![7 => Just(0u8), 1 => Just(1u8)], w * h);
        let poses = prop::collection::vec((0.0..w as f64, 0.0..h as f64, 0.0..std::f64::consts::TAU), 1..6);
        (cells.prop_map(move |c| OccupancyGrid::from_cells(w, h, c).unwrap()), poses)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    #[test]
    fn update_inflated_view_equals_a_fresh_inflation(
        (grid, poses) in case(),
        r in prop_oneof![Just(0.0), Just(1.0), Just(1.5), Just(3.0), 0.0..4.0f64],
        blocked in any::<bool>(),
        seed in any::<u64>(),
        sigma in prop_oneof![Just(0.0), 0.0..1.5f64],
        false_hit in prop_oneof![Just(0.0), 0.0..0.3f64],
        max_range in prop_oneof![Just(100.0), 3.0..20.0f64],
    ) {
        let (w, h) = (grid.width(), grid.height());
        let sensor = RangeSensor::new(&grid, max_range, SensorModel::Beams).unwrap();
        let noise = SensorNoise::new(sigma, 0.05, false_hit).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let unknown = if blocked { UnknownCells::Blocked } else { UnknownCells::Free };
        let mut map = LocalMap::with_model(w, h, r, log_odds(unknown)).unwrap();
        let mut scan = Scan::new();
        for (x, y, theta) in poses {
            if grid.is_blocked(x as usize, y as usize) {
                continue;
            }
            let (raw_before, inflated_before) = (blocked_set(map.raw()), blocked_set(map.inflated()));
            sensor.sweep(Pose::new(x, y, theta), &[], &mut scan);
            noise.apply(&mut scan, w, h, &mut rng);
            let update = map.update(&scan);
            prop_assert_eq!(map.inflated(), &inflate_grid(map.raw(), r));
            let (raw_after, inflated_after) = (blocked_set(map.raw()), blocked_set(map.inflated()));
            let changed: BTreeSet<_> = map.changed_raw().iter().copied().collect();
            prop_assert_eq!(changed.len(), map.changed_raw().len(), "duplicates in the raw change list");
            prop_assert_eq!(changed, raw_before.symmetric_difference(&raw_after).copied().collect::<BTreeSet<_>>());
            let changed: BTreeSet<_> = map.changed_inflated().iter().copied().collect();
            prop_assert_eq!(changed.len(), map.changed_inflated().len(), "duplicates in the inflated change list");
            let expected: BTreeSet<_> = inflated_before.symmetric_difference(&inflated_after).copied().collect();
            prop_assert_eq!(changed, expected);
            prop_assert_eq!(update.new_hits + update.freed, map.changed_raw().len());
            prop_assert_eq!(update.newly_inflated, inflated_after.difference(&inflated_before).count());
            prop_assert_eq!(update.freed_inflated, inflated_before.difference(&inflated_after).count());
            prop_assert_eq!(map.hit_count(), raw_after.len());
            let known = map.knowledge().unwrap();
            for (c, row) in (0..h).flat_map(|row| (0..w).map(move |c| (c, row))) {
                let state = known.state(c, row);
                let value = map.log_odds_at(c, row).unwrap();
                prop_assert!((-2.0..=3.5).contains(&value));
                let expected = if value >= 0.85 {
                    CellState::Occupied
                } else if value <= -0.4 {
                    CellState::Free
                } else {
                    CellState::Unknown
                };
                prop_assert_eq!(state, expected);
                match state {
                    CellState::Occupied => prop_assert!(map.raw().is_blocked(c, row)),
                    CellState::Free => prop_assert!(!map.raw().is_blocked(c, row)),
                    CellState::Unknown => prop_assert!(blocked || !map.raw().is_blocked(c, row)),
                }
            }
        }
    }
}
