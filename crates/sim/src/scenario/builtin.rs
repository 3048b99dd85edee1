//! Scenarios compiled into the binary (SPEC §8: `bench --scenario B` works
//! from any directory). Each entry is a name, the scenario TOML and the map
//! file's bytes, embedded with `include_str!` / `include_bytes!`.

use std::path::Path;

use super::ScenarioFile;
use crate::error::ScenarioError;

/// One compiled-in scenario: its TOML text and the bytes of the map file it
/// names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltinScenario {
    name: &'static str,
    toml: &'static str,
    map_bytes: &'static [u8],
    map_file: &'static str,
}

impl BuiltinScenario {
    /// A built-in scenario called `name` whose TOML is `toml` and whose
    /// `map` key names `map_file`, a file with contents `map_bytes` (the
    /// extension tells the map loader the format).
    ///
    /// ```
    /// use indoorsim_sim::BuiltinScenario;
    /// const B: BuiltinScenario = BuiltinScenario::new(
    ///     "B",
    ///     "map = \"b.pgm\"\nstart = [1.5, 1.5]\ngoal = [8.5, 1.5]\n",
    ///     b"P2\n10 3\n255\n",
    ///     "b.pgm",
    /// );
    /// assert_eq!(B.file_label(), "builtin:B");
    /// ```
    pub const fn new(name: &'static str, toml: &'static str, map_bytes: &'static [u8], map_file: &'static str) -> Self {
        Self { name, toml, map_bytes, map_file }
    }

    /// The scenario's name (`A`, `B`, …), as given to `--scenario`.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The scenario TOML.
    pub fn toml(&self) -> &'static str {
        self.toml
    }

    /// The map file's contents.
    pub fn map_bytes(&self) -> &'static [u8] {
        self.map_bytes
    }

    /// The map file's name (what the TOML's `map` key says).
    pub fn map_file(&self) -> &'static str {
        self.map_file
    }

    /// How this scenario is named in messages: `builtin:<name>`.
    pub fn file_label(&self) -> String {
        format!("builtin:{}", self.name)
    }

    /// Parses the TOML (default name: the built-in's name; no base
    /// directory) and checks that its `map` key names the embedded map file.
    pub fn parse(&self) -> Result<ScenarioFile, ScenarioError> {
        let file = ScenarioFile::parse_with(self.toml, self.file_label(), None, self.name.to_string())?;
        let map = &file.config().map;
        if Path::new(map.get_ref()) != Path::new(self.map_file) {
            return Err(ScenarioError::Invalid {
                file: file.file().to_string(),
                line: super::line_of(self.toml, map.span().start),
                field: "map".into(),
                expected: format!("the embedded map file {:?}", self.map_file),
                value: format!("{:?}", map.get_ref()),
            });
        }
        Ok(file)
    }
}

/// A list of built-in scenarios, looked up by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScenarioRegistry {
    entries: &'static [BuiltinScenario],
}

/// The scenarios compiled into indoorsim. The maps A, B and the corridor
/// with people are added here as `BuiltinScenario::new(name,
/// include_str!(toml), include_bytes!(map), map file name)` entries.
const BUILTINS: &[BuiltinScenario] = &[
    BuiltinScenario::new(
        "A",
        include_str!("../../../../maps/scenario_a.toml"),
        include_bytes!("../../../../maps/scenario_a.png"),
        "scenario_a.png",
    ),
    BuiltinScenario::new(
        "B",
        include_str!("../../../../maps/scenario_b.toml"),
        include_bytes!("../../../../maps/scenario_b.png"),
        "scenario_b.png",
    ),
    BuiltinScenario::new(
        "corridor-people",
        include_str!("../../../../maps/corridor_people.toml"),
        include_bytes!("../../../../maps/corridor_people.png"),
        "corridor_people.png",
    ),
    BuiltinScenario::new(
        "lobby-crowd",
        include_str!("../../../../maps/lobby_crowd.toml"),
        include_bytes!("../../../../maps/lobby_crowd.png"),
        "lobby_crowd.png",
    ),
    BuiltinScenario::new(
        "office-people",
        include_str!("../../../../maps/office_people.toml"),
        include_bytes!("../../../../maps/scenario_a.png"),
        "scenario_a.png",
    ),
];

/// The registry of the scenarios compiled into indoorsim.
pub fn builtin_scenarios() -> ScenarioRegistry {
    ScenarioRegistry::new(BUILTINS)
}

impl ScenarioRegistry {
    /// A registry over `entries` (names should be unique; the first wins).
    pub const fn new(entries: &'static [BuiltinScenario]) -> Self {
        Self { entries }
    }

