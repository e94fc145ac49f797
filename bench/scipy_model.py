#!/usr/bin/env python3
"""The seat model of Choi & Wereley (2005) written plainly with scipy's solve_ivp, as the
benchmark's reference point for the Rust engine (bench/run.sh).

Same equations as crates/seat_physics/src/plant.rs and MODEL-NOTES.md: Eqs. 1-5 with the
unilateral pelvis spring in series with the cushion (Eqs. 7, 9, 11), the upper-torso spring in
its default "stretch_secant" reading (Eq. 10), the MR yield force (Eq. 12), the end-stop (Eq. 13),
and for the semi-active seat the RCLF law (Eqs. 22-30) clipped to [0, F_max] with the first-order
lag of Eq. 32 as an 11th ODE state (the Rust engine instead holds F0 over 0.1 ms control periods;
the two agree to the level reported by `--check`).

Parameters come from the TOML that `seat-testbed config` prints (so both sides run one
configuration). Measures: peaks of |acceleration| on the Rust sample grid (k * time_step),
segment forces, HIC15 (trapezoid, all windows <= 15 ms), transmissibility rms over the
steady state, all as in crates/injury.

Usage: scipy_model.py --config cfg.toml [--rust-shock shock.json] [--sweep-subset 6]
       [--vibration-subset 4] [--rtol 1e-7 --atol 1e-9 --method LSODA]
Prints one JSON object on stdout.
"""
import argparse
import json
import math
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

G = 9.80665
SEGMENTS = ["seat", "pelvis", "upper_torso", "viscera", "head"]
SUSPENSIONS = ["hydraulic", "passive-mr", "semi-active"]


