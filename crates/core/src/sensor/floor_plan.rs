//! A deterministic synthetic multi-room floor plan for sensor tests and the
//! sensor benchmark (`benches/sensor.rs` includes this file by path). Not
//! part of the public API.

/// SplitMix64: a tiny portable seeded generator, enough for map synthesis.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform integer in `lo..hi` (`hi > lo`).
    pub(crate) fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo) as u64) as usize
    }
}

/// Cells (row-major, 0 free / 1 occupied) of a `width × height` floor plan:
/// outer walls, a jittered grid of rooms (walls 2 cells thick) with a door in
/// every inner wall segment, and furniture (rectangles and pillars) inside
/// the rooms.
pub(crate) fn floor_plan_cells(width: usize, height: usize, seed: u64) -> Vec<u8> {
    let mut rng = SplitMix(seed);
    let mut cells = vec![0u8; width * height];
    let fill = |cells: &mut Vec<u8>, c0: usize, r0: usize, c1: usize, r1: usize, v: u8| {
        for r in r0..r1.min(height) {
            for c in c0..c1.min(width) {
                cells[r * width + c] = v;
            }
        }
    };
    fill(&mut cells, 0, 0, width, 2, 1);
    fill(&mut cells, 0, height - 2, width, height, 1);
    fill(&mut cells, 0, 0, 2, height, 1);
    fill(&mut cells, width - 2, 0, width, height, 1);
    // Room boundaries.
    let split = |rng: &mut SplitMix, size: usize| -> Vec<usize> {
        let mut lines = vec![0];
        let n = (size / 140).max(1);
        for i in 1..n + 1 {
            let nominal = i * size / (n + 1);
            lines.push(nominal - 20 + rng.range(0, 40));
        }
        lines.push(size - 2);
        lines
    };
    let xs = split(&mut rng, width);
    let ys = split(&mut rng, height);
    for &x in &xs[1..xs.len() - 1] {
        fill(&mut cells, x, 0, x + 2, height, 1);
    }
    for &y in &ys[1..ys.len() - 1] {
        fill(&mut cells, 0, y, width, y + 2, 1);
    }
    // A door in every inner wall segment of every room.
    for w in ys.windows(2) {
        for &x in &xs[1..xs.len() - 1] {
            let door = rng.range(8, 15);
            let r = rng.range(w[0] + 4, w[1] - door - 2);
            fill(&mut cells, x, r, x + 2, r + door, 0);
        }
    }
    for w in xs.windows(2) {
        for &y in &ys[1..ys.len() - 1] {
            let door = rng.range(8, 15);
            let c = rng.range(w[0] + 4, w[1] - door - 2);
            fill(&mut cells, c, y, c + door, y + 2, 0);
        }
    }
    // Furniture: tables, shelves and pillars, away from the walls.
    for wy in ys.windows(2) {
        for wx in xs.windows(2) {
            let (rx0, rx1, ry0, ry1) = (wx[0] + 12, wx[1] - 12, wy[0] + 12, wy[1] - 12);
            if rx1 <= rx0 + 25 || ry1 <= ry0 + 25 {
                continue;
            }
            for _ in 0..rng.range(2, 6) {
                let (fw, fh) = (rng.range(3, 22), rng.range(3, 14));
                let c = rng.range(rx0, rx1 - fw);
                let r = rng.range(ry0, ry1 - fh);
                fill(&mut cells, c, r, c + fw, r + fh, 1);
            }
            for _ in 0..rng.range(0, 4) {
                let c = rng.range(rx0, rx1 - 2);
                let r = rng.range(ry0, ry1 - 2);
                fill(&mut cells, c, r, c + 2, r + 2, 1);
            }
        }
    }
    cells
}

/// `count` free cell-centre poses `(x, y, theta)` of the plan, seeded.
pub(crate) fn free_poses(cells: &[u8], width: usize, height: usize, count: usize, seed: u64) -> Vec<(f64, f64, f64)> {
    let mut rng = SplitMix(seed);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let (c, r) = (rng.range(0, width), rng.range(0, height));
        if cells[r * width + c] == 0 {
            let jitter = |rng: &mut SplitMix| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let theta = jitter(&mut rng) * std::f64::consts::TAU;
            out.push((c as f64 + jitter(&mut rng), r as f64 + jitter(&mut rng), theta));
        }
    }
    out
}
