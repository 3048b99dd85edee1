//! The synthetic floor-plan generator: outer walls, a grid of rooms split
//! by inner walls, a door in every inner wall segment of every room, and
//! optionally furniture (tables, shelves and pillars) inside the rooms.
//!
//! Two layouts of the one generator: [`FloorPlan::offices`] (jittered rooms
//! about 140 cells apart, 2-cell walls, doors of 8–14 cells, furniture; the
//! sensor tests' and benches' plan) and [`FloorPlan::rooms`] (a regular grid
//! of square rooms, 1-cell walls, doors of one width, no furniture; the
//! planner tests' plan); [`FloorPlan::scatter`] is clutter without walls and [`FloorPlan::maze`] a
//! perfect maze.
//! Every draw comes from [`Draws`], in a fixed order, so
//! a layout and a seed give the same cells on every platform.

use crate::Draws;

/// A generated plan: `width × height` cells, row-major, 0 free and 1
/// occupied (the canonical grid storage, SPEC §12).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FloorPlan {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `cells[row * width + col]`: 0 free, 1 occupied.
    pub cells: Vec<u8>,
}

/// Where the room boundaries run along one axis.
#[derive(Debug, Clone, Copy)]
enum Lines {
    /// `size / spacing` inner lines (at least one) at even spacing, each moved
    /// by a draw in `-jitter/2 .. jitter/2`.
    Jittered { spacing: usize, jitter: usize },
    /// Inner lines at every multiple of `room`.
    Regular { room: usize },
}

/// What the generator draws.
#[derive(Debug, Clone, Copy)]
struct Layout {
    width: usize,
    height: usize,
    /// Thickness of every wall, outer and inner, cells.
    wall: usize,
    lines: Lines,
    /// Door widths, `lo..hi` cells.
    door: (usize, usize),
    furniture: bool,
}

impl FloorPlan {
    /// Offices on `width × height` cells: jittered rooms about 140 cells
    /// apart, walls 2 cells thick, a door of 8–14 cells in every inner wall
    /// segment, and 2–5 tables or shelves plus up to 3 pillars in each room
    /// big enough (more than 49 cells across both ways).
    ///
    /// ```
    /// let plan = indoorsim_testkit::FloorPlan::offices(640, 480, 7);
    /// assert_eq!(plan.cells.len(), 640 * 480);
    /// assert_eq!(plan.cells[0], 1); // the outer wall
    /// ```
    pub fn offices(width: usize, height: usize, seed: u64) -> Self {
        let lines = Lines::Jittered { spacing: 140, jitter: 40 };
        generate(&Layout { width, height, wall: 2, lines, door: (8, 15), furniture: true }, seed)
    }

    /// `cols × rows` square rooms of `room` cells (walls 1 cell thick,
    /// outer walls included, so the plan is `cols·room + 1` by
    /// `rows·room + 1`), with one door of `door` cells in every wall between
    /// neighbouring rooms, at an offset drawn from `seed`. Room `(i, j)`
    /// spans cells `i·room + 1 .. (i+1)·room` (columns) and likewise rows;
    /// its centre cell is free. Needs `room ≥ door + 6`.
    ///
    /// ```
    /// let plan = indoorsim_testkit::FloorPlan::rooms(2, 1, 30, 4, 3);
    /// assert_eq!((plan.width, plan.height), (61, 31));
    /// assert_eq!(plan.cells[15 * 61 + 15], 0); // the first room's centre
    /// ```
    pub fn rooms(cols: usize, rows: usize, room: usize, door: usize, seed: u64) -> Self {
        let (width, height) = (cols * room + 1, rows * room + 1);
        let lines = Lines::Regular { room };
        generate(&Layout { width, height, wall: 1, lines, door: (door, door + 1), furniture: false }, seed)
    }

    /// No walls: each cell occupied with probability `percent`/100 (drawn
    /// in row-major order), for tests that want clutter rather than rooms.
    ///
    /// ```
    /// let plan = indoorsim_testkit::FloorPlan::scatter(10, 10, 0, 1);
    /// assert!(plan.cells.iter().all(|&c| c == 0));
    /// ```
    pub fn scatter(width: usize, height: usize, percent: usize, seed: u64) -> Self {
        let mut draws = Draws::new(seed);
        let cells = (0..width * height).map(|_| u8::from(draws.range(0, 100) < percent)).collect();
        Self { width, height, cells }
    }

