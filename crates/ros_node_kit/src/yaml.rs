//! Scalars and lists of parameter YAML typed the way rcl_yaml_param_parser types them (by
//! quoting style and tag), for `-p` values and params files alike.

use ros2_client::ParameterValue;
use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

// ----- a tiny YAML tree that keeps what rcl types by (quoting style, tag) -----

#[derive(Debug, Clone)]
pub(crate) enum Node {
    Scalar { text: String, quoted: bool, str_tag: bool, line: usize },
    Seq { items: Vec<Node>, line: usize },
    Map { entries: Vec<(Node, Node)>, pending_key: Option<Box<Node>>, line: usize },
}

impl Node {
    pub(crate) fn line(&self) -> usize {
        match self {
            Node::Scalar { line, .. } | Node::Seq { line, .. } | Node::Map { line, .. } => *line,
        }
    }
}

#[derive(Default)]
struct TreeBuilder {
    stack: Vec<Node>,
    docs: Vec<Node>,
}

impl TreeBuilder {
    fn push_value(&mut self, n: Node) {
        match self.stack.last_mut() {
            Some(Node::Seq { items, .. }) => items.push(n),
            // Keys and values arrive alternately.
            Some(Node::Map { entries, pending_key, .. }) => match pending_key.take() {
                Some(k) => entries.push((*k, n)),
                None => *pending_key = Some(Box::new(n)),
            },
            _ => self.docs.push(n),
        }
    }
}

/// The deepest nesting of maps and sequences a parameter YAML may have: 64 (a params file's is
/// node namespaces + `ros__parameters` + nested parameter names, a handful). Deeper is refused
/// naming the line, so the tree, its walk and its drop stay shallow.
pub const MAX_YAML_DEPTH: usize = 64;

/// The anchor's name of the alias starting at `mark` (`*name`), for the error message.
fn alias_name(text: &str, mark: &Marker) -> String {
    let line = text.lines().nth(mark.line().saturating_sub(1)).unwrap_or("");
    let name: String = line.chars().skip(mark.col()).take_while(|c| !c.is_whitespace() && !",[]{}".contains(*c)).take(64).collect();
    if name.starts_with('*') {
        name
    } else {
        "*".into()
    }
}

/// Parses `text` into its documents; Err is (line, why). Events are pulled one at a time, so a
/// refused file stops the parse where it is refused: an alias (rcl refuses them: "Will not
/// support aliasing"; so no alias bomb can expand), or nesting deeper than [`MAX_YAML_DEPTH`].
pub(crate) fn parse_tree(text: &str) -> Result<Vec<Node>, (usize, String)> {
    let mut b = TreeBuilder::default();
    let mut parser = Parser::new_from_str(text);
    loop {
        let (ev, mark) = parser.next_token().map_err(|e| (e.marker().line(), format!("not valid YAML: {}", e.info())))?;
        let line = mark.line();
        match ev {
            Event::StreamEnd => break,
            Event::Scalar(text, style, _, tag) => {
                let quoted = matches!(style, TScalarStyle::SingleQuoted | TScalarStyle::DoubleQuoted);
                let str_tag = tag.is_some_and(|t| t.suffix == "str" && (t.handle == "!!" || t.handle == "tag:yaml.org,2002:"));
                b.push_value(Node::Scalar { text, quoted, str_tag, line });
            }
            Event::SequenceStart(..) | Event::MappingStart(..) if b.stack.len() >= MAX_YAML_DEPTH => {
                return Err((line, format!("maps and sequences nested deeper than allowed: at most {MAX_YAML_DEPTH} levels")));
            }
            Event::SequenceStart(..) => b.stack.push(Node::Seq { items: Vec::new(), line }),
            Event::MappingStart(..) => b.stack.push(Node::Map { entries: Vec::new(), pending_key: None, line }),
            Event::SequenceEnd | Event::MappingEnd => {
                if let Some(n) = b.stack.pop() {
                    b.push_value(n);
                }
            }
            Event::Alias(_) => {
                let name = alias_name(text, &mark);
                return Err((line, format!("alias {name}: YAML aliases are not allowed in parameter files (as in rcl)")));
            }
            _ => {}
        }
    }
    Ok(b.docs)
}

// ----- scalar typing, as rcl_yaml_param_parser's get_value() -----

/// C `strtoll(s, &end, 0)` over the whole string: sign, then `0x` hex, `0` octal or decimal.
fn c_strtoll(s: &str) -> Option<i64> {
    let (neg, body) = match s.as_bytes().first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    let (radix, digits) = if let Some(h) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        (16, h)
    } else if body.len() > 1 && body.starts_with('0') {
        (8, &body[1..])
    } else {
        (10, body)
    };
    if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
        return None;
    }
    // Out of range sets ERANGE in C, and rcl then tries double: same here via None.
    let mag = i128::from_str_radix(digits, radix).ok()?;
    i64::try_from(if neg { -mag } else { mag }).ok()
}

