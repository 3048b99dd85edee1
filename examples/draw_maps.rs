//! Draws the built-in scenario maps into `maps/` deterministically.
//!
//! ```text
//! cargo run --example draw_maps            # writes maps/*.png and maps/*.doors.toml
//! cargo run --example draw_maps -- OUT_DIR # somewhere else
//! ```
//!
//! Every map is a list of axis-aligned rectangles (cells, half-open
//! `[x0, x1) × [y0, y1)`, x = column, y = row down) painted black (occupied)
//! or carved white (free), in order, so the pictures can be reviewed as code.
//! Door gaps are recorded beside the picture in `<map>.doors.toml` (one
//! segment across each gap, on the wall's centre line) so tests can count the
//! doors a path passes. See `maps/README.md` for what each scenario is.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Wall thickness of the building, cells.
const WALL: i32 = 4;

/// A half-open rectangle `[x0, x1) × [y0, y1)` in cells.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

const fn rect(x0: i32, y0: i32, x1: i32, y1: i32) -> Rect {
    Rect { x0, y0, x1, y1 }
}

/// A door: its name and the segment across the gap, cells.
#[derive(Debug, Clone)]
struct Door {
    name: &'static str,
    a: (f64, f64),
    b: (f64, f64),
}

/// A binary picture under construction: `true` = occupied.
#[derive(Debug)]
struct Canvas {
    width: i32,
    height: i32,
    occupied: Vec<bool>,
    doors: Vec<Door>,
}

impl Canvas {
    fn new(width: i32, height: i32, occupied: bool) -> Self {
        Self { width, height, occupied: vec![occupied; (width * height) as usize], doors: Vec::new() }
    }

    fn paint(&mut self, r: Rect, value: bool) {
        for y in r.y0.max(0)..r.y1.min(self.height) {
            for x in r.x0.max(0)..r.x1.min(self.width) {
                self.occupied[(y * self.width + x) as usize] = value;
            }
        }
    }

    /// Paints an obstacle (wall, furniture).
    fn block(&mut self, r: Rect) {
        self.paint(r, true);
    }

    /// Carves free space.
    fn carve(&mut self, r: Rect) {
        self.paint(r, false);
    }

    /// A wall from `(x0, y)` to `(x1, y)`, `WALL` cells thick below `y`.
    fn wall_h(&mut self, y: i32, x0: i32, x1: i32) {
        self.block(rect(x0, y, x1, y + WALL));
    }

    /// A wall from `(x, y0)` to `(x, y1)`, `WALL` cells thick right of `x`.
    fn wall_v(&mut self, x: i32, y0: i32, y1: i32) {
        self.block(rect(x, y0, x + WALL, y1));
    }

    /// A door in a horizontal wall at `y`: the gap `[x0, x1)`.
    fn door_h(&mut self, name: &'static str, y: i32, x0: i32, x1: i32) {
        self.carve(rect(x0, y, x1, y + WALL));
        let yc = f64::from(y) + f64::from(WALL) / 2.0;
        self.doors.push(Door { name, a: (f64::from(x0), yc), b: (f64::from(x1), yc) });
    }

    /// A door in a vertical wall at `x`: the gap `[y0, y1)`.
    fn door_v(&mut self, name: &'static str, x: i32, y0: i32, y1: i32) {
        self.carve(rect(x, y0, x + WALL, y1));
        let xc = f64::from(x) + f64::from(WALL) / 2.0;
        self.doors.push(Door { name, a: (xc, f64::from(y0)), b: (xc, f64::from(y1)) });
    }

    fn save(&self, dir: &Path, stem: &str) -> Result<(), Box<dyn std::error::Error>> {
        let pixels: Vec<u8> = self.occupied.iter().map(|&o| if o { 0 } else { 255 }).collect();
        let img = image::GrayImage::from_raw(self.width as u32, self.height as u32, pixels)
            .ok_or("canvas size does not match its pixels")?;
        img.save(dir.join(format!("{stem}.png")))?;
        if !self.doors.is_empty() {
            let mut text = format!(
                "# Door gaps of {stem}.png, written by `cargo run --example draw_maps`.\n\
                 # Each segment spans a gap on its wall's centre line, cells (x = column, y = row down).\n"
            );
            for d in &self.doors {
                writeln!(
                    text,
                    "\n[[door]]\nname = \"{}\"\na = [{:.1}, {:.1}]\nb = [{:.1}, {:.1}]",
                    d.name, d.a.0, d.a.1, d.b.0, d.b.1
                )?;
            }
            std::fs::write(dir.join(format!("{stem}.doors.toml")), text)?;
        }
        Ok(())
    }
}

