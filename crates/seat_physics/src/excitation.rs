//! Floor motion z0(t), ż0(t), z̈0(t): always exact integrals of the prescribed acceleration, so
//! that the plant sees a consistent floor (no numerical drift in z0).

use std::f64::consts::PI;

/// Floor position, velocity and acceleration at one instant (downward positive, SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FloorMotion {
    pub position: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Eq. 8: z̈0 = -(π v0 / 2 t_s) sin(π t / t_s) for 0 <= t <= t_s, then 0; ż0(0) = v0.
    HalfSine { sink_rate: f64, duration: f64 },
    /// A symmetric triangle taking ż0 from v0 to 0 over `duration` T: peak A = 2 v0/T at T/2,
    /// z̈0 = -2A t/T rising, -2A (T - t)/T falling, then 0 (the certification pulses' shape).
    Triangle { sink_rate: f64, duration: f64 },
    /// z0 = A sin(2π f t), starting at t = 0 with the floor's own velocity A·2πf.
    Sinusoid { amplitude: f64, frequency: f64 },
    /// Linear chirp z0 = A sin φ(t), f going from `f_start` to `f_end` over `duration`.
    Sweep { amplitude: f64, f_start: f64, f_end: f64, duration: f64 },
    /// A measured acceleration pulse, linearly interpolated and integrated exactly.
    Table(FloorTable),
}

#[derive(Debug, thiserror::Error)]
pub enum ExcitationError {
    #[error("floor CSV {file}: {msg}")]
    Csv { file: String, msg: String },
    /// Too large, unreadable or not UTF-8 (the message names the file).
    #[error(transparent)]
    File(#[from] seat_config::textfile::TextFileError),
}

/// The most samples a floor CSV may hold: 1,000,000 (10 s at 100 kHz; the table keeps four
/// f64 per sample, 32 MB).
pub const MAX_FLOOR_SAMPLES: usize = 1_000_000;

impl Excitation {
    /// Floor motion at time t >= 0.
    #[inline]
    pub fn at(&self, t: f64) -> FloorMotion {
        match self {
            Excitation::HalfSine { sink_rate: v0, duration: ts } => {
                if t <= *ts {
                    let w = PI / ts;
                    let (s, c) = (w * t).sin_cos();
                    FloorMotion { position: 0.5 * v0 * (t + s / w), velocity: 0.5 * v0 * (1.0 + c), acceleration: -0.5 * v0 * w * s }
                } else {
                    FloorMotion { position: 0.5 * v0 * ts, velocity: 0.0, acceleration: 0.0 }
                }
            }
            Excitation::Triangle { sink_rate: v0, duration: tt } => {
                let (v0, tt) = (*v0, *tt);
                // k = A/T = 2 v0/T²; v = v0 - k t² rising, k (T - t)² falling (both v0/2 at T/2);
                // x its exact integral, v0·T/2 at the end.
                let k = 2.0 * v0 / (tt * tt);
                if t <= 0.5 * tt {
                    FloorMotion { position: v0 * t - k * t * t * t / 3.0, velocity: v0 - k * t * t, acceleration: -2.0 * k * t }
                } else if t <= tt {
                    let r = tt - t;
                    FloorMotion { position: 0.5 * v0 * tt - k * r * r * r / 3.0, velocity: k * r * r, acceleration: -2.0 * k * r }
                } else {
                    FloorMotion { position: 0.5 * v0 * tt, velocity: 0.0, acceleration: 0.0 }
                }
            }
            Excitation::Sinusoid { amplitude: a, frequency: f } => {
                let w = 2.0 * PI * f;
                let (s, c) = (w * t).sin_cos();
                FloorMotion { position: a * s, velocity: a * w * c, acceleration: -a * w * w * s }
            }
            Excitation::Sweep { amplitude: a, f_start, f_end, duration } => {
                let rate = (f_end - f_start) / duration;
                let (f, fdot, phase) = if t <= *duration {
                    (f_start + rate * t, rate, 2.0 * PI * (f_start * t + 0.5 * rate * t * t))
                } else {
                    let p_end = 2.0 * PI * (f_start * duration + 0.5 * rate * duration * duration);
                    (*f_end, 0.0, p_end + 2.0 * PI * f_end * (t - duration))
                };
                let (w, wdot) = (2.0 * PI * f, 2.0 * PI * fdot);
                let (s, c) = phase.sin_cos();
                FloorMotion { position: a * s, velocity: a * w * c, acceleration: -a * w * w * s + a * wdot * c }
            }
            Excitation::Table(table) => table.at(t),
        }
    }