    /// Every entry, in registry order.
    pub fn entries(&self) -> &'static [BuiltinScenario] {
        self.entries
    }

    /// Every name, in registry order.
    pub fn names(&self) -> Vec<&'static str> {
        self.entries.iter().map(|e| e.name).collect()
    }

    /// The scenario called `name`: an exact match, else the only
    /// case-insensitive match (`b` finds `B`).
    ///
    /// ```
    /// use indoorsim_sim::{BuiltinScenario, ScenarioRegistry};
    /// static ENTRIES: [BuiltinScenario; 1] = [BuiltinScenario::new("B", "", b"", "b.png")];
    /// let registry = ScenarioRegistry::new(&ENTRIES);
    /// assert_eq!(registry.get("b").unwrap().name(), "B");
    /// assert_eq!(
    ///     registry.get("Z").unwrap_err().to_string(),
    ///     "unknown scenario \"Z\"; built-in scenarios: B"
    /// );
    /// ```
    pub fn get(&self, name: &str) -> Result<&'static BuiltinScenario, ScenarioError> {
        if let Some(e) = self.entries.iter().find(|e| e.name == name) {
            return Ok(e);
        }
        let mut folded = self.entries.iter().filter(|e| e.name.eq_ignore_ascii_case(name));
        match (folded.next(), folded.next()) {
            (Some(e), None) => Ok(e),
            _ => Err(ScenarioError::UnknownBuiltin {
                name: name.to_string(),
                known: if self.entries.is_empty() { "(none)".into() } else { self.names().join(", ") },
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static TINY: [BuiltinScenario; 1] = [BuiltinScenario::new(
        "tiny",
        include_str!("../../tests-data/tiny.toml"),
        include_bytes!("../../tests-data/tiny.pgm"),
        "tiny.pgm",
    )];

    #[test]
    fn registry_tiny_parses_and_resolves() {
        let registry = ScenarioRegistry::new(&TINY);
        let tiny = registry.get("tiny").unwrap();
        assert!(tiny.map_bytes().starts_with(b"P2"));
        let file = tiny.parse().unwrap();
        assert_eq!(file.file(), "builtin:tiny");
        assert_eq!(file.map_path(), Path::new("tiny.pgm"));
        let s = file.resolve(None).unwrap();
        assert_eq!((s.name.as_str(), s.robot.radius, s.planner.range), ("tiny", 0.4, 5.0));
        assert_eq!(s.planner.max_samples, 2000);
    }

    #[test]
    fn registry_unknown_name_lists_the_known_ones() {
        let registry = ScenarioRegistry::new(&TINY);
        let err = registry.get("A").unwrap_err();
        assert_eq!(err, ScenarioError::UnknownBuiltin { name: "A".into(), known: "tiny".into() });
        assert_eq!(registry.get("TINY").unwrap().name(), "tiny");
    }

    #[test]
    fn registry_ambiguous_case_folding_is_not_a_match() {
        static TWO: [BuiltinScenario; 2] =
            [BuiltinScenario::new("Ab", "", b"", "a.png"), BuiltinScenario::new("aB", "", b"", "a.png")];
        let registry = ScenarioRegistry::new(&TWO);
        assert!(registry.get("ab").is_err());
        assert_eq!(registry.get("aB").unwrap().name(), "aB");
    }

    #[test]
    fn builtin_map_key_must_name_the_embedded_file() {
        let wrong = BuiltinScenario::new("w", "map = \"other.png\"\nstart = [1, 1]\ngoal = [5, 5]\n", b"", "w.png");
        let err = wrong.parse().unwrap_err();
        assert_eq!(
            err.to_string(),
            "scenario builtin:w line 1: map must be the embedded map file \"w.png\", got \"other.png\""
        );
    }

    #[test]
    fn builtin_scenarios_all_parse_resolve_and_are_unique() {
        let registry = builtin_scenarios();
        let mut names = std::collections::HashSet::new();
        for entry in registry.entries() {
            assert!(names.insert(entry.name().to_ascii_lowercase()), "duplicate built-in {}", entry.name());
            let file = entry.parse().unwrap_or_else(|e| panic!("{e}"));
            if !file.uses_metres() {
                file.resolve(None).unwrap_or_else(|e| panic!("{e}"));
            }
        }
        if registry.entries().is_empty() {
            assert_eq!(
                registry.get("B").unwrap_err().to_string(),
                "unknown scenario \"B\"; built-in scenarios: (none)"
            );
        }
    }
}
