#!/usr/bin/env python3
"""Independent high-precision reference values for mr_control's tests.

Evaluates the *plain* formulas of Choi & Wereley (2005), Eqs. 22-24 and 30, with
mpmath at 60 significant digits on the exact binary values of the f64 inputs, and
prints them rounded to the nearest f64 (repr). Run: python3 tools/reference.py
"""
from mpmath import mp, mpf, sqrt, tanh, fabs

mp.dps = 60

K1, C1, M, L1, L2, D = mpf(22600.0), mpf(750.0), mpf(76.6), mpf(7.5), mpf(65.0), mpf(3.0)


def sontag(psi, lg):
    psi, lg = mpf(psi), mpf(lg)
    if lg == 0:
        return mpf(0), mpf(0)
    q = lg * lg
    p = (psi + sqrt(psi * psi + q * q)) / q
    return p, -p * lg


def lie(x1, x2, w1, w2):
    x1, x2, w1, w2 = map(mpf, (x1, x2, w1, w2))
    s = x1 + x2
    lf = 2 * x1 * x2 + x2 ** 2 + s * (-(K1 / M) * x1 - (C1 / M) * x2)
    lg = -s * tanh(((x2 - w2) + L1 * (x1 - w1)) * L2) / M
    ld1 = s * K1 / M
    ld2 = s * C1 / M
    delta = D * (fabs(x1) + fabs(x2))
    psi = lf + fabs(ld1) * delta + fabs(ld2) * delta
    p, up = sontag(psi, lg)
    return dict(lf_v=lf, lg_v=lg, ld1_v=ld1, ld2_v=ld2, psi=psi, p=p, u_p=up)


STATES = {
    "A crash, seat faster than floor": (0.05, 6.7, 0.03, 3.0),
    "B seat slower than floor (LgV > 0)": (0.01, 0.5, 0.02, 1.0),
    "C x1+x2 ~ 0, Psi < 0, tiny LgV": (0.02, -0.01999, 0.0199, -0.0195),
}

SONTAG = [
    (1.0, 1.0), (-1.0, 1.0), (0.0, -2.0), (1e10, 1e-6), (-1e10, 1e-6), (-1e10, -1e-6),
    (4.1e4, -0.088), (-50.0, 0.3), (1e200, 1e100), (-1e200, 1e100), (1e-200, -1e-100),
    (-1e-200, 1e-100), (3.0, 1e-170), (-3.0, -1e-170), (1e-300, 1e150), (-1e300, 1e-100),
]

if __name__ == "__main__":
    for name, st in STATES.items():
        print(f"// {name}: x1, x2, w1, w2 = {st}")
        for k, v in lie(*st).items():
            print(f"//   {k} = {float(v)!r}")
    print("// sontag (psi, lg_v) -> (p, u_p)")
    for psi, lg in SONTAG:
        p, up = sontag(psi, lg)
        print(f"    ({psi!r}, {lg!r}, {float(p)!r}, {float(up)!r}),")
