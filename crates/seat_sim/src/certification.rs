//! Certification measures: the injury measures a crash lab reports, computed on SAE J211-1
//! channel-class filtered channels, by the same code for a simulated run and for a rig's
//! recording.
//!
//! [`certification`] takes a [`History`] (a simulation's, or one read from a rig's CSV by
//! [`history_from_channels_csv`]), filters each channel it uses with its
//! [`injury::RECOMMENDED`] class, and measures:
//!
//! | measure | channel (column) | CFC | how |
//! |---|---|---|---|
//! | `hic15`, `hic15_window_s`, `head_peak_g` | `head_acceleration` (z̈5) | 1000 | [`injury::hic15`] of the filtered head acceleration in g; max \|a\|/g |
//! | `dri`, `seat_peak_g` | `seat_acceleration` (z̈1) | 180 | [`injury::dri`] of the filtered -z̈1 (the seat pan pushing up the spine); max \|a\|/g |
//! | `pelvis_peak_g` | `pelvis_acceleration` (z̈2) | 180 | max \|a\|/g |
//! | `upper_torso_peak_g` | `upper_torso_acceleration` (z̈3) | 180 | max \|a\|/g |
//! | `floor_peak_g` | `floor_acceleration` (z̈0) | 60 | max \|a\|/g (the pulse as the lab's floor channel sees it) |
//! | `lumbar_load_kN` | `lumbar_load` (spine force) | 600 | max(0, max filtered compression)/1000, as [`crate::RunMeasures`] |
//!
//! [`Certification::classes`] lists the (channel, CFC number) pairs actually filtered.
//!
//! **Sampling.** The time column must be uniformly sampled: every step within
//! [`UNIFORM_REL_TOL`] (relative) of the mean step (t_last - t_0)/(n - 1), which is the filters'
//! sample period. The rate must be at least 10·F_H of each present channel's class (J211-1;
//! [`injury::Cfc::min_sample_rate`]: 10 kHz for the head's CFC 1000, 6 kHz for the lumbar load's
//! CFC 600, 1.8 kHz for CFC 180, 600 Hz for CFC 60). A slower record is refused, naming every
//! channel it is too slow for and the rate each needs; it is not filtered at a lower class
//! instead (the numbers would not be J211 numbers). Drop the channel from the CSV to certify
//! the others.
//!
//! **Missing channels.** A column that is empty (a [`crate::Recording::Accelerations`] history)
//! or NaN throughout (a column the rig's CSV did not have) is *not recorded*: the measures that
//! need it are NaN and it is absent from `classes`; the others are still computed. A column that
//! is NaN or infinite only in places is an error naming it (a diverged run or a dropped sample
//! is not a certification record). In JSON a NaN measure is written as `null`, and `null` reads
//! back as NaN.
//!
//! The unfiltered measures of a simulated run are [`crate::RunMeasures`]. On the paper's 6.71 m/s
//! crash at the default 10 kHz the filters move the lumbar load, HIC15 and the head peak by
//! ~1e-9 relative, the pelvis peak by ~1e-5 and DRI by 1e-4 at most; the seat pan's end-stop
//! crest (a hump some 5 ms wide, not a spike) moves by under 1%: -0.14% hydraulic, +0.62%
//! passive MR and +0.33% semi-active, where the damper's yield force reverses 2 ms after the
//! crest and the zero-phase filter spreads that step back onto it (`tests/certification.rs`
//! here and in seat_studies).

use injury::{cfc_filter, dri, hic15, recommended_cfc, Cfc, CfcError, DriError};
use seat_config::G;
use serde::{Deserialize, Deserializer, Serialize};

use crate::history::History;

/// Allowed spread of the sample period: every step of the time column within this fraction of
/// the mean step. Rounding of times written as k·dt is ~1e-12 relative; a rig's clock that drifts
/// or drops a sample is far outside it.
pub const UNIFORM_REL_TOL: f64 = 1e-6;

