//! The whole configuration as a user's TOML file holds it: the model, the scenario and the
//! numerics, each in its own sections (`[pelvis]`, `[crash]`, `[numerics]`, ...). A file need only
//! name what it changes; unknown keys and out-of-range values are refused naming the key.

use serde::Serialize;

use crate::{ConfigError, ModelConfig, Numerics, Scenario, Sensors};

/// Model + scenario + numerics + sensors. Defaults: the paper's (and a drop-tower DAQ's).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Config {
    #[serde(flatten)]
    pub model: ModelConfig,
    #[serde(flatten)]
    pub scenario: Scenario,
    pub numerics: Numerics,
    /// `[sensors]`: the rig's instruments and the estimator (defaults: a drop-tower DAQ).
    pub sensors: Sensors,
}

/// Where earlier files kept the two numerics keys; still read, so a lab's file keeps working.
const MOVED: [(&str, &str, &str); 2] =
    [("controller", "control_period", "control_period"), ("vibration", "time_step", "vibration_time_step")];

impl Config {
    /// Parses a TOML override file on top of the defaults and validates the result.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let parse = |e: toml::de::Error| ConfigError::Parse(e.message().to_string());
        let mut table: toml::Table = toml::from_str(text).map_err(parse)?;
        let mut numerics = match table.remove("numerics") {
            Some(toml::Value::Table(t)) => t,
            Some(_) => return Err(ConfigError::Parse("`numerics` must be a table".into())),
            None => toml::Table::new(),
        };
        for (section, old, new) in MOVED {
            if let Some(v) = table.get_mut(section).and_then(|s| s.as_table_mut()).and_then(|s| s.remove(old)) {
                if numerics.contains_key(new) {
                    return Err(ConfigError::Conflict {
                        keys: [format!("{section}.{old}"), format!("numerics.{new}")],
                        why: "the same quantity given twice (the first is its old place)".into(),
                    });
                }
                numerics.insert(new.into(), v);
            }
        }
        let sensors = table.remove("sensors");
        let mut scenario = toml::Table::new();
        for key in ["crash", "vibration"] {
            if let Some(v) = table.remove(key) {
                scenario.insert(key.into(), v);
            }
        }
        let cfg = Config {
            model: table.try_into().map_err(parse)?,
            scenario: scenario.try_into().map_err(parse)?,
            numerics: numerics.try_into().map_err(parse)?,
            sensors: match sensors {
                Some(toml::Value::Table(user)) => {
                    // Onto the defaults, table by table: `[sensors.stroke] rate = 5000` keeps the
                    // stroke channel's other defaults, not an accelerometer's.
                    let mut merged = toml::Table::try_from(Sensors::default()).expect("sensors serialise");
                    merge(&mut merged, user);
                    merged.try_into().map_err(parse)?
                }
                Some(_) => return Err(ConfigError::Parse("`sensors` must be a table".into())),
                None => Sensors::default(),
            },
        };
        cfg.validate()?;
        Ok(cfg)
    }

    /// Reads and parses a TOML override file.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Io(format!("{}: {e}", path.display())))?;
        Self::from_toml_str(&text).map_err(|e| e.in_file(path))
    }

    /// The whole configuration as TOML (what `seat-testbed config` prints).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("config serialises")
    }
}

/// `user` over `base`: tables merged key by key, anything else replaced.
fn merge(base: &mut toml::Table, user: toml::Table) {
    for (k, v) in user {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(u)) => merge(b, u),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_overrides_a_subset() {
        let c = Config::from_toml_str("[pelvis]\nmass = 30.0\n[crash]\nsink_rate = 8.0\n").unwrap();
        assert_eq!(c.model.pelvis.mass, 30.0);
        assert_eq!(c.model.pelvis.zeta, 0.25);
        assert_eq!(c.scenario.crash.sink_rate, 8.0);
        assert_eq!(c.model.head, ModelConfig::default().head);
        assert_eq!(c.numerics, Numerics::default());
    }

    #[test]
    fn old_places_of_the_numerics_are_read() {
        let c = Config::from_toml_str("[controller]\ncontrol_period = 2e-4\n[vibration]\ntime_step = 5e-5\n").unwrap();
        assert_eq!((c.numerics.control_period, c.numerics.vibration_time_step), (2e-4, 5e-5));
        let e = Config::from_toml_str("[controller]\ncontrol_period = 2e-4\n[numerics]\ncontrol_period = 2e-4\n").unwrap_err();
        assert!(e.to_string().contains("controller.control_period") && e.to_string().contains("numerics.control_period"), "{e}");
    }

    #[test]
    fn unknown_key_is_refused_by_name() {
        for (text, name) in [("[pelvis]\nmas = 30.0\n", "mas"), ("[pelvic]\nmass = 30.0\n", "pelvic"), ("[numerics]\nstep = 1.0\n", "step")]
        {
            let e = Config::from_toml_str(text).unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
    }

    #[test]
    fn a_sensor_table_overrides_its_own_channel_only() {
        let c = Config::from_toml_str("[sensors.stroke]\nrate = 5000.0\n[sensors]\nseed = 9\n").unwrap();
        let d = Sensors::default();
        assert_eq!((c.sensors.stroke.rate, c.sensors.seed), (5000.0, 9));
        assert_eq!(c.sensors.stroke.range, d.stroke.range);
        assert_eq!(c.sensors.floor_accelerometer, d.floor_accelerometer);
        let e = Config::from_toml_str("[sensors.stroke]\nrte = 5000.0\n").unwrap_err().to_string();
        assert!(e.contains("rte"), "{e}");
        let e = Config::from_toml_str("[sensors.stroke]\nrate = 3.0\n").unwrap_err().to_string();
        assert!(e.contains("sensors.stroke.rate"), "{e}");
    }

    #[test]
    fn round_trips_through_toml() {
        let c = Config::default();
        let text = c.to_toml_string();
        assert!(text.contains("[numerics]\ntime_step = 0.0001\ncontrol_period = 0.0001"), "{text}");
        assert_eq!(Config::from_toml_str(&text).unwrap(), c);
    }
}
