//! MovingAI grid benchmark files (Sturtevant 2012, <https://movingai.com/benchmarks/>):
//! `.map` grids and `.scen` problem lists.
//!
//! A `.map` file is
//!
//! ```text
//! type octile
//! height 209
//! width 281
//! map
//! @@@@....TT
//! …            (height rows of width characters)
//! ```
//!
//! `.`, `G` and `S` are free; `@`, `O`, `T` (trees) and `W` (water) are
//! blocked; any other character is an error naming its line and column. Row 0
//! is the top of the map, the same as our frame. `height` and `width` may come
//! in either order; trailing blank lines are allowed, `\r\n` line ends too.
//!
//! A `.scen` file is an optional `version 1` line followed by one problem per
//! line: `bucket map width height start_x start_y goal_x goal_y optimal_length`
//! (tab-separated; any whitespace is accepted). Coordinates are cell indices,
//! `x` = column, `y` = row; [`ScenProblem::start`] and [`ScenProblem::goal`]
//! give the cell centres (index + 0.5) in our continuous frame.

use std::path::Path;

use super::load::{LoadOptions, check_size, read_text};
use super::{CellState, OccupancyGrid};
use crate::error::MapError;
use crate::math::{Point, Real};

/// Loads a MovingAI `.map` file as a binary grid.
///
/// ```no_run
/// use indoorsim_core::Occupancy;
/// use indoorsim_core::grid::load::LoadOptions;
/// use indoorsim_core::grid::movingai::load_movingai_map;
/// let grid = load_movingai_map("tests/data/real/movingai/arena2.map", &LoadOptions::default()).unwrap();
/// assert_eq!((grid.width(), grid.height()), (281, 209));
/// ```
pub fn load_movingai_map(path: impl AsRef<Path>, options: &LoadOptions) -> Result<OccupancyGrid, MapError> {
    let path = path.as_ref();
    let text = read_text(path, crate::input::max_movingai_map_bytes(options.cell_limit()))?;
    parse_movingai_map(&text, path, options)
}

