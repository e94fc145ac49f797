"""The semi-active MR seat law of Choi & Wereley (2005) in Python, as crates/mr_control does it:
RCLF V = x1²/2 + (x1+x2)²/2 (Eq. 29), Lie derivatives (Eq. 30), Ψ (Eq. 24), Sontag's formula in
the cancellation-free form (Eq. 23, law.rs), u_p = -p·LgV clipped to [0, F_max], then the
first-order lag τ integrated exactly over the state stamps (Eq. 32).

Bit-for-bit with the Rust crate where the C library allows: the same operation order, the same
power-of-two scaling (exact), `exp`/`tanh` from libm (Python's math module calls them) and
`hypot` from libm through ctypes (Python's math.hypot has its own algorithm; Rust's f64::hypot
is libm's).
"""
import ctypes
import ctypes.util
import math
from dataclasses import dataclass

_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
_libm.hypot.restype = ctypes.c_double
_libm.hypot.argtypes = (ctypes.c_double, ctypes.c_double)
hypot = _libm.hypot
F64_MAX = 1.7976931348623157e308


@dataclass(frozen=True)
class LawParams:
    """Table 1 defaults (seat_config); total_mass = M1+…+M5 summed in that order."""
    k1: float = 22600.0
    c1: float = 750.0
    masses: tuple = (13.5, 29.0, 21.8, 6.8, 5.5)
    lambda1: float = 7.5
    lambda2: float = 65.0
    delta_gain: float = 3.0
    f_max: float = 1500.0
    tau: float = 0.01

    @property
    def total_mass(self):
        m = 0.0
        for x in self.masses:
            m = m + x
        return m


def saturate(v):
    if v == math.inf:
        return F64_MAX
    if v == -math.inf:
        return -F64_MAX
    return v


def exponent(v):
    """floor(log2|v|) for finite non-zero v."""
    return math.frexp(v)[1] - 1


def sontag_u(psi, lg):
    if lg == 0.0:
        return 0.0
    a = abs(lg)
    r = psi / a
    h = hypot(r, a)
    if psi >= 0.0:
        m = r + h
    else:
        p = a / (h - r)
        m = a * p
    m = saturate(m)
    return -m if lg > 0.0 else m


def tanh_switch(P, x1, x2, w1, w2):
    big = max(abs(x1), abs(x2), abs(w1), abs(w2))
    if big == 0.0:
        return 0.0
    k = exponent(big)
    y1, y2, v1, v2 = (math.ldexp(v, -k) for v in (x1, x2, w1, w2))
    bracket = (y2 - v2) + P.lambda1 * (y1 - v1)
    return math.tanh(math.ldexp(bracket * P.lambda2, k))


def u_p(P, x1, x2, w1, w2):
    """Unclipped u_p = -p·LgV at seat (x1, x2) and floor (w1, w2) positions/velocities."""
    sigma = max(abs(x1), abs(x2))
    if sigma == 0.0:
        return 0.0
    k = exponent(sigma)
    y1, y2 = math.ldexp(x1, -k), math.ldexp(x2, -k)
    M = P.total_mass
    km = P.k1 / M
    cm = P.c1 / M
    s = y1 + y2
    lf = 2.0 * y1 * y2 + y2 * y2 + s * (-km * y1 - cm * y2)
    ld1 = s * km
    ld2 = s * cm
    delta = P.delta_gain * (abs(y1) + abs(y2))
    psi = lf + abs(ld1) * delta + abs(ld2) * delta
    th = tanh_switch(P, x1, x2, w1, w2)
    lg = -s * th / M
    return saturate(math.ldexp(sontag_u(psi, lg), k))


def clip(u, f_max):
    if math.isnan(u) or u <= 0.0:
        return 0.0
    return f_max if u > f_max else u


class Controller:
    """law → clip → lag; `step(t, x1, x2, w1, w2)` -> (desired_force, yield_force)."""

    def __init__(self, params=None):
        self.P = params or LawParams()
        self.state = 0.0
        self.last_time = None

    def step(self, t, x1, x2, w1, w2):
        desired = clip(u_p(self.P, x1, x2, w1, w2), self.P.f_max)
        if self.last_time is not None:
            dt = t - self.last_time
            if dt < 0.0:
                raise ValueError(f"stamp {t} went backwards (previous {self.last_time})")
            if dt > 0.0:
                decay = math.exp(-dt / self.P.tau)
                nxt = desired + (self.state - desired) * decay
                lo, hi = (self.state, desired) if self.state <= desired else (desired, self.state)
                self.state = min(max(nxt, lo), hi)
        self.last_time = t
        return desired, self.state


class Responder:
    """What mr_controller_node's responder does per SeatState: seq 0 starts a fresh controller,
    a repeated (seq, stamp) gets the same answer again without stepping the lag."""

    def __init__(self, params=None):
        self.params = params
        self.ctl = Controller(params)
        self.last = None
        self.repeats = 0

    def on_state(self, seq, t, x1, x2, w1, w2):
        if self.last is not None and self.last[0] == seq and self.last[1] == t:
            self.repeats += 1
            return self.last[2], self.last[3]
        if seq == 0:
            self.ctl = Controller(self.params)
        d, y = self.ctl.step(t, x1, x2, w1, w2)
        self.last = (seq, t, d, y)
        return d, y
