//! Occupants from the 5th-percentile female to the 95th-percentile male, scaled from the
//! paper's occupant (a 50th-percentile male: Table 1's four segments, 63.1 kg above the seat).
//!
//! Scaling (Mertz 1984, "A procedure for normalizing impact response data", SAE 840884, the
//! rule the Hybrid III family was sized by): equal density and equal tissue modulus, so with the
//! mass ratio λm the length ratio is λL = λm^(1/3); a mass scales by λm, a force by λL², a
//! deflection by λL, so a linear stiffness by λL and a natural frequency √(k/m) by 1/λL; the
//! damping ratios ζ are kept (the model derives each damper from ζ, m and k). The pelvis
//! spring K2 = k·q² (N/m, k in N/m³) and the spine's stiff branch K3 = a + b·q + c·q² scale as
//! stiffnesses of a deflection scaled by λL: k·λL⁻¹, a·λL, b, c·λL⁻¹, threshold·λL. The seat,
//! its cushion, spring, dampers and end-stop are the seat's, not the occupant's: unchanged.
//!
//! Whole-dummy masses (49 CFR 572 subparts E and O, Humanetics' 95th male): Hybrid III 5th
//! female 49.1 kg, 50th male 78.2 kg, 95th male 101.3 kg (sources differ by up to 2%).

use crate::ModelConfig;

/// Whole-body mass of the Hybrid III 50th-percentile male, kg: the paper's occupant.
pub const HYBRID_III_50M_MASS: f64 = 78.2;

/// The whole-body masses an occupant may be given, kg: the span the scaling is meant for (a
/// small child to well past the 95th male).
pub const MASS_RANGE: std::ops::RangeInclusive<f64> = 20.0..=200.0;

/// An occupant size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Occupant {
    /// Hybrid III 5th-percentile female, 49.1 kg.
    Hybrid3Female5th,
    /// Hybrid III 50th-percentile male, 78.2 kg: the paper's occupant, unscaled.
    Hybrid3Male50th,
    /// Hybrid III 95th-percentile male, 101.3 kg.
    Hybrid3Male95th,
    /// Any whole-body mass, kg, scaled from the 50th male the same way (a mass sweep).
    Mass(f64),
}

impl std::str::FromStr for Occupant {
    type Err = crate::UnknownChoice;

    /// A preset's name, or a mass in kg ("85" or "85kg") within [`MASS_RANGE`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if let Some(p) = Self::PRESETS.into_iter().find(|p| p.name() == s) {
            return Ok(p);
        }
        let mass = s.strip_suffix("kg").unwrap_or(s).parse::<f64>().ok().filter(|m| m.is_finite() && MASS_RANGE.contains(m));
        mass.map(Occupant::Mass).ok_or_else(|| crate::UnknownChoice::new(s, Self::allowed()))
    }
}

impl Occupant {
    /// The allowed values in words: the presets, then the mass range.
    pub fn allowed() -> Vec<String> {
        let mut names: Vec<String> = Self::PRESETS.iter().map(|p| p.name()).collect();
        names.push(format!("a whole-body mass in kg, {} to {}", MASS_RANGE.start(), MASS_RANGE.end()));
        names
    }
}

/// The ratios an occupant is scaled by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OccupantScale {
    /// λm: mass ratio to the 50th male.
    pub mass: f64,
    /// λL = λm^(1/3): length ratio.
    pub length: f64,
}

impl Occupant {
    pub const PRESETS: [Occupant; 3] = [Occupant::Hybrid3Female5th, Occupant::Hybrid3Male50th, Occupant::Hybrid3Male95th];

    pub fn name(self) -> String {
        match self {
            Occupant::Hybrid3Female5th => "hybrid3-5f".into(),
            Occupant::Hybrid3Male50th => "hybrid3-50m".into(),
            Occupant::Hybrid3Male95th => "hybrid3-95m".into(),
            Occupant::Mass(m) => format!("{m}kg"),
        }
    }

    /// A preset's name, or a mass in kg ("85" or "85kg").
    pub fn from_name(s: &str) -> Option<Self> {
        s.parse().ok()
    }

    /// Whole-body mass, kg.
    pub fn body_mass(self) -> f64 {
        match self {
            Occupant::Hybrid3Female5th => 49.1,
            Occupant::Hybrid3Male50th => HYBRID_III_50M_MASS,
            Occupant::Hybrid3Male95th => 101.3,
            Occupant::Mass(m) => m,
        }
    }

    pub fn scale(self) -> OccupantScale {
        let mass = self.body_mass() / HYBRID_III_50M_MASS;
        OccupantScale { mass, length: mass.cbrt() }
    }

    /// `base` (taken to be a 50th male, the paper's) with this occupant's segments.
    pub fn apply(self, base: &ModelConfig) -> ModelConfig {
        if self == Occupant::Hybrid3Male50th {
            return base.clone();
        }
        let OccupantScale { mass: lm, length: ll } = self.scale();
        let mut c = base.clone();
        c.pelvis.mass *= lm;
        c.pelvis.k2_coefficient /= ll;
        c.upper_torso.mass *= lm;
        c.upper_torso.k3_soft *= ll;
        let [a, b, cc] = c.upper_torso.k3_stiff;
        c.upper_torso.k3_stiff = [a * ll, b, cc / ll];
        c.upper_torso.k3_threshold *= ll;
        c.viscera.mass *= lm;
        c.viscera.k4 *= ll;
        c.head.mass *= lm;
        c.head.k5 *= ll;
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_50th_male_is_the_paper_and_the_others_scale() {
        let base = ModelConfig::default();
        assert_eq!(Occupant::Hybrid3Male50th.apply(&base), base);
        let occupant = |c: &ModelConfig| c.pelvis.mass + c.upper_torso.mass + c.viscera.mass + c.head.mass;
        for (o, mass) in [(Occupant::Hybrid3Female5th, 49.1), (Occupant::Hybrid3Male95th, 101.3), (Occupant::Mass(90.0), 90.0)] {
            let c = o.apply(&base);
            let lm = mass / 78.2;
            assert!((occupant(&c) / occupant(&base) - lm).abs() < 1e-12, "{o:?}");
            assert_eq!(
                (c.seat.clone(), c.cushion.clone(), c.spring.clone(), c.end_stop.clone()),
                (base.seat.clone(), base.cushion.clone(), base.spring.clone(), base.end_stop.clone())
            );
            // A linear stiffness by λL = λm^(1/3): the head's frequency √(k/m) by λL^-1.
            let ll = lm.cbrt();
            assert!((c.head.k5 / base.head.k5 - ll).abs() < 1e-12);
            let f = |c: &ModelConfig| (c.head.k5 / c.head.mass).sqrt();
            assert!((f(&c) / f(&base) - 1.0 / ll).abs() < 1e-12);
            // The spine's stiff branch at the scaled deflection: the scaled stiffness.
            let k3 = |c: &ModelConfig, q: f64| {
                let [a, b, cc] = c.upper_torso.k3_stiff;
                a + b * q + cc * q * q
            };
            assert!((k3(&c, 0.05 * ll) / k3(&base, 0.05) - ll).abs() < 1e-12);
            assert_eq!(c.pelvis.zeta, base.pelvis.zeta);
        }
        assert_eq!(Occupant::from_name("hybrid3-95m"), Some(Occupant::Hybrid3Male95th));
        assert_eq!(Occupant::from_name("85kg"), Some(Occupant::Mass(85.0)));
        assert_eq!(Occupant::from_name("5kg"), None);
    }
}