    /// ż0(0): the whole system starts moving with the floor (Eq. 6) in a crash.
    pub fn initial_velocity(&self) -> f64 {
        self.at(0.0).velocity
    }

    /// Peak |z̈0| of the excitation (for sanity checks and plots).
    pub fn nominal_peak_acceleration(&self) -> f64 {
        match self {
            Excitation::HalfSine { sink_rate, duration } => PI * sink_rate.abs() / (2.0 * duration),
            Excitation::Triangle { sink_rate, duration } => 2.0 * sink_rate.abs() / duration,
            Excitation::Sinusoid { amplitude, frequency } => amplitude * (2.0 * PI * frequency).powi(2),
            Excitation::Sweep { amplitude, f_end, f_start, .. } => amplitude * (2.0 * PI * f_end.max(*f_start)).powi(2),
            Excitation::Table(t) => t.acc.iter().fold(0.0, |m, a| m.max(a.abs())),
        }
    }
}

/// A floor acceleration time series (downward positive, m/s²), with the exact integrals of its
/// piecewise-linear interpolation. Before the first sample the floor moves at the initial
/// velocity with zero acceleration; after the last it keeps its final velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct FloorTable {
    time: Vec<f64>,
    acc: Vec<f64>,
    vel: Vec<f64>,
    pos: Vec<f64>,
    initial_velocity: f64,
}