class Model:
    """One suspension's plant (+ controller) with every constant precomputed."""

    def __init__(self, cfg, suspension, gravity):
        self.susp = suspension
        self.m = [cfg["seat"]["mass"], cfg["pelvis"]["mass"], cfg["upper_torso"]["mass"],
                  cfg["viscera"]["mass"], cfg["head"]["mass"]]
        mr = cfg["mr_damper"]
        self.k1 = cfg["spring"]["k1"]
        self.c1 = cfg["hydraulic"]["c1"] if suspension == "hydraulic" else mr["c1"]
        self.lam1, self.lam2 = mr["lambda1"], mr["lambda2"]
        self.f_passive = mr["passive_yield_force"]
        self.f_max, self.tau = mr["max_yield_force"], mr["tau"]
        self.k2c, self.c2c = cfg["cushion"]["k2c"], cfg["cushion"]["c2c"]
        self.k2_coef, self.zeta2 = cfg["pelvis"]["k2_coefficient"], cfg["pelvis"]["zeta"]
        ut = cfg["upper_torso"]
        if ut["k3_reading"] != "stretch_secant":
            raise SystemExit("scipy_model.py implements only k3_reading = stretch_secant")
        self.k3_soft, self.k3_stiff, self.k3_thr, self.zeta3 = ut["k3_soft"], ut["k3_stiff"], ut["k3_threshold"], ut["zeta"]
        self.k4 = cfg["viscera"]["k4"]
        self.c4 = 2 * cfg["viscera"]["zeta"] * math.sqrt(self.m[3] * self.k4)
        self.k5 = cfg["head"]["k5"]
        self.c5 = 2 * cfg["head"]["zeta"] * math.sqrt(self.m[4] * self.k5)
        es = cfg["end_stop"]
        self.z_st, self.k_st1, self.k_st3 = es["free_travel"], es["k_linear"], es["k_cubic"]
        self.g = G if gravity == "static" else 0.0
        # RCLF (Eq. 30) uses the MR damper's C1 and the total mass.
        self.rc_k1, self.rc_c1 = self.k1, mr["c1"]
        self.rc_m = sum(self.m)
        self.delta = cfg["controller"]["delta_gain"]
        self.rest_stroke = 0.0
        self.start = [0.0] * 5
        if self.g:
            self.start = self.static_equilibrium()
            self.rest_stroke = self.start[0]

    # --- elements -------------------------------------------------------------------------
    def cushion(self, q, qd):
        if q < 0.0:
            return 0.0  # pelvis lifted off: K2 = C2 = 0
        k2 = self.k2_coef * q * q
        if k2 == 0.0:
            return 0.0
        c2 = 2 * self.zeta2 * math.sqrt(self.m[1] * k2)
        k2t = k2 * self.k2c / (k2 + self.k2c)
        c2t = c2 * self.c2c / (c2 + self.c2c) if c2 + self.c2c > 0 else 0.0
        return k2t * q + c2t * qd

    def spine(self, d, dd):
        q = -d  # stretch
        if q >= self.k3_thr:
            a, b, c = self.k3_stiff
            k3 = max(a + q * (b + q * c), 0.0)
        else:
            k3 = self.k3_soft
        return k3 * d + 2 * self.zeta3 * math.sqrt(self.m[2] * k3) * dd

    def end_stop(self, s):
        if abs(s) <= self.z_st:
            return 0.0
        e = s - math.copysign(self.z_st, s)
        return self.k_st1 * e + self.k_st3 * e ** 3

    def yield_force(self, f0, s, sd):
        if f0 == 0.0:
            return 0.0
        return f0 * math.tanh((sd + self.lam1 * (s - self.rest_stroke)) * self.lam2)

    def desired_force(self, z1, v1, z0, v0):
        """RCLF u_p (Eqs. 22-30) clipped to [0, F_max]."""
        x1, x2 = z1 - self.start[0], v1
        km, cm = self.rc_k1 / self.rc_m, self.rc_c1 / self.rc_m
        s = x1 + x2
        lf = 2 * x1 * x2 + x2 * x2 + s * (-km * x1 - cm * x2)
        dlt = self.delta * (abs(x1) + abs(x2))
        psi = lf + abs(s * km) * dlt + abs(s * cm) * dlt
        lg = -s * math.tanh(((x2 - v0) + self.lam1 * (x1 - z0)) * self.lam2) / self.rc_m
        if lg == 0.0:
            return 0.0
        a = abs(lg)
        r = psi / a
        h = math.hypot(r, a)
        mag = r + h if psi >= 0 else a * (a / (h - r))  # Sontag, cancellation-free
        u = -mag if lg > 0 else mag
        return min(max(u, 0.0), self.f_max)

    # --- equations of motion -----------------------------------------------------------------
    def accelerations(self, floor, y, f0):
        z0, v0, _ = floor
        z1, z2, z3, z4, z5, v1, v2, v3, v4, v5 = y[:10]
        s, sd = z1 - z0, v1 - v0
        fs = self.k1 * s + self.c1 * sd
        fy = self.yield_force(f0, s, sd)
        fst = self.end_stop(s)
        fc = self.cushion(z2 - z1, v2 - v1)
        fsp = self.spine(z3 - z2, v3 - v2)
        fv = self.k4 * (z3 - z4) + self.c4 * (v3 - v4)
        fn = self.k5 * (z5 - z3) + self.c5 * (v5 - v3)
        m, g = self.m, self.g
        return ((-fs + fc - fy - fst) / m[0] + g, (-fc + fsp) / m[1] + g, (-fsp - fv + fn) / m[2] + g,
                fv / m[3] + g, -fn / m[4] + g)

    def f0_of(self, y):
        if self.susp == "hydraulic":
            return 0.0
        if self.susp == "passive-mr":
            return self.f_passive
        return max(y[10], 0.0)

    def rhs(self, floor_at):
        def f(t, y):
            fl = floor_at(t)
            a = self.accelerations(fl, y, self.f0_of(y))
            out = [y[5], y[6], y[7], y[8], y[9], a[0], a[1], a[2], a[3], a[4]]
            if self.susp == "semi-active":
                out.append((self.desired_force(y[0], y[5], fl[0], fl[1]) - y[10]) / self.tau)
            return out
        return f

    def static_equilibrium(self):
        w = [mi * G for mi in self.m]
        neck = w[4] / self.k5
        visc = -w[3] / self.k4
        spine = brentq(lambda d: self.spine(d, 0.0) - (w[2] + w[3] + w[4]), -0.5, 0.5, xtol=1e-15)
        q = brentq(lambda q: self.cushion(q, 0.0) - (w[1] + w[2] + w[3] + w[4]), 0.0, 1.0, xtol=1e-15)
        s = brentq(lambda s: self.k1 * s + self.end_stop(s) - sum(w), 0.0, 1.0, xtol=1e-15)
        z3 = s + q + spine
        return [s, s + q, z3, z3 - visc, z3 + neck]

    def initial_state(self, v0):
        y = list(self.start) + [v0] * 5
        if self.susp == "semi-active":
            y.append(0.0)  # u_pf(0) = 0
        return y


def half_sine(v0, ts):
    w = math.pi / ts

    def at(t):
        if t <= ts:
            s, c = math.sin(w * t), math.cos(w * t)
            return (0.5 * v0 * (t + s / w), 0.5 * v0 * (1 + c), -0.5 * v0 * w * s)
        return (0.5 * v0 * ts, 0.0, 0.0)
    return at


def sinusoid(a, f):
    w = 2 * math.pi * f

    def at(t):
        s, c = math.sin(w * t), math.cos(w * t)
        return (a * s, a * w * c, -a * w * w * s)
    return at


