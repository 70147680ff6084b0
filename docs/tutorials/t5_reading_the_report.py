# %% [markdown]
# # 5. Reading the report
#
# `springleg reproduce` redoes the study: it compares the legs (1 linear spring, 2 growing
# rest length, 3 falling stiffness, 4 both, 5 the PRBM C-leg, 6 the elastica C-leg) at their
# periodic gaits, and writes a report with its figures and tables.  This tutorial runs the
# quick version (coarser grids, seconds instead of minutes) and reads its results the way a
# leg designer would: which leg runs fastest, which is most stable, which results are
# fragile.  Every statement below is computed from the files the run wrote.
#
# The folder is the one the documentation's gallery fills, so during the docs build the run
# is already complete and the command below only finds it finished (a finished run folder
# is not redone).

# %%
# the figures drawn inline when the script runs as a notebook
# %matplotlib inline
import json
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt

from springleg.reproduce import FRAGILE

out = Path("out/docs/reproduce")
cmd = [sys.executable, "-m", "springleg", "reproduce", "--quick", "--out", str(out)]
proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
print("$ springleg reproduce --quick --out", out)
print(proc.stdout)
print(sorted(p.name for p in out.iterdir()))

# %% [markdown]
# ## What the report holds
#
# `report.md` is the report; its sections, read from the file:

# %%
report = (out / "report.md").read_text()
for line in report.splitlines():
    if line.startswith("#"):
        print(line)

# %% [markdown]
# ## Figure 10: the legs at their periodic gaits

# %%
fig, ax = plt.subplots(figsize=(9, 5))
ax.imshow(mpimg.imread(out / "figure10.png"))
ax.axis("off")
plt.show()

# %% [markdown]
# ## The numbers behind it
#
# `summary.json` holds every leg's gait by name (the same numbers as `legs.csv` and the
# report's tables).  Mean speed is stride length over stride time (m/s), apex height the apex
# of the periodic gait (m), cost of transport the actuator work over M g times the stride
# length (1), and the multipliers say how fast a disturbance dies out (stable: all inside the
# unit circle).

# %%
summary = json.loads((out / "summary.json").read_text())
legs = summary["legs"]
print(f"{'leg':<22}{'speed m/s':>10}{'height m':>10}{'|mult|':>8}{'CoT':>7}  flags")
for name, leg in legs.items():
    rho = max(abs(complex(*z)) for z in leg["multipliers"])
    print(
        f"{name:<22}{leg['mean_speed']:>10.4f}{leg['max_height']:>10.4f}{rho:>8.3f}"
        f"{leg['cost_of_transport']:>7.3f}  {', '.join(leg['flags']) or '-'}"
    )

# %% [markdown]
# ## Fragile results
#
# A flag marks a result that does not stand on equal terms with the others.  The report's
# fragile flags (`springleg.reproduce.FRAGILE`) mark a gait that is stable on paper but not a
# way to run: no or almost no start of the robustness grid settles on it, it survives steps of
# millimetres only, or its stance is a sliver of the leg's range or far shorter than the other
# legs'.  The report's rankings set such legs apart; the legs it flags so:

# %%
for flag, words in FRAGILE.items():
    print(f"{flag:<28}{words}")
fragile = {n: [f for f in leg["flags"] if f in FRAGILE] for n, leg in legs.items()}
fragile = {n: flags for n, flags in fragile.items() if flags}
stance = {n: leg["stance_time"] for n, leg in legs.items()}
print()
for n, flags in sorted(fragile.items()):
    others = [t for m, t in stance.items() if m != n]
    print(
        f"{n}: {', '.join(FRAGILE[f] for f in flags)}; stance "
        f"{stance[n] * 1e3:.1f} ms against {min(others) * 1e3:.1f}-{max(others) * 1e3:.1f} ms "
        f"for the others, basin share {legs[n]['basin_share']}"
    )
at_bound = [n for n, leg in legs.items() if "optimum_at_bound" in leg["flags"]]
print(f"optimum at the edge of its search box: {len(at_bound)} of {len(legs)} legs")

# %% [markdown]
# ## Which leg runs best
#
# Ranked among the stable gaits that are not fragile, per objective: the report's own
# rankings (`summary.json`'s `rankings`), and the same order computed here from the legs'
# numbers.

# %%
for key, ranking in summary["rankings"].items():
    print(f"{key.replace('_', ' ')}: {' > '.join(ranking['order'])}")
fair = {n: leg for n, leg in legs.items() if leg["stable"] and n not in fragile}


def best(key, reverse):
    ranked = sorted(fair, key=lambda n: fair[n][key], reverse=reverse)
    first, second = ranked[0], ranked[1]
    return first, fair[first][key], second, fair[second][key]


print()
for key, reverse, what in (
    ("mean_speed", True, "fastest (m/s)"),
    ("max_height", True, "highest apex (m)"),
    ("cost_of_transport", False, "cheapest (cost of transport)"),
):
    a, va, b, vb = best(key, reverse)
    print(f"{what}: {a} at {va:.4g}, then {b} at {vb:.4g} ({abs(va / vb - 1) * 100:.1f} % apart)")
rho = {n: max(abs(complex(*z)) for z in fair[n]["multipliers"]) for n in fair}
order = sorted(rho, key=rho.get)
print(
    f"most stable (smallest |multiplier|): {order[0]} at {rho[order[0]]:.3f}, then "
    f"{order[1]} at {rho[order[1]]:.3f}"
)

# %% [markdown]
# ## The report's conclusions
#
# The report opens with its conclusions: what the numbers above say, leg by leg and claim by
# claim, with the fragile legs set apart.  The section as `report.md` holds it (the same text,
# with the figures and the animations embedded, is `report.html`, one self-contained file to
# open in a browser or send):

# %%
lines = report.splitlines()
start = lines.index("## Conclusions")
end = next(
    (i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines)
)
print("\n".join(lines[start:end]).strip())
print()
print(f"the whole report as one page: {out / 'report.html'}")

# %% [markdown]
# The study's claim that a growing rest length raises the gait (leg 2 against leg 1), checked
# on these numbers:

# %%
l1, l2 = legs["1-linear"], legs["2-growing-length"]
print(
    f"leg 2 against leg 1: apex height {l2['max_height'] / l1['max_height']:.2f} x, mean speed "
    f"{(l2['mean_speed'] / l1['mean_speed'] - 1) * 100:+.1f} %"
)
