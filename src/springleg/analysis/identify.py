"""The template identified from observed strides, and the multipliers of observed motion.

``fit_template`` fits named parameters of a template (any of ``springleg.analysis.PARAMETERS``
that set the model, e.g. ``stiffness``, ``damping``, ``touchdown_angle``, ``sweep_rate``,
``stiffness_decay``, and the PRBM leg's ``youngs_modulus`` and ``deflection_point``) to
observed strides by ``scipy.optimize.least_squares``.  Each observed stride runs from one apex
(height h_i, speed v_i) to the next; the template predicts the next apex from the observed one,
P_theta(h_i, v_i), and the residuals are

    r_i = (P_theta(x_i) - x_{i+1}) / scale      per apex coordinate (the ``"apex"`` term),

optionally with the stride time and the stance time of the same stride (terms
``"stride_time"``, ``"stance_time"``) and the body's velocity at its touchdown and liftoff
(``"touchdown_vy"``, ``"liftoff_vx"``, ``"liftoff_vy"``), each divided by its stated scale
(``DEFAULT_SCALES``: 1 mm, 1 mm/s, 1 ms).  The parameters are searched in units of their
own size (the start value, or a floor for a parameter that starts at 0), within bounds
(``default_bounds``), from several starts; the best converged start is the estimate.

Uncertainty: with J the Jacobian of the scaled residuals at the estimate, m residuals and p
parameters, the covariance is s^2 (J^T J)^{-1} with s^2 = |r|^2 / (m - p) (the residuals'
own variance: the scales weight the terms against each other, the data set the level).
Identifiability: the singular values of J in the search units.  A right singular vector whose
singular value is below ``rcond`` times the largest is a combination of parameters the data do
not constrain (its standard error is infinite); a parameter is ``identified`` when its
standard error is at most ``max_relative_error`` of its size, ``weakly identified`` up to 1,
``not identifiable`` beyond that or on a null direction.

``observed_multipliers`` estimates the apex return map's Jacobian from pairs of consecutive apex
states near a fixed point, x_{i+1} = c + A x_i + e, by linear least squares, and the
multipliers (eigenvalues of A) with their standard errors (first-order propagation of the
covariance of A).  The clock-driven template's apex map has rank one (the touchdown reset keeps
only the radial rate), so every apex after the first lies on one curve: strides of a run
(past its first) span one direction, and only the multiplier along it can be estimated; the
estimate is then that of the map restricted to the spanned direction (``rank`` 1).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from springleg import _validate as v
from springleg.analysis.fixedpoints import FixedPoint, find_fixed_point, multiplier_pairs
from springleg.analysis.parameters import (
    LEG_PATHS,
    LEVEL_FIELDS,
    MODEL_FIELDS,
    PARAMETERS,
    canonical,
    with_parameter,
)
from springleg.analysis.returnmap import analysis_settings
from springleg.engine.batch import apex_map_groups
from springleg.engine.initial import InitialState
from springleg.engine.settings import SolverSettings
from springleg.engine.simulate import simulate
from springleg.errors import SpringlegError

# the terms of a stride besides its apex: each the stride column of the same name (the
# stride time is apex to apex), its unit
STRIDE_TERMS = {
    "stride_time": "s",
    "stance_time": "s",
    "touchdown_vy": "m/s",
    "liftoff_vx": "m/s",
    "liftoff_vy": "m/s",
}
TERMS = ("apex", *STRIDE_TERMS)
SCALE_UNITS = {"apex_height": "m", "apex_speed": "m/s", **STRIDE_TERMS}
# residual scales (SI): the size of a difference that counts as one unit of misfit
DEFAULT_SCALES = dict.fromkeys(SCALE_UNITS, 1e-3)

# leg fields of the material C-legs that a fit may set besides PARAMETERS
BEAM_FIELDS = {"youngs_modulus": "Pa", "deflection_point": "m"}
UNITS = {**{k: u for k, u in PARAMETERS.items() if k not in LEVEL_FIELDS}, **BEAM_FIELDS}
UNITS["touchdown_angle_deg"] = "deg"

# the size of a parameter that starts at 0 (its search unit), in SI
_FLOORS = {
    "damping": 1.0,
    "roll_speed": 0.01,
    "stiffness_decay": 0.1,
    "sweep_rate": 0.1,
    "touchdown_angle": 0.01,
}
MIN_PAIRS = 2  # the fewest observed strides (apex-to-apex pairs) a fit takes
_FAILED = 1e3  # scaled residual of a stride the template does not complete

REQUIRED_COLUMNS = ("apex_height", "apex_speed")
OPTIONAL_COLUMNS = (
    "stride",
    "apex_time",
    "stance_time",
    "touchdown_vy",
    "liftoff_vx",
    "liftoff_vy",
)


class FitOutcome(enum.Enum):
    """How an identification ended; ``.message`` says it in words."""

    CONVERGED = "the search converged and the data pin down every parameter"
    NOT_IDENTIFIABLE = "the data do not pin down every parameter"
    NO_GAIT = "the template at the estimate does not run the observed motion"
    NOT_CONVERGED = "no start met the stopping rule within max_evaluations"

    @property
    def message(self) -> str:
        return self.value

    @property
    def label(self) -> str:
        """Lower-case name used in files and JSON, e.g. ``"not_identifiable"``."""
        return self.name.lower()


VERDICTS = ("identified", "weakly identified", "not identifiable")


# ----------------------------------------------------------------------------- observed data
@dataclass(frozen=True)
class ObservedStrides:
    """Observed strides as pairs of consecutive apex states, read by name.

    Row i is one stride: from the apex ``before[i]`` (height m, speed m/s) to the apex
    ``after[i]``, with its ``stride_time`` (apex to apex) and ``stance_time`` (s), and the
    body's vertical velocity at its touchdown and velocity at its liftoff (m/s); NaN where
    not observed.

    Parameters
    ----------
    before, after : numpy.ndarray
        Apex states (n, 2): height (m) and horizontal speed (m/s).
    stride_time, stance_time : numpy.ndarray, optional
        Durations (s) of each stride, shape (n,); default (and NaN entries): not observed.
    touchdown_vy, liftoff_vx, liftoff_vy : numpy.ndarray, optional
        Body velocity (m/s) at the stride's touchdown and liftoff, shape (n,).

    Raises
    ------
    SpringlegError
        Shapes that do not match, or a non-finite apex state.
    """

    before: np.ndarray
    after: np.ndarray
    stride_time: np.ndarray | None = None
    stance_time: np.ndarray | None = None
    touchdown_vy: np.ndarray | None = None
    liftoff_vx: np.ndarray | None = None
    liftoff_vy: np.ndarray | None = None

    def __post_init__(self) -> None:
        arrays = {}
        for name in ("before", "after"):
            a = np.array(getattr(self, name), dtype=float, copy=True)
            if a.ndim != 2 or a.shape[1] != 2:
                raise SpringlegError(
                    f"{name} must be apex states (height, speed) of shape (n, 2), got {a.shape}"
                )
            if not np.all(np.isfinite(a)):
                raise SpringlegError(f"{name} holds a non-finite apex state: give finite values")
            arrays[name] = a
        n = arrays["before"].shape[0]
        if arrays["after"].shape[0] != n:
            raise SpringlegError(
                f"before has {n} apex states, after {arrays['after'].shape[0]}: give pairs"
            )
        for name in STRIDE_TERMS:
            value = getattr(self, name)
            if value is None:
                value = np.full(n, np.nan)
            try:
                a = np.array(value, dtype=float, copy=True).ravel()
            except (TypeError, ValueError):
                raise SpringlegError(f"{name} must be numbers, got {v.short(value)}") from None
            if a.shape != (n,):
                raise SpringlegError(f"{name} must have one entry per stride ({n}), got {a.size}")
            arrays[name] = a
        for name, a in arrays.items():
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return self.before.shape[0]

    @classmethod
    def from_columns(cls, columns: Mapping, *, source: str = "strides") -> ObservedStrides:
        """Pairs of consecutive strides of one run, from its stride columns.

        Parameters
        ----------
        columns : mapping of str to sequence
            The columns of ``springleg simulate --out``'s ``strides.csv`` (or of a
            :class:`~springleg.engine.results.StrideTable`): ``apex_height`` (m) and
            ``apex_speed`` (m/s) are needed; ``stride`` (stride numbers: pairs are formed of
            consecutive numbers only), ``apex_time`` and ``stance_time`` (s),
            ``touchdown_vy``, ``liftoff_vx`` and ``liftoff_vy`` (m/s) are used when present.
        source : str
            What the columns came from, for messages (a file name).

        Returns
        -------
        ObservedStrides
            One pair per two consecutive strides (n strides give n - 1 pairs: the apex
            before the first stride is not in the columns).

        Raises
        ------
        SpringlegError
            A missing column, a non-numeric or non-finite value, columns of unequal length.
        """
        missing = [c for c in REQUIRED_COLUMNS if c not in columns]
        if missing:
            raise SpringlegError(
                f"{source} has no column {', '.join(missing)}: give the strides.csv of "
                "'springleg simulate --out' (columns apex_height, apex_speed, ...)"
            )
        cols = {}
        for name in REQUIRED_COLUMNS + OPTIONAL_COLUMNS:
            if name not in columns:
                continue
            try:
                a = np.asarray(columns[name], dtype=float).ravel()
            except (TypeError, ValueError):
                raise SpringlegError(
                    f"{source}: column {name} holds a value that is not a number"
                ) from None
            cols[name] = a
        n = cols["apex_height"].size
        for name, a in cols.items():
            if a.size != n:
                raise SpringlegError(f"{source}: column {name} has {a.size} rows, not {n}")
            if name in REQUIRED_COLUMNS + ("stride",) and not np.all(np.isfinite(a)):
                raise SpringlegError(f"{source}: column {name} holds a non-finite value")
        state = np.column_stack([cols["apex_height"], cols["apex_speed"]])
        link = np.ones(max(n - 1, 0), dtype=bool)
        if "stride" in cols:
            link = np.diff(cols["stride"]) == 1  # a gap in the numbering breaks the chain
        nan = np.full(n, np.nan)
        apex_time = cols.get("apex_time", nan)
        # the pair (stride k, stride k + 1) is the stride k + 1: its own columns
        per_stride = {t: cols.get(t, nan)[1:][link] for t in STRIDE_TERMS if t != "stride_time"}
        return cls(
            before=state[:-1][link],
            after=state[1:][link],
            stride_time=np.diff(apex_time)[link] if n > 1 else np.empty(0),
            **per_stride,
        )

    @classmethod
    def concatenate(cls, parts: Sequence[ObservedStrides]) -> ObservedStrides:
        """The pairs of several runs (perturbed runs, or files) as one set.

        Parameters
        ----------
        parts : sequence of ObservedStrides
            The runs' pairs.

        Returns
        -------
        ObservedStrides
            All pairs, in order.
        """
        parts = list(parts)
        if not parts:
            raise SpringlegError("no observed strides: give at least one run")
        if not all(isinstance(p, ObservedStrides) for p in parts):
            raise SpringlegError("parts must be ObservedStrides (ObservedStrides.from_columns)")
        return cls(
            before=np.concatenate([p.before for p in parts]),
            after=np.concatenate([p.after for p in parts]),
            **{t: np.concatenate([getattr(p, t) for p in parts]) for t in STRIDE_TERMS},
        )


# ----------------------------------------------------------------------------- parameters
def parameter_unit(name: str) -> str:
    """Unit of a fit parameter ``name`` (``deg`` for a ``_deg`` name)."""
    _base(name)
    return UNITS[name] if name in UNITS else UNITS[canonical(name)[0]]


def _base(name: str) -> tuple[str, float]:
    """(SI name, factor to SI) of a fit parameter; one-line error for a name a fit cannot set."""
    if not isinstance(name, str):
        raise SpringlegError(f"a parameter name must be a string, got {v.short(name)}")
    if name in BEAM_FIELDS:
        return name, 1.0
    try:
        base, factor = canonical(name)
    except SpringlegError:
        choices = ", ".join(sorted(UNITS))
        raise SpringlegError(
            f"unknown parameter {v.short(name)} for a fit: choose from {choices}"
        ) from None
    if base in LEVEL_FIELDS:
        raise SpringlegError(
            f"parameter {v.short(name)} sets an energy level, not the model: it cannot be fitted"
        )
    return base, factor


def parameter_value(model, name: str) -> float:
    """The value of fit parameter ``name`` in ``model`` (in the name's unit).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template.
    name : str
        A name of ``UNITS`` (``touchdown_angle_deg`` in degrees).

    Returns
    -------
    float
        The value.

    Raises
    ------
    SpringlegError
        A name that does not apply to the model or its leg.
    """
    base, factor = _base(name)
    if base in BEAM_FIELDS:
        if not _has(model.leg, base):
            raise SpringlegError(
                f"parameter {v.short(name)} applies to the PRBM and elastica C-legs only"
            )
        return float(getattr(model.leg, base))
    if base in MODEL_FIELDS:
        if not _has(model, base):
            raise SpringlegError(
                f"parameter {v.short(name)} applies to the clock-driven model only"
            )
        return float(getattr(model, base)) / factor
    for attr, fld in LEG_PATHS[base]:
        obj = getattr(model.leg, attr, None) if attr else model.leg
        if obj is not None and _has(obj, fld):
            return float(getattr(obj, fld)) / factor
    raise SpringlegError(
        f"parameter {v.short(name)} does not apply to this leg ({type(model.leg).__name__}): "
        "choose a parameter of its laws"
    )


def _has(obj, name: str) -> bool:
    return dataclasses.is_dataclass(obj) and name in {f.name for f in dataclasses.fields(obj)}


def set_parameters(model, names: Sequence[str], values: Sequence[float]):
    """A copy of ``model`` with each parameter ``names[j]`` set to ``values[j]``.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template.
    names : sequence of str
        Fit parameter names (``UNITS``).
    values : sequence of float
        Their values, in each name's unit.

    Returns
    -------
    ConservativeSLIP or ClockDrivenSLIP
        The copy (``dataclasses.replace``).

    Raises
    ------
    SpringlegError
        A name that does not apply, or an impossible value.
    """
    for name, value in zip(names, values, strict=True):
        base, _ = _base(name)
        if base in BEAM_FIELDS:
            parameter_value(model, name)  # refuses a leg without the field
            model = dataclasses.replace(
                model, leg=dataclasses.replace(model.leg, **{base: float(value)})
            )
        else:
            model = with_parameter(model, name, float(value))
    return model


def default_bounds(name: str, value: float) -> tuple[float, float]:
    """Search bounds of parameter ``name`` starting from ``value`` (the name's unit).

    Stiffness, masses and the Young's modulus: a factor 20 either way; lengths: a factor 3;
    damping: 0 to 20 times the start (at least 50 N s/m); sweep rate: 0 to 5 times the start
    (at least 10 rad/s); touchdown angle: 1 to 80 degrees; ``stiffness_decay`` 0 to 10; roll
    speed within +-1 m/s.

    Parameters
    ----------
    name : str
        A fit parameter name.
    value : float
        Its start value.

    Returns
    -------
    (float, float)
        Lower and upper bound, in the name's unit.
    """
    base, factor = _base(name)
    x = float(value) * factor  # SI
    a = abs(x)
    if base in ("stiffness", "mass", "gravity", "youngs_modulus"):
        lo, hi = a / 20.0, a * 20.0
    elif base in ("rest_length", "radius", "deflection_point"):
        lo, hi = a / 3.0, a * 3.0
    elif base == "damping":
        lo, hi = 0.0, max(20.0 * a, 50.0)
    elif base == "sweep_rate":
        lo, hi = 0.0, max(5.0 * a, 10.0)
    elif base == "touchdown_angle":
        lo, hi = math.radians(1.0), math.radians(80.0)
    elif base == "stiffness_decay":
        lo, hi = 0.0, max(10.0, 2.0 * a)
    else:  # roll_speed
        lo, hi = -max(1.0, 2 * a), max(1.0, 2 * a)
    return lo / factor, hi / factor


def _size(name: str, value: float) -> float:
    """The search unit of a parameter: its start value, or a floor when it starts near 0."""
    base, factor = _base(name)
    return max(abs(float(value)), _FLOORS.get(base, 1e-12 / factor) / factor)


# ----------------------------------------------------------------------------- settings
@dataclass(frozen=True, kw_only=True)
class FitSettings:
    """The stopping rule and the tolerances of :func:`fit_template`.

    Parameters
    ----------
    ftol, xtol, gtol : float
        ``scipy.optimize.least_squares`` stops when the cost falls by less than ``ftol``
        (relative), the step is below ``xtol`` (relative, in the search units) or the scaled
        gradient below ``gtol``.  Defaults 1e-10.
    max_evaluations : int
        Residual evaluations allowed per start (default 100).
    step : float
        Relative step of the central-difference Jacobian, in the search units (default 1e-5:
        the maps are smooth to ~1e-13 at the analysis settings).
    rcond : float
        A singular value of the Jacobian below ``rcond`` times the largest is a direction the
        data do not constrain (default 1e-6).
    max_relative_error : float
        A parameter is ``identified`` when its standard error is at most this fraction of its
        size (default 0.1), ``weakly identified`` up to 1.
    """

    ftol: float = 1e-10
    xtol: float = 1e-10
    gtol: float = 1e-10
    max_evaluations: int = 100
    step: float = 1e-5
    rcond: float = 1e-6
    max_relative_error: float = 0.1

    def __post_init__(self) -> None:
        for name in ("ftol", "xtol", "gtol", "step", "rcond", "max_relative_error"):
            v.positive(name, getattr(self, name))
        v.whole("max_evaluations", self.max_evaluations, 1, 100_000, "(evaluations per start)")


# ----------------------------------------------------------------------------- result
@dataclass(frozen=True)
class Identification:
    """A fit of template parameters to observed strides (see :mod:`springleg.analysis.identify`).

    Parameters
    ----------
    names : tuple of str
        The fitted parameters.
    units : tuple of str
        Their units.
    estimates : tuple of float
        The estimates (each in its name's unit).
    standard_errors : tuple of float
        Their standard errors (inf on a direction the data do not constrain).
    correlation : tuple of tuple of float
        Correlation matrix of the estimates (NaN where a standard error is infinite).
    verdicts : tuple of str
        ``"identified"``, ``"weakly identified"`` or ``"not identifiable"``, per parameter.
    relative_errors : tuple of float
        Standard error over the parameter's size.
    singular_values : tuple of float
        Of the residual Jacobian in the search units, largest first, over the largest.
    condition_number : float
        Largest over smallest singular value (inf when one is 0).
    null_directions : tuple of tuple of float
        Right singular vectors (in the search units, one entry per parameter) whose singular
        value is below ``rcond``: the combinations the data leave free.
    residuals : numpy.ndarray
        Scaled residuals at the estimate, in the order of ``residual_terms``.
    residual_terms : tuple of str
        The term of each residual (``apex_height``, ``apex_speed``, or a term of
        ``STRIDE_TERMS``).
    rms : dict
        Root-mean-square misfit per term, in the term's unit (m, m/s, s).
    sigma : float
        sqrt(|r|^2 / (m - p)): the scaled residuals' standard deviation (1 when the scales
        are the data's noise).
    outcome : FitOutcome
        How the fit ended.
    message : str
        Why the fit ended with its outcome, in words.
    starts : tuple of dict
        Each start: its values, final cost, status and evaluations.
    evaluations : int
        Residual evaluations over all starts.
    model : object
        The template at the estimate.
    predicted : numpy.ndarray
        The template's next apex (n, 2) from each observed apex, at the estimate.
    observed : ObservedStrides
        The data.
    fixed_point : FixedPoint or None
        The template's periodic gait at the estimate nearest the observed motion.
    scales : dict
        The residual scales used.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    estimates: tuple[float, ...]
    standard_errors: tuple[float, ...]
    correlation: tuple[tuple[float, ...], ...]
    verdicts: tuple[str, ...]
    relative_errors: tuple[float, ...]
    singular_values: tuple[float, ...]
    condition_number: float
    null_directions: tuple[tuple[float, ...], ...]
    residuals: np.ndarray
    residual_terms: tuple[str, ...]
    rms: dict
    sigma: float
    outcome: FitOutcome
    message: str
    starts: tuple[dict, ...]
    evaluations: int
    model: object = field(repr=False)
    predicted: np.ndarray = field(repr=False)
    observed: ObservedStrides = field(repr=False)
    fixed_point: FixedPoint | None = field(repr=False)
    scales: dict = field(default_factory=dict)

    @property
    def converged(self) -> bool:
        return self.outcome is FitOutcome.CONVERGED

    def estimate(self, name: str) -> tuple[float, float]:
        """(estimate, standard error) of parameter ``name``."""
        if name not in self.names:
            raise KeyError(f"no fitted parameter {name!r}; fitted: {', '.join(self.names)}")
        k = self.names.index(name)
        return self.estimates[k], self.standard_errors[k]

    def to_dict(self) -> dict:
        """JSON-ready summary (non-finite numbers as None)."""

        def num(x):
            x = float(x)
            return x if math.isfinite(x) else None

        fp = self.fixed_point
        return {
            "outcome": self.outcome.label,
            "message": self.message,
            "parameters": [
                {
                    "name": n,
                    "unit": u,
                    "estimate": num(e),
                    "standard_error": num(s),
                    "relative_error": num(r),
                    "verdict": d,
                }
                for n, u, e, s, r, d in zip(
                    self.names,
                    self.units,
                    self.estimates,
                    self.standard_errors,
                    self.relative_errors,
                    self.verdicts,
                    strict=True,
                )
            ],
            "correlation": [[num(c) for c in row] for row in self.correlation],
            "singular_values": [num(s) for s in self.singular_values],
            "condition_number": num(self.condition_number),
            "null_directions": [list(d) for d in self.null_directions],
            "sigma": num(self.sigma),
            "rms": {k: num(x) for k, x in self.rms.items()},
            "scales": dict(self.scales),
            "strides": len(self.observed),
            "evaluations": self.evaluations,
            "starts": [
                {**s, "values": [num(x) for x in s["values"]], "cost": num(s["cost"])}
                for s in self.starts
            ],
            "fixed_point": None
            if fp is None or not fp.converged
            else {
                "apex_height": fp.apex_height,
                "apex_speed": fp.apex_speed,
                "multipliers": multiplier_pairs(fp.multipliers),
            },
        }


# ----------------------------------------------------------------------------- the fit
class _Problem:
    """The scaled residuals of a fit, evaluated for many parameter rows in one batched call."""

    def __init__(self, model, observed, names, terms, scales, settings, fit):
        self.model, self.obs, self.names = model, observed, tuple(names)
        self.terms, self.settings, self.fit = terms, settings, fit
        self.x0 = np.array([parameter_value(model, n) for n in names])
        self.size = np.array([_size(n, x) for n, x in zip(names, self.x0, strict=True)])
        self.scale_h = scales["apex_height"]
        self.scale_v = scales["apex_speed"]
        self.scales = scales
        self.timed = [t for t in terms if t != "apex"]
        self.time_rows = {t: np.flatnonzero(np.isfinite(getattr(observed, t))) for t in self.timed}
        self.evaluations = 0

    def labels(self) -> tuple[str, ...]:
        n = len(self.obs)
        out = ["apex_height"] * n + ["apex_speed"] * n
        for t in self.timed:
            out += [t] * self.time_rows[t].size
        return tuple(out)

    def models(self, Z: np.ndarray) -> list:
        out = []
        for z in Z:
            try:
                out.append(set_parameters(self.model, self.names, z * self.size))
            except SpringlegError:
                out.append(None)  # an impossible value: every stride fails there
        return out

    def predict(self, Z: np.ndarray):
        """Predicted next apex (q, n, 2) and stride and stance times (q, n) for rows ``Z``."""
        Z = np.atleast_2d(Z)
        models = self.models(Z)
        self.evaluations += Z.shape[0]
        n = len(self.obs)
        apex = np.full((Z.shape[0], n, 2), np.nan)
        jobs = [(m, self.obs.before, None) for m in models if m is not None]
        done = iter(apex_map_groups(jobs, settings=self.settings)) if jobs else iter(())
        for q, m in enumerate(models):
            if m is not None:
                apex[q] = next(done)[0]
        times = {t: np.full((Z.shape[0], n), np.nan) for t in self.timed}
        for q, m in enumerate(models):
            if m is None or not self.timed:
                continue
            rows = np.unique(np.concatenate([self.time_rows[t] for t in self.timed]))
            for i in rows:
                if not np.all(np.isfinite(apex[q, i])):
                    continue
                h, s = self.obs.before[i]
                res = simulate(m, InitialState(height=h, speed=s), 1, settings=self.settings)
                if res.n_strides == 1:
                    for t in times:
                        # the run starts at the observed apex at t = 0: its apex time is
                        # the stride time
                        col = "apex_time" if t == "stride_time" else t
                        times[t][q, i] = res.strides[col][0]
        return apex, times

    def residuals(self, Z: np.ndarray) -> np.ndarray:
        """Scaled residuals (q, m) for parameter rows ``Z`` (search units)."""
        apex, times = self.predict(Z)
        parts = [
            (apex[:, :, 0] - self.obs.after[:, 0]) / self.scale_h,
            (apex[:, :, 1] - self.obs.after[:, 1]) / self.scale_v,
        ]
        for t in self.timed:
            rows = self.time_rows[t]
            parts.append((times[t][:, rows] - getattr(self.obs, t)[rows]) / self.scales[t])
        r = np.concatenate(parts, axis=1)
        # a stride the template does not complete counts as a large, constant misfit: the
        # search steps back from it (its derivative is 0) instead of meeting NaN
        return np.where(np.isfinite(r), r, _FAILED)

    def jacobian(self, z: np.ndarray, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
        """Central differences in the search units, one batched call for all 2p rows."""
        h = self.fit.step * np.maximum(1.0, np.abs(z))
        p = z.size
        up = np.minimum(z + h, ub)
        down = np.maximum(z - h, lb)
        rows = np.repeat(z[None, :], 2 * p, axis=0)
        rows[np.arange(p), np.arange(p)] = up
        rows[p + np.arange(p), np.arange(p)] = down
        R = self.residuals(rows)
        return ((R[:p] - R[p:]) / (up - down)[:, None]).T


def _check_fit(model, observed, names, terms, scales, bounds, starts) -> dict:
    v.model(model)
    if not isinstance(observed, ObservedStrides):
        raise SpringlegError("observed must be an ObservedStrides (ObservedStrides.from_columns)")
    if isinstance(names, str):
        names = [n for n in names.split(",") if n.strip()]
    names = tuple(n.strip() for n in names)
    if not names:
        raise SpringlegError("give at least one parameter to fit, e.g. stiffness,damping")
    seen = set()
    for n in names:
        base, _ = _base(n)
        if base in seen:
            raise SpringlegError(f"parameter {v.short(n)} is named twice: fit each once")
        seen.add(base)
        parameter_value(model, n)  # refuses a parameter that does not apply
    terms = tuple(terms)
    for t in terms:
        v.choice("term", t, TERMS)
    if "apex" not in terms:
        raise SpringlegError("the terms must include 'apex' (the apex-to-apex map)")
    scales = {**DEFAULT_SCALES, **dict(scales or {})}
    for k, s in scales.items():
        if k not in DEFAULT_SCALES:
            raise SpringlegError(
                f"unknown residual scale {v.short(k)}: choose from {', '.join(DEFAULT_SCALES)}"
            )
        v.positive(f"scale {k}", s, SCALE_UNITS[k])
    n = len(observed)
    m = 2 * n
    for t in terms[1:]:
        m += int(np.isfinite(getattr(observed, t)).sum())
        if not np.isfinite(getattr(observed, t)).any():
            raise SpringlegError(
                f"the term {t} needs the observed {t}: the strides have none (column "
                f"{'apex_time' if t == 'stride_time' else t})"
            )
    if n < MIN_PAIRS or m <= len(names):
        raise SpringlegError(
            f"too few strides: {n} observed stride(s) (pairs of consecutive apexes) give {m} "
            f"residuals for {len(names)} parameter(s); give at least "
            f"{max(MIN_PAIRS, len(names) // 2 + 1)} strides after the first of a run"
        )
    bounds = dict(bounds or {})
    for k in bounds:
        if k not in names:
            raise SpringlegError(f"bounds for {v.short(k)}, which is not fitted")
    v.whole("starts", starts, 1, 100, "(starts of the search)")
    return {"names": names, "terms": terms, "scales": scales, "bounds": bounds}


def fit_template(
    model,
    observed: ObservedStrides,
    fit: Sequence[str],
    *,
    terms: Sequence[str] = ("apex",),
    scales: Mapping[str, float] | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    starts: int = 4,
    seed: int = 0,
    settings: SolverSettings | None = None,
    fit_settings: FitSettings | None = None,
) -> Identification:
    """Fit template parameters to observed strides by least squares on the apex-to-apex map.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template: its values of the fitted parameters are the first start, the others
        stay as they are.
    observed : ObservedStrides
        The strides (pairs of consecutive apex states, with their times).
    fit : sequence of str
        Parameters to fit (``UNITS``: e.g. ``stiffness``, ``damping``,
        ``touchdown_angle_deg``, ``sweep_rate``).
    terms : sequence of str
        Residual terms, ``"apex"`` first, optionally ``"stride_time"``, ``"stance_time"``,
        ``"touchdown_vy"``, ``"liftoff_vx"``, ``"liftoff_vy"`` (``STRIDE_TERMS``).
    scales : mapping, optional
        Residual scales by term (``DEFAULT_SCALES``: 1e-3 m, 1e-3 m/s, 1e-3 s).
    bounds : mapping of str to (float, float), optional
        Bounds per parameter in its unit; default ``default_bounds``.
    starts : int
        Starts of the search: the model's values, then ``starts - 1`` drawn uniformly within
        a factor 2 of them (inside the bounds) by a generator seeded with ``seed``.
    seed : int
        Seed of the starts.
    settings : SolverSettings, optional
        Engine settings of the template's strides (default ``analysis_settings()``).
    fit_settings : FitSettings, optional
        Stopping rule and tolerances.

    Returns
    -------
    Identification
        The estimates, their standard errors and correlation, the verdicts and the outcome.

    Raises
    ------
    SpringlegError
        Unknown or inapplicable parameter names, too few strides, bad scales or bounds.

    Examples
    --------
    >>> import springleg as sl
    >>> from springleg.analysis.identify import ObservedStrides, fit_template
    >>> cfg = sl.load_config("examples/edubot-tripod.toml")
    >>> run = sl.simulate(cfg.model, cfg.initial, 12)
    >>> obs = ObservedStrides.from_columns(run.strides.columns)
    >>> start = sl.analysis.with_parameter(cfg.model, "damping", 7.0)
    >>> fit = fit_template(start, obs, ["damping"], starts=1)
    >>> round(fit.estimates[0], 3)
    10.0
    """
    checked = _check_fit(model, observed, fit, terms, scales, bounds, starts)
    names = checked["names"]
    settings = settings or analysis_settings()
    v.settings(settings)
    fs = fit_settings or FitSettings()
    v.instance("fit_settings", fs, FitSettings, "a springleg.analysis.identify.FitSettings")
    prob = _Problem(model, observed, names, checked["terms"], checked["scales"], settings, fs)
    lo, hi = np.empty(len(names)), np.empty(len(names))
    for j, n in enumerate(names):
        b = checked["bounds"].get(n, default_bounds(n, prob.x0[j]))
        try:
            lo[j], hi[j] = (float(b[0]), float(b[1]))
        except (TypeError, ValueError, IndexError):
            raise SpringlegError(f"bounds for {n} must be (low, high), got {v.short(b)}") from None
        if not (lo[j] < hi[j]) or not (lo[j] <= prob.x0[j] <= hi[j]):
            raise SpringlegError(
                f"bounds {lo[j]:g}:{hi[j]:g} for {n} must be increasing and hold the start "
                f"value {prob.x0[j]:g}"
            )
    lb, ub = lo / prob.size, hi / prob.size
    rng = np.random.default_rng(seed)
    z0s = [prob.x0 / prob.size]
    for _ in range(starts - 1):
        z = z0s[0] * rng.uniform(0.5, 2.0, size=len(names))
        z = np.where(z0s[0] == 0, rng.uniform(0.0, 2.0, size=len(names)), z)
        z0s.append(np.clip(z, lb + 1e-9 * (ub - lb), ub - 1e-9 * (ub - lb)))

    runs = []
    for z0 in z0s:
        sol = least_squares(
            lambda z: prob.residuals(z[None, :])[0],
            z0,
            jac=lambda z: prob.jacobian(z, lb, ub),
            bounds=(lb, ub),
            method="trf",
            ftol=fs.ftol,
            xtol=fs.xtol,
            gtol=fs.gtol,
            max_nfev=fs.max_evaluations,
        )
        runs.append(sol)
    start_docs = tuple(
        {
            "values": [float(x) for x in z0 * prob.size],
            "estimate": [float(x) for x in sol.x * prob.size],
            "cost": float(sol.cost),
            "status": int(sol.status),
            "evaluations": int(sol.nfev),
            "completed": bool(np.all(sol.fun != _FAILED)),
        }
        for z0, sol in zip(z0s, runs, strict=True)
    )
    # a start converged when least_squares met a stopping rule there with every stride run
    ok = [s for s in runs if s.status > 0 and np.all(s.fun != _FAILED)]
    best = min(ok or runs, key=lambda s: s.cost)
    return _assemble(prob, best, bool(ok), start_docs, lb, ub, fs)


def _assemble(prob, sol, converged, starts, lb, ub, fs) -> Identification:
    z = sol.x
    names = prob.names
    p = len(names)
    r = prob.residuals(z[None, :])[0]
    apex, _ = prob.predict(z[None, :])
    J = prob.jacobian(z, lb, ub)
    m = r.size
    failed = bool(np.any(r == _FAILED)) or not np.all(np.isfinite(apex))
    sigma = math.sqrt(float(r @ r) / (m - p))
    U, S, Vt = np.linalg.svd(J, full_matrices=False)
    smax = S[0] if S.size and S[0] > 0 else 1.0
    rel_s = S / smax
    null = rel_s < fs.rcond
    # covariance in search units on the constrained directions; a parameter with weight on a
    # null direction has an infinite standard error
    keep = ~null
    cov_z = (Vt[keep].T / S[keep] ** 2) @ Vt[keep] * sigma**2
    free = np.zeros(p, dtype=bool)
    for k in np.flatnonzero(null):
        free |= np.abs(Vt[k]) > 1e-3
    est = z * prob.size
    se = np.sqrt(np.maximum(np.diag(cov_z), 0.0)) * prob.size
    se = np.where(free, np.inf, se)
    with np.errstate(invalid="ignore", divide="ignore"):
        sd_z = np.sqrt(np.maximum(np.diag(cov_z), 0.0))
        corr = cov_z / np.outer(sd_z, sd_z)
    corr[free, :] = np.nan
    corr[:, free] = np.nan
    corr[np.diag_indices(p)] = np.where(free, np.nan, 1.0)
    corr = np.where(np.isfinite(corr), np.clip(corr, -1.0, 1.0), np.nan)
    sizes = np.array([_size(n, x) for n, x in zip(names, est, strict=True)])
    rel = se / sizes
    verdicts = tuple(
        "not identifiable"
        if (f or not rr <= 1.0)
        else "identified"
        if rr <= fs.max_relative_error
        else "weakly identified"
        for f, rr in zip(free, rel, strict=True)
    )
    model = None
    fp = None
    with_model = not failed
    if with_model:
        model = set_parameters(prob.model, names, est)
        mean = np.mean(prob.obs.after, axis=0)
        fp = find_fixed_point(model, tuple(mean), settings=prob.settings)
    labels = prob.labels()
    rms = {}
    for term in dict.fromkeys(labels):
        mask = np.array([lab == term for lab in labels])
        rms[term] = float(np.sqrt(np.mean(r[mask] ** 2))) * prob.scales[term]
    if failed:
        outcome = FitOutcome.NO_GAIT
        why = "the template at the estimate does not complete every observed stride"
    elif fp is None or not fp.converged:
        outcome = FitOutcome.NO_GAIT
        why = "the template at the estimate has no periodic gait near the observed apexes"
    elif not converged:
        outcome = FitOutcome.NOT_CONVERGED
        why = f"every start reached {fs.max_evaluations} evaluations"
    elif any(d == "not identifiable" for d in verdicts):
        outcome = FitOutcome.NOT_IDENTIFIABLE
        why = "the data leave free " + ", ".join(
            n for n, d in zip(names, verdicts, strict=True) if d == "not identifiable"
        )
    else:
        outcome = FitOutcome.CONVERGED
        weak = [n for n, d in zip(names, verdicts, strict=True) if d == "weakly identified"]
        why = "every parameter identified" + (f", weakly: {', '.join(weak)}" if weak else "")
    return Identification(
        names=names,
        units=tuple(parameter_unit(n) for n in names),
        estimates=tuple(float(x) for x in est),
        standard_errors=tuple(float(x) for x in se),
        correlation=tuple(tuple(float(c) for c in row) for row in corr),
        verdicts=verdicts,
        relative_errors=tuple(float(x) for x in rel),
        singular_values=tuple(float(s) for s in rel_s),
        condition_number=float(S[0] / S[-1]) if S.size and S[-1] > 0 else math.inf,
        null_directions=tuple(tuple(float(x) for x in Vt[k]) for k in np.flatnonzero(null)),
        residuals=_frozen(r),
        residual_terms=labels,
        rms=rms,
        sigma=sigma,
        outcome=outcome,
        message=why,
        starts=starts,
        evaluations=prob.evaluations,
        model=model,
        predicted=_frozen(apex[0]),
        observed=prob.obs,
        fixed_point=fp,
        scales=dict(prob.scales),
    )


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


# ----------------------------------------------------------------------------- multipliers
@dataclass(frozen=True)
class ObservedMultipliers:
    """The apex return map's Jacobian estimated from observed pairs of apex states.

    Parameters
    ----------
    jacobian : numpy.ndarray
        The estimated Jacobian at the fixed point: (2, 2) in (height, speed) when the data
        span both directions, else (1, 1), the map restricted to the spanned direction.
    jacobian_std : numpy.ndarray
        Standard errors of its entries.
    multipliers : tuple of complex
        Eigenvalues of ``jacobian``.
    multiplier_std : tuple of float
        Standard error of each multiplier's modulus (first-order propagation).
    fixed_point : tuple of float
        The estimated fixed point (height m, speed m/s): where f(x) = x on the spanned
        directions.
    directions : numpy.ndarray
        The spanned directions (rank, 2), in units of each coordinate's spread.
    rank : int
        Directions the data span (1 or 2).
    spread_ratio : float
        Smallest over largest singular value of the standardised apex states.
    residual_rms : tuple of float
        RMS misfit of the fitted map (m, m/s).
    pairs : int
        Pairs used.
    order : int
        Degree of the fitted map (1 linear, 2 quadratic).
    """

    jacobian: np.ndarray
    jacobian_std: np.ndarray
    multipliers: tuple[complex, ...]
    multiplier_std: tuple[float, ...]
    fixed_point: tuple[float, float]
    directions: np.ndarray
    rank: int
    spread_ratio: float
    residual_rms: tuple[float, float]
    pairs: int
    order: int = 1

    @property
    def spectral_radius(self) -> float:
        return max(abs(m) for m in self.multipliers)

    def to_dict(self) -> dict:
        """JSON-ready summary."""
        return {
            "multipliers": multiplier_pairs(self.multipliers),
            "multiplier_std": [float(s) for s in self.multiplier_std],
            "jacobian": self.jacobian.tolist(),
            "jacobian_std": self.jacobian_std.tolist(),
            "fixed_point": list(self.fixed_point),
            "rank": self.rank,
            "spread_ratio": self.spread_ratio,
            "residual_rms": list(self.residual_rms),
            "pairs": self.pairs,
            "order": self.order,
        }


def _features(S: np.ndarray, order: int) -> np.ndarray:
    """Regressors of the map: 1, s, and (order 2) the products s_i s_j, i <= j."""
    cols = [np.ones(S.shape[0]), *S.T]
    if order == 2:
        r = S.shape[1]
        cols += [S[:, i] * S[:, j] for i in range(r) for j in range(i, r)]
    return np.column_stack(cols)


def _map_jacobian(coef: np.ndarray, s: np.ndarray, order: int) -> np.ndarray:
    """d f / d s of the fitted map f(s) = features(s) @ coef at ``s`` (rank x rank)."""
    r = s.size
    J = coef[1 : 1 + r].T.copy()
    if order == 2:
        k = 1 + r
        for i in range(r):
            for j in range(i, r):
                # d(s_i s_j)/ds_i = s_j, d/ds_j = s_i
                J[:, i] += coef[k] * s[j]
                J[:, j] += coef[k] * s[i]
                k += 1
    return J


def _fixed(coef: np.ndarray, order: int) -> np.ndarray | None:
    """s* with f(s*) = s*, by Newton from the linear map's fixed point; None if singular."""
    r = coef.shape[1]
    s = np.zeros(r)
    for _ in range(50):
        F = _features(s[None, :], order)[0] @ coef - s
        Jf = _map_jacobian(coef, s, order) - np.eye(r)
        try:
            step = np.linalg.solve(Jf, F)
        except np.linalg.LinAlgError:
            return None
        s = s - step
        if not np.all(np.isfinite(s)):
            return None
        if np.max(np.abs(step)) <= 1e-13 * max(1.0, float(np.max(np.abs(s)))):
            break
    return s


def _mult_of(coef: np.ndarray, order: int, T: np.ndarray):
    """(multipliers, Jacobian in physical units, s*) of the fitted map, or None."""
    s = _fixed(coef, order)
    if s is None:
        return None
    A = _map_jacobian(coef, s, order)
    return np.linalg.eigvals(A), T @ A @ np.linalg.inv(T), s


def observed_multipliers(
    observed, after=None, *, order: int = 1, min_spread: float = 0.05
) -> ObservedMultipliers:
    """Multipliers of observed motion: the apex map's Jacobian fitted to pairs of apex states.

    The pairs (x_i, x_{i+1}) obey x_{i+1} = f(x_i) + e, f linear (``order`` 1: c + A x) or
    quadratic (``order`` 2, for pairs that reach beyond the linear range of the map, as a
    transient does), fitted by linear least squares (each coordinate of x_{i+1} its own
    regression on the same design; residual covariance s^2).  The fixed point solves
    f(x*) = x*; the Jacobian is Df(x*) and the multipliers are its eigenvalues.  Their
    standard errors propagate the covariance of the coefficients, (X^T X)^{-1} (x) s^2,
    to first order (central differences of the multipliers' moduli in the coefficients).
    When the standardised apex states span one direction only (their smallest singular value
    below ``min_spread`` times the largest), f is fitted on that direction: the multiplier
    is that of the map restricted to it (``rank`` 1).

    Parameters
    ----------
    observed : ObservedStrides or array (n, 2)
        The pairs, or the apex states before each stride (height m, speed m/s).
    after : array (n, 2), optional
        The apex states after each stride, when ``observed`` is an array.
    order : {1, 2}
        Degree of the fitted map (default 1: pairs close to the gait).
    min_spread : float
        Least ratio of the smaller to the larger spread of the standardised states for a
        2-D fit (default 0.05).

    Returns
    -------
    ObservedMultipliers
        The Jacobian at the fixed point, the multipliers and their standard errors.

    Raises
    ------
    SpringlegError
        Too few pairs for the fit (two more than its coefficients), states that do not vary,
        or a fitted map without a fixed point.

    Notes
    -----
    Noise in the observed states biases a linear map towards 0 (errors in the regressors):
    the perturbations must be large against the measurement noise.
    """
    if isinstance(observed, ObservedStrides):
        X, Y = observed.before, observed.after
    else:
        if after is None:
            raise SpringlegError("give the apex states after each stride (after=...)")
        obs = ObservedStrides(before=observed, after=after)
        X, Y = obs.before, obs.after
    v.positive("min_spread", min_spread)
    if order not in (1, 2):
        raise SpringlegError(f"order must be 1 (linear) or 2 (quadratic), got {v.short(order)}")
    n = X.shape[0]
    mean = X.mean(axis=0)
    spread = X.std(axis=0)
    if n < 3 or not np.any(spread > 0):
        raise SpringlegError(
            f"too few or identical apex states ({n}): give at least 3 strides from states "
            "perturbed around the gait"
        )
    spread = np.where(spread > 0, spread, 1.0)
    Xs = (X - mean) / spread
    _, sv, vt = np.linalg.svd(Xs, full_matrices=False)
    ratio = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
    rank = 2 if ratio >= min_spread else 1
    D = vt[:rank]  # spanned directions, in standardised coordinates
    # coordinates along the spanned directions: x = mean + (s @ D) * spread
    S_before = Xs @ D.T
    S_after = ((Y - mean) / spread) @ D.T
    design = _features(S_before, order)
    nf = design.shape[1]
    if n < nf + 2:
        raise SpringlegError(
            f"{n} pairs are too few for an order-{order} map on {rank} direction(s): give at "
            f"least {nf + 2}" + (" or use order=1" if order == 2 else "")
        )
    coef, *_ = np.linalg.lstsq(design, S_after, rcond=None)
    res = S_after - design @ coef
    sigma = res.T @ res / (n - nf)  # residual covariance of the output coordinates
    XtX_inv = np.linalg.pinv(design.T @ design)
    cov = np.kron(XtX_inv, sigma)  # of coef.ravel(): entry (j, i) is index j * rank + i
    T = D.T * spread[:, None] if rank == 2 else np.ones((1, 1))  # x - mean = T s
    base = _mult_of(coef, order, T)
    if base is None:
        raise SpringlegError("the fitted map has no fixed point: give pairs around a gait")
    lam, Jp, s_star = base
    # first-order propagation: central differences of |lambda_k| and J in the coefficients
    flat = coef.ravel()
    G_mod = np.zeros((rank, flat.size))
    G_jac = np.zeros((Jp.size, flat.size))
    for q in range(flat.size):
        h = 1e-7 * max(1.0, abs(flat[q]))
        vals = []
        for sign in (1.0, -1.0):
            c = flat.copy()
            c[q] += sign * h
            got = _mult_of(c.reshape(coef.shape), order, T)
            if got is None:
                vals = None
                break
            # the same multiplier: the nearest to each base one
            mods = [abs(got[0][int(np.argmin(np.abs(got[0] - lk)))]) for lk in lam]
            vals.append((np.array(mods), got[1].ravel()))
        if vals is None:
            G_mod[:, q] = np.inf
            continue
        G_mod[:, q] = (vals[0][0] - vals[1][0]) / (2 * h)
        G_jac[:, q] = (vals[0][1] - vals[1][1]) / (2 * h)
    with np.errstate(invalid="ignore"):
        mult_std = np.sqrt(np.maximum(np.einsum("kq,qp,kp->k", G_mod, cov, G_mod), 0.0))
        jac_std = np.sqrt(np.maximum(np.einsum("kq,qp,kp->k", G_jac, cov, G_jac), 0.0))
    fixed = mean + (s_star @ D) * spread
    resid = Y - (mean + ((design @ coef) @ D) * spread)
    return ObservedMultipliers(
        jacobian=_frozen(Jp),
        jacobian_std=_frozen(jac_std.reshape(Jp.shape)),
        multipliers=tuple(complex(x) for x in lam),
        multiplier_std=tuple(float(x) for x in mult_std),
        fixed_point=(float(fixed[0]), float(fixed[1])),
        directions=_frozen(D),
        rank=rank,
        spread_ratio=ratio,
        residual_rms=tuple(float(x) for x in np.sqrt(np.mean(resid**2, axis=0))),
        pairs=n,
        order=order,
    )