    /// A perfect maze (one path between any two passages, drawn by a seeded
    /// depth-first backtracker) on `width × height` cells: passages
    /// `corridor` cells wide between walls `wall` cells thick, outer walls
    /// included; the free passage cells start at `(wall, wall)`. MovingAI's
    /// `maze512-1-*` maps are this shape with `corridor = wall = 1`.
    ///
    /// ```
    /// let plan = indoorsim_testkit::FloorPlan::maze(21, 21, 1, 1, 3);
    /// assert!(plan.is_free(1, 1) && !plan.is_free(0, 0));
    /// // A perfect maze on 10 × 10 passages: 100 passage cells, 99 openings.
    /// assert_eq!(plan.cells.iter().filter(|&&c| c == 0).count(), 100 + 99);
    /// ```
    pub fn maze(width: usize, height: usize, corridor: usize, wall: usize, seed: u64) -> Self {
        let mut plan = Self { width, height, cells: vec![1; width * height] };
        let pitch = corridor + wall;
        let (cols, rows) = ((width.saturating_sub(wall)) / pitch, (height.saturating_sub(wall)) / pitch);
        if cols == 0 || rows == 0 {
            return plan;
        }
        let origin = |i: usize| wall + i * pitch;
        let mut draws = Draws::new(seed);
        let mut visited = vec![false; cols * rows];
        let mut stack = vec![(0usize, 0usize)];
        visited[0] = true;
        plan.fill(origin(0), origin(0), origin(0) + corridor, origin(0) + corridor, 0);
        while let Some(&(i, j)) = stack.last() {
            let mut next = Vec::with_capacity(4);
            if i > 0 && !visited[j * cols + i - 1] {
                next.push((i - 1, j));
            }
            if i + 1 < cols && !visited[j * cols + i + 1] {
                next.push((i + 1, j));
            }
            if j > 0 && !visited[(j - 1) * cols + i] {
                next.push((i, j - 1));
            }
            if j + 1 < rows && !visited[(j + 1) * cols + i] {
                next.push((i, j + 1));
            }
            if next.is_empty() {
                stack.pop();
                continue;
            }
            let (ni, nj) = next[draws.range(0, next.len())];
            visited[nj * cols + ni] = true;
            // Open the passage cell and the wall between it and the current one.
            let (c0, r0) = (origin(i.min(ni)), origin(j.min(nj)));
            let (c1, r1) = (origin(i.max(ni)) + corridor, origin(j.max(nj)) + corridor);
            plan.fill(c0, r0, c1, r1, 0);
            stack.push((ni, nj));
        }
        plan
    }

    /// Whether cell `(col, row)` is free.
    pub fn is_free(&self, col: usize, row: usize) -> bool {
        self.cells[row * self.width + col] == 0
    }

    /// `count` seeded poses `(x, y, θ)` on free cells: a uniformly drawn
    /// free cell, a point uniform in its square, a heading uniform in
    /// `[0, 2π)`.
    pub fn free_poses(&self, count: usize, seed: u64) -> Vec<(f64, f64, f64)> {
        let mut draws = Draws::new(seed);
        let mut out = Vec::with_capacity(count);
        while out.len() < count {
            let (c, r) = (draws.range(0, self.width), draws.range(0, self.height));
            if self.is_free(c, r) {
                let theta = draws.unit() * std::f64::consts::TAU;
                out.push((c as f64 + draws.unit(), r as f64 + draws.unit(), theta));
            }
        }
        out
    }

    /// Sets columns `c0..c1`, rows `r0..r1` (clipped to the plan) to `value`.
    fn fill(&mut self, c0: usize, r0: usize, c1: usize, r1: usize, value: u8) {
        for r in r0..r1.min(self.height) {
            for c in c0..c1.min(self.width) {
                self.cells[r * self.width + c] = value;
            }
        }
    }
}

/// The start of every room boundary along an axis of `size` cells, the two
/// outer walls included (`0` and `size − wall`).
fn boundaries(lines: Lines, size: usize, wall: usize, draws: &mut Draws) -> Vec<usize> {
    let mut out = vec![0];
    match lines {
        Lines::Jittered { spacing, jitter } => {
            let n = (size / spacing).max(1);
            for i in 1..=n {
                out.push(i * size / (n + 1) - jitter / 2 + draws.range(0, jitter));
            }
        }
        Lines::Regular { room } => out.extend((1..).map(|i| i * room).take_while(|&at| at + wall < size)),
    }
    out.push(size - wall);
    out
}