/// The certification measures of one record, on J211-filtered channels (module docs). NaN means
/// "channel not recorded".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certification {
    /// Peak compressive lumbar load (CFC 600), kN; 0 if the spine was never compressed.
    #[serde(rename = "lumbar_load_kN", deserialize_with = "nan_if_null")]
    pub lumbar_load_kn: f64,
    /// DRI of the filtered seat-pan deceleration -z̈1 (CFC 180).
    #[serde(deserialize_with = "nan_if_null")]
    pub dri: f64,
    /// HIC15 of the filtered head acceleration (CFC 1000), in g.
    #[serde(deserialize_with = "nan_if_null")]
    pub hic15: f64,
    /// [t1, t2] of the HIC15 window, s.
    #[serde(deserialize_with = "nan_pair_if_null")]
    pub hic15_window_s: [f64; 2],
    /// max |z̈2| filtered (CFC 180), g.
    #[serde(deserialize_with = "nan_if_null")]
    pub pelvis_peak_g: f64,
    /// max |z̈1| filtered (CFC 180), g.
    #[serde(deserialize_with = "nan_if_null")]
    pub seat_peak_g: f64,
    /// max |z̈5| filtered (CFC 1000), g.
    #[serde(deserialize_with = "nan_if_null")]
    pub head_peak_g: f64,
    /// max |z̈3| filtered (CFC 180), g.
    #[serde(deserialize_with = "nan_if_null")]
    pub upper_torso_peak_g: f64,
    /// max |z̈0| filtered (CFC 60), g.
    #[serde(deserialize_with = "nan_if_null")]
    pub floor_peak_g: f64,
    /// (channel, CFC number) of every channel filtered, in the module table's order.
    pub classes: Vec<(String, u32)>,
    /// 1 / the mean sample period, Hz.
    pub sample_rate_hz: f64,
}

/// `null` (how JSON writes a NaN) reads as NaN.
fn nan_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn nan_pair_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let [a, b] = <[Option<f64>; 2]>::deserialize(d)?;
    Ok([a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)])
}

/// Why a record cannot be certified; the message names the column and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertificationError {
    #[error("certification: time_s has {len} samples: need at least 2")]
    TooShort { len: usize },
    #[error("certification: time_s[{index}] = {value}: must be finite")]
    NonFiniteTime { index: usize, value: f64 },
    #[error("certification: time_s runs from {first} s to {last} s: it must increase")]
    TimeNotIncreasing { first: f64, last: f64 },
    #[error(
        "certification: time_s is not uniformly sampled: time_s[{index}] - time_s[{}] = {step} s, the mean step is {mean} s; every step must be within {rel_tol:e} (relative) of the mean, i.e. in [{lo}, {hi}] s",
        .index - 1
    )]
    NonUniform { index: usize, step: f64, mean: f64, rel_tol: f64, lo: f64, hi: f64 },
    #[error("certification: {column} has {len} samples, time_s has {expected}: a column is either complete or empty")]
    LengthMismatch { column: &'static str, len: usize, expected: usize },
    #[error(
        "certification: {column}[{index}] = {value}: must be finite (a column not recorded is NaN throughout; NaN in places is a damaged record)"
    )]
    NonFinite { column: &'static str, index: usize, value: f64 },
    #[error(
        "certification: sampled at {rate_hz} Hz, too slow for {detail}; SAE J211-1 asks for at least 10 x the class's F_H: record at >= {needed_hz} Hz or leave those columns out"
    )]
    SampleRateTooLow { rate_hz: f64, needed_hz: f64, detail: String, channels: Vec<String> },
    #[error("certification: {channel} has no class in injury::RECOMMENDED")]
    NoClass { channel: &'static str },
    #[error("certification: {channel}: {source}")]
    Filter { channel: &'static str, source: CfcError },
    #[error("certification: seat_acceleration: {0}")]
    Dri(#[from] DriError),
}

/// One channel certification filters: its [`injury::RECOMMENDED`] name, its CSV column.
struct Channel {
    name: &'static str,
    column: &'static str,
}

const HEAD: Channel = Channel { name: "head_acceleration", column: "head_acceleration_m_s2" };
const SEAT: Channel = Channel { name: "seat_acceleration", column: "seat_acceleration_m_s2" };
const PELVIS: Channel = Channel { name: "pelvis_acceleration", column: "pelvis_acceleration_m_s2" };
const TORSO: Channel = Channel { name: "upper_torso_acceleration", column: "upper_torso_acceleration_m_s2" };
const FLOOR: Channel = Channel { name: "floor_acceleration", column: "floor_acceleration_m_s2" };
const LUMBAR: Channel = Channel { name: "lumbar_load", column: "lumbar_load_n" };

/// The mean sample period of a uniform time column.
fn uniform_period(t: &[f64]) -> Result<f64, CertificationError> {
    let n = t.len();
    if n < 2 {
        return Err(CertificationError::TooShort { len: n });
    }
    if let Some((index, &value)) = t.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(CertificationError::NonFiniteTime { index, value });
    }
    let (first, last) = (t[0], t[n - 1]);
    if !(last > first) {
        return Err(CertificationError::TimeNotIncreasing { first, last });
    }
    let mean = (last - first) / (n - 1) as f64;
    let (lo, hi) = (mean * (1.0 - UNIFORM_REL_TOL), mean * (1.0 + UNIFORM_REL_TOL));
    match (1..n).find(|&k| !(lo..=hi).contains(&(t[k] - t[k - 1]))) {
        Some(index) => Err(CertificationError::NonUniform { index, step: t[index] - t[index - 1], mean, rel_tol: UNIFORM_REL_TOL, lo, hi }),
        None => Ok(mean),
    }
}

/// The column if recorded (see the module docs), or None.
fn recorded<'a>(c: &Channel, x: &'a [f64], n: usize) -> Result<Option<&'a [f64]>, CertificationError> {
    if x.is_empty() || x.iter().all(|v| v.is_nan()) {
        return Ok(None);
    }
    if x.len() != n {
        return Err(CertificationError::LengthMismatch { column: c.column, len: x.len(), expected: n });
    }
    match x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(CertificationError::NonFinite { column: c.column, index, value }),
        None => Ok(Some(x)),
    }
}

