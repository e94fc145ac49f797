//! A run's measures computed as its steps come ([`Recording::Stream`]): the same numbers
//! [`RunMeasures::from_history`] gives, without keeping the history (a real-time run of any length
//! holds one HIC window, not its whole time series).

use injury::{DriStream, HicStream, PeakTracker, TorsoSplit};
use seat_config::{ModelConfig, G};
use seat_physics::Plant;

use crate::history::HistoryRow;
use crate::measures::{DecelPeak, EndStopHit, ForcesKn, RunMeasures, SegmentPeaks};

/// Running maxima, first crossing and HIC of a run.
#[derive(Debug, Clone)]
pub struct MeasureStream {
    masses: [f64; 5],
    z_st: f64,
    /// max |z̈i| and its first time, per body.
    peaks: [PeakTracker; 5],
    /// Upper torso max |z̈3| with the neck in compression / in tension.
    torso: TorsoSplit,
    hic: HicStream,
    max_stroke: f64,
    hit_at: Option<f64>,
    end_stop: f64,
    damper: f64,
    /// Peak compressive spine force, N.
    lumbar: f64,
    /// The DRI spine model driven by the seat pan's deceleration -z̈1; None once a sample was
    /// refused (a diverged run: the DRI is then NaN, not a value of the part before).
    dri: Option<DriStream>,
}

impl MeasureStream {
    pub fn new(cfg: &ModelConfig, plant: &Plant) -> Self {
        MeasureStream {
            masses: plant.masses(),
            z_st: cfg.end_stop.free_travel,
            peaks: [PeakTracker::default(); 5],
            torso: TorsoSplit::default(),
            hic: HicStream::hic15(),
            max_stroke: f64::NEG_INFINITY,
            hit_at: None,
            end_stop: 0.0,
            damper: 0.0,
            lumbar: 0.0,
            dri: Some(DriStream::new()),
        }
    }

    /// One recorded step.
    pub fn push(&mut self, r: &HistoryRow) {
        let a = [
            r.seat_acceleration_m_s2,
            r.pelvis_acceleration_m_s2,
            r.upper_torso_acceleration_m_s2,
            r.viscera_acceleration_m_s2,
            r.head_acceleration_m_s2,
        ];
        for (p, &ai) in self.peaks.iter_mut().zip(&a) {
            p.push(r.time_s, ai);
        }
        self.torso.push(a[2], r.neck_compression_m);
        self.hic.push(r.time_s, a[4] / G);
        self.max_stroke = self.max_stroke.max(r.stroke_m);
        if self.hit_at.is_none() && r.stroke_m.abs() > self.z_st {
            self.hit_at = Some(r.time_s);
        }
        self.end_stop = self.end_stop.max(r.end_stop_force_n.abs());
        self.damper = self.damper.max(r.damper_yield_force_n.abs());
        // Deceleration of the downward-moving seat pan (-z̈1, z down) pushes up the spine.
        if let Some(d) = self.dri.as_mut() {
            if d.push(r.time_s, -r.seat_acceleration_m_s2).is_err() {
                self.dri = None;
            }
        }
        // NaN (an old recording without the column) stays NaN: unknown, not 0.
        self.lumbar = if r.lumbar_load_n.is_nan() || self.lumbar.is_nan() { f64::NAN } else { self.lumbar.max(r.lumbar_load_n) };
    }

    /// Peak lumbar load so far, kN (as [`RunMeasures::lumbar_load_kn`]: a running maximum).
    pub fn lumbar_load_kn(&self) -> f64 {
        self.lumbar / 1e3
    }

    /// Peak seat deceleration so far, g (as the seat's [`crate::DecelPeak::decel_g`]).
    pub fn seat_decel_g(&self) -> f64 {
        self.peaks[0].peak().value / G
    }

    /// The measures of every step pushed.
    pub fn measures(&self) -> RunMeasures {
        let m = self.masses;
        let peak = |i: usize| {
            let p = self.peaks[i].peak();
            DecelPeak { decel_g: p.value / G, time_s: p.time }
        };
        // As peak_force: mass × max |a|.
        let force = |i: usize| m[i] * self.peaks[i].max_abs();
        let (utc, utt) = self.torso.forces(m[2]);
        let h = self.hic.result();
        RunMeasures {
            peaks: SegmentPeaks { seat: peak(0), pelvis: peak(1), upper_torso: peak(2), viscera: peak(3), head: peak(4) },
            forces_kn: ForcesKn {
                pelvis: force(1) / 1e3,
                upper_torso_compression: utc / 1e3,
                upper_torso_tension: utt / 1e3,
                viscera: force(3) / 1e3,
            },
            hic15: h.value,
            hic15_window_s: [h.t1, h.t2],
            max_stroke_m: self.max_stroke,
            end_stop: EndStopHit { hit: self.hit_at.is_some(), time_s: self.hit_at, peak_force_n: self.end_stop },
            peak_damper_yield_force_n: self.damper,
            lumbar_load_kn: self.lumbar / 1e3,
            dri: self.dri.as_ref().map_or(f64::NAN, DriStream::value),
        }
    }
}

