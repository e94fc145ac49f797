//! The injury table: each measure with its thresholds and level, and a fixed-width formatter.

use crate::peaks::SegmentForces;
use crate::thresholds::{InjuryLevel, Thresholds};
use serde::{Deserialize, Serialize};

/// One measure of one run. Forces are in N (`unit = "N"`), HIC is dimensionless (`unit = "-"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InjuryRow {
    /// One of `pelvis`, `upper_torso_compression`, `upper_torso_tension`, `viscera`, `hic15`.
    pub measure: String,
    pub value: f64,
    pub unit: String,
    pub moderate: f64,
    pub severe: f64,
    pub level: InjuryLevel,
}

/// The five rows of the paper's assessment, in the order of [`Thresholds::fields`].
pub fn injury_table(forces: &SegmentForces, hic15: f64, th: &Thresholds) -> Vec<InjuryRow> {
    let values = [forces.pelvis, forces.upper_torso_compression, forces.upper_torso_tension, forces.viscera, hic15];
    th.fields()
        .into_iter()
        .zip(values)
        .map(|((measure, t, unit), value)| InjuryRow {
            measure: measure.into(),
            value,
            unit: unit.into(),
            moderate: t.moderate,
            severe: t.severe,
            level: t.classify(value),
        })
        .collect()
}

/// Forces in kN with 2 decimals, other measures plain with 1 decimal.
fn fmt_value(v: f64, unit: &str) -> String {
    if unit == "N" {
        format!("{:.2} kN", v / 1000.0)
    } else {
        format!("{v:.1}")
    }
}

fn fmt_cell(r: &InjuryRow) -> String {
    let v = fmt_value(r.value, &r.unit);
    match r.level {
        InjuryLevel::None => v,
        l => format!("{v} ({l})"),
    }
}

fn fmt_thresholds(r: &InjuryRow) -> String {
    if r.unit == "N" {
        format!("{:.2} / {:.2} kN", r.moderate / 1000.0, r.severe / 1000.0)
    } else {
        format!("{} / {}", r.moderate, r.severe)
    }
}

/// One run's table (value column headed "value"); see [`format_injury_tables`].
pub fn format_injury_table(rows: &[InjuryRow]) -> String {
    format_injury_tables(&[("value", rows.to_vec())])
}

/// Several suspensions side by side: one line per measure (in the order they first appear),
/// the thresholds taken from the first column that has the measure, then one cell per column,
/// e.g. `3.21 kN` or `4.10 kN (moderate)`; `-` where a column lacks the measure.
/// Columns are left-aligned, separated by two spaces; lines end in `\n`, without trailing blanks.
pub fn format_injury_tables(columns: &[(&str, Vec<InjuryRow>)]) -> String {
    let mut measures: Vec<&InjuryRow> = Vec::new();
    for (_, rows) in columns {
        for r in rows {
            if !measures.iter().any(|m| m.measure == r.measure) {
                measures.push(r);
            }
        }
    }
    let mut grid: Vec<Vec<String>> = Vec::with_capacity(measures.len() + 1);
    let mut header = vec!["measure".to_string(), "moderate / severe".to_string()];
    header.extend(columns.iter().map(|(name, _)| name.to_string()));
    grid.push(header);
    for m in &measures {
        let mut line = vec![m.measure.to_string(), fmt_thresholds(m)];
        for (_, rows) in columns {
            line.push(rows.iter().find(|r| r.measure == m.measure).map_or_else(|| "-".to_string(), fmt_cell));
        }
        grid.push(line);
    }
    let ncol = grid[0].len();
    let widths: Vec<usize> = (0..ncol).map(|c| grid.iter().map(|l| l[c].chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for line in &grid {
        let mut s = String::new();
        for (c, cell) in line.iter().enumerate() {
            if c > 0 {
                s.push_str("  ");
            }
            // `{:<w$}` pads by chars, so a non-ASCII column name still aligns.
            s.push_str(&format!("{cell:<w$}", w = widths[c]));
        }
        out.push_str(s.trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forces() -> SegmentForces {
        SegmentForces { pelvis: 4100.0, upper_torso_compression: 3210.0, upper_torso_tension: 3300.0, viscera: 999.9 }
    }

    #[test]
    fn rows_are_named_and_classified() {
        let rows = injury_table(&forces(), 85.31, &Thresholds::default());
        let got: Vec<(&str, f64, &str, InjuryLevel)> =
            rows.iter().map(|r| (r.measure.as_str(), r.value, r.unit.as_str(), r.level)).collect();
        assert_eq!(
            got,
            vec![
                ("pelvis", 4100.0, "N", InjuryLevel::Moderate),
                ("upper_torso_compression", 3210.0, "N", InjuryLevel::None),
                ("upper_torso_tension", 3300.0, "N", InjuryLevel::Severe),
                ("viscera", 999.9, "N", InjuryLevel::None),
                ("hic15", 85.31, "-", InjuryLevel::None),
            ]
        );
        assert_eq!((rows[0].moderate, rows[0].severe), (3800.0, 10000.0));
        assert_eq!((rows[4].moderate, rows[4].severe), (700.0, 1000.0));
        let json = serde_json::to_value(&rows[0]).unwrap();
        assert_eq!(json["level"], "moderate");
        assert_eq!(json["measure"], "pelvis");
    }

    #[test]
    fn side_by_side_text() {
        let th = Thresholds::default();
        let a = injury_table(&forces(), 85.31, &th);
        let mut f = forces();
        f.pelvis = 3210.0;
        let b = injury_table(&f, 712.0, &th);
        let s = format_injury_tables(&[("hydraulic", a), ("semi-active MR", b[..4].to_vec())]);
        let want = "\
measure                  moderate / severe  hydraulic           semi-active MR
pelvis                   3.80 / 10.00 kN    4.10 kN (moderate)  3.21 kN
upper_torso_compression  4.00 / 7.40 kN     3.21 kN             3.21 kN
upper_torso_tension      1.60 / 3.30 kN     3.30 kN (severe)    3.30 kN (severe)
viscera                  1.00 / 2.50 kN     1.00 kN             1.00 kN
hic15                    700 / 1000         85.3                -
";
        assert_eq!(s, want, "\n{s}");
    }

    #[test]
    fn single_table_has_value_column() {
        let rows = injury_table(&forces(), 1000.0, &Thresholds::default());
        let s = format_injury_table(&rows);
        assert!(s.starts_with("measure "), "{s}");
        assert!(s.lines().last().unwrap().ends_with("1000.0 (severe)"), "{s}");
        assert_eq!(s.lines().count(), 6);
    }
}
