# %% [markdown]
# # 2. Changing the leg radius
#
# The C-leg is a half circle of radius r_l fixed to the hip at one end.  Its rest length is
# the chord from the hip to the contact point, l0 = 2 r_l cos(phi) (eq. 5): the radius sets
# how long the leg is and how that length changes through stance.  This tutorial builds the
# C-leg of the study's gait (r_l = 0.0675 m, the stiffness of a tripod, k = 4200 N/m), changes
# the radius, and reads the effect on the periodic gait.

# %%
# the figures drawn inline when the script runs as a notebook
# %matplotlib inline
import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np

import springleg as sl
from springleg.analysis import find_fixed_point, gait_metrics

base = sl.load_config("examples/edubot-tripod.toml").model


def c_leg_model(radius):
    """The tripod gait's robot on a C-leg of ``radius`` (m): eq. (5) rest length."""
    leg = sl.SpringLeg(
        touchdown_angle=math.radians(20),
        rest_length=sl.CLegRestLength(radius=radius),
        stiffness=sl.ConstantStiffness(stiffness=4200.0),
    )
    return dataclasses.replace(base, leg=leg)


# %% [markdown]
# ## The rest length through stance
#
# At touchdown the leg stands at phi = -20 degrees; the chord is longest when the leg is
# vertical (phi = 0).  A larger radius is a longer leg at every angle.

# %%
phi = np.radians(np.linspace(-20, 20, 81))
fig, ax = plt.subplots(figsize=(6, 3.5))
for r in (0.055, 0.0675, 0.080):
    ax.plot(np.degrees(phi), 2 * r * np.cos(phi) * 1e3, label=f"r_l = {r * 1e3:.1f} mm")
ax.set_xlabel("leg angle phi (deg)")
ax.set_ylabel("rest length l0 (mm)")
ax.legend()
plt.show()
grow = 2 * 0.0675 * (1 - math.cos(math.radians(20)))
print(f"r_l = 67.5 mm: l0 grows by {grow * 1e3:.2f} mm from touchdown to vertical")

# %% [markdown]
# ## The gait at each radius
#
# For each radius, the periodic gait is found from the same guess and its apex height, mean
# speed and largest multiplier are recorded.  The first gait seeds the next (a continuation by
# hand: `springleg continue` does this along any parameter).

# %%
radii = np.linspace(0.055, 0.080, 6)
rows = []
guess = (0.15, 0.55)
for r in radii:
    model = c_leg_model(float(r))
    fp = find_fixed_point(model, guess)
    if not fp.converged:
        print(f"r_l = {r * 1e3:.1f} mm: no gait found ({fp.message})")
        continue
    m = gait_metrics(model, fp)
    rows.append((r, fp.apex_height, m.mean_speed, fp.spectral_radius, fp.stable))
    guess = (fp.apex_height, fp.apex_speed)
    print(
        f"r_l = {r * 1e3:5.1f} mm: apex {fp.apex_height:.4f} m, mean speed "
        f"{m.mean_speed:.4f} m/s, multiplier {fp.spectral_radius:.3f}, stable {fp.stable}"
    )

# %%
r_mm = np.array([row[0] for row in rows]) * 1e3
fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(10, 3.2))
a1.plot(r_mm, [row[1] for row in rows], "o-")
a1.set_ylabel("apex height (m)")
a2.plot(r_mm, [row[2] for row in rows], "o-")
a2.set_ylabel("mean speed (m/s)")
a3.plot(r_mm, [row[3] for row in rows], "o-")
a3.set_ylabel("largest |multiplier| (1)")
for a in (a1, a2, a3):
    a.set_xlabel("radius r_l (mm)")
fig.tight_layout()
plt.show()

# %% [markdown]
# What changed, computed from the rows above:

# %%
first, last = rows[0], rows[-1]
print(
    f"from r_l = {first[0] * 1e3:.1f} to {last[0] * 1e3:.1f} mm: apex height "
    f"{first[1]:.4f} -> {last[1]:.4f} m ({(last[1] - first[1]) * 1e3:+.1f} mm), mean speed "
    f"{first[2]:.4f} -> {last[2]:.4f} m/s ({(last[2] / first[2] - 1) * 100:+.1f} %), "
    f"multiplier {first[3]:.3f} -> {last[3]:.3f}"
)
print(f"stable at {sum(row[4] for row in rows)} of {len(rows)} radii")

# %% [markdown]
# The hip sweeps at a fixed rate (the clock), so a longer leg covers more ground per radian
# of sweep.  How closely the speed follows the radius:

# %%
print(f"radius x {last[0] / first[0]:.3f}, mean speed x {last[2] / first[2]:.3f}")

# %% [markdown]
# In a config file the same leg reads `rest_length_law = "c-leg"` with `radius = ...` under
# `[leg]`.
