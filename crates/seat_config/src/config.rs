//! The whole configuration as a user's TOML file holds it: the model, the scenario and the
//! numerics, each in its own sections (`[pelvis]`, `[crash]`, `[numerics]`, ...). A file need only
//! name what it changes; unknown keys and out-of-range values are refused naming the key.

use serde::Serialize;

use crate::textfile::{line_col, read_text, MAX_CONFIG_BYTES};
use crate::{ConfigError, ModelConfig, Numerics, Scenario, Sensors};

/// The deepest nesting of tables and arrays a config file may have: 8 (the deepest key,
/// `sensors.<channel>.<key>`, is at 3). Deeper is refused naming the line, so a hostile file
/// cannot make the parse or its drop recurse without bound.
pub const MAX_TOML_DEPTH: usize = 8;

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
    /// Parses a TOML override file on top of the defaults and validates the result. A syntax
    /// error, a nesting deeper than [`MAX_TOML_DEPTH`] or a refused value names its line.
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        Self::from_toml_located(text).map_err(|(e, at)| match (e, at) {
            (ConfigError::Parse(msg), Some(at)) => ConfigError::Parse(format!("{at}: {msg}")),
            (e, _) => e,
        })
    }

    /// [`Config::from_toml_str`] with the error's place in `text` apart (`line L[, column C]`).
    fn from_toml_located(text: &str) -> Result<Self, (ConfigError, Option<String>)> {
        // The file's structure first, with spans: syntax errors and depth, then lines of keys.
        let doc = toml_edit::ImDocument::parse(text).map_err(|e| {
            let at = e.span().map(|s| place(text, s.start, true));
            let msg = e.message().trim_end();
            let msg = if msg.contains("recursion limit exceeded") {
                format!("tables and arrays nested deeper than allowed: at most {MAX_TOML_DEPTH} levels")
            } else {
                format!("not valid TOML: {msg}")
            };
            (ConfigError::Parse(msg), at)
        })?;
        check_depth(&doc, text)?;
        Self::from_toml_unlocated(text).map_err(|e| {
            let at = match &e {
                ConfigError::OutOfRange { key, .. } => key_line(&doc, key, text),
                ConfigError::Conflict { keys, .. } => keys.iter().find_map(|k| key_line(&doc, k, text)),
                _ => None,
            };
            (e, at)
        })
    }

    fn from_toml_unlocated(text: &str) -> Result<Self, ConfigError> {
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

    /// Reads and parses a TOML override file: at most [`MAX_CONFIG_BYTES`] (refused by its size
    /// before reading), UTF-8 (a byte-order mark is dropped, CRLF line ends are read); every
    /// error names the file and, where the file has one, the line.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = read_text(path, "file", MAX_CONFIG_BYTES).map_err(|e| ConfigError::Io(e.to_string()))?;
        Self::from_toml_located(&text).map_err(|(e, at)| match at {
            Some(at) => ConfigError::InFile { file: format!("{}, {at}", path.display()), inner: Box::new(e) },
            None => e.in_file(path),
        })
    }

    /// The whole configuration as TOML (what `seat-testbed config` prints).
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("config serialises")
    }
}

/// `line L` (and `, column C`) of byte `offset` of `text`.
fn place(text: &str, offset: usize, column: bool) -> String {
    let (line, col) = line_col(text.as_bytes(), offset);
    if column {
        format!("line {line}, column {col}")
    } else {
        format!("line {line}")
    }
}

/// The line of a dotted key (`pelvis.mass`) in the file, also at the key's old place
/// ([`MOVED`]).
fn key_line(doc: &toml_edit::ImDocument<&str>, key: &str, text: &str) -> Option<String> {
    let find = |key: &str| -> Option<String> {
        let mut table: &dyn toml_edit::TableLike = doc.as_table();
        let parts: Vec<&str> = key.split('.').collect();
        for (i, part) in parts.iter().enumerate() {
            let (k, item) = table.get_key_value(part)?;
            if i + 1 == parts.len() {
                return k.span().or_else(|| item.span()).map(|s| place(text, s.start, false));
            }
            table = item.as_table_like()?;
        }
        None
    };
    find(key).or_else(|| {
        let (section, old, _) = MOVED.iter().find(|(_, _, new)| key == format!("numerics.{new}"))?;
        find(&format!("{section}.{old}"))
    })
}

