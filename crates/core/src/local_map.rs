//! The robot's local map: what it knows of the static world (SPEC §4, §13).
//!
//! Two models ([`LocalMapModel`]):
//!
//! - **`hits`** (the seed mode): it starts empty and accumulates the static
//!   hit cells of every scan over the mission (movers are never inserted:
//!   no ghost trails). Planning is optimistic: a cell never seen is free.
//! - **`log_odds`** (SPEC §13): every beam carves the cells it crosses and
//!   marks its hit cell, in clamped log-odds ([`log_odds`]); a cell is
//!   unknown, free or occupied ([`LocalMap::knowledge`]) and can become free
//!   again. With [`UnknownCells::Blocked`] planning also treats as blocked
//!   every unknown cell that a scan had within its reach (module
//!   [`UnknownCells`] docs), except the cells given to
//!   [`LocalMap::allow_unknown`] (the mission's start and goal).
//!
//! Beside the raw map (the cells planning treats as blocked) the local map
//! keeps an **inflated view** for the robot radius `r`: a cell is blocked
//! there when it is a raw blocked cell or when its closed square lies within
//! distance `< r` of one's square (so `r = 0` inflates nothing). The view is
//! updated incrementally: with `hits` each *new* hit cell stamps a
//! precomputed disc-of-cells pattern around itself; with `log_odds` the
//! stamps are reference-counted (each inflated cell counts the stamps on it) so a cell that stops being
//! blocked frees its margin. Nothing is ever rebuilt from scratch.
//!
//! The rule and why strict `<` is conservative: [`crate::inflation`].

mod counted;
pub mod log_odds;

use crate::error::{CoreError, MapError};
use crate::grid::{CellState, Occupancy, OccupancyGrid};
use crate::inflation::InflationStencil;
use crate::math::{Point, Real};
use crate::sensor::{BEAM_RESOLVED_RANGE, Scan};
use counted::{CountedInflation, Flips};
use log_odds::LogOdds;

/// How a [`LocalMap`] turns scans into knowledge (`[local_map] model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LocalMapModel {
    /// Static hit cells accumulate forever; unseen space is free (`hits`,
    /// the seed mode).
    #[default]
    Hits,
    /// Log-odds along each beam, tri-state cells (`log_odds`); `unknown`
    /// says what planning makes of unknown cells (`[planner] unknown`).
    LogOdds {
        /// Unknown cells: free or blocked for planning.
        unknown: UnknownCells,
    },
}

impl LocalMapModel {
    /// The scenario name of the model: `hits` or `log_odds`.
    ///
    /// ```
    /// use indoorsim_core::local_map::{LocalMapModel, UnknownCells};
    /// assert_eq!(LocalMapModel::Hits.name(), "hits");
    /// assert_eq!(LocalMapModel::LogOdds { unknown: UnknownCells::Blocked }.name(), "log_odds");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            LocalMapModel::Hits => "hits",
            LocalMapModel::LogOdds { .. } => "log_odds",
        }
    }

    /// What planning makes of unknown cells (always free with `hits`).
    pub fn unknown(self) -> UnknownCells {
        match self {
            LocalMapModel::Hits => UnknownCells::Free,
            LocalMapModel::LogOdds { unknown } => unknown,
        }
    }
}

/// What planning makes of a log-odds map's unknown cells (`[planner] unknown`).
///
/// `Blocked` blocks an unknown cell once some scan had it within its
/// *reach*: its centre within `min(max_range, 57)` cells of the sensor
/// ([`BEAM_RESOLVED_RANGE`]: every fully visible cell that near is entered by
/// a beam, so an unknown one there is hidden). Cells no scan has reached yet
/// stay free for planning: a goal out of sight can be planned toward, and
/// the robot senses those cells before it drives there, since a segment of
/// `λ + r ≤ 57` cells from a scan's pose lies inside that scan's reach. So
/// the robot drives through seen-free cells only, while the part of a route
/// beyond everything reached so far stays optimistic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UnknownCells {
    /// Unknown is free (`free`, the seed's optimism).
    #[default]
    Free,
    /// Unknown within a scan's reach is blocked (`blocked`).
    Blocked,
}

impl UnknownCells {
    /// The scenario name: `free` or `blocked`.
    pub fn name(self) -> &'static str {
        match self {
            UnknownCells::Free => "free",
            UnknownCells::Blocked => "blocked",
        }
    }
}

