# %% [markdown]
# # 3. A stability map of the C-leg
#
# Which touchdown angles and sweep rates give the C-leg a stable gait?  A stability map finds
# the periodic gait at every point of a grid and classes it: `stable` (every multiplier
# inside the unit circle), `unstable`, `none` (no gait found) or `fell`.  The grid here is
# small (6 x 6) so the page builds in seconds; `springleg stability-map` takes the same axes
# (`--x touchdown_angle_deg=15:40:6 --y sweep_rate=3:6:6`) and writes the map as netCDF.

# %%
# the figures drawn inline when the script runs as a notebook
# %matplotlib inline
import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np

import springleg as sl
from springleg.sweeps import CLASSES, parse_axis, stability_map

base = sl.load_config("examples/edubot-tripod.toml").model
leg = sl.SpringLeg(
    touchdown_angle=math.radians(20),
    rest_length=sl.CLegRestLength(radius=0.0675),
    stiffness=sl.ConstantStiffness(stiffness=4200.0),
)
model = dataclasses.replace(base, leg=leg)
x = parse_axis("touchdown_angle_deg=15:40:6")
y = parse_axis("sweep_rate=3:6:6")
ds = stability_map(model, (0.3, 0.55), x, y, executor="serial")
print(ds)

# %% [markdown]
# The classes, counted:

# %%
cls = ds["class"].values
for code, name in enumerate(CLASSES):
    print(f"{name:>9}: {int((cls == code).sum())} of {cls.size} points")

# %%
rho = ds["spectral_radius"].where(ds["class"] <= 1)
fig, ax = plt.subplots(figsize=(6.5, 4))
mesh = ax.pcolormesh(
    ds[x.name].values, ds[y.name].values, rho.values.T, shading="nearest", cmap="viridis"
)
fig.colorbar(mesh, label="largest |multiplier| (1)")
ax.set_xlabel("touchdown angle (deg)")
ax.set_ylabel("sweep rate (rad/s)")
ax.set_title("C-leg, r_l = 67.5 mm, k = 4200 N/m (blank: no gait, fell or none)")
plt.show()

# %% [markdown]
# The most stable point of the grid (the smallest largest multiplier) and the range of
# touchdown angles that are stable at the study's sweep rate (the row nearest 4.19 rad/s):

# %%
stable = cls == CLASSES.index("stable")
values = np.where(stable, ds["spectral_radius"].values, np.inf)
i, j = np.unravel_index(np.argmin(values), values.shape)
print(
    f"most stable: touchdown {ds[x.name].values[i]:.0f} deg, sweep rate "
    f"{ds[y.name].values[j]:.1f} rad/s, multiplier {values[i, j]:.3f}"
)
row = int(np.argmin(np.abs(ds[y.name].values - 4.19)))
angles = ds[x.name].values[stable[:, row]]
print(
    f"at {ds[y.name].values[row]:.1f} rad/s: stable at touchdown angles "
    f"{', '.join(f'{a:.0f}' for a in angles) or 'none'} (deg)"
)
