# %% [markdown]
# # 4. Designing a leg from E, I and d
#
# A real C-leg is not a spring of given k: it is a curved beam of some material and section.
# The study replaces it by a pseudo-rigid-body model (PRBM, eqs. 6-10 and 12-20): a rigid
# link from a characteristic pivot on the arc to the contact point, held by a torsional
# spring of constant k_t = rho K_Theta E I / h (eq. 10).  Its radial stiffness
# k = k_t alpha / (n (l0 - r) cos(beta)) (eq. 9) then follows from Young's modulus E, the
# second moment of area I of the section and d, the arc length from the hip to the point of
# deflection.  This tutorial designs such a leg and finds its gait.

# %%
# the figures drawn inline when the script runs as a notebook
# %matplotlib inline
import dataclasses
import math

import matplotlib.pyplot as plt
import numpy as np

import springleg as sl
from springleg.analysis import (
    find_fixed_point,
    gait_metrics,
    stiffness_vs_angle,
    stiffness_vs_deflection,
)
from springleg.analysis.legstiffness import deflection_range

E = 2.0e9  # Pa: a glass-fibre composite
width, thickness = 0.02, 0.005  # m: a rectangular section
I = width * thickness**3 / 12  # m^4
leg = sl.PRBMLeg(
    touchdown_angle=math.radians(20),
    radius=0.0675,
    youngs_modulus=E,
    width=width,
    thickness=thickness,
    deflection_point=0.07,
)
print(f"I = {I:.4g} m^4, E I = {E * I:.4g} N m^2 (the leg's: {leg.bending_stiffness:.4g})")

# %% [markdown]
# ## Stiffness from the point of deflection
#
# Moving the point of deflection d changes how much of the arc bends and where the pivot
# sits: this is the variable-stiffness C-leg of the study's Figure 8, whose slider sets d.
# The stiffness below is taken with the leg vertical, as on a force plate,
# over the points of deflection the PRBM covers for this leg (`deflection_range`: Howell's
# table ends at a curvature ratio h / r_l of 2.2, and d must stay clear of the contact arc).

# %%
d_first, d_last = deflection_range(leg)
d = np.linspace(d_first, d_last, 19)
k_d = stiffness_vs_deflection(leg, d)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(d * 1e3, k_d, "o-")
ax.set_xlabel("point of deflection d (mm of arc from the hip)")
ax.set_ylabel("radial stiffness k (N/m)")
ax.set_title(f"PRBM C-leg, E I = {E * I:.3g} N m^2, leg vertical")
plt.show()
print(
    f"k from {k_d.min():.0f} to {k_d.max():.0f} N/m over d = {d[0] * 1e3:.0f}.."
    f"{d[-1] * 1e3:.0f} mm; softest at d = {d[np.argmin(k_d)] * 1e3:.0f} mm, stiffest at "
    f"d = {d[np.argmax(k_d)] * 1e3:.0f} mm"
)

# %% [markdown]
# ## Stiffness through stance
#
# At a fixed d, the radial stiffness changes as the leg sweeps: the study's reason for its
# falling-stiffness law (eq. 11), here computed from the geometry instead of assumed.

# %%
phis = np.radians(np.linspace(-20, 20, 41))
k_phi = stiffness_vs_angle(leg, phis)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(np.degrees(phis), k_phi)
ax.set_xlabel("leg angle phi (deg)")
ax.set_ylabel("radial stiffness k (N/m)")
plt.show()
print(
    f"d = 70 mm: k = {k_phi[0]:.0f} N/m at touchdown, {k_phi[20]:.0f} N/m vertical, "
    f"{k_phi[-1]:.0f} N/m at +20 deg"
)
late = k_phi[phis >= 0]
print(f"from the vertical on, k varies by {np.ptp(late):.3g} N/m")

# %% [markdown]
# Past the vertical the C-leg stands on its toe (`c-leg-toe`): the geometry stops changing,
# and so does the stiffness, as the last line shows.
#
# ## The gait of the designed leg
#
# The leg goes into the study's robot (the tripod gait's mass, damping and sweep rate) and
# the periodic gait is found for two points of deflection.

# %%
base = sl.load_config("examples/edubot-tripod.toml").model
results = {}
for dp in (0.07, 0.10):
    model = dataclasses.replace(base, leg=dataclasses.replace(leg, deflection_point=dp))
    fp = find_fixed_point(model, (0.15, 0.5))
    m = gait_metrics(model, fp)
    results[dp] = (fp, m)
    print(
        f"d = {dp * 1e3:.0f} mm: converged {fp.converged}, apex {fp.apex_height:.4f} m, "
        f"mean speed {m.mean_speed:.4f} m/s, multiplier {fp.spectral_radius:.3f}, "
        f"stable {fp.stable}"
    )

# %% [markdown]
# Which point of deflection runs faster, from the two gaits just found:

# %%
(fa, ma), (fb, mb) = results[0.07], results[0.10]
print(
    f"d = 100 mm against 70 mm: mean speed {(mb.mean_speed / ma.mean_speed - 1) * 100:+.1f} %, "
    f"apex height {(fb.apex_height - fa.apex_height) * 1e3:+.1f} mm"
)

# %% [markdown]
# The same leg from the command line: `examples/edubot-prbm.toml` holds these values
# (`stiffness_law = "prbm"`, `youngs_modulus`, `width`, `thickness`, `deflection_point`), and
# `springleg leg-stiffness examples/edubot-prbm.toml --out out/leg` draws the Figure 8 curve
# beside the elastica's (see the gallery).