fn generate(layout: &Layout, seed: u64) -> FloorPlan {
    let &Layout { width, height, wall, lines, door, furniture } = layout;
    let mut draws = Draws::new(seed);
    let mut plan = FloorPlan { width, height, cells: vec![0; width * height] };
    plan.fill(0, 0, width, wall, 1);
    plan.fill(0, height - wall, width, height, 1);
    plan.fill(0, 0, wall, height, 1);
    plan.fill(width - wall, 0, width, height, 1);
    let xs = boundaries(lines, width, wall, &mut draws);
    let ys = boundaries(lines, height, wall, &mut draws);
    let (inner_xs, inner_ys) = (&xs[1..xs.len() - 1], &ys[1..ys.len() - 1]);
    for &x in inner_xs {
        plan.fill(x, 0, x + wall, height, 1);
    }
    for &y in inner_ys {
        plan.fill(0, y, width, y + wall, 1);
    }
    // A door in every inner wall segment, two cells of wall kept beside it.
    for w in ys.windows(2) {
        for &x in inner_xs {
            let size = draws.range(door.0, door.1);
            let r = draws.range(w[0] + wall + 2, w[1] - size - 2);
            plan.fill(x, r, x + wall, r + size, 0);
        }
    }
    for w in xs.windows(2) {
        for &y in inner_ys {
            let size = draws.range(door.0, door.1);
            let c = draws.range(w[0] + wall + 2, w[1] - size - 2);
            plan.fill(c, y, c + size, y + wall, 0);
        }
    }
    if furniture {
        furnish(&mut plan, &xs, &ys, &mut draws);
    }
    plan
}

/// Tables, shelves and pillars, 12 cells or more away from the walls.
fn furnish(plan: &mut FloorPlan, xs: &[usize], ys: &[usize], draws: &mut Draws) {
    for wy in ys.windows(2) {
        for wx in xs.windows(2) {
            let (rx0, rx1, ry0, ry1) = (wx[0] + 12, wx[1] - 12, wy[0] + 12, wy[1] - 12);
            if rx1 <= rx0 + 25 || ry1 <= ry0 + 25 {
                continue;
            }
            for _ in 0..draws.range(2, 6) {
                let (fw, fh) = (draws.range(3, 22), draws.range(3, 14));
                let c = draws.range(rx0, rx1 - fw);
                let r = draws.range(ry0, ry1 - fh);
                plan.fill(c, r, c + fw, r + fh, 1);
            }
            for _ in 0..draws.range(0, 4) {
                let c = draws.range(rx0, rx1 - 2);
                let r = draws.range(ry0, ry1 - 2);
                plan.fill(c, r, c + 2, r + 2, 1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rooms_have_free_centres_and_a_door_in_every_inner_wall() {
        for seed in 0..20 {
            let plan = FloorPlan::rooms(3, 2, 20, 4, seed);
            for (i, j) in [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1)] {
                assert!(plan.is_free(i * 20 + 10, j * 20 + 10), "seed {seed}: room ({i}, {j})");
            }
            // Vertical walls at x = 20, 40 in both bands; horizontal at y = 20.
            for x in [20, 40] {
                for band in 0..2 {
                    let open = (band * 20 + 1..(band + 1) * 20).filter(|&r| plan.is_free(x, r)).count();
                    assert_eq!(open, 4, "seed {seed}: wall x = {x}, band {band}");
                }
            }
            for band in 0..3 {
                let open = (band * 20 + 1..(band + 1) * 20).filter(|&c| plan.is_free(c, 20)).count();
                assert_eq!(open, 4, "seed {seed}: wall y = 20, band {band}");
            }
        }
    }

    #[test]
    fn offices_keep_their_outer_walls_and_free_poses_are_free() {
        let plan = FloorPlan::offices(640, 480, 7);
        assert!((0..640).all(|c| !plan.is_free(c, 0) && !plan.is_free(c, 479)));
        assert!((0..480).all(|r| !plan.is_free(0, r) && !plan.is_free(639, r)));
        for (x, y, theta) in plan.free_poses(50, 1) {
            assert!(plan.is_free(x as usize, y as usize));
            assert!((0.0..std::f64::consts::TAU).contains(&theta));
        }
    }
}
