"""The Monte Carlo figure: the lumbar-load distribution of the three seats (a histogram per
seat, the 1500 lbf limit marked), from `seat-testbed monte-carlo --format json` (a file or
stdin). Not a test.

    seat-testbed monte-carlo --runs 100000 --format json > mc.json
    .venv/bin/python bench/monte_carlo_figure.py mc.json docs/figures/monte_carlo_lumbar.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

src, png = sys.argv[1], sys.argv[2]
r = json.load(open(src) if src != "-" else sys.stdin)
s = r["spread"]
fig, ax = plt.subplots(figsize=(8, 4.5))
bins = np.linspace(2.0, 9.0, 141)
for seat in r["seats"]:
    name, v = seat["suspension"], np.asarray(seat["lumbar_load_kN"])
    x = r["summary"][name]["lumbar_load_kN"]
    ax.hist(v, bins=bins, histtype="step", linewidth=1.4, density=True,
            label=f"{name}: p50 {x['p50']:.2f}, p95 {x['p95']:.2f} kN, {100 * x['share_above_limit']:.1f}% over")
ax.axvline(r["lumbar_limit_kN"], color="k", linestyle="--", linewidth=1)
ax.text(r["lumbar_limit_kN"] + 0.05, ax.get_ylim()[1] * 0.9, "1500 lbf", fontsize=9)
ax.set_xlabel("peak lumbar load (kN)")
ax.set_ylabel("density")
ax.set_title(f"{r['runs']:,} runs (seed {r['seed']}): cv mass {s['mass_cv']}, duration {s['duration_cv']}, "
             f"sink rate {s['sink_rate_cv']}, F_max {s['max_yield_force_cv']}, tau {s['tau_cv']}", fontsize=9)
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
fig.savefig(png, dpi=110)