/// What one [`LocalMap::insert_hits`] or [`LocalMap::update`] call changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LocalMapUpdate {
    /// Cells that became blocked in the raw view (with `hits`: hit cells
    /// that were not in the map before).
    pub new_hits: usize,
    /// Cells that became blocked in the inflated view.
    pub newly_inflated: usize,
    /// Hit cells outside the map, ignored.
    pub ignored: usize,
    /// Cells that stopped being blocked in the raw view (`log_odds` only).
    pub freed: usize,
    /// Cells that stopped being blocked in the inflated view (`log_odds` only).
    pub freed_inflated: usize,
}

impl LocalMapUpdate {
    /// Whether the raw view (and so possibly the inflated one) changed.
    pub fn changed(&self) -> bool {
        self.new_hits > 0 || self.freed > 0
    }
}

/// The state of a log-odds map beside the raw and inflated views.
#[derive(Debug, Clone, PartialEq)]
struct LogOddsLayer {
    odds: LogOdds,
    /// Tri-state cells: 0 free, 1 occupied, 2 unknown ([`CellState`]).
    knowledge: OccupancyGrid,
    unknown: UnknownCells,
    /// Per cell: some scan had it within its reach (`Blocked` only).
    reached: Vec<bool>,
    /// Cells planning may cross while unknown (start, goal), row-major indices.
    allowed: Vec<usize>,
    counts: CountedInflation,
    flips: Flips,
    /// Cells to re-settle in the current update (reused buffer).
    pending: Vec<usize>,
}

impl LogOddsLayer {
    fn new(width: usize, height: usize, unknown: UnknownCells) -> Self {
        let cells = width * height;
        let knowledge = OccupancyGrid::from_cells(width, height, vec![CellState::Unknown as u8; cells])
            .expect("the size was checked by the raw grid");
        Self {
            odds: LogOdds::new(width, height),
            knowledge,
            unknown,
            reached: if unknown == UnknownCells::Blocked { vec![false; cells] } else { Vec::new() },
            allowed: Vec::new(),
            counts: CountedInflation::new(cells),
            flips: Flips::new(cells),
            pending: Vec::new(),
        }
    }

    /// Whether planning treats cell `index` as blocked.
    fn blocks(&self, index: usize) -> bool {
        match CellState::from_u8(self.knowledge.cells()[index]) {
            CellState::Occupied => true,
            CellState::Free => false,
            CellState::Unknown => {
                self.unknown == UnknownCells::Blocked && self.reached[index] && !self.allowed.contains(&index)
            }
        }
    }

    /// Marks the cells within the reach of a scan from `origin` (module
    /// docs of [`UnknownCells`]) and queues the newly reached ones.
    fn reach(&mut self, origin: Point, max_range: Real) {
        let (width, height) = (self.knowledge.width(), self.knowledge.height());
        let reach = max_range.min(BEAM_RESOLVED_RANGE);
        let (x, y) = (origin.x - 0.5, origin.y - 0.5);
        if !(y + reach >= 0.0 && y - reach <= height as Real - 1.0) {
            return;
        }
        let rows = ((y - reach).ceil().max(0.0) as usize)..=((y + reach).floor().min(height as Real - 1.0) as usize);
        for row in rows {
            let dy = row as Real - y;
            let half = (reach * reach - dy * dy).max(0.0).sqrt();
            let lo = (x - half).ceil().max(0.0);
            let hi = (x + half).floor().min(width as Real - 1.0);
            if lo > hi {
                continue;
            }
            for col in lo as usize..=hi as usize {
                let index = row * width + col;
                if !self.reached[index] {
                    self.reached[index] = true;
                    self.pending.push(index);
                }
            }
        }
    }
}