def integrate(model, floor_at, y0, grid, breaks, opts):
    """solve_ivp over [grid[0], grid[-1]], restarted at each kink of the forcing in `breaks`;
    returns the states on `grid` (10 or 11 rows)."""
    edges = [grid[0]] + [b for b in breaks if grid[0] < b < grid[-1]] + [grid[-1]]
    ys, y = [], y0
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        last = i == len(edges) - 2
        # Each piece also reports its end state, the next piece's start (dropped from output).
        sel = grid[grid >= a] if last else np.append(grid[(grid >= a) & (grid < b)], b)
        sol = solve_ivp(model.rhs(floor_at), (a, b), y, t_eval=sel, **opts)
        if not sol.success:
            raise RuntimeError(sol.message)
        ys.append(sol.y if last else sol.y[:, :-1])
        y = sol.y[:, -1].tolist()
    return np.hstack(ys)


def histories(model, floor_at, grid, Y):
    acc = np.empty((5, grid.size))
    fl = np.empty((3, grid.size))
    for k, t in enumerate(grid):
        f = floor_at(t)
        fl[:, k] = f
        acc[:, k] = model.accelerations(f, Y[:, k], model.f0_of(Y[:, k]))
    return acc, fl


def hic15(t, a_g):
    a = np.abs(a_g)
    c = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(t))])
    best, w = 0.0, 0.015 * (1 + 1e-9)
    for k in range(1, t.size):
        d = t[k:] - t[:-k]
        if d.min() > w:
            break
        v = np.where(d <= w, d * ((c[k:] - c[:-k]) / d) ** 2.5, 0.0)
        best = max(best, float(v.max()))
    return best


def crash(cfg, susp, v0, ts, opts):
    model = Model(cfg, susp, cfg["crash"]["gravity"])
    dt = cfg["numerics"]["time_step"]
    n = round(cfg["crash"]["run_duration"] / dt)
    grid = np.arange(n + 1) * dt
    floor_at = half_sine(v0, ts)
    Y = integrate(model, floor_at, model.initial_state(v0), grid, [ts], opts)
    acc, fl = histories(model, floor_at, grid, Y)
    peaks = {}
    for i, seg in enumerate(SEGMENTS):
        k = int(np.argmax(np.abs(acc[i])))
        peaks[seg] = {"decel_g": float(abs(acc[i, k]) / G), "time_s": float(grid[k])}
    m = model.m
    neck = Y[4] - Y[2]
    ut = np.abs(acc[2])
    comp = ut[neck >= 0]
    tens = ut[neck < 0]
    forces = {
        "pelvis": m[1] * float(np.abs(acc[1]).max()) / 1e3,
        "upper_torso_compression": m[2] * float(comp.max() if comp.size else 0.0) / 1e3,
        "upper_torso_tension": m[2] * float(tens.max() if tens.size else 0.0) / 1e3,
        "viscera": m[3] * float(np.abs(acc[3]).max()) / 1e3,
    }
    return {"peaks": peaks, "forces_kN": forces, "hic15": hic15(grid, acc[4] / G),
            "max_stroke_m": float((Y[0] - fl[0]).max())}