/// Parses the text of a MovingAI `.map` file; `path` is only used in errors.
///
/// ```
/// use indoorsim_core::{CellState, MapError};
/// use indoorsim_core::grid::load::LoadOptions;
/// use indoorsim_core::grid::movingai::parse_movingai_map;
/// let text = "type octile\nheight 2\nwidth 3\nmap\n.@T\nGSW\n";
/// let grid = parse_movingai_map(text, "t.map", &LoadOptions::default()).unwrap();
/// assert_eq!(grid.state(1, 0), CellState::Occupied);
/// assert_eq!(grid.counts(), (3, 3, 0));
///
/// let err = parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n.@\n", "t.map", &LoadOptions::default());
/// assert!(matches!(err, Err(MapError::RowLength { line: 5, expected: 3, found: 2, .. })));
/// ```
pub fn parse_movingai_map(
    text: &str,
    path: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<OccupancyGrid, MapError> {
    let path = path.as_ref();
    let header_error =
        |line: usize, message: String| MapError::MovingAiHeader { path: path.to_path_buf(), line, message };
    let mut lines = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l)).enumerate().map(|(i, l)| (i + 1, l));

    let mut next_header_line = |what: &str| {
        lines.next().ok_or_else(|| header_error(text.lines().count() + 1, format!("file ends before the {what} line")))
    };
    let (line_no, line) = next_header_line("`type`")?;
    match line.split_whitespace().collect::<Vec<_>>().as_slice() {
        ["type", "octile"] => {}
        _ => return Err(header_error(line_no, format!("expected `type octile`, got {line:?}"))),
    }
    let mut height = None;
    let mut width = None;
    for _ in 0..2 {
        let (line_no, line) = next_header_line("`height`/`width`")?;
        let words: Vec<_> = line.split_whitespace().collect();
        let (slot, name) = match words.first() {
            Some(&"height") if height.is_none() => (&mut height, "height"),
            Some(&"width") if width.is_none() => (&mut width, "width"),
            _ => {
                let wanted = match (height, width) {
                    (None, None) => "`height N` or `width N`",
                    (None, Some(_)) => "`height N`",
                    _ => "`width N`",
                };
                return Err(header_error(line_no, format!("expected {wanted}, got {line:?}")));
            }
        };
        let value = match words.as_slice() {
            [_, n] => n.parse::<usize>().ok(),
            _ => None,
        };
        *slot =
            Some(value.ok_or_else(|| {
                header_error(line_no, format!("`{name}` needs one non-negative integer, got {line:?}"))
            })?);
    }
    let (Some(height), Some(width)) = (height, width) else {
        // The loop above fills both slots or returns; kept as an error, not a panic.
        return Err(header_error(line_no, "expected both `height N` and `width N`".into()));
    };
    let (line_no, line) = next_header_line("`map`")?;
    if line.trim() != "map" {
        return Err(header_error(line_no, format!("expected `map`, got {line:?}")));
    }
    check_size(path, width, height, options.cell_limit())?;

    let mut cells = Vec::with_capacity(width * height);
    let mut rows = 0;
    let mut last_line = line_no;
    for (line_no, line) in lines {
        last_line = line_no;
        if rows == height {
            if line.trim().is_empty() {
                continue;
            }
            return Err(MapError::RowCount {
                path: path.to_path_buf(),
                line: line_no,
                expected: height,
                found: rows + 1,
            });
        }
        let found = line.chars().count();
        if found != width {
            return Err(MapError::RowLength { path: path.to_path_buf(), line: line_no, expected: width, found });
        }
        for (column, ch) in line.chars().enumerate() {
            let state = match ch {
                '.' | 'G' | 'S' => CellState::Free,
                '@' | 'O' | 'T' | 'W' => CellState::Occupied,
                character => {
                    return Err(MapError::BadCell {
                        path: path.to_path_buf(),
                        line: line_no,
                        column: column + 1,
                        character,
                    });
                }
            };
            cells.push(state as u8);
        }
        rows += 1;
    }
    if rows < height {
        return Err(MapError::RowCount {
            path: path.to_path_buf(),
            line: last_line + 1,
            expected: height,
            found: rows,
        });
    }
    OccupancyGrid::from_cells(width, height, cells).map_err(|_| MapError::Empty {
        path: path.to_path_buf(),
        width,
        height,
    })
}

/// One problem of a MovingAI `.scen` file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ScenProblem {
    /// Difficulty bucket (`floor(optimal_length / 4)` in the standard sets).
    pub bucket: u32,
    /// The map file name the problem refers to (as written, e.g. `arena2.map`).
    pub map: String,
    /// Map width in cells.
    pub width: usize,
    /// Map height in cells.
    pub height: usize,
    /// Start column index.
    pub start_x: usize,
    /// Start row index.
    pub start_y: usize,
    /// Goal column index.
    pub goal_x: usize,
    /// Goal row index.
    pub goal_y: usize,
    /// Optimal 8-connected path length (diagonal √2, no corner cutting), cells.
    pub optimal_length: Real,
}

impl ScenProblem {
    /// The start as a continuous point: the centre of its cell (index + 0.5).
    ///
    /// ```
    /// use indoorsim_core::grid::movingai::parse_scen;
    /// let p = &parse_scen("version 1\n0\ta.map\t8\t8\t1\t2\t3\t4\t2.82842712\n", "a.scen").unwrap()[0];
    /// assert_eq!((p.start().x, p.start().y), (1.5, 2.5));
    /// assert_eq!((p.goal().x, p.goal().y), (3.5, 4.5));
    /// ```
    pub fn start(&self) -> Point {
        Point::new(self.start_x as Real + 0.5, self.start_y as Real + 0.5)
    }