/// The accumulated static hits and their inflation by the robot radius.
///
/// Both views are [`OccupancyGrid`]s (values 0 free, 1 occupied), so they
/// implement [`Occupancy`] and can be handed out zero-copy; [`LocalMap`]
/// itself implements [`Occupancy`] as the raw view.
///
/// ```
/// use indoorsim_core::{LocalMap, Occupancy};
/// let mut map = LocalMap::new(7, 5, 1.5).unwrap();
/// let update = map.insert_hits([(3, 2), (3, 2)]);
/// assert_eq!(update.new_hits, 1);
/// assert!(map.is_blocked(3, 2) && !map.is_blocked(4, 2));
/// // Neighbours (gap 0) and cells one step beyond (gap 1 < 1.5) are inflated,
/// // diagonal ones two steps away (gap √2 ≈ 1.41 < 1.5) too; three steps away is not.
/// let inflated = map.inflated();
/// assert!(inflated.is_blocked(5, 2) && inflated.is_blocked(5, 4) && !inflated.is_blocked(6, 2));
/// assert_eq!(map.changed_inflated().len(), update.newly_inflated);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LocalMap {
    raw: OccupancyGrid,
    inflated: OccupancyGrid,
    radius: Real,
    /// The cells each new hit inflates.
    stamp: InflationStencil,
    changed_raw: Vec<(usize, usize)>,
    changed_inflated: Vec<(usize, usize)>,
    hit_count: usize,
    /// The log-odds state (`None`: the `hits` model).
    log_odds: Option<Box<LogOddsLayer>>,
}

