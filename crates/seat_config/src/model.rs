//! The configuration tree. Section and key names are the paper's quantities; every default is
//! the paper's value, with the equation or table it comes from.

use serde::{Deserialize, Serialize};

/// The physical model: the paper's Table 1 and the values its text gives, nothing else (the
/// scenario and the numerics are [`crate::Scenario`] and [`crate::Numerics`]). These are the
/// only quantities exposed as `model.*` ROS parameters. Every section has `#[serde(default)]`, so
/// a file need only name what it changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ModelConfig {
    pub seat: Seat,
    pub spring: CoilSpring,
    pub hydraulic: HydraulicDamper,
    pub mr_damper: MrDamper,
    pub cushion: Cushion,
    pub pelvis: Pelvis,
    pub upper_torso: UpperTorso,
    pub viscera: Viscera,
    pub head: Head,
    pub end_stop: EndStop,
    pub controller: Controller,
}

/// Seat mass M1 (Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Seat {
    /// M1, kg.
    pub mass: f64,
}
impl Default for Seat {
    fn default() -> Self {
        Self { mass: 13.5 }
    }
}

/// The suspension's coil spring K1 (Table 1), shared by all three suspensions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoilSpring {
    /// K1, N/m.
    pub k1: f64,
}
impl Default for CoilSpring {
    fn default() -> Self {
        Self { k1: 22.6e3 }
    }
}

/// The passive hydraulic damper the paper compares against (text: 22.6 kN/m, 1100 N·s/m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HydraulicDamper {
    /// C1 of the hydraulic damper, N·s/m.
    pub c1: f64,
}
impl Default for HydraulicDamper {
    fn default() -> Self {
        Self { c1: 1100.0 }
    }
}

/// The MR damper: viscous part C1 (Table 1) and the hysteresis model of Eq. 12.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MrDamper {
    /// C1, viscous component of the MR damper, N·s/m.
    pub c1: f64,
    /// λ1 of Eq. 12, 1/s.
    pub lambda1: f64,
    /// λ2 of Eq. 12, s/m.
    pub lambda2: f64,
    /// F0 of the passive MR seat (constant field), N.
    pub passive_yield_force: f64,
    /// F_max: saturation of the yield force F0, N.
    pub max_yield_force: f64,
    /// τ of the first-order lag (Eq. 32), s.
    pub tau: f64,
    /// Where Eq. 12's displacement term λ1·(z1 - z0) is measured from (a reading: MODEL-NOTES).
    pub displacement_origin: DisplacementOrigin,
}
impl Default for MrDamper {
    fn default() -> Self {
        Self {
            c1: 750.0,
            lambda1: 7.5,
            lambda2: 65.0,
            passive_yield_force: 1.5e3,
            max_yield_force: 1.5e3,
            tau: 0.010,
            displacement_origin: DisplacementOrigin::Rest,
        }
    }
}

/// The origin of Eq. 12's displacement term. It matters only with gravity `static` (without
/// weight the rest stroke is 0 and both are the same); see MODEL-NOTES.md.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DisplacementOrigin {
    /// From the rest stroke under the occupant's weight: a damper at rest carries no yield force.
    Rest,
    /// From the spring's free length: at rest the yield force holds part of the occupant's
    /// weight (the static equilibrium includes it), and the MR seats stiffen.
    FreeLength,
}

/// The model's readings of garbled or ambiguous text: keys whose values are names, not numbers
/// (so they have no entry in [`crate::limits::MODEL`]), with what each name means.
pub const READINGS: [(&str, &str); 2] = [
    (
        "upper_torso.k3_reading",
        "how Eq. 10's stiff branch is read: stretch_secant (as written), compression_secant, stretch_tangent",
    ),
    (
        "mr_damper.displacement_origin",
        "where Eq. 12's displacement term is measured from (gravity static only): rest (the rest stroke), free_length (the spring's free length)",
    ),
];

/// Soft seat cushion K2c, C2c (Table 1), in series with the pelvis (Eq. 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cushion {
    /// K2c, N/m.
    pub k2c: f64,
    /// C2c, N·s/m.
    pub c2c: f64,
}
impl Default for Cushion {
    fn default() -> Self {
        Self { k2c: 37.7e3, c2c: 159.0 }
    }
}

