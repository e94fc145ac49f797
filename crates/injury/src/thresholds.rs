//! Moderate / severe injury thresholds (paper, "Injury Assessment Criteria").

use serde::{Deserialize, Serialize};
use std::fmt;

/// Injury level of a measure against its [`Threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InjuryLevel {
    None,
    Moderate,
    Severe,
}

impl fmt::Display for InjuryLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InjuryLevel::None => "none",
            InjuryLevel::Moderate => "moderate",
            InjuryLevel::Severe => "severe",
        })
    }
}

/// A pair of thresholds in the measure's unit (N for forces, dimensionless for HIC).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {
    pub moderate: f64,
    pub severe: f64,
}

impl Threshold {
    pub const fn new(moderate: f64, severe: f64) -> Self {
        Threshold { moderate, severe }
    }

    /// `Severe` if value >= severe, else `Moderate` if value >= moderate, else `None`.
    /// A NaN value compares false everywhere and gives `None`; callers that can produce NaN
    /// (diverged runs) must check the value itself, which the table shows as NaN.
    pub fn classify(&self, value: f64) -> InjuryLevel {
        if value >= self.severe {
            InjuryLevel::Severe
        } else if value >= self.moderate {
            InjuryLevel::Moderate
        } else {
            InjuryLevel::None
        }
    }
}

/// The paper's thresholds per measure. Deserialising accepts any subset of the fields (the
/// others keep the paper values) and refuses unknown names; call [`Thresholds::validate`] after.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Thresholds {
    /// N. Paper: 3.8 kN (EuroNCAP femur, 5% pelvic risk) / 10 kN (FMVSS 208 femur).
    pub pelvis: Threshold,
    /// N. Paper: 4.0 kN (FMVSS 208 neck compression) / 7.4 kN (Maiman et al.).
    pub upper_torso_compression: Threshold,
    /// N. Paper: 1.6 kN (Yoganandan et al.) / 3.3 kN (EuroNCAP lower limit, EEVC).
    pub upper_torso_tension: Threshold,
    /// N. Paper: 1.0 kN / 2.5 kN total abdominal force (EuroNCAP, EEVC).
    pub viscera: Threshold,
    /// Dimensionless. Paper: 700 (5% severe head injury risk) / 1000 (16%), FMVSS 208.
    pub hic15: Threshold,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            pelvis: Threshold::new(3800.0, 10000.0),
            upper_torso_compression: Threshold::new(4000.0, 7400.0),
            upper_torso_tension: Threshold::new(1600.0, 3300.0),
            viscera: Threshold::new(1000.0, 2500.0),
            hic15: Threshold::new(700.0, 1000.0),
        }
    }
}

/// A threshold outside its allowed range; the message names the field and the range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThresholdError {
    #[error("thresholds.{field} = {value}: must be a finite number >= 0 ({unit})")]
    OutOfRange { field: String, value: f64, unit: &'static str },
    #[error(
        "thresholds.{field}: moderate = {moderate} exceeds severe = {severe}; \
         need 0 <= moderate <= severe ({unit})"
    )]
    Order { field: &'static str, moderate: f64, severe: f64, unit: &'static str },
}

impl Thresholds {
    /// (name, threshold, unit) in table order.
    pub fn fields(&self) -> [(&'static str, Threshold, &'static str); 5] {
        [
            ("pelvis", self.pelvis, "N"),
            ("upper_torso_compression", self.upper_torso_compression, "N"),
            ("upper_torso_tension", self.upper_torso_tension, "N"),
            ("viscera", self.viscera, "N"),
            ("hic15", self.hic15, "-"),
        ]
    }

    /// Refuses non-finite or negative values and moderate > severe (first offending field).
    pub fn validate(&self) -> Result<(), ThresholdError> {
        for (name, th, unit) in self.fields() {
            for (part, value) in [("moderate", th.moderate), ("severe", th.severe)] {
                if !value.is_finite() || value < 0.0 {
                    return Err(ThresholdError::OutOfRange { field: format!("{name}.{part}"), value, unit });
                }
            }
            if th.moderate > th.severe {
                return Err(ThresholdError::Order { field: name, moderate: th.moderate, severe: th.severe, unit });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_paper_values_in_newton() {
        let th = Thresholds::default();
        assert_eq!(th.pelvis, Threshold::new(3800.0, 10000.0));
        assert_eq!(th.upper_torso_compression, Threshold::new(4000.0, 7400.0));
        assert_eq!(th.upper_torso_tension, Threshold::new(1600.0, 3300.0));
        assert_eq!(th.viscera, Threshold::new(1000.0, 2500.0));
        assert_eq!(th.hic15, Threshold::new(700.0, 1000.0));
        assert_eq!(th.validate(), Ok(()));
    }

    #[test]
    fn classify_boundaries_are_inclusive() {
        let th = Threshold::new(3800.0, 10000.0);
        assert_eq!(th.classify(3799.999), InjuryLevel::None);
        assert_eq!(th.classify(3800.0), InjuryLevel::Moderate);
        assert_eq!(th.classify(9999.0), InjuryLevel::Moderate);
        assert_eq!(th.classify(10000.0), InjuryLevel::Severe);
        assert_eq!(th.classify(f64::NAN), InjuryLevel::None);
    }

    #[test]
    fn level_serialises_lowercase() {
        assert_eq!(serde_json::to_string(&InjuryLevel::Moderate).unwrap(), "\"moderate\"");
        let l: InjuryLevel = serde_json::from_str("\"severe\"").unwrap();
        assert_eq!(l, InjuryLevel::Severe);
        assert_eq!(InjuryLevel::None.to_string(), "none");
    }

    #[test]
    fn partial_override_keeps_paper_values() {
        let th: Thresholds = serde_json::from_str(r#"{"pelvis": {"moderate": 4000, "severe": 9000}}"#).unwrap();
        assert_eq!(th.pelvis, Threshold::new(4000.0, 9000.0));
        assert_eq!(th.viscera, Threshold::new(1000.0, 2500.0));
    }

    #[test]
    fn unknown_fields_are_refused() {
        let e = serde_json::from_str::<Thresholds>(r#"{"pelvic": {"moderate": 1, "severe": 2}}"#).unwrap_err().to_string();
        assert!(e.contains("unknown field `pelvic`"), "{e}");
        let e = serde_json::from_str::<Thresholds>(r#"{"viscera": {"moderate": 1, "severe": 2, "critical": 3}}"#).unwrap_err().to_string();
        assert!(e.contains("unknown field `critical`"), "{e}");
    }

    #[test]
    fn validate_names_field_and_range() {
        let mut th = Thresholds::default();
        th.upper_torso_tension.severe = -1.0;
        let e = th.validate().unwrap_err().to_string();
        assert_eq!(e, "thresholds.upper_torso_tension.severe = -1: must be a finite number >= 0 (N)");

        let mut th = Thresholds::default();
        th.hic15.moderate = f64::INFINITY;
        assert!(th.validate().unwrap_err().to_string().starts_with("thresholds.hic15.moderate = inf"));

        let mut th = Thresholds { viscera: Threshold::new(3000.0, 2500.0), ..Thresholds::default() };
        let e = th.validate().unwrap_err().to_string();
        assert_eq!(e, "thresholds.viscera: moderate = 3000 exceeds severe = 2500; need 0 <= moderate <= severe (N)");
        // Equal thresholds are allowed (a single cut-off).
        th.viscera = Threshold::new(2500.0, 2500.0);
        assert_eq!(th.validate(), Ok(()));
    }
}