impl FloorTable {
    /// Builds a table from samples; `time` strictly increasing, starting at >= 0.
    pub fn new(time: Vec<f64>, acc: Vec<f64>, initial_velocity: f64) -> Result<Self, String> {
        if time.len() < 2 || time.len() != acc.len() {
            return Err("need at least two (time, acceleration) samples".into());
        }
        if time[0] < 0.0 {
            return Err(format!("time must start at >= 0 s, got {}", time[0]));
        }
        for (i, w) in time.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(format!("time must increase strictly: row {} ({} s) after {} s", i + 2, w[1], w[0]));
            }
        }
        if let Some((i, a)) = acc.iter().enumerate().find(|(_, a)| !a.is_finite()) {
            return Err(format!("acceleration at row {} is {a}: must be finite", i + 1));
        }
        let mut vel = vec![0.0; time.len()];
        let mut pos = vec![0.0; time.len()];
        vel[0] = initial_velocity;
        pos[0] = initial_velocity * time[0];
        for i in 0..time.len() - 1 {
            let h = time[i + 1] - time[i];
            let k = (acc[i + 1] - acc[i]) / h;
            vel[i + 1] = vel[i] + acc[i] * h + 0.5 * k * h * h;
            pos[i + 1] = pos[i] + vel[i] * h + 0.5 * acc[i] * h * h + k * h * h * h / 6.0;
        }
        Ok(Self { time, acc, vel, pos, initial_velocity })
    }

    /// Reads a CSV with a header: `time_s` and one of `acceleration_m_s2` (downward positive),
    /// `acceleration_g` (downward positive, in g) or `deceleration_g` (a drop tower's usual
    /// record: positive = slowing the downward motion). `#` starts a comment line.
    ///
    /// A hostile file is refused naming the file, the line (of the file, comments counted) and
    /// the rule: larger than [`seat_config::textfile::MAX_FLOOR_CSV_BYTES`] (by its size, before
    /// reading), invalid UTF-8, more than [`MAX_FLOOR_SAMPLES`] samples, a value that is not a
    /// finite number (NaN, inf: line and column), a time that repeats or goes back. A UTF-8
    /// byte-order mark and CRLF line ends are read.
    pub fn from_csv(path: &std::path::Path, initial_velocity: f64) -> Result<Self, ExcitationError> {
        use seat_config::textfile::{line_col, read_text, MAX_FLOOR_CSV_BYTES};
        let file = path.display().to_string();
        let err = |msg: String| ExcitationError::Csv { file: file.clone(), msg };
        let text = read_text(path, "floor CSV", MAX_FLOOR_CSV_BYTES)?;
        let bytes = text.as_bytes();
        // Where a record really starts: csv's position can be the `\n` of a CRLF or a comment
        // line before it. Lines are counted onward from the last record (linear in the file).
        let record_start = |pos: Option<&csv::Position>| {
            let mut at = pos.map_or(0, |p| p.byte() as usize).min(bytes.len());
            loop {
                while at < bytes.len() && matches!(bytes[at], b'\r' | b'\n') {
                    at += 1;
                }
                if bytes.get(at) != Some(&b'#') {
                    return at;
                }
                at = bytes[at..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| at + i + 1);
            }
        };
        let csv_err = |e: csv::Error| match e.position() {
            Some(p) => {
                let line = line_col(bytes, record_start(Some(p))).0;
                match e.kind() {
                    csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
                        err(format!("line {line}: {len} field(s) where the header has {expected_len}: every row needs all its columns"))
                    }
                    _ => err(format!("line {line}: {e}")),
                }
            }
            None => err(e.to_string()),
        };
        let mut counted = (0usize, 1usize);
        let mut line_at = |at: usize| {
            let at = at.max(counted.0);
            counted = (at, counted.1 + bytes[counted.0..at].iter().filter(|&&b| b == b'\n').count());
            counted.1
        };
        let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(bytes);
        let headers = rdr.headers().map_err(csv_err)?.clone();
        let col = |name: &str| headers.iter().position(|h| h == name);
        let t_col = col("time_s").ok_or_else(|| err("missing column `time_s`".into()))?;
        let (a_col, scale) = if let Some(c) = col("acceleration_m_s2") {
            (c, 1.0)
        } else if let Some(c) = col("acceleration_g") {
            (c, seat_config::G)
        } else if let Some(c) = col("deceleration_g") {
            (c, -seat_config::G)
        } else {
            return Err(err("need one of the columns `acceleration_m_s2`, `acceleration_g`, `deceleration_g`".into()));
        };
        let (mut time, mut acc) = (Vec::new(), Vec::new());
        let mut prev_line = 0;
        let mut rec = csv::StringRecord::new();
        while rdr.read_record(&mut rec).map_err(csv_err)? {
            let start = record_start(rec.position());
            let line = line_at(start);
            if time.len() == MAX_FLOOR_SAMPLES {
                return Err(err(format!("line {line}: more than {MAX_FLOOR_SAMPLES} samples: allowed at most {MAX_FLOOR_SAMPLES}")));
            }
            let num = |c: usize| -> Result<f64, ExcitationError> {
                let name = &headers[c];
                // The column of field c in the raw line (fields split at commas, as written).
                let raw = text[start..].split(['\n', '\r']).next().unwrap_or("");
                let skip: usize = raw.split(',').take(c).map(|f| f.len() + 1).sum();
                let lead = raw.get(skip..).map_or(0, |f| f.len() - f.trim_start().len());
                let at = format!("line {line}, column {}", skip + lead + 1);
                let s = rec.get(c).unwrap_or("");
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    Ok(v) => Err(err(format!("{at}: `{name}` is {v}: must be a finite number"))),
                    Err(_) => Err(err(format!("{at}: `{name}` is not a number: {s:?}"))),
                }
            };
            let t = num(t_col)?;
            if let Some(&before) = time.last() {
                if !(t > before) {
                    return Err(err(format!(
                        "line {line}: time {t} s repeats or goes back (after {before} s at line {prev_line}): times must increase strictly"
                    )));
                }
            } else if t < 0.0 {
                return Err(err(format!("line {line}: time {t} s: the first time must be >= 0 s")));
            }
            time.push(t);
            acc.push(scale * num(a_col)?);
            prev_line = line;
        }
        Self::new(time, acc, initial_velocity).map_err(err)
    }

    pub fn initial_velocity(&self) -> f64 {
        self.initial_velocity
    }

    /// Δv of the pulse: the initial velocity less the velocity at the last sample, m/s.
    pub fn velocity_change(&self) -> f64 {
        self.initial_velocity - self.vel[self.vel.len() - 1]
    }

    /// When the recorded pulse's Δv and the configured sink rate (the initial velocity) differ by
    /// more than 5%, why: the floor then does not come to rest (Δv < v0) or reverses (Δv > v0),
    /// usually a wrong sink rate, a missing pre-trigger offset or a clipped record.
    pub fn velocity_change_mismatch(&self) -> Option<String> {
        let (dv, v0) = (self.velocity_change(), self.initial_velocity);
        ((dv - v0).abs() > 0.05 * v0.abs().max(1e-3)).then(|| {
            format!(
                "the floor pulse's velocity change {dv:.3} m/s differs from the sink rate {v0:.3} m/s by {:.1}%: the floor ends at {:.3} m/s, not at rest",
                100.0 * (dv - v0) / v0.abs().max(1e-3),
                v0 - dv
            )
        })
    }

    /// Last sample time, s.
    pub fn end_time(&self) -> f64 {
        *self.time.last().unwrap()
    }

    fn at(&self, t: f64) -> FloorMotion {
        if t <= self.time[0] {
            return FloorMotion { position: self.initial_velocity * t, velocity: self.initial_velocity, acceleration: 0.0 };
        }
        let n = self.time.len();
        let i = self.time.partition_point(|&ti| ti <= t).saturating_sub(1);
        if i >= n - 1 {
            let s = t - self.time[n - 1];
            return FloorMotion { position: self.pos[n - 1] + self.vel[n - 1] * s, velocity: self.vel[n - 1], acceleration: 0.0 };
        }
        let h = self.time[i + 1] - self.time[i];
        let k = (self.acc[i + 1] - self.acc[i]) / h;
        let s = t - self.time[i];
        FloorMotion {
            position: self.pos[i] + self.vel[i] * s + 0.5 * self.acc[i] * s * s + k * s * s * s / 6.0,
            velocity: self.vel[i] + self.acc[i] * s + 0.5 * k * s * s,
            acceleration: self.acc[i] + k * s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_sine_brings_the_floor_to_rest_at_ts() {
        let e = Excitation::HalfSine { sink_rate: 6.71, duration: 0.03 };
        let m0 = e.at(0.0);
        assert_eq!((m0.position, m0.velocity, m0.acceleration), (0.0, 6.71, 0.0));
        let end = e.at(0.03);
        assert!(end.velocity.abs() < 1e-12);
        assert!((end.position - 6.71 * 0.03 / 2.0).abs() < 1e-12);
        // Peak deceleration π v0 / (2 t_s) at t_s / 2: 351.3 m/s² = 35.8 g at 6.71 m/s.
        let mid = e.at(0.015);
        assert!((mid.acceleration + std::f64::consts::PI * 6.71 / 0.06).abs() < 1e-9);
        let after = e.at(0.1);
        assert_eq!((after.velocity, after.acceleration), (0.0, 0.0));
    }

    #[test]
    fn derivatives_are_consistent() {
        // Central differences of position/velocity match velocity/acceleration for every kind.
        let table = FloorTable::new(vec![0.0, 0.01, 0.02, 0.04], vec![0.0, -300.0, -100.0, 0.0], 5.0).unwrap();
        let kinds = [
            Excitation::HalfSine { sink_rate: 8.0, duration: 0.03 },
            Excitation::Triangle { sink_rate: 8.0, duration: 0.031 },
            Excitation::Sinusoid { amplitude: 0.0254, frequency: 3.0 },
            Excitation::Sweep { amplitude: 0.0254, f_start: 0.5, f_end: 20.0, duration: 10.0 },
            Excitation::Table(table),
        ];
        let h = 1e-6;
        for e in &kinds {
            for &t in &[0.004, 0.013, 0.027, 0.035, 0.6] {
                let (a, b, m) = (e.at(t - h), e.at(t + h), e.at(t));
                let scale = 1.0 + m.velocity.abs();
                assert!(((b.position - a.position) / (2.0 * h) - m.velocity).abs() < 1e-6 * scale, "{e:?} at {t}");
                let scale = 1.0 + m.acceleration.abs();
                assert!(((b.velocity - a.velocity) / (2.0 * h) - m.acceleration).abs() < 1e-4 * scale, "{e:?} at {t}");
            }
        }
    }

    #[test]
    fn triangle_meets_the_rotorcraft_rule() {
        // 14 CFR 27.562: 30 ft/s, 30 g reached within 31 ms, as a 62 ms triangle.
        let (v0, tt) = (9.144, 0.062);
        let e = Excitation::Triangle { sink_rate: v0, duration: tt };
        let peak = e.at(0.031);
        assert!((peak.acceleration + 2.0 * v0 / tt).abs() < 1e-9 && -peak.acceleration / seat_config::G > 30.0);
        assert!((peak.velocity - v0 / 2.0).abs() < 1e-12);
        let end = e.at(tt);
        assert!(end.velocity.abs() < 1e-12 && (end.position - v0 * tt / 2.0).abs() < 1e-12);
        assert_eq!(e.at(0.1), FloorMotion { position: v0 * tt / 2.0, velocity: 0.0, acceleration: 0.0 });
        assert!((e.nominal_peak_acceleration() - 2.0 * v0 / tt).abs() < 1e-9);
        // Sampled into a table, the same pulse gives Δv = v0 (no warning); told 20% too fast, it warns.
        let time: Vec<f64> = (0..=620).map(|i| i as f64 * 1e-4).collect();
        let acc: Vec<f64> = time.iter().map(|&t| e.at(t).acceleration).collect();
        let t = FloorTable::new(time.clone(), acc.clone(), v0).unwrap();
        assert!((t.velocity_change() - v0).abs() < 1e-9 && t.velocity_change_mismatch().is_none());
        let w = FloorTable::new(time, acc, 1.2 * v0).unwrap().velocity_change_mismatch().unwrap();
        assert!(w.contains("9.144 m/s") && w.contains("10.973 m/s") && w.contains("-16.7%"), "{w}");
    }

    #[test]
    fn table_reproduces_a_sampled_half_sine() {
        let exact = Excitation::HalfSine { sink_rate: 6.71, duration: 0.03 };
        let n = 3001;
        let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.03 / (n - 1) as f64).collect();
        let acc: Vec<f64> = time.iter().map(|&t| exact.at(t).acceleration).collect();
        let table = Excitation::Table(FloorTable::new(time, acc, 6.71).unwrap());
        for &t in &[0.01, 0.03, 0.05] {
            let (a, b) = (exact.at(t), table.at(t));
            assert!((a.velocity - b.velocity).abs() < 1e-6, "v at {t}");
            // Linear interpolation of a 10 µs-sampled sine leaves ~1e-6 m/s of velocity at t_s, which
            // grows into ~2e-8 m by 50 ms.
            assert!((a.position - b.position).abs() < 1e-7, "z at {t}: {} vs {}", a.position, b.position);
        }
    }

    #[test]
    fn table_rejects_bad_rows() {
        assert!(FloorTable::new(vec![0.0, 0.0], vec![1.0, 2.0], 0.0).unwrap_err().contains("increase"));
        assert!(FloorTable::new(vec![0.0, 1.0], vec![1.0, f64::NAN], 0.0).unwrap_err().contains("row 2"));
    }

    #[test]
    fn csv_in_g_is_read_with_sign() {
        let dir = std::env::temp_dir().join(format!("floor-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("pulse.csv");
        std::fs::write(&p, "# drop tower\ntime_s,deceleration_g\n0,0\n0.01,10\n0.02,0\n").unwrap();
        let t = FloorTable::from_csv(&p, 3.0).unwrap();
        let m = Excitation::Table(t).at(0.01);
        assert!((m.acceleration + 10.0 * seat_config::G).abs() < 1e-9);
        // Velocity lost by 0.01 s: area of the ramp = 0.5 * 0.01 * 10 g.
        assert!((m.velocity - (3.0 - 0.05 * seat_config::G)).abs() < 1e-9);
        std::fs::write(&p, "time_s,accel\n0,0\n").unwrap();
        let e = FloorTable::from_csv(&p, 0.0).unwrap_err().to_string();
        assert!(e.contains("acceleration_m_s2"), "{e}");
    }

    fn csv_file(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("floor-csv-hostile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    fn csv_err(name: &str, bytes: &[u8]) -> (String, String) {
        let p = csv_file(name, bytes);
        (FloorTable::from_csv(&p, 1.0).unwrap_err().to_string(), p.display().to_string())
    }

    #[test]
    fn hostile_csv_nan_inf_and_times_name_the_line() {
        for (name, text, want) in [
            (
                "nan.csv",
                "time_s,acceleration_m_s2\n0,0\n0.01,NaN\n0.02,0\n",
                "line 3, column 6: `acceleration_m_s2` is NaN: must be a finite number",
            ),
            (
                "inf.csv",
                "# drop 7\n\ntime_s , acceleration_g\n0, 0\n0.01,  -inf\n",
                "line 5, column 8: `acceleration_g` is -inf: must be a finite number",
            ),
            ("nan_time.csv", "time_s,deceleration_g\n0,0\nnan,1\n", "line 3, column 1: `time_s` is NaN: must be a finite number"),
            ("word.csv", "time_s,deceleration_g\n0,0\n0.01,x1\n", "line 3, column 6: `deceleration_g` is not a number: \"x1\""),
            (
                "repeat.csv",
                "time_s,acceleration_m_s2\r\n0,0\r\n# note\r\n0.01,1\r\n0.01,2\r\n",
                "line 5: time 0.01 s repeats or goes back (after 0.01 s at line 4): times must increase strictly",
            ),
            (
                "back.csv",
                "# a\n# b\ntime_s,acceleration_m_s2\n0,0\n0.02,1\n0.01,2\n",
                "line 6: time 0.01 s repeats or goes back (after 0.02 s at line 5): times must increase strictly",
            ),
            ("neg.csv", "time_s,acceleration_m_s2\n-1,0\n0,1\n", "line 2: time -1 s: the first time must be >= 0 s"),
            (
                "ragged.csv",
                "time_s,acceleration_m_s2\r\n0,0\r\n#\r\n0.01\r\n",
                "line 4: 1 field(s) where the header has 2: every row needs all its columns",
            ),
        ] {
            let (e, f) = csv_err(name, text.as_bytes());
            assert!(e.starts_with(&format!("floor CSV {f}: {want}")), "{name}: {e}");
        }
    }

    #[test]
    fn hostile_csv_size_utf8_bom_and_crlf() {
        let p = csv_file("huge.csv", b"");
        std::fs::File::options().write(true).open(&p).unwrap().set_len(1 << 30).unwrap();
        let t = std::time::Instant::now();
        let e = FloorTable::from_csv(&p, 1.0).unwrap_err().to_string();
        std::fs::remove_file(&p).unwrap();
        assert!(t.elapsed().as_millis() < 100, "{:?}", t.elapsed());
        assert_eq!(
            e,
            format!(
                "floor CSV {}: 1073741824 bytes is larger than the limit of 67108864 bytes (64 MiB); refused before reading",
                p.display()
            )
        );
        let (e, f) = csv_err("latin1.csv", b"time_s,acceleration_m_s2\n0,0\n0.01,1\xff\n");
        assert_eq!(e, format!("floor CSV {f}: line 3, column 7 (byte offset 35): invalid UTF-8 (the file must be UTF-8 text)"));
        // BOM and CRLF: the same table as the plain file.
        let plain = FloorTable::from_csv(&csv_file("plain.csv", b"time_s,deceleration_g\n0,0\n0.01,10\n0.02,0\n"), 3.0).unwrap();
        let bom = b"\xEF\xBB\xBF# drop\r\ntime_s,deceleration_g\r\n0,0\r\n0.01,10\r\n0.02,0\r\n";
        assert_eq!(FloorTable::from_csv(&csv_file("bom.csv", bom), 3.0).unwrap(), plain);
        let bom_header = b"\xEF\xBB\xBFtime_s,deceleration_g\r\n0,0\r\n0.01,10\r\n0.02,0";
        assert_eq!(FloorTable::from_csv(&csv_file("bom2.csv", bom_header), 3.0).unwrap(), plain);
        // More samples than a table holds: refused at the first one too many.
        let mut big = String::from("time_s,acceleration_m_s2\n");
        for i in 0..=MAX_FLOOR_SAMPLES {
            big.push_str(&format!("{i},0\n"));
        }
        let (e, _) = csv_err("many.csv", big.as_bytes());
        assert!(e.ends_with("line 1000002: more than 1000000 samples: allowed at most 1000000"), "{e}");
    }
}
