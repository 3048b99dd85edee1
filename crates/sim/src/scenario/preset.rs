//! Presets: named sets of defaults for the round-2 keys (SPEC §13).
//!
//! A preset changes only what a scenario leaves unsaid: every key the file
//! sets explicitly keeps its value. `seed` (the default) is the source
//! study's robot, `realistic` the robot of SPEC §13's realistic setting
//! (sensing at 10 Hz, a noisy sensor, a log-odds local map, a noisy drive). A scenario picks one with the
//! top-level key `preset = "realistic"`; the faces can impose one on any
//! scenario ([`super::ScenarioFile::set_preset`], `--preset` in the CLI),
//! which takes precedence over the file's key.

use std::fmt;

use indoorsim_core::Real;

use super::LocalMapKind;

/// A named set of defaults; see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Preset {
    /// The source study's robot: every round-2 behaviour off.
    #[default]
    Seed,
    /// SPEC §13's realistic robot: sensing while moving at 10 Hz, range
    /// noise σ = 0.5 cell and 1 % dropouts, the log-odds local map, and
    /// actuator noise (turns 0.02 rad per rad, travel 2 %, heading drift
    /// 0.001 rad per cell).
    Realistic,
}

/// The values a preset gives the keys a scenario does not set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PresetDefaults {
    /// `sensor.rate_hz`, scans per simulated second (`None` = off).
    pub(super) rate_hz: Option<Real>,
    /// `sensor.range_sigma`, cells.
    pub(super) range_sigma: Real,
    /// `sensor.dropout`, probability per reading.
    pub(super) dropout: Real,
    /// `local_map.model`.
    pub(super) local_map: LocalMapKind,
    /// `robot.turn_sigma`, rad per rad.
    pub(super) turn_sigma: Real,
    /// `robot.travel_sigma`, fraction.
    pub(super) travel_sigma: Real,
    /// `robot.heading_drift`, rad per cell.
    pub(super) heading_drift: Real,
}

impl Preset {
    /// Every preset, in the order help texts list them.
    pub const ALL: [Preset; 2] = [Preset::Seed, Preset::Realistic];

    /// The name scenario files and flags use.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Seed => "seed",
            Preset::Realistic => "realistic",
        }
    }

    /// The preset called `name`, if there is one.
    ///
    /// ```
    /// use indoorsim_sim::Preset;
    /// assert_eq!(Preset::from_name("realistic"), Some(Preset::Realistic));
    /// assert_eq!(Preset::from_name("Realistic"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The names of every preset, quoted and separated by ` | ` (for messages).
    pub fn choices() -> String {
        Preset::ALL.iter().map(|p| format!("\"{}\"", p.name())).collect::<Vec<_>>().join(" | ")
    }

    /// The defaults this preset gives (the seed preset: those of [`super::DEFAULTS`]).
    pub(super) fn defaults(self) -> PresetDefaults {
        let (sensor, motion) = (super::DEFAULTS.sensor, super::DEFAULTS.motion);
        match self {
            Preset::Seed => PresetDefaults {
                rate_hz: sensor.rate_hz,
                range_sigma: sensor.range_sigma,
                dropout: sensor.dropout,
                local_map: super::DEFAULTS.local_map.model,
                turn_sigma: motion.turn_sigma,
                travel_sigma: motion.travel_sigma,
                heading_drift: motion.heading_drift,
            },
            Preset::Realistic => PresetDefaults {
                rate_hz: Some(10.0),
                range_sigma: 0.5,
                dropout: 0.01,
                local_map: LocalMapKind::LogOdds,
                turn_sigma: 0.02,
                travel_sigma: 0.02,
                heading_drift: 0.001,
            },
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_the_seed_preset_is_the_defaults_table() {
        for p in Preset::ALL {
            assert_eq!(Preset::from_name(p.name()), Some(p));
        }
        assert_eq!(Preset::from_name("noisy"), None);
        assert_eq!(Preset::choices(), "\"seed\" | \"realistic\"");
        let seed = Preset::Seed.defaults();
        let (d, m) = (super::super::DEFAULTS.sensor, super::super::DEFAULTS.motion);
        assert_eq!((seed.rate_hz, seed.range_sigma, seed.dropout), (d.rate_hz, d.range_sigma, d.dropout));
        assert_eq!(seed.local_map, super::super::DEFAULTS.local_map.model);
        assert_eq!(
            (seed.turn_sigma, seed.travel_sigma, seed.heading_drift),
            (m.turn_sigma, m.travel_sigma, m.heading_drift)
        );
    }
}