fn class_of(c: &Channel) -> Result<Cfc, CertificationError> {
    recommended_cfc(c.name).ok_or(CertificationError::NoClass { channel: c.name })
}

fn peak_g(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs())) / G
}

/// The certification measures of `h` (module docs): a simulation's history or a rig's
/// recording read by [`history_from_channels_csv`].
pub fn certification(h: &History) -> Result<Certification, CertificationError> {
    let period = uniform_period(&h.time)?;
    let rate = 1.0 / period;
    let n = h.len();
    let a = &h.acceleration;
    let table: [(&Channel, &[f64]); 6] =
        [(&HEAD, &a[4]), (&SEAT, &a[0]), (&PELVIS, &a[1]), (&TORSO, &a[2]), (&FLOOR, &h.floor_acceleration), (&LUMBAR, &h.lumbar_load)];
    let mut present = Vec::new();
    for (c, x) in table {
        if let Some(x) = recorded(c, x, n)? {
            present.push((c, class_of(c)?, x));
        }
    }
    // Every channel too slow, so one message says all that a new recording needs. The slack
    // is cfc_filter's (1/600 s must count as 600 Hz).
    let slow: Vec<_> = present.iter().filter(|(_, cfc, _)| rate < cfc.min_sample_rate() * (1.0 - 1e-9)).collect();
    if !slow.is_empty() {
        let detail = slow
            .iter()
            .map(|(c, cfc, _)| format!("{} ({cfc} needs >= {} Hz)", c.name, cfc.min_sample_rate()))
            .collect::<Vec<_>>()
            .join(", ");
        let needed_hz = slow.iter().map(|(_, cfc, _)| cfc.min_sample_rate()).fold(0.0, f64::max);
        let channels = slow.iter().map(|(c, _, _)| c.name.to_string()).collect();
        return Err(CertificationError::SampleRateTooLow { rate_hz: rate, needed_hz, detail, channels });
    }
    let mut out = Certification {
        lumbar_load_kn: f64::NAN,
        dri: f64::NAN,
        hic15: f64::NAN,
        hic15_window_s: [f64::NAN; 2],
        pelvis_peak_g: f64::NAN,
        seat_peak_g: f64::NAN,
        head_peak_g: f64::NAN,
        upper_torso_peak_g: f64::NAN,
        floor_peak_g: f64::NAN,
        classes: Vec::new(),
        sample_rate_hz: rate,
    };
    for (c, cfc, x) in present {
        let y = cfc_filter(x, period, cfc).map_err(|source| CertificationError::Filter { channel: c.name, source })?;
        out.classes.push((c.name.to_string(), cfc.number()));
        match c.name {
            "head_acceleration" => {
                let a_g: Vec<f64> = y.iter().map(|v| v / G).collect();
                let hic = hic15(&h.time, &a_g);
                (out.hic15, out.hic15_window_s) = (hic.value, [hic.t1, hic.t2]);
                out.head_peak_g = peak_g(&y);
            }
            "seat_acceleration" => {
                // -z̈1 (z down): the seat pan decelerating a falling occupant compresses the spine.
                let up: Vec<f64> = y.iter().map(|v| -v).collect();
                out.dri = dri(&h.time, &up)?.value;
                out.seat_peak_g = peak_g(&y);
            }
            "pelvis_acceleration" => out.pelvis_peak_g = peak_g(&y),
            "upper_torso_acceleration" => out.upper_torso_peak_g = peak_g(&y),
            "floor_acceleration" => out.floor_peak_g = peak_g(&y),
            _ => out.lumbar_load_kn = y.iter().fold(0.0f64, |m, &v| m.max(v)) / 1e3,
        }
    }
    Ok(out)
}