def vibration_point(cfg, susp, f, opts):
    v = cfg["vibration"]
    model = Model(cfg, susp, v["gravity"])
    period = 1.0 / f
    settle = max(math.ceil(v["settle_time"] / period), 2) * period
    total = settle + v["measure_cycles"] * period
    dt = max(cfg["numerics"]["control_period"], cfg["numerics"]["vibration_time_step"])
    n = round(total / dt)
    grid = np.arange(n + 1) * dt
    floor_at = sinusoid(v["amplitude"], f)
    Y = integrate(model, floor_at, model.initial_state(floor_at(0.0)[1]), grid, [], opts)
    # Steady state only: accelerations are evaluated on that part of the grid.
    k0 = int(np.searchsorted(grid, settle - 1e-12))
    acc, fl = histories(model, floor_at, grid[k0:], Y[:, k0:])
    t = grid[k0:]

    def rms(x):
        return math.sqrt(float(np.sum(0.5 * (x[1:] ** 2 + x[:-1] ** 2) * np.diff(t))) / (t[-1] - t[0]))
    floor_rms = rms(fl[2])
    return {"frequency_hz": f, "transmissibility": {seg: rms(acc[i]) / floor_rms for i, seg in enumerate(SEGMENTS)}}


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-12)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--config", required=True, help="TOML printed by `seat-testbed config`")
    ap.add_argument("--rust-shock", help="`seat-testbed shock --v0 6.71 --format json` output, for the agreement report")
    ap.add_argument("--rust-vibration", help="`seat-testbed vibration --format json` output (0.5-20 Hz, 40 points)")
    ap.add_argument("--sweep-subset", type=int, default=6, help="sink rates timed (of 62); time is extrapolated")
    ap.add_argument("--vibration-subset", type=int, default=4, help="frequencies timed (of 40); time is extrapolated")
    ap.add_argument("--method", default="LSODA")
    # The loosest tolerances whose 6.71 m/s peaks still agree with the Rust engine well inside
    # 0.5% (measured: <= 0.2%): tighter ones only make the reference slower.
    ap.add_argument("--rtol", type=float, default=1e-4)
    ap.add_argument("--atol", type=float, default=1e-6)
    a = ap.parse_args()
    with open(a.config, "rb") as fh:
        cfg = tomllib.load(fh)
    opts = {"method": a.method, "rtol": a.rtol, "atol": a.atol}
    ts = cfg["crash"]["duration"]
    out = {"method": a.method, "rtol": a.rtol, "atol": a.atol}

    # Shock is cheap: median of 3 repetitions (the first also pays solve_ivp's first-call cost).
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        shock = {s: crash(cfg, s, 6.71, ts, opts) for s in SUSPENSIONS}
        times.append((time.perf_counter() - t0) * 1e3)
    out["shock_ms"] = sorted(times)[1]
    out["shock_runs"] = 3
    out["shock"] = shock

    rates = [6.1 + 0.1 * i for i in range(62)]
    sub = [rates[round(i * 61 / max(a.sweep_subset - 1, 1))] for i in range(a.sweep_subset)]
    t0 = time.perf_counter()
    for s in SUSPENSIONS:
        for v0 in sub:
            crash(cfg, s, v0, ts, opts)
    el = (time.perf_counter() - t0) * 1e3
    out["sweep_timed_runs"] = len(sub) * 3
    out["sweep_ms"] = el / (len(sub) * 3) * 62 * 3  # extrapolated to 62 x 3 runs
    out["sweep_runs"] = 62 * 3

    freqs = list(np.exp(np.linspace(math.log(0.5), math.log(20.0), 40)))
    fsub = [freqs[round(i * 39 / max(a.vibration_subset - 1, 1))] for i in range(a.vibration_subset)]
    t0 = time.perf_counter()
    vib = {s: [vibration_point(cfg, s, f, opts) for f in fsub] for s in SUSPENSIONS}
    el = (time.perf_counter() - t0) * 1e3
    out["vibration_timed_runs"] = len(fsub) * 3
    # Extrapolated per run; a run's cost grows with its simulated time (settle + 4 cycles), so
    # scale by the simulated seconds of the full set over those of the subset.
    def sim_time(f):
        p = 1.0 / f
        return max(math.ceil(cfg["vibration"]["settle_time"] / p), 2) * p + cfg["vibration"]["measure_cycles"] * p
    scale = sum(sim_time(f) for f in freqs) / sum(sim_time(f) for f in fsub)
    out["vibration_ms"] = el * scale
    out["vibration_runs"] = 40 * 3
    out["vibration"] = vib

    if a.rust_shock:
        with open(a.rust_shock) as fh:
            rust = json.load(fh)["suspensions"]
        agree = {}
        for s in SUSPENSIONS:
            r, p = rust[s], shock[s]
            d = {f"peaks.{seg}.decel_g": rel(p["peaks"][seg]["decel_g"], r["peaks"][seg]["decel_g"]) for seg in SEGMENTS}
            d.update({f"forces_kN.{k}": rel(p["forces_kN"][k], r["forces_kN"][k])
                      for k in ["pelvis", "upper_torso_compression", "viscera"]})
            d["hic15"] = rel(p["hic15"], r["hic15"])
            d["max_stroke_m"] = rel(p["max_stroke_m"], r["max_stroke_m"])
            worst = max(d, key=d.get)
            agree[s] = {"max_rel_diff": d[worst], "worst": worst, "all": d}
        out["agreement_6_71"] = agree
    if a.rust_vibration:
        with open(a.rust_vibration) as fh:
            rust = json.load(fh)["suspensions"]
        agree = {}
        for s in SUSPENSIONS:
            worst = (0.0, "")
            for p in vib[s]:
                r = min(rust[s]["rows"], key=lambda row: abs(row["frequency_hz"] - p["frequency_hz"]))
                for seg in SEGMENTS:
                    d = rel(p["transmissibility"][seg], r["transmissibility"][seg])
                    if d > worst[0]:
                        worst = (d, f"{seg} at {p['frequency_hz']:.2f} Hz")
            agree[s] = {"max_rel_diff": worst[0], "worst": worst[1]}
        out["agreement_vibration"] = agree
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
