# %% [markdown]
# # 1. A first gait
#
# This tutorial runs the Edubot robot of the study on its clock-driven spring-mass model
# (eqs. 3-4), watches the motion settle, and then asks for the periodic gait it settles onto.
# Run it from the repository root (`python docs/tutorials/t1_first_gait.py`); every number
# below is computed by the cells as the page is built.
#
# The config `examples/edubot-tripod.toml` holds the robot (M = 2.69 kg), its leg (a straight
# spring of k = 4200 N/m: three legs of 1400 N/m in parallel, a tripod) and where the run
# starts (an apex 0.14 m high at 0.5 m/s).

# %%
# the figures drawn inline when the script runs as a notebook
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import springleg as sl
from springleg.analysis import find_fixed_point, gait_metrics

cfg = sl.load_config("examples/edubot-tripod.toml")
model, start = cfg.model, cfg.initial
print(model.leg)
print(f"mass {model.mass} kg, damping {model.damping} N s/m, sweep rate {model.sweep_rate} rad/s")

# %% [markdown]
# ## Thirty strides
#
# `simulate` runs strides from the initial state; `dense=True` keeps the trajectory sampled
# every millisecond.  The outcome names how the run ended: `stride_limit` is the normal end
# (a fall would be `fell`, a result too).

# %%
res = sl.simulate(model, start, 30, dense=True)
print(res.outcome, "-", res.n_strides, "strides")
s = res.samples
fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 4.5))
ax1.plot(s.t, s.x)
ax1.set_ylabel("x (m)")
ax2.plot(s.t, s.y)
ax2.set_ylabel("y (m)")
ax2.set_xlabel("time (s)")
fig.suptitle("the study's Figure 4: horizontal and vertical position")
plt.show()

# %% [markdown]
# Stride by stride, the apex height climbs from where the run started onto a steady value:

# %%
apex = res.strides["apex_height"]
speed = res.strides["apex_speed"]
for i in (0, 4, 9, 19, 29):
    print(f"stride {i + 1:2d}: apex {apex[i]:.4f} m at {speed[i]:.4f} m/s")
print(f"change over the last stride: {abs(apex[-1] - apex[-2]) * 1e3:.3f} mm")

# %% [markdown]
# ## The periodic gait
#
# The steady value is a fixed point of the apex-to-apex return map.  `find_fixed_point`
# searches for it from a guess (apex height, apex speed) and reports its multipliers, the
# eigenvalues of the map's Jacobian there: inside the unit circle means a small disturbance
# dies out stride by stride.

# %%
fp = find_fixed_point(model, (start.height, start.speed))
m = gait_metrics(model, fp)
print(f"converged: {fp.converged}; apex {fp.apex_height:.4f} m at {fp.apex_speed:.4f} m/s")
print(f"multipliers: {', '.join(f'{abs(z):.3g}' for z in fp.multipliers)}; stable: {fp.stable}")
print(
    f"mean speed {m.mean_speed:.4f} m/s, stance {m.stance_time * 1e3:.1f} ms, "
    f"duty factor {m.duty_factor:.3f}"
)

# %% [markdown]
# The largest multiplier says how fast the run settles: a disturbance shrinks by that factor
# each stride.  From the first stride's distance to the gait, the strides until it is within
# 1 mm follow, and the simulation above agrees:

# %%
rho = fp.spectral_radius
gap0 = abs(apex[0] - fp.apex_height)
predicted = int(np.ceil(np.log(1e-3 / gap0) / np.log(rho))) + 1
observed = int(np.argmax(np.abs(apex - fp.apex_height) < 1e-3)) + 1
print(
    f"first gap {gap0 * 1e3:.1f} mm, multiplier {rho:.3f}: within 1 mm after about "
    f"{predicted} strides by the multiplier, {observed} in the run"
)
