//! The native half of the Python module `seat_testbed` (`seat_testbed._native`): runs a
//! `seat-testbed` command line through the CLI's own parser and studies with the GIL released,
//! and hands back exactly what the CLI prints with `--format json`. The keyword arguments are
//! turned into that command line in `python/seat_testbed/__init__.py`, from [`options`].

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

/// One time history as the bytes of native-endian f64 (numpy.frombuffer reads them, no copy
/// through Python floats).
fn f64_bytes<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyBytes> {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_ne_bytes()).collect();
    PyBytes::new(py, &bytes)
}

/// `seat-testbed ARGS... --format json`: (its stdout, the shock runs' histories when
/// `histories`). A usage error (a flag's value out of range, an unknown flag) is a ValueError
/// carrying the CLI's message; a failed run a RuntimeError.
#[pyfunction]
#[pyo3(signature = (args, histories = false))]
fn run(py: Python<'_>, args: Vec<String>, histories: bool) -> PyResult<(String, Py<PyDict>)> {
    let captured = py.allow_threads(|| seat_testbed::run_captured(&args, histories)).map_err(|e| match e {
        seat_testbed::Failure::Usage(m) => PyValueError::new_err(m),
        seat_testbed::Failure::Run(m) => PyRuntimeError::new_err(m),
    })?;
    let out = PyDict::new(py);
    for (suspension, h, masses) in &captured.histories {
        let d = PyDict::new(py);
        d.set_item("time", f64_bytes(py, &h.time))?;
        d.set_item("stroke", f64_bytes(py, &h.stroke))?;
        d.set_item("yield_force", f64_bytes(py, &h.damper_yield_force))?;
        d.set_item("yield_force_command", f64_bytes(py, &h.yield_force_command))?;
        d.set_item("floor_acceleration", f64_bytes(py, &h.floor_acceleration))?;
        let (acc, force) = (PyDict::new(py), PyDict::new(py));
        for (i, name) in seat_sim::SEGMENTS.iter().enumerate() {
            acc.set_item(*name, f64_bytes(py, &h.acceleration[i]))?;
            // The paper's segment force: M_i times the deceleration -z̈_i (compression > 0).
            let f: Vec<f64> = h.acceleration[i].iter().map(|a| -masses[i] * a).collect();
            force.set_item(*name, f64_bytes(py, &f))?;
        }
        d.set_item("acceleration", acc)?;
        d.set_item("force", force)?;
        out.set_item(suspension.name(), d)?;
    }
    Ok((captured.json, out.unbind()))
}

/// The JSON texts of a study's `--shard I/N` runs for every I, joined into the unsharded
/// study's JSON text (`seat-testbed merge`); a ValueError names a missing, doubled or foreign
/// share.
#[pyfunction]
fn merge(py: Python<'_>, shares: Vec<String>) -> PyResult<String> {
    let labelled: Vec<(String, String)> = shares.into_iter().enumerate().map(|(i, t)| (format!("share #{i}"), t)).collect();
    py.allow_threads(|| seat_testbed::merge_shares(&labelled)).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Parses `seat-testbed ARGS... --format json` as the CLI does, without running it: a
/// ValueError carries the CLI's message for a value out of its flag's range.
#[pyfunction]
fn check(args: Vec<String>) -> PyResult<()> {
    seat_testbed::check_study(&args).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The options of subcommand `command` as the CLI declares them: (long name, takes a value),
/// the global ones (`--config`, `--out`) included; `--format` is the module's to set.
#[pyfunction]
fn options(command: &str) -> PyResult<Vec<(String, bool)>> {
    let cli = seat_testbed::cli_command();
    let sub = cli.find_subcommand(command).ok_or_else(|| PyValueError::new_err(format!("no study `{command}`")))?;
    let globals = cli.get_arguments().filter(|a| a.is_global_set());
    Ok(sub
        .get_arguments()
        .chain(globals)
        .filter_map(|a| Some((a.get_long()?.to_string(), a.get_action().takes_values())))
        .filter(|(long, _)| long != "format" && long != "dump-config" && long != "help")
        .collect())
}

#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(options, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    Ok(())
}