impl LocalMap {
    /// An empty local map of `width × height` cells for a robot of radius
    /// `radius` cells. Fails on an empty size or a negative or non-finite
    /// radius (named `robot.radius`).
    ///
    /// ```
    /// use indoorsim_core::LocalMap;
    /// assert!(LocalMap::new(10, 10, 0.0).is_ok());
    /// assert!(LocalMap::new(10, 10, -1.0).is_err());
    /// assert!(LocalMap::new(0, 10, 1.0).is_err());
    /// ```
    pub fn new(width: usize, height: usize, radius: Real) -> Result<Self, CoreError> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(CoreError::InvalidParameter {
                name: "robot.radius".to_owned(),
                value: radius,
                expected: ">= 0 and finite".to_owned(),
            });
        }
        let raw = OccupancyGrid::from_cells(width, height, vec![CellState::Free as u8; width * height]).map_err(
            |e| match e {
                MapError::Empty { width, height, .. } => MapError::Empty { path: "<local map>".into(), width, height },
                other => other,
            },
        )?;
        let stamp = InflationStencil::new(radius, width.max(height));
        Ok(Self {
            inflated: raw.clone(),
            raw,
            radius,
            stamp,
            changed_raw: Vec::new(),
            changed_inflated: Vec::new(),
            hit_count: 0,
            log_odds: None,
        })
    }

    /// An empty local map of the given `model` (see [`LocalMap::new`] for
    /// the size and radius). With `log_odds` every cell starts unknown.
    ///
    /// ```
    /// use indoorsim_core::local_map::{LocalMapModel, UnknownCells};
    /// use indoorsim_core::{CellState, LocalMap, OccupancyGrid, Pose, RangeSensor, Scan, SensorModel};
    /// let grid = OccupancyGrid::from_ascii("........#").unwrap();
    /// let sensor = RangeSensor::new(&grid, 20.0, SensorModel::Beams).unwrap();
    /// let mut scan = Scan::new();
    /// sensor.sweep(Pose::new(0.5, 0.5, 0.0), &[], &mut scan);
    /// let model = LocalMapModel::LogOdds { unknown: UnknownCells::Free };
    /// let mut map = LocalMap::with_model(9, 1, 0.0, model).unwrap();
    /// assert_eq!(map.knowledge().unwrap().state(3, 0), CellState::Unknown);
    /// let update = map.update(&scan);
    /// assert_eq!(update.new_hits, 1);
    /// let known = map.knowledge().unwrap();
    /// assert_eq!((known.state(3, 0), known.state(8, 0)), (CellState::Free, CellState::Occupied));
    /// ```
    pub fn with_model(width: usize, height: usize, radius: Real, model: LocalMapModel) -> Result<Self, CoreError> {
        let mut map = Self::new(width, height, radius)?;
        if let LocalMapModel::LogOdds { unknown } = model {
            map.log_odds = Some(Box::new(LogOddsLayer::new(width, height, unknown)));
        }
        Ok(map)
    }

    /// The model this map was built with.
    pub fn model(&self) -> LocalMapModel {
        match &self.log_odds {
            None => LocalMapModel::Hits,
            Some(layer) => LocalMapModel::LogOdds { unknown: layer.unknown },
        }
    }

    /// The tri-state cells of a `log_odds` map ([`CellState`] values: 0
    /// free, 1 occupied, 2 unknown); `None` with `hits`.
    pub fn knowledge(&self) -> Option<&OccupancyGrid> {
        self.log_odds.as_ref().map(|layer| &layer.knowledge)
    }

    /// The log-odds of cell `(col, row)` (natural units) of a `log_odds`
    /// map; `None` with `hits` or outside the map.
    pub fn log_odds_at(&self, col: usize, row: usize) -> Option<Real> {
        let layer = self.log_odds.as_ref()?;
        (col < self.raw.width() && row < self.raw.height()).then(|| layer.odds.value(row * self.raw.width() + col))
    }

    /// Cells `(col, row)` that planning may cross while unknown (with
    /// [`UnknownCells::Blocked`]: the mission's start and goal cells). Cells
    /// outside the map are ignored; nothing changes with `hits`. Replaces
    /// the change lists.
    pub fn allow_unknown(&mut self, cells: &[(usize, usize)]) -> LocalMapUpdate {
        let Some(mut layer) = self.log_odds.take() else {
            return LocalMapUpdate::default();
        };
        let (width, height) = (self.raw.width(), self.raw.height());
        layer.pending.clear();
        for &(col, row) in cells.iter().filter(|&&(c, r)| c < width && r < height) {
            layer.allowed.push(row * width + col);
            layer.pending.push(row * width + col);
        }
        let update = self.settle(&mut layer);
        self.log_odds = Some(layer);
        update
    }

    /// Integrates one scan: with `hits` its static hit cells
    /// ([`LocalMap::insert_hits`], the seed mode), with `log_odds` every
    /// reading along its beam ([`log_odds`]). Replaces the change lists,
    /// which then hold every cell whose raw or inflated state changed, in
    /// either direction.
    pub fn update(&mut self, scan: &Scan) -> LocalMapUpdate {
        let Some(mut layer) = self.log_odds.take() else {
            return self.insert_hits(scan.static_cells());
        };
        layer.pending.clear();
        let LogOddsLayer { odds, knowledge, pending, .. } = &mut *layer;
        let cells = knowledge.cells_mut();
        odds.integrate(scan, self.radius, |index, state| {
            cells[index] = state as u8;
            pending.push(index);
        });
        if layer.unknown == UnknownCells::Blocked {
            layer.reach(scan.pose().position(), scan.max_range());
        }
        let update = self.settle(&mut layer);
        self.log_odds = Some(layer);
        update
    }

    /// Brings the raw and inflated views in line with the knowledge of the
    /// cells in `layer.pending` and fills the change lists.
    fn settle(&mut self, layer: &mut LogOddsLayer) -> LocalMapUpdate {
        self.changed_raw.clear();
        let width = self.raw.width();
        let (mut blocked, mut freed) = (0, 0);
        let pending = std::mem::take(&mut layer.pending);
        for &index in &pending {
            let want = layer.blocks(index);
            if want == (self.raw.cells()[index] != CellState::Free as u8) {
                continue;
            }
            let cell = (index % width, index / width);
            self.raw.cells_mut()[index] = if want { CellState::Occupied } else { CellState::Free } as u8;
            self.changed_raw.push(cell);
            layer.counts.change(&self.stamp, cell, want, &mut self.inflated, &mut layer.flips);
            if want {
                blocked += 1;
            } else {
                freed += 1;
            }
        }
        layer.pending = pending;
        layer.pending.clear();
        layer.flips.finish(width, &mut self.changed_inflated);
        self.hit_count = self.hit_count + blocked - freed;
        let newly_inflated = self.changed_inflated.iter().filter(|&&(c, r)| self.inflated.is_blocked(c, r)).count();
        LocalMapUpdate {
            new_hits: blocked,
            newly_inflated,
            ignored: 0,
            freed,
            freed_inflated: self.changed_inflated.len() - newly_inflated,
        }
    }

    /// The robot radius the inflated view is built for, cells.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// The cells planning treats as blocked (1) or not (0): with `hits` the
    /// accumulated hit cells, with `log_odds` the occupied cells (and, with
    /// [`UnknownCells::Blocked`], the reached unknown ones).
    pub fn raw(&self) -> &OccupancyGrid {
        &self.raw
    }

    /// The inflated view (1 = hit or within `< r` of a hit, 0 = free).
    pub fn inflated(&self) -> &OccupancyGrid {
        &self.inflated
    }

    /// Number of cells blocked in the raw view (with `hits`: distinct hit
    /// cells so far).
    pub fn hit_count(&self) -> usize {
        self.hit_count
    }

    /// The cells `(col, row)` whose raw state changed in the last update
    /// (with `hits`: the hit cells added by the last [`LocalMap::insert_hits`]).
    pub fn changed_raw(&self) -> &[(usize, usize)] {
        &self.changed_raw
    }

    /// The cells `(col, row)` whose inflated state changed in the last
    /// update (with `hits` they only become blocked), so checkers can update
    /// incrementally; each is listed once.
    pub fn changed_inflated(&self) -> &[(usize, usize)] {
        &self.changed_inflated
    }

    /// Adds static hit cells `(col, row)` (the `hits` model). Cells already
    /// known are skipped, cells outside the map are ignored and counted; each
    /// new cell stamps the inflation pattern around itself. Replaces the
    /// change lists. Not for a `log_odds` map, whose cells change through
    /// [`LocalMap::update`] only (this would bypass its reference counts).
    pub fn insert_hits<I: IntoIterator<Item = (usize, usize)>>(&mut self, cells: I) -> LocalMapUpdate {
        self.changed_raw.clear();
        self.changed_inflated.clear();
        let (width, height) = (self.raw.width(), self.raw.height());
        let mut ignored = 0;
        for (col, row) in cells {
            if col >= width || row >= height {
                ignored += 1;
                continue;
            }
            let index = row * width + col;
            if self.raw.cells()[index] != CellState::Free as u8 {
                continue;
            }
            self.raw.cells_mut()[index] = CellState::Occupied as u8;
            self.changed_raw.push((col, row));
            self.stamp_around(col, row);
        }
        self.hit_count += self.changed_raw.len();
        LocalMapUpdate {
            new_hits: self.changed_raw.len(),
            newly_inflated: self.changed_inflated.len(),
            ignored,
            ..LocalMapUpdate::default()
        }
    }

    /// Forgets everything (for reuse across missions without reallocating).
    pub fn clear(&mut self) {
        self.raw.cells_mut().fill(CellState::Free as u8);
        self.inflated.cells_mut().fill(CellState::Free as u8);
        self.changed_raw.clear();
        self.changed_inflated.clear();
        self.hit_count = 0;
        if let Some(layer) = &mut self.log_odds {
            let (width, height, unknown) = (self.raw.width(), self.raw.height(), layer.unknown);
            let allowed = std::mem::take(&mut layer.allowed);
            **layer = LogOddsLayer::new(width, height, unknown);
            layer.allowed = allowed;
        }
    }

    fn stamp_around(&mut self, col: usize, row: usize) {
        let (width, height) = (self.inflated.width(), self.inflated.height());
        let cells = self.inflated.cells_mut();
        let changed = &mut self.changed_inflated;
        self.stamp.for_each_span(col, row, width, height, |r, cols| {
            let (lo, base) = (*cols.start(), r * width);
            for (offset, cell) in cells[base + cols.start()..=base + cols.end()].iter_mut().enumerate() {
                if *cell == CellState::Free as u8 {
                    *cell = CellState::Occupied as u8;
                    changed.push((lo + offset, r));
                }
            }
        });
    }
}

