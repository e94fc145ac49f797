//! `seat-testbed report DIR` against `seat-testbed shock`: a directory of plant-style reports
//! made from the offline engine's own results must print the very same tables and JSON, and
//! bad directories are refused naming the problem. (The DDS node pair itself is tested by
//! tests/pair, which compares the plant's real reports the same way.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_seat-testbed")).args(args).output().expect("binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seat-testbed-report-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `<s>_report.json` + `<s>.csv` as seat_plant_node does (its own report type, from
/// offline runs of the same crash), and returns what `shock --format json` prints for it.
fn plant_dir(name: &str, v0: &str) -> (PathBuf, serde_json::Value) {
    let o = run(&["shock", "--v0", v0, "--format", "json"]);
    assert!(o.status.success());
    let shock: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let dir = tmpdir(name);
    let cfg = seat_config::Config::default();
    for s in seat_sim::Suspension::ALL {
        let result = seat_studies::offline_run(&cfg, seat_sim::RunSpec::crash(&cfg, s, v0.parse().unwrap(), 0.03)).unwrap();
        let counters = seat_loop::Counters { states_published: 1500, commands_received: 1500, ..Default::default() };
        let summary = seat_loop::OutcomeSummary {
            timing: Default::default(),
            counters,
            fallback_active_at_end: false,
            interrupted: false,
            fallback_times: Default::default(),
            sim_time_s: 0.15,
        };
        let info = seat_loop::RunInfo { mode: seat_loop::Mode::Lockstep, scenario: "crash", wall_time_s: 0.5 };
        let rep = seat_loop::RunReport::new(&info, &summary, &result);
        std::fs::write(dir.join(format!("{}_report.json", s.name())), serde_json::to_string_pretty(&rep).unwrap()).unwrap();
        let csv = std::fs::File::create(dir.join(format!("{}.csv", s.name()))).unwrap();
        result.history.write_csv(csv, 1).unwrap();
    }
    (dir, shock)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn report_prints_the_shock_tables_and_json() {
    let (dir, shock_json) = plant_dir("same", "6.71");
    let table = stdout(&run(&["shock", "--v0", "6.71"]));
    let o = run(&["report", s(&dir)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rep = stdout(&o);
    assert!(rep.starts_with(&table), "report table differs from shock's:\n{rep}\n---\n{table}");
    assert!(rep.contains("Node-pair runs") && rep.contains("semi-active  lockstep period 0.0001 s: states 1500"), "{rep}");

    let figs = dir.join("figs");
    let o = run(&["report", s(&dir), "--format", "json", "--out", s(&figs)]);
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j, shock_json, "report --format json differs from shock --format json");
    let png = std::fs::read(figs.join("fig4_shock_response.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 20_000, "Fig. 4 from the CSVs");
    assert!(figs.join("shock.json").exists());
}

#[test]
fn report_refuses_bad_directories() {
    let empty = tmpdir("empty");
    let o = run(&["report", s(&empty)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no plant report"));

    let o = run(&["report", s(&empty.join("nope"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not a directory"));

    // Two different crashes in one directory cannot make one table.
    let (a, _) = plant_dir("mixed", "6.71");
    let (b, _) = plant_dir("mixed-b", "8.0");
    std::fs::copy(b.join("hydraulic_report.json"), a.join("hydraulic_report.json")).unwrap();
    let o = run(&["report", s(&a)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different crashes"), "{}", String::from_utf8_lossy(&o.stderr));

    // A report whose suspension key does not match its file name.
    let (c, _) = plant_dir("wrongname", "6.71");
    std::fs::rename(c.join("hydraulic_report.json"), c.join("x.json")).unwrap();
    std::fs::copy(c.join("passive-mr_report.json"), c.join("hydraulic_report.json")).unwrap();
    let o = run(&["report", s(&c)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`suspension`"));
}