/// Why a channels CSV cannot be read; the message names the column or line.
#[derive(Debug, thiserror::Error)]
pub enum ChannelsCsvError {
    #[error("channels csv: {0}")]
    Csv(#[from] csv::Error),
    #[error("channels csv: no time_s column (columns: {found})")]
    NoTime { found: String },
    #[error("channels csv: unknown column `{name}` (accepted: {accepted})")]
    UnknownColumn { name: String, accepted: String },
    #[error("channels csv: column `{name}` appears twice")]
    DuplicateColumn { name: String },
    #[error("channels csv: line {line}, column {column}: `{text}` is not a number")]
    NotANumber { line: u64, column: String, text: String },
}

/// The column of `h` a CSV header names ([`crate::HistoryRow`]'s field names).
fn column_mut<'a>(h: &'a mut History, name: &str) -> Option<&'a mut Vec<f64>> {
    Some(match name {
        "time_s" => &mut h.time,
        "floor_position_m" => &mut h.floor_position,
        "floor_velocity_m_s" => &mut h.floor_velocity,
        "floor_acceleration_m_s2" => &mut h.floor_acceleration,
        "seat_position_m" => &mut h.position[0],
        "pelvis_position_m" => &mut h.position[1],
        "upper_torso_position_m" => &mut h.position[2],
        "viscera_position_m" => &mut h.position[3],
        "head_position_m" => &mut h.position[4],
        "seat_velocity_m_s" => &mut h.velocity[0],
        "pelvis_velocity_m_s" => &mut h.velocity[1],
        "upper_torso_velocity_m_s" => &mut h.velocity[2],
        "viscera_velocity_m_s" => &mut h.velocity[3],
        "head_velocity_m_s" => &mut h.velocity[4],
        "seat_acceleration_m_s2" => &mut h.acceleration[0],
        "pelvis_acceleration_m_s2" => &mut h.acceleration[1],
        "upper_torso_acceleration_m_s2" => &mut h.acceleration[2],
        "viscera_acceleration_m_s2" => &mut h.acceleration[3],
        "head_acceleration_m_s2" => &mut h.acceleration[4],
        "stroke_m" => &mut h.stroke,
        "yield_force_command_n" => &mut h.yield_force_command,
        "desired_force_n" => &mut h.desired_force,
        "damper_yield_force_n" => &mut h.damper_yield_force,
        "end_stop_force_n" => &mut h.end_stop_force,
        "neck_compression_m" => &mut h.neck_compression,
        "lumbar_load_n" => &mut h.lumbar_load,
        _ => return None,
    })
}

