//! Range checks: a bad value is refused with the key's dotted name and the allowed range, never
//! clamped.

use crate::model::ModelConfig;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("config: {0}")]
    Parse(String),
    #[error("config: {0}")]
    Io(String),
    #[error("config: `{key}` = {value} is out of range: allowed {allowed}")]
    OutOfRange { key: String, value: f64, allowed: &'static str },
    #[error("config file {file}: {inner}")]
    InFile { file: String, inner: Box<ConfigError> },
}

impl ConfigError {
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        ConfigError::InFile { file: path.display().to_string(), inner: Box::new(self) }
    }
}

fn check(key: &str, value: f64, ok: bool, allowed: &'static str) -> Result<(), ConfigError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ConfigError::OutOfRange { key: key.to_string(), value, allowed })
    }
}
fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    check(key, v, v > 0.0, "> 0 and finite")
}
fn non_negative(key: &str, v: f64) -> Result<(), ConfigError> {
    check(key, v, v >= 0.0, ">= 0 and finite")
}

impl ModelConfig {
    /// Checks every value's range. Called by the loaders; call it after editing a config in code.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("seat.mass", self.seat.mass)?;
        non_negative("spring.k1", self.spring.k1)?;
        non_negative("hydraulic.c1", self.hydraulic.c1)?;
        let mr = &self.mr_damper;
        non_negative("mr_damper.c1", mr.c1)?;
        check("mr_damper.lambda1", mr.lambda1, true, "finite")?;
        positive("mr_damper.lambda2", mr.lambda2)?;
        positive("mr_damper.max_yield_force", mr.max_yield_force)?;
        check(
            "mr_damper.passive_yield_force",
            mr.passive_yield_force,
            (0.0..=mr.max_yield_force).contains(&mr.passive_yield_force),
            "[0, mr_damper.max_yield_force]",
        )?;
        positive("mr_damper.tau", mr.tau)?;
        positive("cushion.k2c", self.cushion.k2c)?;
        non_negative("cushion.c2c", self.cushion.c2c)?;
        positive("pelvis.mass", self.pelvis.mass)?;
        non_negative("pelvis.k2_coefficient", self.pelvis.k2_coefficient)?;
        non_negative("pelvis.zeta", self.pelvis.zeta)?;
        let ut = &self.upper_torso;
        positive("upper_torso.mass", ut.mass)?;
        positive("upper_torso.k3_soft", ut.k3_soft)?;
        for (i, c) in ut.k3_stiff.iter().enumerate() {
            check(&format!("upper_torso.k3_stiff[{i}]"), *c, true, "finite")?;
        }
        positive("upper_torso.k3_threshold", ut.k3_threshold)?;
        non_negative("upper_torso.zeta", ut.zeta)?;
        positive("viscera.mass", self.viscera.mass)?;
        non_negative("viscera.k4", self.viscera.k4)?;
        non_negative("viscera.zeta", self.viscera.zeta)?;
        positive("head.mass", self.head.mass)?;
        non_negative("head.k5", self.head.k5)?;
        non_negative("head.zeta", self.head.zeta)?;
        positive("end_stop.free_travel", self.end_stop.free_travel)?;
        non_negative("end_stop.k_linear", self.end_stop.k_linear)?;
        non_negative("end_stop.k_cubic", self.end_stop.k_cubic)?;
        non_negative("controller.delta_gain", self.controller.delta_gain)?;
        positive("controller.control_period", self.controller.control_period)?;
        check("crash.sink_rate", self.crash.sink_rate, self.crash.sink_rate.abs() <= 100.0, "[-100, 100] m/s")?;
        positive("crash.duration", self.crash.duration)?;
        positive("crash.run_duration", self.crash.run_duration)?;
        non_negative("vibration.amplitude", self.vibration.amplitude)?;
        non_negative("vibration.settle_time", self.vibration.settle_time)?;
        check("vibration.measure_cycles", self.vibration.measure_cycles as f64, self.vibration.measure_cycles >= 1, ">= 1")?;
        positive("vibration.time_step", self.vibration.time_step)?;
        let dt = self.numerics.time_step;
        check("numerics.time_step", dt, dt > 0.0 && dt <= 1e-3, "(0, 1e-3] s")?;
        let ratio = self.controller.control_period / dt;
        check(
            "controller.control_period",
            self.controller.control_period,
            (ratio - ratio.round()).abs() < 1e-9 && ratio.round() >= 1.0,
            "a whole multiple of numerics.time_step",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_1_and_valid() {
        let c = ModelConfig::default();
        c.validate().unwrap();
        assert_eq!(c.seat.mass, 13.5);
        assert_eq!(c.pelvis.mass, 29.0);
        assert_eq!(c.upper_torso.mass, 21.8);
        assert_eq!(c.viscera.mass, 6.8);
        assert_eq!(c.head.mass, 5.5);
        assert!((c.total_mass() - 76.6).abs() < 1e-12);
        assert_eq!(c.spring.k1, 22600.0);
        assert_eq!(c.cushion.k2c, 37700.0);
        assert_eq!(c.viscera.k4, 2840.0);
        assert_eq!(c.head.k5, 202300.0);
        assert_eq!(c.mr_damper.c1, 750.0);
        assert_eq!(c.cushion.c2c, 159.0);
        assert_eq!([c.pelvis.zeta, c.upper_torso.zeta, c.viscera.zeta, c.head.zeta], [0.25, 0.11, 0.5, 0.1]);
    }

    #[test]
    fn a_file_overrides_a_subset() {
        let c = ModelConfig::from_toml_str("[pelvis]\nmass = 30.0\n[crash]\nsink_rate = 8.0\n").unwrap();
        assert_eq!(c.pelvis.mass, 30.0);
        assert_eq!(c.pelvis.zeta, 0.25);
        assert_eq!(c.crash.sink_rate, 8.0);
        assert_eq!(c.head, ModelConfig::default().head);
    }

    #[test]
    fn unknown_key_is_refused_by_name() {
        let e = ModelConfig::from_toml_str("[pelvis]\nmas = 30.0\n").unwrap_err().to_string();
        assert!(e.contains("mas"), "{e}");
        let e = ModelConfig::from_toml_str("[pelvic]\nmass = 30.0\n").unwrap_err().to_string();
        assert!(e.contains("pelvic"), "{e}");
    }

    #[test]
    fn bad_values_name_key_and_range() {
        let e = ModelConfig::from_toml_str("[head]\nmass = -1.0\n").unwrap_err().to_string();
        assert!(e.contains("head.mass") && e.contains("> 0"), "{e}");
        let e = ModelConfig::from_toml_str("[mr_damper]\ntau = 0.0\n").unwrap_err().to_string();
        assert!(e.contains("mr_damper.tau"), "{e}");
        let e = ModelConfig::from_toml_str("[spring]\nk1 = nan\n").unwrap_err().to_string();
        assert!(e.contains("spring.k1") && e.contains("NaN"), "{e}");
        let e = ModelConfig::from_toml_str("[controller]\ncontrol_period = 7.5e-5\n").unwrap_err().to_string();
        assert!(e.contains("whole multiple"), "{e}");
        let e = ModelConfig::from_toml_str("[mr_damper]\npassive_yield_force = 2000.0\n").unwrap_err().to_string();
        assert!(e.contains("passive_yield_force"), "{e}");
    }

    #[test]
    fn round_trips_through_toml() {
        let c = ModelConfig::default();
        let back = ModelConfig::from_toml_str(&c.to_toml_string()).unwrap();
        assert_eq!(c, back);
    }
}
