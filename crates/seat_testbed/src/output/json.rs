//! `--format json`: one pretty-printed object per study (schema in the crate README).

use serde::Serialize;

pub fn to_string<T: Serialize>(value: &T) -> String {
    // The reports hold only f64, strings, bools and options: serialising cannot fail, except that
    // serde_json writes non-finite floats as null, which the README documents.
    let mut s = serde_json::to_string_pretty(value).expect("report serialises to JSON");
    s.push('\n');
    s
}