/// A rig's recording (or a testbed history CSV) as a [`History`]: a header row, then one row
/// per sample. `time_s` is required; any of [`crate::HistoryRow`]'s other columns may follow in any
/// order (a rig typically has `seat_acceleration_m_s2`, `pelvis_acceleration_m_s2`,
/// `head_acceleration_m_s2`, `upper_torso_acceleration_m_s2`, `floor_acceleration_m_s2`,
/// `lumbar_load_n`, `stroke_m`), with this project's conventions: SI, z downward positive
/// (a deceleration of the falling seat is negative), kinematic accelerations (0 at rest: remove
/// an accelerometer's 1 g), spine force compression positive. Every column not in the file is
/// NaN throughout ("not recorded": [`certification`] then reports the measures that need it as
/// NaN). A full [`History::write_csv`] file (what seat-testbed and seat_plant_node write) reads
/// back to the same history as [`History::read_csv`] gives.
///
/// Cells are trimmed; `NaN` and `inf` parse as such. Unknown or repeated column names are
/// refused (a misspelt channel would otherwise pass silently as not recorded).
pub fn history_from_channels_csv(reader: impl std::io::Read) -> Result<History, ChannelsCsvError> {
    let mut r = csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(reader);
    let headers: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
    let mut h = History::default();
    for (i, name) in headers.iter().enumerate() {
        if column_mut(&mut h, name).is_none() {
            return Err(ChannelsCsvError::UnknownColumn { name: name.clone(), accepted: History::csv_header().replace(',', ", ") });
        }
        if headers[..i].contains(name) {
            return Err(ChannelsCsvError::DuplicateColumn { name: name.clone() });
        }
    }
    if !headers.iter().any(|n| n == "time_s") {
        return Err(ChannelsCsvError::NoTime { found: headers.join(", ") });
    }
    let mut record = csv::StringRecord::new();
    while r.read_record(&mut record)? {
        let line = record.position().map_or(0, |p| p.line());
        for (name, text) in headers.iter().zip(record.iter()) {
            let v: f64 = text.parse().map_err(|_| ChannelsCsvError::NotANumber { line, column: name.clone(), text: text.to_string() })?;
            column_mut(&mut h, name).expect("checked above").push(v);
        }
    }
    let n = h.len();
    let names = History::csv_header();
    for name in names.split(',') {
        let col = column_mut(&mut h, name).expect("every HistoryRow field is a column");
        if col.is_empty() {
            col.resize(n, f64::NAN);
        }
    }
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::value::{Error as DeError, UnitDeserializer};

    #[test]
    fn every_history_column_is_accepted() {
        let mut h = History::default();
        for name in History::csv_header().split(',') {
            assert!(column_mut(&mut h, name).is_some(), "{name}");
        }
    }

    #[test]
    fn null_reads_as_nan() {
        assert!(nan_if_null(UnitDeserializer::<DeError>::new()).unwrap().is_nan());
    }

    #[test]
    fn every_channel_has_a_class() {
        for c in [HEAD, SEAT, PELVIS, TORSO, FLOOR, LUMBAR] {
            assert!(class_of(&c).is_ok(), "{}", c.name);
        }
    }

    #[test]
    fn uniform_period_limits() {
        let t: Vec<f64> = (0..11).map(|k| k as f64 * 1e-4).collect();
        assert!((uniform_period(&t).unwrap() - 1e-4).abs() < 1e-18);
        assert_eq!(uniform_period(&t[..1]), Err(CertificationError::TooShort { len: 1 }));
        let mut bad = t.clone();
        bad[5] += 1e-9; // 1e-5 relative of the step
        let e = uniform_period(&bad).unwrap_err();
        assert!(matches!(e, CertificationError::NonUniform { index: 5, .. }), "{e:?}");
        let mut back = t.clone();
        back.reverse();
        assert!(matches!(uniform_period(&back), Err(CertificationError::TimeNotIncreasing { .. })));
    }
}
