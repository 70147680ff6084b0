"""Integration methods: one module each (``dp5.py``, ``dop853.py``), the same functions in each.

| function | what it does |
|---|---|
| ``controller()`` | the step controller (safety factor, step factor bounds, exponent) |
| ``step(fam, law, P, T, phi_td, t, W, h, iyn, ifn)`` | one step, FSAL |
| ``error(W, n_err, rtol, atol, h)`` | the error norm (accept when <= 1) |
| ``prepare_dense(fam, law, P, T, phi_td, t, W, h)`` | what event location needs |
| ``locate(fam, law, ..., tol, max_iter, h)`` | a guard's root inside the step |
| ``advance_to(fam, law, P, T, phi_td, t, W, he, h)`` | the state at the event |

They work on rows of the stance work array ``W`` (``work.py``): a step goes from the state in
row Y with its flow in row F to rows ``iyn``, ``ifn``.

The generic functions take the method's tag first (``tags.DP5``, ``tags.DOP853``).
"""

from __future__ import annotations

from springleg._kernels import dop853, dp5, tags
from springleg._kernels._jit import generics

METHODS = {tags.DP5: dp5, tags.DOP853: dop853}

_ARITY = {
    "controller": 0,
    "step": 10,
    "error": 5,
    "prepare_dense": 8,
    "locate": 14,
    "advance_to": 9,
}


_INLINE = ("step", "error", "controller")  # every step


_GENERIC = generics(METHODS, _ARITY, _INLINE)
controller = _GENERIC["controller"]
step = _GENERIC["step"]
error = _GENERIC["error"]
prepare_dense = _GENERIC["prepare_dense"]
locate = _GENERIC["locate"]
advance_to = _GENERIC["advance_to"]