/// Refuses tables and arrays nested deeper than [`MAX_TOML_DEPTH`], naming the line (walked
/// with a stack of its own, not by recursion).
fn check_depth(doc: &toml_edit::ImDocument<&str>, text: &str) -> Result<(), (ConfigError, Option<String>)> {
    use toml_edit::{Item, Table, Value};
    enum N<'a> {
        Item(&'a Item),
        Table(&'a Table),
        Value(&'a Value),
    }
    type Span = Option<std::ops::Range<usize>>;
    let mut stack: Vec<(N, Span, usize)> = vec![(N::Table(doc.as_table()), None, 0)];
    while let Some((n, span, depth)) = stack.pop() {
        if depth > MAX_TOML_DEPTH {
            let msg = format!("tables and arrays nested deeper than allowed: at most {MAX_TOML_DEPTH} levels");
            return Err((ConfigError::Parse(msg), span.map(|s| place(text, s.start, false))));
        }
        let at = |k: Option<&toml_edit::Key>| k.and_then(|k| k.span()).or(span.clone());
        match n {
            N::Item(Item::Table(t)) | N::Table(t) => stack.extend(t.iter().map(|(k, i)| (N::Item(i), at(t.key(k)), depth + 1))),
            N::Item(Item::ArrayOfTables(a)) => stack.extend(a.iter().map(|t| (N::Table(t), t.span().or(span.clone()), depth + 1))),
            N::Item(Item::Value(v)) => stack.push((N::Value(v), span, depth)),
            N::Item(Item::None) => {}
            N::Value(Value::Array(a)) => stack.extend(a.iter().map(|x| (N::Value(x), x.span().or(span.clone()), depth + 1))),
            N::Value(Value::InlineTable(t)) => stack.extend(t.iter().map(|(k, x)| (N::Value(x), at(t.key(k)), depth + 1))),
            N::Value(_) => {}
        }
    }
    Ok(())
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

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("seat_config_hostile_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    fn file_err(name: &str, bytes: &[u8]) -> (String, std::path::PathBuf) {
        let p = tmp(name, bytes);
        (Config::from_toml_file(&p).unwrap_err().to_string(), p)
    }

    #[test]
    fn hostile_toml_nan_and_inf_name_the_file_the_line_and_the_range() {
        let (e, p) = file_err("nan.toml", b"# lab\n[pelvis]\nzeta = 0.25\nmass = nan\n");
        assert!(e.contains(&format!("{}, line 4", p.display())) && e.contains("`pelvis.mass` = NaN is out of range: allowed"), "{e}");
        let (e, _) = file_err("inf.toml", b"[crash]\nsink_rate = inf\n");
        assert!(e.contains("line 2") && e.contains("`crash.sink_rate` = inf"), "{e}");
        // At its old place the line is still found.
        let (e, _) = file_err("old.toml", b"[pelvis]\nmass = 30.0\n[controller]\ncontrol_period = -nan\n");
        assert!(e.contains("line 4") && e.contains("control_period"), "{e}");
    }

    #[test]
    fn hostile_toml_deep_nesting_is_refused_by_line_without_recursing() {
        for (name, text) in [
            ("deep_array.toml", format!("[pelvis]\nmass = {}1{}\n", "[".repeat(100_000), "]".repeat(100_000))),
            ("deep_inline.toml", format!("x = {}1{}\n", "{a = ".repeat(100_000), "}".repeat(100_000))),
            ("deep_header.toml", format!("# c\n[{}]\nk = 1\n", vec!["a"; 200_000].join("."))),
            ("deep_nine.toml", format!("\n[{}]\nk = 1\n", ["a"; 9].join("."))),
        ] {
            let t = std::time::Instant::now();
            let (e, p) = file_err(name, text.as_bytes());
            assert!(t.elapsed().as_secs_f64() < 2.0, "{name}: {:?}", t.elapsed());
            assert!(e.contains(&p.display().to_string()) && e.contains("line "), "{name}: {e}");
            assert!(e.contains("tables and arrays nested deeper than allowed: at most 8 levels"), "{name}: {e}");
        }
    }

    #[test]
    fn hostile_toml_bom_crlf_utf8_and_size() {
        let c = Config::from_toml_file(&tmp("bom.toml", b"\xEF\xBB\xBF[pelvis]\r\nmass = 30.0\r\n[crash]\r\nsink_rate = 8.0\r\n")).unwrap();
        assert_eq!((c.model.pelvis.mass, c.scenario.crash.sink_rate), (30.0, 8.0));
        let (e, p) = file_err("utf8.toml", b"[pelvis]\nmass = 30.0 # caf\xE9\n");
        assert!(e.contains(&p.display().to_string()) && e.contains("line 2, column 18 (byte offset 26): invalid UTF-8"), "{e}");
        let p = tmp("huge.toml", b"");
        std::fs::File::options().write(true).open(&p).unwrap().set_len(1 << 30).unwrap();
        let t = std::time::Instant::now();
        let e = Config::from_toml_file(&p).unwrap_err().to_string();
        std::fs::remove_file(&p).unwrap();
        assert!(t.elapsed().as_millis() < 100 && e.contains("1073741824 bytes is larger than the limit of 1048576 bytes"), "{e}");
        // A syntax error names its line and column.
        let (e, _) = file_err("syntax.toml", b"[pelvis]\nmass = = 3\n");
        assert!(e.contains("line 2, column 8") && e.contains("not valid TOML"), "{e}");
    }
}