/// A vibration run's steady-state figures as its steps come ([`crate::Recording::Rms`]), in
/// O(1) memory: per channel (floor, then z̈1..z̈5) the trapezoid integral of the square summed
/// in the order and with the expression of `injury::rms_over`, so [`RmsStream::rms`] equals
/// `rms_over` on the same samples bit for bit; and the stroke's extremes.
#[derive(Debug, Clone, Default)]
pub struct RmsStream {
    first_t: Option<f64>,
    /// (t, floor acceleration, z̈1..z̈5) of the previous sample.
    last: Option<(f64, [f64; 6])>,
    integral: [f64; 6],
    samples: usize,
    /// max |stroke|, the rest stroke, max |stroke - rest|.
    max_abs_stroke: f64,
    rest: f64,
    max_dev: f64,
    /// The two halves of the measurement, split at the first sample at or after `split`: the
    /// sums up to and including that sample (the second half's are the rest of the whole's).
    split: f64,
    first_half: Option<(f64, [f64; 6])>,
}

impl RmsStream {
    /// A stream measuring the stroke's deviation from `rest` (the rest stroke, m).
    pub fn with_rest_stroke(rest: f64) -> Self {
        RmsStream { rest, split: f64::INFINITY, ..Default::default() }
    }

    /// The same, also measuring the two halves of the window either side of the first sample
    /// at or after `t` (s): how far the steady state still moves ([`RmsStream::halves`]).
    pub fn split_at(self, t: f64) -> Self {
        RmsStream { split: t, ..self }
    }

    /// One recorded step: time (s), floor acceleration, z̈1..z̈5 (m/s²) and stroke z1 - z0 (m).
    pub fn push(&mut self, t: f64, floor_acc: f64, acc: &[f64; 5], stroke: f64) {
        let x = [floor_acc, acc[0], acc[1], acc[2], acc[3], acc[4]];
        if let Some((tp, xp)) = self.last {
            let dt = t - tp;
            for ((s, &a), &b) in self.integral.iter_mut().zip(&xp).zip(&x) {
                *s += 0.5 * (a * a + b * b) * dt;
            }
        }
        if self.first_half.is_none() && t >= self.split {
            self.first_half = Some((t, self.integral));
        }
        self.first_t.get_or_insert(t);
        self.last = Some((t, x));
        self.samples += 1;
        self.max_abs_stroke = self.max_abs_stroke.max(stroke.abs());
        self.max_dev = self.max_dev.max((stroke - self.rest).abs());
    }

    /// rms over the samples of channel `k` (0 floor, 1..=5 z̈1..z̈5), as `injury::rms_over` from
    /// the first sample: NaN with fewer than two samples or a span that is not positive.
    pub fn rms(&self, k: usize) -> f64 {
        let (Some(t0), Some((t1, _))) = (self.first_t, self.last) else { return f64::NAN };
        let span = t1 - t0;
        if self.samples < 2 || !span.is_finite() || span <= 0.0 {
            return f64::NAN;
        }
        (self.integral[k] / span).sqrt()
    }

    /// rms of channel `k` over the first and the second half ([`RmsStream::split_at`], the
    /// split sample ends one and starts the other; the second's sum is the whole's less the
    /// first's, no work per sample): NaN without a split.
    pub fn halves(&self, k: usize) -> (f64, f64) {
        let (Some(t0), Some((t1, _)), Some((tm, first))) = (self.first_t, self.last, self.first_half) else {
            return (f64::NAN, f64::NAN);
        };
        halves_rms((t0, tm, t1), first[k], self.integral[k])
    }

    /// max |stroke - rest stroke| over the samples, m (0 before any).
    pub fn stroke_amplitude(&self) -> f64 {
        self.max_dev
    }

    /// max |stroke| over the samples, m (0 before any).
    pub fn max_abs_stroke(&self) -> f64 {
        self.max_abs_stroke
    }
}

/// (first, second) half rms from the times (start, split, end), the first half's sum of
/// squares and the whole's: the one formula the streamed and the recorded measures share.
pub fn halves_rms((t0, tm, t1): (f64, f64, f64), first: f64, whole: f64) -> (f64, f64) {
    let rms = |sum: f64, span: f64| if span > 0.0 { (sum / span).sqrt() } else { f64::NAN };
    (rms(first, tm - t0), rms(whole - first, t1 - tm))
}
