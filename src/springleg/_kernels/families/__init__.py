"""Model families: one module each, the same small functions in each.

| function | what it does |
|---|---|
| ``n_dynamic(law)`` | leading stance components the flow reads (the rest are quadratures) |
| ``flow(law, P, T, phi_td, t, W, iy, io)`` | the stance vector field at time t since touchdown |
| ``guards(law, P, T, phi_td, t, W, iy, jf, ig, jg)`` | liftoff, ground, sweep guards and rates |
| ``touchdown(law, P, T, angle, x, y, vx, vy, ys)`` | the reset flight -> stance |
| ``to_ground(law, P, T, phi_td, t, y, foot0)`` | the body and foot in the ground frame |
| ``polar(law, P, T, phi_td, t, y)`` | (r, r', phi, phi') of the virtual leg |
| ``compression(law, P, T, phi_td, t, W, iy)`` | (l0 - r, its rate, inside the leg's range) |
| ``kink_time(law, P, phi_td)`` | when the leg law kinks (the toe), or -1 |
| ``next_break(law, P, phi_td, t, t_kink)`` | the next time no step may straddle |
| ``jumps_at_kink(law, P)`` / ``at_kink(...)`` | whether, and how, the state jumps there |
| ``liftoff_end(law, P)`` | the END_* code of a liftoff |
| ``records(law, P, T, phi_td, t, y, row)`` | the stance's work into the stride's record |

The three that run on every step read and write rows of the stance work array ``W``
(``work.py``): the state in row ``iy``, its derivative in row ``io`` or ``jf``, the guards in
row ``ig`` and their rates in row ``jg``.  The others take the state as a vector ``y``.

The generic functions below take the family's tag first; ``FAMILIES`` says which module serves
which tag.  A new family is a module with these functions and a row here.
"""

from __future__ import annotations

from springleg._kernels import tags
from springleg._kernels._jit import generics
from springleg._kernels.families import clock, conservative, elastica

FAMILIES = {tags.Conservative: conservative, tags.Clock: clock, tags.Elastica: elastica}

_ARITY = {
    "n_dynamic": 1,
    "flow": 8,
    "guards": 10,
    "touchdown": 9,
    "to_ground": 7,
    "polar": 6,
    "compression": 7,
    "kink_time": 3,
    "next_break": 5,
    "jumps_at_kink": 2,
    "at_kink": 6,
    "liftoff_end": 2,
    "records": 7,
}


_INLINE = ("flow", "guards", "compression", "n_dynamic", "next_break")  # every step


_GENERIC = generics(FAMILIES, _ARITY, _INLINE)
n_dynamic = _GENERIC["n_dynamic"]
flow = _GENERIC["flow"]
guards = _GENERIC["guards"]
touchdown = _GENERIC["touchdown"]
to_ground = _GENERIC["to_ground"]
polar = _GENERIC["polar"]
compression = _GENERIC["compression"]
kink_time = _GENERIC["kink_time"]
next_break = _GENERIC["next_break"]
jumps_at_kink = _GENERIC["jumps_at_kink"]
at_kink = _GENERIC["at_kink"]
liftoff_end = _GENERIC["liftoff_end"]
records = _GENERIC["records"]
