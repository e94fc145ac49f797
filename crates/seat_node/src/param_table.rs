//! A node's parameters declared once, as ros2_control declares its parameters: one [`Param`] per
//! parameter with its name, type, default, description, range or allowed names, and whether it
//! is read at start-up only. The defaults, the descriptors (`ros2 param describe`), the
//! refusals, the typed reads and the README's parameter tables are all made from that table.

use ros2_client::parameters::ParameterDescriptor;
use ros2_client::ParameterValue;
use seat_config::{Config, Limit, ModelConfig, UnknownChoice};

use crate::{ModelKeys, NodeError};

/// What a parameter holds and how it is checked.
pub enum Kind {
    /// A number in its limit's range (the unit and, unless the table gives one, the
    /// description are the limit's).
    Number(&'static Limit),
    /// A yield force: its limit, and at most the model's `mr_damper.max_yield_force`.
    YieldForce(&'static Limit),
    Flag,
    /// One of a fixed set of names (an enum's: see [`seat_config::Choice`]).
    Choice(fn() -> Vec<String>),
    /// Free text: a path, a GUID prefix.
    Text,
}

/// Where a default comes from: the model configuration in force and its file's name.
pub struct Defaults<'a> {
    pub cfg: &'a Config,
    pub model_config_file: &'a str,
}

/// One declared parameter.
pub struct Param {
    pub name: &'static str,
    pub kind: Kind,
    pub default: fn(&Defaults) -> ParameterValue,
    /// What it is (for a number, empty: its limit's description).
    pub description: &'static str,
    /// Read at start-up only: what to do instead of setting it later.
    pub start_up_only: Option<&'static str>,
}

/// The names of a [`seat_config::Choice`], for [`Kind::Choice`].
pub fn names_of<T: seat_config::Choice>() -> Vec<String> {
    T::names().into_iter().map(str::to_owned).collect()
}

impl Param {
    fn limit(&self) -> Option<&'static Limit> {
        match self.kind {
            Kind::Number(l) | Kind::YieldForce(l) => Some(l),
            _ => None,
        }
    }

    /// The description a reader sees (the limit's for a number the table leaves blank).
    pub fn describe(&self) -> &'static str {
        match self.limit() {
            Some(l) if self.description.is_empty() => l.description,
            _ => self.description,
        }
    }

    /// Why it cannot be set now (None: it can).
    pub fn refusal(&self) -> Option<String> {
        self.start_up_only.map(|advice| format!("`{}` is read at start-up only; {advice}", self.name))
    }

    /// `ros2 param describe`: the limits table's range, or the allowed names.
    pub fn descriptor(&self) -> ParameterDescriptor {
        let mut d = crate::descriptor(self.name, self.describe(), self.limit(), self.start_up_only.is_some());
        if let Kind::Choice(names) = &self.kind {
            let allowed = format!("one of {}", names().join(", "));
            d.additional_constraints =
                if d.additional_constraints.is_empty() { allowed } else { format!("{allowed}; {}", d.additional_constraints) };
        }
        d
    }
}

/// Every parameter of `table` with its default, then the model parameters of `model_keys`.
pub fn defaults(table: &[&Param], d: &Defaults, model_keys: ModelKeys) -> Vec<(String, ParameterValue)> {
    let mut p: Vec<(String, ParameterValue)> = table.iter().map(|x| (x.name.to_string(), (x.default)(d))).collect();
    p.extend(crate::model_parameters(&d.cfg.model, model_keys));
    p
}

/// Every declared parameter's descriptor, in declaration order.
pub fn descriptors(table: &[&Param], cfg: &Config, model_keys: ModelKeys) -> Vec<ParameterDescriptor> {
    let d = Defaults { cfg, model_config_file: "" };
    defaults(table, &d, model_keys)
        .iter()
        .map(|(name, _)| match table.iter().find(|p| p.name == name) {
            Some(p) => p.descriptor(),
            None => crate::model_descriptor(name).unwrap_or_else(|| panic!("model parameter `{name}` has no limit")),
        })
        .collect()
}

/// The refusal of a table parameter, if it is read at start-up only.
pub fn refusal(table: &[&Param], name: &str) -> Option<String> {
    table.iter().find(|p| p.name == name).and_then(|p| p.refusal())
}

/// Typed reads of a parameter set; every error names the parameter and its allowed values.
pub struct Values<'a>(pub &'a [(String, ParameterValue)]);

impl Values<'_> {
    /// A [`Kind::Number`], checked against its limit.
    pub fn number(&self, p: &Param) -> Result<f64, NodeError> {
        let Kind::Number(limit) = p.kind else { panic!("`{}` is not a number parameter", p.name) };
        crate::param_f64(self.0, p.name, limit)
    }

    /// A [`Kind::YieldForce`], checked against its limit and `model`'s F_max.
    pub fn yield_force(&self, p: &Param, model: &ModelConfig) -> Result<f64, NodeError> {
        let Kind::YieldForce(_) = p.kind else { panic!("`{}` is not a yield-force parameter", p.name) };
        crate::param_yield_force(self.0, p.name, model)
    }

    pub fn flag(&self, p: &Param) -> Result<bool, NodeError> {
        crate::param_bool(self.0, p.name)
    }

    pub fn text(&self, p: &Param) -> Result<String, NodeError> {
        crate::param_string(self.0, p.name)
    }

    /// A [`Kind::Text`] holding a participant's GUID prefix (24 hex digits), or empty (None).
    pub fn guid_prefix(&self, p: &Param) -> Result<Option<[u8; 12]>, NodeError> {
        match self.text(p)?.as_str() {
            "" => Ok(None),
            g => seat_loop::writer_binding::parse_guid_prefix(g).map(Some).map_err(|why| NodeError::Param { name: p.name.into(), why }),
        }
    }

    /// A [`Kind::Choice`] as its enum.
    pub fn choice<T: std::str::FromStr<Err = UnknownChoice>>(&self, p: &Param) -> Result<T, NodeError> {
        self.text(p)?.parse().map_err(|e: UnknownChoice| NodeError::Param { name: p.name.into(), why: e.to_string() })
    }
}