/// The office building of scenarios A and B, 800 × 600 cells.
///
/// Top row: office R1, lab R2, hall R3; a corridor across the middle;
/// bottom row: store R4, kitchen R5, meeting room R6.
fn building() -> Canvas {
    let mut c = Canvas::new(800, 600, false);
    // Outer walls.
    c.wall_h(0, 0, 800);
    c.wall_h(596, 0, 800);
    c.wall_v(0, 0, 600);
    c.wall_v(796, 0, 600);
    // Corridor walls (corridor interior y in [270, 326)).
    c.wall_h(266, 0, 800);
    c.wall_h(326, 0, 800);
    // Room partitions.
    c.wall_v(196, 0, 270); // R1 | R2
    c.wall_v(446, 0, 270); // R2 | R3
    c.wall_v(256, 326, 600); // R4 | R5
    c.wall_v(536, 326, 600); // R5 | R6

    // Doors (gaps 26–36 cells in 4-cell walls). R1 and R4 open only into
    // their neighbours, not onto the corridor.
    c.door_v("R1-R2", 196, 30, 60);
    c.door_h("R2-corridor", 266, 400, 432);
    c.door_h("R3-corridor", 266, 600, 636);
    c.door_h("corridor-R5", 326, 480, 508);
    c.door_v("R4-R5", 256, 540, 566);
    c.door_h("corridor-R6", 326, 700, 730);
    c.door_v("R5-R6", 536, 360, 390);

    // R1 office: a desk, a shelf along the west wall, a filing cabinet.
    c.block(rect(90, 110, 150, 134));
    c.block(rect(4, 150, 14, 240));
    c.block(rect(160, 200, 184, 216));
    // R2 lab: two long benches, a column, a cabinet by the door.
    c.block(rect(240, 60, 400, 80));
    c.block(rect(240, 150, 400, 170));
    c.block(rect(300, 210, 312, 222));
    c.block(rect(420, 100, 432, 112));
    c.block(rect(210, 90, 220, 130));
    // R3 hall (scenario B): furniture along the walls, well off the B diagonal
    // and more than λ from B's goal (maps/README.md).
    c.block(rect(700, 30, 760, 50)); // sofa
    c.block(rect(520, 200, 540, 220)); // plant box
    c.block(rect(470, 130, 530, 160)); // table
    c.block(rect(780, 60, 796, 120)); // shelf on the east wall
    // Corridor: a bin and a plant.
    c.block(rect(300, 270, 310, 280));
    c.block(rect(560, 314, 572, 326));
    // R4 store: three shelf rows.
    c.block(rect(40, 380, 200, 390));
    c.block(rect(40, 450, 200, 460));
    c.block(rect(40, 520, 200, 530));
    // R5 kitchen: table, counter along the south wall, a fridge.
    c.block(rect(330, 400, 420, 440));
    c.block(rect(264, 578, 520, 596));
    c.block(rect(470, 500, 482, 512));
    c.block(rect(500, 340, 530, 356));
    // R6 meeting room: big table with four chairs, a cupboard.
    c.block(rect(600, 420, 740, 500));
    for (x, y) in [(620, 400), (700, 400), (620, 510), (700, 510)] {
        c.block(rect(x, y, x + 10, y + 10));
    }
    c.block(rect(760, 540, 796, 596));
    c
}

/// The corridor with people crossing it, 640 × 320 cells: a west room and an
/// east room joined only by a 60-cell corridor; four pairs of dead-end
/// alcoves open onto the corridor, and people walk from each top alcove across
/// the corridor into the bottom one and back.
fn corridor_people() -> Canvas {
    let mut c = Canvas::new(640, 320, true);
    c.carve(rect(4, 4, 120, 316)); // west room
    c.carve(rect(520, 4, 636, 316)); // east room
    c.carve(rect(120, 130, 520, 190)); // corridor
    for xc in [200, 280, 360, 440] {
        c.carve(rect(xc - 25, 40, xc + 25, 126)); // top alcove
        c.carve(rect(xc - 15, 126, xc + 15, 130)); // its opening
        c.carve(rect(xc - 15, 194, xc + 35, 280)); // bottom alcove (shifted 10 east)
        c.carve(rect(xc - 5, 190, xc + 25, 194)); // its opening
    }
    // A few obstacles in the end rooms.
    c.block(rect(40, 60, 80, 80));
    c.block(rect(40, 240, 80, 260));
    c.block(rect(560, 60, 600, 80));
    c.block(rect(560, 240, 600, 260));
    c
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("maps"));
    std::fs::create_dir_all(&dir)?;
    let building = building();
    building.save(&dir, "scenario_a")?;
    building.save(&dir, "scenario_b")?;
    corridor_people().save(&dir, "corridor_people")?;
    lobby().save(&dir, "lobby_crowd")?;
    Ok(())
}

/// The entrance hall of `lobby-crowd`, 600 × 300 cells: three doors in the
/// north wall and three in the south wall, through which flows of people
/// cross the hall (and the robot's west–east route); a reception desk by
/// the west wall and two pillars, off the route.
fn lobby() -> Canvas {
    let mut c = Canvas::new(600, 300, false);
    c.wall_h(0, 0, 600);
    c.wall_h(296, 0, 600);
    c.wall_v(0, 0, 300);
    c.wall_v(596, 0, 300);
    for (name, x0) in [("north-1", 150), ("north-2", 280), ("north-3", 410)] {
        c.door_h(name, 0, x0, x0 + 40);
    }
    for (name, x0) in [("south-1", 190), ("south-2", 320), ("south-3", 450)] {
        c.door_h(name, 296, x0, x0 + 40);
    }
    // The doors lead outside: a strip of wall beyond each keeps the map closed.
    c.block(rect(0, 0, 600, 1));
    c.block(rect(0, 299, 600, 300));
    c.block(rect(20, 40, 60, 100)); // reception desk
    c.block(rect(240, 60, 252, 72)); // pillar
    c.block(rect(360, 228, 372, 240)); // pillar
    c
}
