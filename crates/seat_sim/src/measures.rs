//! The measures of one run, in the shape of `seat-testbed shock --format json`.

use injury::{hic15, injury_table, peak_abs, peak_force, upper_torso_split, Hic, InjuryRow, SegmentForces, Thresholds};
use seat_config::{ModelConfig, G};
use seat_physics::Plant;
use serde::{Deserialize, Serialize};

use crate::history::History;

/// The five bodies whose decelerations the paper plots (Fig. 4a-e), in z1..z5 order.
pub const SEGMENTS: [&str; 5] = ["seat", "pelvis", "upper_torso", "viscera", "head"];

/// Peak deceleration of one body: max |z̈| in g and when it happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DecelPeak {
    pub decel_g: f64,
    pub time_s: f64,
}

/// Peak deceleration of each body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SegmentPeaks {
    pub seat: DecelPeak,
    pub pelvis: DecelPeak,
    pub upper_torso: DecelPeak,
    pub viscera: DecelPeak,
    pub head: DecelPeak,
}

impl SegmentPeaks {
    pub fn as_array(&self) -> [DecelPeak; 5] {
        [self.seat, self.pelvis, self.upper_torso, self.viscera, self.head]
    }
}

/// Peak segment forces (mass × max |deceleration|) in kN.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcesKn {
    pub pelvis: f64,
    pub upper_torso_compression: f64,
    pub upper_torso_tension: f64,
    pub viscera: f64,
}

impl ForcesKn {
    /// The same forces in N, as the injury tables take them.
    pub fn to_newtons(&self) -> SegmentForces {
        SegmentForces {
            pelvis: self.pelvis * 1e3,
            upper_torso_compression: self.upper_torso_compression * 1e3,
            upper_torso_tension: self.upper_torso_tension * 1e3,
            viscera: self.viscera * 1e3,
        }
    }
}

/// Whether and when the stroke first went beyond the free travel z_st (Eq. 13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EndStopHit {
    pub hit: bool,
    pub time_s: Option<f64>,
    /// Peak end-stop force, N.
    pub peak_force_n: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunMeasures {
    pub peaks: SegmentPeaks,
    #[serde(rename = "forces_kN")]
    pub forces_kn: ForcesKn,
    pub hic15: f64,
    /// [t1, t2] of the HIC15 window, s.
    pub hic15_window_s: [f64; 2],
    /// max (z1 - z0), m (compression toward the floor is positive).
    pub max_stroke_m: f64,
    pub end_stop: EndStopHit,
    /// Peak |F_y| actually produced by the damper, N.
    pub peak_damper_yield_force_n: f64,
}

impl RunMeasures {
    /// The paper's injury table of these measures (forces in N, HIC15) against `th`.
    pub fn injury(&self, th: &Thresholds) -> Vec<InjuryRow> {
        injury_table(&self.forces_kn.to_newtons(), self.hic15, th)
    }

    /// False when any measure came out non-finite (a diverged run: its numbers mean nothing).
    pub fn is_finite(&self) -> bool {
        let p = &self.peaks;
        let f = &self.forces_kn;
        [p.seat, p.pelvis, p.upper_torso, p.viscera, p.head].iter().all(|x| x.decel_g.is_finite() && x.time_s.is_finite())
            && [f.pelvis, f.upper_torso_compression, f.upper_torso_tension, f.viscera, self.hic15, self.max_stroke_m]
                .iter()
                .all(|x| x.is_finite())
            && self.hic15_window_s.iter().all(|x| x.is_finite())
            && self.end_stop.time_s.is_none_or(f64::is_finite)
            && self.end_stop.peak_force_n.is_finite()
            && self.peak_damper_yield_force_n.is_finite()
    }

    pub fn from_history(cfg: &ModelConfig, plant: &Plant, h: &History) -> Self {
        let m = plant.masses();
        let peak = |i: usize| {
            let p = peak_abs(&h.time, &h.acceleration[i]);
            DecelPeak { decel_g: p.value / G, time_s: p.time }
        };
        let peaks = SegmentPeaks { seat: peak(0), pelvis: peak(1), upper_torso: peak(2), viscera: peak(3), head: peak(4) };
        let (utc, utt) = upper_torso_split(m[2], &h.acceleration[2], &h.neck_compression);
        let forces_kn = ForcesKn {
            pelvis: peak_force(m[1], &h.acceleration[1]) / 1e3,
            upper_torso_compression: utc / 1e3,
            upper_torso_tension: utt / 1e3,
            viscera: peak_force(m[3], &h.acceleration[3]) / 1e3,
        };
        let head_g: Vec<f64> = h.acceleration[4].iter().map(|a| a / G).collect();
        let Hic { value, t1, t2 } = hic15(&h.time, &head_g);
        let z_st = cfg.end_stop.free_travel;
        let hit_at = h.stroke.iter().position(|s| s.abs() > z_st).map(|i| h.time[i]);
        RunMeasures {
            peaks,
            forces_kn,
            hic15: value,
            hic15_window_s: [t1, t2],
            max_stroke_m: h.stroke.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            end_stop: EndStopHit {
                hit: hit_at.is_some(),
                time_s: hit_at,
                peak_force_n: h.end_stop_force.iter().fold(0.0, |m, f| m.max(f.abs())),
            },
            peak_damper_yield_force_n: h.damper_yield_force.iter().fold(0.0, |m, f| m.max(f.abs())),
        }
    }
}
