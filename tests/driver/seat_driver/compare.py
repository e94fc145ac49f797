"""Comparing crash measures (plant reports, CLI JSON, InjuryAssessment messages)."""
import json


def rel_diff(a, b):
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def measures(report):
    """The crash measures of a plant report / CLI suspension entry as a flat {name: float}."""
    m = {}
    for seg, p in report["peaks"].items():
        m[f"peaks.{seg}.decel_g"] = p["decel_g"]
        m[f"peaks.{seg}.time_s"] = p["time_s"]
    for k, v in report["forces_kN"].items():
        m[f"forces_kN.{k}"] = v
    m["hic15"] = report["hic15"]
    m["hic15_t1"], m["hic15_t2"] = report["hic15_window_s"]
    m["max_stroke_m"] = report["max_stroke_m"]
    m["end_stop.hit"] = float(report["end_stop"]["hit"])
    m["end_stop.time_s"] = report["end_stop"]["time_s"] if report["end_stop"]["time_s"] is not None else float("nan")
    return m


def assert_measures_close(got, want, rtol, what):
    g, w = measures(got), measures(want)
    bad = {k: (g[k], w[k]) for k in w
           if not (g[k] == w[k] or (g[k] != g[k] and w[k] != w[k]) or rel_diff(g[k], w[k]) <= rtol)}
    assert not bad, f"{what}: measures differ beyond {rtol} relative: {json.dumps(bad)}"
    return max((rel_diff(g[k], w[k]) for k in w if g[k] == g[k]), default=0.0)


def assessment_measures(msg):
    """The same flat measures from a seat_msgs/InjuryAssessment (forces N -> kN as the CLI)."""
    m = {}
    for seg in ("seat", "pelvis", "upper_torso", "viscera", "head"):
        p = getattr(msg, seg)
        m[f"peaks.{seg}.decel_g"] = p.peak_deceleration
        m[f"peaks.{seg}.time_s"] = p.time
    m["forces_kN.pelvis"] = msg.pelvis_force.value / 1000.0
    m["forces_kN.upper_torso_compression"] = msg.upper_torso_compression.value / 1000.0
    m["forces_kN.upper_torso_tension"] = msg.upper_torso_tension.value / 1000.0
    m["forces_kN.viscera"] = msg.viscera_force.value / 1000.0
    m["hic15"] = msg.hic15.value
    m["hic15_t1"], m["hic15_t2"] = msg.hic15_t1, msg.hic15_t2
    m["max_stroke_m"] = msg.max_stroke
    m["end_stop.hit"] = float(msg.end_stop_hit)
    m["end_stop.time_s"] = msg.end_stop_time
    return m


def assert_flat_close(g, w, rtol, what):
    bad = {k: (g[k], w[k]) for k in w
           if not (g[k] == w[k] or (g[k] != g[k] and w[k] != w[k]) or rel_diff(g[k], w[k]) <= rtol)}
    assert not bad, f"{what}: differ beyond {rtol} relative: {json.dumps(bad)}"
    return max((rel_diff(g[k], w[k]) for k in w if g[k] == g[k]), default=0.0)
