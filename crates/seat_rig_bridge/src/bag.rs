//! `--bag DIR`: a recorded run (the plant's rosbag2 directory) replayed into a controller, what a
//! lab does with `ros2 bag play` to re-test a controller change on yesterday's drop. Its
//! `seat/state`s go out again in order; the controller's answers are set beside the commands
//! the bag recorded for the same states.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use seat_msgs::msg::{SeatState, YieldForceCommand};

/// What a bag holds for a replay: its states in seq order with their log times (ns), and the
/// command recorded for each state seq (the last one: a lockstep re-send is answered the same).
pub struct Recorded {
    pub mcap: PathBuf,
    pub states: Vec<(u64, SeatState)>,
    pub commands: BTreeMap<u64, YieldForceCommand>,
}

/// The bag's MCAP: the file metadata.yaml lists first, else the one `*.mcap` in `dir`.
fn mcap_of(dir: &Path) -> Result<PathBuf, String> {
    let yaml = dir.join("metadata.yaml");
    if let Ok(text) = std::fs::read_to_string(&yaml) {
        // `relative_file_paths:` then `    - name_0.mcap` (rosbag2's layout; no YAML parser needed
        // for one list item).
        let mut lines = text.lines().skip_while(|l| l.trim() != "relative_file_paths:");
        if let Some(first) = lines.nth(1).and_then(|l| l.trim().strip_prefix("- ")) {
            return Ok(dir.join(first.trim()));
        }
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("--bag {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(format!("--bag {}: no metadata.yaml and no .mcap file (a bag directory is expected)", dir.display())),
        n => Err(format!("--bag {}: no metadata.yaml and {n} .mcap files: which one is the run?", dir.display())),
    }
}

/// Reads the states and commands of the bag in `dir` (topics ending in `seat/state` and
/// `seat/yield_force_command`, any namespace).
pub fn read(dir: &Path) -> Result<Recorded, String> {
    let mcap = mcap_of(dir)?;
    let bytes = std::fs::read(&mcap).map_err(|e| format!("{}: {e}", mcap.display()))?;
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| format!("{}: {e}", mcap.display()))?;
    let (mut states, mut commands) = (Vec::new(), BTreeMap::new());
    for m in stream {
        let m = m.map_err(|e| format!("{}: {e} (a killed plant's bag: `seat-testbed bag repair` it first)", mcap.display()))?;
        let topic = m.channel.topic.as_str();
        let bad = |e: seat_msgs::cdr::CdrError| format!("{}: {topic} at {} ns: {e}", mcap.display(), m.log_time);
        if topic.ends_with(seat_msgs::topics::SEAT_STATE) {
            states.push((m.log_time, seat_msgs::cdr::decode::<SeatState>(&m.data).map_err(bad)?));
        } else if topic.ends_with(seat_msgs::topics::YIELD_FORCE_COMMAND) {
            let c: YieldForceCommand = seat_msgs::cdr::decode(&m.data).map_err(bad)?;
            commands.insert(c.state_seq, c);
        }
    }
    states.sort_by_key(|(_, s)| s.seq);
    states.dedup_by_key(|(_, s)| s.seq);
    if states.is_empty() {
        return Err(format!("{}: no seat/state message to replay", mcap.display()));
    }
    if states[0].1.seq != 0 {
        return Err(format!("{}: the first state is seq {}, not 0 (the start of a run)", mcap.display(), states[0].1.seq));
    }
    Ok(Recorded { mcap, states, commands })
}

/// One row of the answers file of a bag replay.
#[derive(Debug, serde::Serialize)]
pub struct AnswerRow {
    pub time_s: f64,
    pub state_seq: u64,
    /// The controller's answer now (None: unanswered).
    pub yield_force_n: Option<f64>,
    pub desired_force_n: Option<f64>,
    /// The command the bag recorded for this state (None: none recorded).
    pub recorded_yield_force_n: Option<f64>,
    /// yield_force_n - recorded_yield_force_n.
    pub difference_n: Option<f64>,
}

/// The comparison of a replay's answers with a reference: the recorded commands (`--bag`) or
/// the offline answers (`--drop`).
#[derive(Debug, Default, PartialEq, serde::Serialize)]
pub struct Comparison {
    pub states: usize,
    pub answered: usize,
    /// Answers equal to the reference to the bit.
    pub identical: usize,
    /// The largest |answer - reference| over the states both have, N.
    pub max_abs_difference_n: f64,
}

/// One row per state replayed, and the comparison.
pub fn compare(r: &Recorded, answers: &BTreeMap<u64, YieldForceCommand>) -> (Vec<AnswerRow>, Comparison) {
    let mut cmp = Comparison { states: r.states.len(), ..Default::default() };
    let rows = r
        .states
        .iter()
        .map(|(_, s)| {
            let now = answers.get(&s.seq);
            let then = r.commands.get(&s.seq).map(|c| c.yield_force);
            let difference = now.zip(then).map(|(a, b)| a.yield_force - b);
            cmp.answered += now.is_some() as usize;
            if let (Some(a), Some(b), Some(d)) = (now, then, difference) {
                cmp.identical += (a.yield_force.to_bits() == b.to_bits()) as usize;
                cmp.max_abs_difference_n = cmp.max_abs_difference_n.max(d.abs());
            }
            AnswerRow {
                time_s: s.header.stamp.as_secs_f64(),
                state_seq: s.seq,
                yield_force_n: now.map(|c| c.yield_force),
                desired_force_n: now.map(|c| c.desired_force),
                recorded_yield_force_n: then,
                difference_n: difference,
            }
        })
        .collect();
    (rows, cmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(seq: u64, f: f64) -> YieldForceCommand {
        YieldForceCommand { state_seq: seq, yield_force: f, ..Default::default() }
    }

    #[test]
    fn answers_are_compared_to_the_bit_with_the_recorded_commands() {
        let states = (0..3).map(|k| (k * 100_000, SeatState { seq: k, ..Default::default() })).collect();
        let r = Recorded {
            mcap: PathBuf::new(),
            states,
            commands: [cmd(0, 1.0), cmd(1, 2.0), cmd(2, 3.0)].into_iter().map(|c| (c.state_seq, c)).collect(),
        };
        let answers = [cmd(0, 1.0), cmd(2, 3.5)].into_iter().map(|c| (c.state_seq, c)).collect();
        let (rows, c) = compare(&r, &answers);
        assert_eq!(c, Comparison { states: 3, answered: 2, identical: 1, max_abs_difference_n: 0.5 });
        assert_eq!((rows[1].yield_force_n, rows[1].recorded_yield_force_n, rows[1].difference_n), (None, Some(2.0), None));
        assert_eq!(rows[2].difference_n, Some(0.5));
    }
}