/// The README's tables of a node's parameters (what `--print-parameters` prints): the node's own,
/// then its `model.*` ones.
pub fn markdown(node: &str, table: &[&Param], cfg: &Config, model_keys: ModelKeys) -> String {
    let d = Defaults { cfg, model_config_file: "" };
    let mut out = format!("**{node} parameters** (defaults: the paper's, or `model_config_file`'s)\n\n");
    out += "| parameter | type | default | allowed | description |\n|---|---|---|---|---|\n";
    for p in table {
        let allowed = match &p.kind {
            Kind::Number(l) => l.allowed(),
            Kind::YieldForce(l) => format!("{}, at most `model.mr_damper.max_yield_force`", l.allowed()),
            Kind::Flag => "true, false".into(),
            Kind::Choice(names) => names().iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "),
            Kind::Text => String::new(),
        };
        let when = if p.start_up_only.is_some() { " (start-up only)" } else { "" };
        let unit = p.limit().map(|l| l.unit).filter(|u| !u.is_empty()).map_or(String::new(), |u| format!(" {u}"));
        let default = format!("{}{unit}", shown((p.default)(&d)));
        out += &row(&[&format!("`{}`", p.name), type_of(&p.kind), &default, &allowed, &format!("{}{when}", p.describe())]);
    }
    out += &format!("\n**{node} model parameters** (the physical model's, `model.<section>.<key>`)\n\n");
    out += "| parameter | default | allowed | description |\n|---|---|---|---|\n";
    for (name, value) in crate::model_parameters(&cfg.model, model_keys) {
        let desc = crate::model_descriptor(&name).map(|x| (x.additional_constraints, x.description)).unwrap_or_default();
        out += &row(&[&format!("`{name}`"), &shown(value), &desc.0, &desc.1]);
    }
    out
}

fn type_of(k: &Kind) -> &'static str {
    match k {
        Kind::Number(_) | Kind::YieldForce(_) => "double",
        Kind::Flag => "bool",
        Kind::Choice(_) | Kind::Text => "string",
    }
}

fn shown(v: ParameterValue) -> String {
    match v {
        ParameterValue::Double(x) => format!("{x}"),
        ParameterValue::Boolean(b) => b.to_string(),
        ParameterValue::Integer(i) => i.to_string(),
        ParameterValue::String(s) if s.is_empty() => "\"\"".into(),
        ParameterValue::String(s) => format!("`{s}`"),
        ParameterValue::DoubleArray(a) => format!("{a:?}"),
        other => format!("{other:?}"),
    }
}

fn row(cells: &[&str]) -> String {
    // A `|` inside a cell would split it.
    let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
    format!("| {} |\n", cells.join(" | "))
}

/// The part of `text` between `<!-- BEGIN GENERATED: {what}` and `<!-- END GENERATED: {what}`
/// (the marker lines excluded), for the test that the README says what the node declares.
pub fn generated_section<'t>(text: &'t str, what: &str) -> Option<&'t str> {
    let begin = text.find(&format!("<!-- BEGIN GENERATED: {what}"))?;
    let start = begin + text[begin..].find('\n')? + 1;
    let end = start + text[start..].find(&format!("<!-- END GENERATED: {what}"))?;
    Some(&text[start..end])
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLAG: Param = Param {
        name: "autostart",
        kind: Kind::Flag,
        default: |_| ParameterValue::Boolean(true),
        description: "start the first run at start-up",
        start_up_only: Some("set `start_run` to start a run"),
    };
    const MODE: Param = Param {
        name: "mode",
        kind: Kind::Choice(|| vec!["lockstep".into(), "realtime".into()]),
        default: |_| ParameterValue::String("lockstep".into()),
        description: "how the loop is paced",
        start_up_only: None,
    };

    #[test]
    fn a_table_makes_defaults_refusals_descriptors_and_markdown() {
        let cfg = Config::default();
        let table = [&FLAG, &MODE];
        let p = defaults(&table, &Defaults { cfg: &cfg, model_config_file: "" }, ModelKeys::Only(&["spring.k1"]));
        assert_eq!(p.len(), 3);
        assert_eq!(refusal(&table, "autostart").unwrap(), "`autostart` is read at start-up only; set `start_run` to start a run");
        assert_eq!(refusal(&table, "mode"), None);
        let d = descriptors(&table, &cfg, ModelKeys::Only(&["spring.k1"]));
        assert_eq!(d[1].additional_constraints, "one of lockstep, realtime");
        assert!(d[0].read_only && d[2].description.contains("K1"));
        let md = markdown("n", &table, &cfg, ModelKeys::Only(&["spring.k1"]));
        assert!(md.contains("| `mode` | string | `lockstep` | `lockstep`, `realtime` | how the loop is paced |"), "{md}");
        assert!(md.contains("| `model.spring.k1` | 22600 |"), "{md}");
        let e = Values(&[("mode".into(), ParameterValue::String("fast".into()))]).choice::<seat_loop::Mode>(&MODE).unwrap_err();
        assert_eq!(e.to_string(), "parameter `mode`: `fast`: allowed lockstep, realtime");
        let text = "a\n<!-- BEGIN GENERATED: x (cmd) -->\nbody\n<!-- END GENERATED: x -->\n";
        assert_eq!(generated_section(text, "x"), Some("body\n"));
    }
}
