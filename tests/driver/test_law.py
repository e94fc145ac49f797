"""The Python law (seat_driver.law) against the Rust one, offline: fed the recorded states of the
reference run, it must give the recorded commands bit for bit (this is what makes the controller
swap a like-for-like replacement)."""
from seat_driver import base, launch, law


def test_python_law_equals_recorded_commands(reference_run):
    d = launch.read_csv(reference_run["csv"])
    r = law.Responder()
    n = len(d["time_s"]) - 1  # the last row has no command of its own (the run ended)
    diffs = []
    for k in range(n):
        sec, ns = base.split_nanos(d["time_s"][k])
        des, y = r.on_state(k, sec + ns * 1e-9, d["seat_position_m"][k], d["seat_velocity_m_s"][k],
                            d["floor_position_m"][k], d["floor_velocity_m_s"][k])
        if (des, y) != (d["desired_force_n"][k], d["yield_force_command_n"][k]):
            diffs.append((k, des, d["desired_force_n"][k], y, d["yield_force_command_n"][k]))
    assert not diffs, f"{len(diffs)} of {n} commands differ, first: {diffs[:3]}"
    # a repeated state gets the same answer without stepping the lag
    assert r.on_state(n - 1, r.last[1], 0.0, 0.0, 0.0, 0.0) == (r.last[2], r.last[3]) and r.repeats == 1


def test_sontag_is_stable_where_the_plain_formula_cancels():
    # Ψ < 0 with a² << |Ψ|: the plain (Ψ + √(Ψ²+a⁴))/a² cancels to 0; the stable form does not.
    psi, lg = -1e10, 1e-3
    assert law.sontag_u(psi, lg) < 0.0 and law.sontag_u(psi, -lg) > 0.0
    assert law.sontag_u(1e300, 1e-300) == -law.F64_MAX