impl Occupancy for LocalMap {
    fn width(&self) -> usize {
        self.raw.width()
    }
    fn height(&self) -> usize {
        self.raw.height()
    }
    fn is_blocked(&self, col: usize, row: usize) -> bool {
        self.raw.is_blocked(col, row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflation::square_distance_squared;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn brute_inflation(width: usize, height: usize, hits: &BTreeSet<(usize, usize)>, r: Real) -> Vec<u8> {
        let mut cells = vec![0u8; width * height];
        for row in 0..height {
            for col in 0..width {
                let blocked = hits.iter().any(|&h| h == (col, row) || square_distance_squared(h, (col, row)) < r * r);
                cells[row * width + col] = u8::from(blocked);
            }
        }
        cells
    }

    fn blocked_set(grid: &OccupancyGrid) -> BTreeSet<(usize, usize)> {
        (0..grid.height())
            .flat_map(|r| (0..grid.width()).map(move |c| (c, r)))
            .filter(|&(c, r)| grid.is_blocked(c, r))
            .collect()
    }

    #[test]
    fn insert_hits_zero_radius_inflates_nothing() {
        let mut map = LocalMap::new(5, 5, 0.0).unwrap();
        let update = map.insert_hits([(2, 2), (0, 4)]);
        assert_eq!(update, LocalMapUpdate { new_hits: 2, newly_inflated: 2, ..LocalMapUpdate::default() });
        assert_eq!(map.inflated(), map.raw());
    }

    #[test]
    fn insert_hits_radius_one_is_the_3x3_block() {
        // r = 1: gap 0 cells (the 3x3 block) are at distance 0; cells two steps
        // away in a straight line are at exactly 1 (not < 1); so only the 3x3 block.
        let mut map = LocalMap::new(7, 7, 1.0).unwrap();
        map.insert_hits([(3, 3)]);
        let expected: BTreeSet<(usize, usize)> = (2..=4).flat_map(|r| (2..=4).map(move |c| (c, r))).collect();
        assert_eq!(blocked_set(map.inflated()), expected);
        // A hair more than 1 adds the cells two steps away along the axes (gap 1 < r),
        // but not the diagonal ones at gap (1, 1) = √2.
        let mut map = LocalMap::new(7, 7, 1.0001).unwrap();
        map.insert_hits([(3, 3)]);
        assert_eq!(blocked_set(map.inflated()).len(), 9 + 4 * 3);
        assert!(map.inflated().is_blocked(5, 4) && !map.inflated().is_blocked(5, 5));
    }

    #[test]
    fn insert_hits_reports_changes_and_ignores_outside() {
        let mut map = LocalMap::new(6, 4, 0.5).unwrap();
        let first = map.insert_hits([(1, 1), (9, 0), (0, 7)]);
        assert_eq!(first, LocalMapUpdate { new_hits: 1, newly_inflated: 9, ignored: 2, ..LocalMapUpdate::default() });
        assert_eq!(map.changed_raw(), &[(1, 1)]);
        let second = map.insert_hits([(1, 1), (2, 1)]);
        assert_eq!(second.new_hits, 1);
        assert_eq!(map.changed_raw(), &[(2, 1)]);
        // Only the column x = 3 (rows 0..=2) is new in the inflated view.
        let changed: BTreeSet<_> = map.changed_inflated().iter().copied().collect();
        assert_eq!(changed, BTreeSet::from([(3, 0), (3, 1), (3, 2)]));
        assert_eq!(map.hit_count(), 2);
        let none = map.insert_hits([]);
        assert_eq!(none, LocalMapUpdate::default());
        assert!(map.changed_inflated().is_empty());
        map.clear();
        assert_eq!(map.hit_count(), 0);
        assert!(blocked_set(map.inflated()).is_empty());
    }

    #[test]
    fn new_rejects_bad_radius_and_empty_size() {
        assert!(matches!(LocalMap::new(3, 3, Real::NAN), Err(CoreError::InvalidParameter { .. })));
        assert!(matches!(LocalMap::new(3, 0, 1.0), Err(CoreError::Map(MapError::Empty { .. }))));
        // A radius far larger than the map is capped, not a huge allocation.
        let mut map = LocalMap::new(4, 3, 1e12).unwrap();
        map.insert_hits([(0, 0)]);
        assert_eq!(blocked_set(map.inflated()).len(), 12);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn insert_hits_incremental_matches_brute_force(
            width in 1usize..16,
            height in 1usize..16,
            r in prop_oneof![
                Just(0.0), Just(0.5), Just(1.0), Just(1.5), Just(std::f64::consts::SQRT_2), Just(2.0), 0.0..4.0f64
            ],
            batches in prop::collection::vec(prop::collection::vec((0usize..18, 0usize..18), 0..8), 1..6),
        ) {
            let mut map = LocalMap::new(width, height, r).unwrap();
            let mut hits = BTreeSet::new();
            for batch in batches {
                let before = blocked_set(map.inflated());
                let update = map.insert_hits(batch.iter().copied());
                let mut new_hits = BTreeSet::new();
                for &(c, rw) in &batch {
                    if c < width && rw < height && hits.insert((c, rw)) {
                        new_hits.insert((c, rw));
                    }
                }
                prop_assert_eq!(map.changed_raw().iter().copied().collect::<BTreeSet<_>>(), new_hits.clone());
                prop_assert_eq!(update.new_hits, new_hits.len());
                prop_assert_eq!(map.inflated().cells(), &brute_inflation(width, height, &hits, r)[..]);
                let after = blocked_set(map.inflated());
                let changed: BTreeSet<_> = map.changed_inflated().iter().copied().collect();
                prop_assert_eq!(changed.len(), map.changed_inflated().len(), "duplicates in the change list");
                prop_assert_eq!(changed, after.difference(&before).copied().collect::<BTreeSet<_>>());
                prop_assert_eq!(blocked_set(map.raw()), hits.clone());
            }
        }
    }
}

#[cfg(test)]
mod model_tests;