/// C `strtod` over the whole string (decimal forms, inf/nan), plus YAML's `.inf`/`.nan`.
fn c_strtod(s: &str) -> Option<f64> {
    match s {
        ".nan" | ".NaN" | ".NAN" => return Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => return Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    let v: f64 = s.parse().ok()?;
    // strtod flags overflow (1e999) with ERANGE, which rcl treats as "not a double".
    let lower = s.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if v.is_infinite() && !(lower == "inf" || lower == "infinity") {
        return None;
    }
    Some(v)
}

fn type_scalar(text: &str, quoted: bool, str_tag: bool) -> ParameterValue {
    if str_tag || quoted {
        return ParameterValue::String(text.to_owned());
    }
    const TRUE: [&str; 11] = ["Y", "y", "yes", "Yes", "YES", "true", "True", "TRUE", "on", "On", "ON"];
    const FALSE: [&str; 11] = ["N", "n", "no", "No", "NO", "false", "False", "FALSE", "off", "Off", "OFF"];
    if TRUE.contains(&text) {
        return ParameterValue::Boolean(true);
    }
    if FALSE.contains(&text) {
        return ParameterValue::Boolean(false);
    }
    if let Some(i) = c_strtoll(text) {
        return ParameterValue::Integer(i);
    }
    if let Some(d) = c_strtod(text) {
        return ParameterValue::Double(d);
    }
    ParameterValue::String(text.to_owned())
}

pub(crate) fn kind_name(v: &ParameterValue) -> &'static str {
    match v {
        ParameterValue::NotSet => "not set",
        ParameterValue::Boolean(_) => "bool",
        ParameterValue::Integer(_) => "integer",
        ParameterValue::Double(_) => "double",
        ParameterValue::String(_) => "string",
        ParameterValue::ByteArray(_) => "byte array",
        ParameterValue::BooleanArray(_) => "bool array",
        ParameterValue::IntegerArray(_) => "integer array",
        ParameterValue::DoubleArray(_) => "double array",
        ParameterValue::StringArray(_) => "string array",
    }
}

/// A value node (scalar or flat sequence) → typed value; Err is the reason.
pub(crate) fn value_of(n: &Node) -> Result<ParameterValue, String> {
    match n {
        Node::Scalar { text, quoted, str_tag, .. } => {
            if text.is_empty() && !quoted {
                return Err("no value (write '' for an empty string)".into());
            }
            Ok(type_scalar(text, *quoted, *str_tag))
        }
        Node::Seq { items, .. } => {
            let mut vals = Vec::with_capacity(items.len());
            for it in items {
                match it {
                    Node::Scalar { .. } => vals.push(value_of(it)?),
                    _ => return Err("sequence elements must be scalars (no nested lists or maps)".into()),
                }
            }
            let first = vals.first().ok_or("empty sequence: rcl cannot type `[]`")?;
            let k = kind_name(first);
            if let Some(other) = vals.iter().find(|v| kind_name(v) != k) {
                return Err(format!(
                    "sequence should be of same type: {k} then {} (quote strings, write 1.0 for doubles)",
                    kind_name(other)
                ));
            }
            Ok(match first {
                ParameterValue::Boolean(_) => {
                    ParameterValue::BooleanArray(vals.into_iter().map(|v| matches!(v, ParameterValue::Boolean(true))).collect())
                }
                ParameterValue::Integer(_) => {
                    ParameterValue::IntegerArray(vals.into_iter().map(|v| if let ParameterValue::Integer(i) = v { i } else { 0 }).collect())
                }
                ParameterValue::Double(_) => {
                    ParameterValue::DoubleArray(vals.into_iter().map(|v| if let ParameterValue::Double(d) = v { d } else { 0.0 }).collect())
                }
                _ => ParameterValue::StringArray(
                    vals.into_iter().map(|v| if let ParameterValue::String(s) = v { s } else { String::new() }).collect(),
                ),
            })
        }
        Node::Map { .. } => Err("a map is not a parameter value".into()),
    }
}

/// Types a `-p NAME:=VALUE` value: a YAML scalar or flow sequence, like `rcl_parse_yaml_value`.
pub fn parse_yaml_value(text: &str) -> Result<ParameterValue, String> {
    if text.is_empty() {
        return Err("no value (write '' for an empty string)".into());
    }
    let docs = parse_tree(text).map_err(|(_, why)| why)?;
    match docs.as_slice() {
        [one] => value_of(one),
        _ => Err("expected one YAML scalar or [list]".into()),
    }
}