    /// The goal as a continuous point: the centre of its cell (index + 0.5).
    pub fn goal(&self) -> Point {
        Point::new(self.goal_x as Real + 0.5, self.goal_y as Real + 0.5)
    }
}

/// Loads a MovingAI `.scen` file.
///
/// ```no_run
/// use indoorsim_core::grid::movingai::load_scen;
/// let problems = load_scen("tests/data/real/movingai/arena2.map.scen").unwrap();
/// assert_eq!(problems.len(), 910);
/// ```
pub fn load_scen(path: impl AsRef<Path>) -> Result<Vec<ScenProblem>, MapError> {
    let path = path.as_ref();
    let text = read_text(path, crate::input::MAX_SCEN_BYTES)?;
    parse_scen(&text, path)
}

/// Parses the text of a `.scen` file; `path` is only used in errors. Blank
/// lines are skipped. Each start and goal must lie inside the problem's
/// `width × height`.
///
/// ```
/// use indoorsim_core::MapError;
/// use indoorsim_core::grid::movingai::parse_scen;
/// let err = parse_scen("version 1\n0\ta.map\t8\t8\t1\tx\t3\t4\t2.8\n", "a.scen").unwrap_err();
/// assert!(matches!(err, MapError::Scen { line: 2, .. }));
/// assert!(err.to_string().contains("start_y"));
/// ```
pub fn parse_scen(text: &str, path: impl AsRef<Path>) -> Result<Vec<ScenProblem>, MapError> {
    let path = path.as_ref();
    let mut problems = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        let error = |message: String| MapError::Scen { path: path.to_path_buf(), line: line_no, message };
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if line_no == 1 && fields[0] == "version" {
            match fields.as_slice() {
                ["version", v] if v.parse::<f64>().is_ok() => continue,
                _ => return Err(error(format!("expected `version N`, got {line:?}"))),
            }
        }
        if fields.len() != 9 {
            return Err(error(format!(
                "expected 9 fields (bucket map width height start_x start_y goal_x goal_y optimal_length), got {}",
                fields.len()
            )));
        }
        let int = |i: usize, name: &str| {
            fields[i]
                .parse::<usize>()
                .map_err(|_| error(format!("{name} must be a non-negative integer, got {:?}", fields[i])))
        };
        let bucket = fields[0]
            .parse::<u32>()
            .map_err(|_| error(format!("bucket must be a non-negative integer, got {:?}", fields[0])))?;
        let (width, height) = (int(2, "width")?, int(3, "height")?);
        let (start_x, start_y, goal_x, goal_y) =
            (int(4, "start_x")?, int(5, "start_y")?, int(6, "goal_x")?, int(7, "goal_y")?);
        let optimal_length = fields[8]
            .parse::<Real>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| error(format!("optimal_length must be a finite number >= 0, got {:?}", fields[8])))?;
        for (name, value, bound) in [
            ("start_x", start_x, width),
            ("start_y", start_y, height),
            ("goal_x", goal_x, width),
            ("goal_y", goal_y, height),
        ] {
            if value >= bound {
                return Err(error(format!("{name} {value} is outside the {width}x{height} map")));
            }
        }
        problems.push(ScenProblem {
            bucket,
            map: fields[1].to_string(),
            width,
            height,
            start_x,
            start_y,
            goal_x,
            goal_y,
            optimal_length,
        });
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<OccupancyGrid, MapError> {
        parse_movingai_map(text, "t.map", &LoadOptions::default())
    }

    #[test]
    fn parse_movingai_map_every_terrain_code() {
        let grid = parse("type octile\nwidth 7\nheight 1\nmap\n.GS@OTW\n\n").unwrap();
        assert_eq!(grid.cells(), &[0, 0, 0, 1, 1, 1, 1]);
    }

    #[test]
    fn parse_movingai_map_crlf_is_accepted() {
        let grid = parse("type octile\r\nheight 1\r\nwidth 2\r\nmap\r\n.@\r\n").unwrap();
        assert_eq!(grid.cells(), &[0, 1]);
    }

    #[test]
    fn parse_movingai_map_bad_headers_name_the_line() {
        let cases = [
            ("type grid\nheight 1\nwidth 1\nmap\n.\n", 1),
            ("type octile\nheight x\nwidth 1\nmap\n.\n", 2),
            ("type octile\nheight 1\nheight 1\nmap\n.\n", 3),
            ("type octile\nheight 1\nwidth 1\nmop\n.\n", 4),
            ("type octile\nheight 1\n", 3),
            ("", 1),
        ];
        for (text, expected) in cases {
            match parse(text) {
                Err(MapError::MovingAiHeader { line, .. }) => assert_eq!(line, expected, "{text:?}"),
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn parse_movingai_map_row_count_errors() {
        let few = parse("type octile\nheight 3\nwidth 1\nmap\n.\n.\n").unwrap_err();
        assert_eq!(few, MapError::RowCount { path: "t.map".into(), line: 7, expected: 3, found: 2 });
        let many = parse("type octile\nheight 1\nwidth 1\nmap\n.\n.\n").unwrap_err();
        assert_eq!(many, MapError::RowCount { path: "t.map".into(), line: 6, expected: 1, found: 2 });
    }

    #[test]
    fn parse_movingai_map_bad_character_names_line_and_column() {
        let err = parse("type octile\nheight 1\nwidth 3\nmap\n..x\n").unwrap_err();
        assert_eq!(err, MapError::BadCell { path: "t.map".into(), line: 5, column: 3, character: 'x' });
    }

    #[test]
    fn parse_movingai_map_limits_and_empty() {
        let opts = LoadOptions::default().with_cell_limit(3);
        let err = parse_movingai_map("type octile\nheight 2\nwidth 2\nmap\n..\n..\n", "t.map", &opts).unwrap_err();
        assert_eq!(err, MapError::TooLarge { path: "t.map".into(), cells: 4, limit: 3 });
        let err = parse("type octile\nheight 0\nwidth 5\nmap\n").unwrap_err();
        assert!(matches!(err, MapError::Empty { .. }));
        // An absurd header fails on the limit, not on allocation.
        let err = parse("type octile\nheight 4000000000\nwidth 4000000000\nmap\n").unwrap_err();
        assert!(matches!(err, MapError::TooLarge { .. }));
    }

    #[test]
    fn parse_scen_fields_and_errors() {
        let text = "version 1\n3\tarena2.map\t281\t209\t99\t159\t101\t162\t12.5\n\n";
        let problems = parse_scen(text, "a.scen").unwrap();
        assert_eq!(
            problems,
            vec![ScenProblem {
                bucket: 3,
                map: "arena2.map".into(),
                width: 281,
                height: 209,
                start_x: 99,
                start_y: 159,
                goal_x: 101,
                goal_y: 162,
                optimal_length: 12.5,
            }]
        );
        // Version line is optional.
        assert_eq!(parse_scen("0 a.map 2 2 0 0 1 1 1.41421356", "a.scen").unwrap().len(), 1);
        for (bad, needle) in [
            ("0 a.map 2 2 0 0 1 1", "9 fields"),
            ("0 a.map 2 2 0 0 2 1 1.0", "goal_x 2 is outside"),
            ("0 a.map 2 2 0 0 1 1 -1", "optimal_length"),
            ("-1 a.map 2 2 0 0 1 1 1", "bucket"),
        ] {
            let err = parse_scen(bad, "a.scen").unwrap_err();
            assert!(matches!(err, MapError::Scen { line: 1, .. }), "{bad}");
            assert!(err.to_string().contains(needle), "{err}");
            assert!(err.to_string().starts_with("a.scen:1:"), "{err}");
        }
        assert!(parse_scen("version one\n", "a.scen").is_err());
    }
}