/// Pelvis M2 with the unilateral nonlinear spring of Eq. 9: K2 = k2_coefficient·(z2-z1)² when
/// z2 - z1 >= 0, else 0 (the pelvis can lift off the cushion).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Pelvis {
    /// M2, kg.
    pub mass: f64,
    /// Coefficient of Eq. 9, N/m³.
    pub k2_coefficient: f64,
    /// ζ2.
    pub zeta: f64,
}
impl Default for Pelvis {
    fn default() -> Self {
        Self { mass: 29.0, k2_coefficient: 1.6215e8, zeta: 0.25 }
    }
}

/// How Eq. 10 (garbled in the source) is read; see MODEL-NOTES.md.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum K3Reading {
    /// As written: stiff branch when q = z2 - z3 >= threshold (spine stretched), force K3·(z3-z2).
    StretchSecant,
    /// Stiff branch when the spine is compressed, q = z3 - z2 >= threshold, force K3·(z3-z2).
    CompressionSecant,
    /// K3 read as the tangent stiffness dF/dq of the stretch branch; force = ∫K3 dq.
    StretchTangent,
}

/// Upper torso M3 with the nonlinear spine spring of Eq. 10.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UpperTorso {
    /// M3, kg.
    pub mass: f64,
    /// K3 below the threshold, N/m (Eq. 10: 77044).
    pub k3_soft: f64,
    /// K3 = a + b·q + c·q² above the threshold: [a N/m, b N/m², c N/m³] (Eq. 10).
    pub k3_stiff: [f64; 3],
    /// q threshold of Eq. 10, m.
    pub k3_threshold: f64,
    /// Which reading of the garbled Eq. 10.
    pub k3_reading: K3Reading,
    /// ζ3.
    pub zeta: f64,
}
impl Default for UpperTorso {
    fn default() -> Self {
        Self {
            mass: 21.8,
            k3_soft: 77044.0,
            k3_stiff: [3.78e6, 1.09e7, -2.69e7],
            k3_threshold: 0.04,
            k3_reading: K3Reading::StretchSecant,
            zeta: 0.11,
        }
    }
}

/// Viscera M4 on K4 (Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Viscera {
    /// M4, kg.
    pub mass: f64,
    /// K4, N/m.
    pub k4: f64,
    /// ζ4.
    pub zeta: f64,
}
impl Default for Viscera {
    fn default() -> Self {
        Self { mass: 6.8, k4: 2.84e3, zeta: 0.5 }
    }
}

/// Head M5 on K5 (Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Head {
    /// M5, kg.
    pub mass: f64,
    /// K5, N/m.
    pub k5: f64,
    /// ζ5.
    pub zeta: f64,
}
impl Default for Head {
    fn default() -> Self {
        Self { mass: 5.5, k5: 202.3e3, zeta: 0.1 }
    }
}

/// End-stop buffer of Eq. 13, acting when |z1 - z0| > free_travel (at both ends).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EndStop {
    /// z_st, m (88.9 mm = 3.5 in).
    pub free_travel: f64,
    /// Linear coefficient, N/m.
    pub k_linear: f64,
    /// Cubic coefficient, N/m³.
    pub k_cubic: f64,
}
impl Default for EndStop {
    fn default() -> Self {
        Self { free_travel: 0.0889, k_linear: 1.2e6, k_cubic: 5.1e9 }
    }
}

/// The RCLF controller's robustness gain (Eqs. 14-30). How often the controller runs is a
/// numerical choice, not the paper's physics: [`crate::Numerics::control_period`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Controller {
    /// δ of Δ1 = Δ2 = δ(|x1| + |x2|) (Eq. 30: 3).
    pub delta_gain: f64,
}
impl Default for Controller {
    fn default() -> Self {
        Self { delta_gain: 3.0 }
    }
}

impl ModelConfig {
    /// Total occupant + seat mass M = M1 + ... + M5 used by the reduced controller model (Eq. 17).
    pub fn total_mass(&self) -> f64 {
        self.seat.mass + self.pelvis.mass + self.upper_torso.mass + self.viscera.mass + self.head.mass
    }
}
