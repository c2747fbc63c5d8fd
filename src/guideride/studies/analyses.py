"""Analyses of a batch of cases: the open registry the study executor runs.

An analysis is a function ``analysis(batch) -> dict of arrays``: it gets a
:class:`CaseBatch` (the cases' variable values in SI, their case numbers and seeds,
the base vehicle and the study's ``[analysis]`` options) and returns, for each
output, an array whose first axis runs over the batch's cases (``(n,)`` or
``(n, k...)``). It evaluates the whole batch at once with the package's batched
kernels. If it raises, the executor splits the batch in halves until it finds the
cases that raise, and records each as failed with its error (see
:func:`guideride.studies.execute.compute_chunk`); the other cases complete.

Register one with :func:`register` (or name it ``"package.module:function"`` in a
study file), so that comfort maps, stability tracking and optimizer populations plug
in without touching the executor or the store.

Built-in analyses (numbers from :mod:`guideride.analysis.frequency`,
:mod:`guideride.analysis.spectra`, :mod:`guideride.analysis.timedomain`; this module
organises the cases):

``rms_wd``
    Linear spectral r.m.s. lateral acceleration at each vehicle's ``ell`` for one
    wall's roughness (eqs. 48-50): ``rms_m_s2`` over the band and the ISO 2631-1
    Wd-weighted ``rms_wd_m_s2`` (k not applied), integrated by the trapezoidal rule
    in f on ``n_freq`` log-spaced points (the quadrature of
    :meth:`guideride.Spectrum.rms_wd` on that grid), the batch's models built
    vectorised and evaluated in one compiled call
    (:func:`guideride.studies.ride_batch.one_wall_acceleration`: the pole-residue form
    checked against the direct solve; agrees with :func:`guideride.acceleration_spectrum`
    on the same grid to about 1e-13); an unstable vehicle (no stationary response)
    gets NaN and ``stable = 0``.
    ``points_per_peak`` [-] is the number of grid points in the half-power bandwidth
    of the vehicle's sharpest mode: below about 2 the grid does not resolve that
    peak and the RMS is uncertain (measured on the 386 stable designs of 512 of
    ``examples/studies/random.toml``, 1000 points against 20001: median error 2e-6,
    99th percentile 0.7 %, worst 7 %, at damping ratios near 1e-4; where
    ``points_per_peak >= 2``, at most 3.1e-6; 4.8e-6 over 89 such designs spread over
    1e5 by ``benchmarks/sweep.py``). AIRTRANS itself has 2.7 points in its
    sharpest peak (damping ratio 0.007 at 17.9 Hz) at the default 1000.
    Options: ``roughness`` (preset, default ``airtrans-fig11``), ``band``
    (default 0.5-80 Hz), ``n_freq`` (default :data:`DEFAULT_N_FREQ`), ``dof`` (6).
``comfort``
    For a comfort map (speed x passenger position ...): the same batch of PSDs
    through :func:`guideride.comfort.spectral_comfort` (the comfort issue's batch
    function): ISO 2631-1 ``a_w`` [m/s^2], the EN 12299 chi-square prediction
    ``a_p95`` [m/s^2], its lateral mean comfort ``n_mv`` [-], Sperling ``wz`` [-]
    and the equivalent bandwidth ``b_e`` [Hz]; ranked by ``n_mv``. Options as
    ``rms_wd`` (the band must cover 0.5-80 Hz).
``stability``
    Eigenvalues of each linear model's A (one batched ``numpy.linalg.eigvals``):
    spectral abscissa ``max_real_1_s`` [1/s], least damping ratio of the
    oscillatory modes ``min_damping_ratio`` [-], the frequency of that mode
    ``f_least_damped_hz`` [Hz] and ``stable``.
``design``
    An optimizer population through :class:`guideride.studies.design.DesignEvaluator`
    (the design issue's batched evaluator, built vectorised from the element table):
    ``wd_rms`` [m/s^2] over (``speed``, ``ell``), ``guidewheel_force_rms`` [N] and
    ``steer_rms`` [rad] over ``speed``, ``max_real`` [1/s] and ``min_damping`` [-]
    over ``stability_speed``, ``wd_rms_worst`` (the largest ``wd_rms`` over speeds
    and seats) and ``stable`` (at every speed); ranked by ``wd_rms_worst``. The
    variables must be vehicle parameters other than V and ell. Options: ``speeds``,
    ``ells``, ``check_speeds`` (lists, units allowed), ``roughness`` (default
    ``airtrans-800ft``), ``dof``, ``n_freq`` (the evaluator's default), ``band``.
``timedomain``
    Nonlinear time domain (Part II laws) on a synthesized wall profile per case
    (:func:`guideride.profiles.synthesize`, seeded by the case's seed, so a
    Monte Carlo's realizations are independent and reproducible), one ensemble
    :func:`guideride.simulate` per batch at a fixed step ``dt``: ``rms_m_s2``
    and ``peak_m_s2`` of the acceleration after ``settle``, its Wd-weighted
    r.m.s. ``rms_wd_m_s2`` (periodogram weighted by |Wd|, 0.5-80 Hz), the largest
    guidewheel force ``max_guidewheel_force_n`` and the fraction of time a
    guidewheel is off its wall ``contact_loss_fraction``.
    Options: ``duration`` (4 s), ``settle`` (1 s), ``dt`` (5e-4 s),
    ``roughness``, ``walls`` (``"one"``: the right wall smooth, or ``"two"``),
    ``coherence`` (two walls), ``dof``, ``linear`` (law groups kept linear).
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..vehicle.parameters import VehicleParameters

__all__ = ["CaseBatch", "AnalysisSpec", "register", "get", "names", "check_options",
           "ANALYSES", "RMS_WD_VERSION", "DESIGN_VERSION", "COMFORT_OUTPUTS"]


@dataclass(frozen=True)
class CaseBatch:
    """The cases one task evaluates.

    Attributes
    ----------
    index : ndarray of int64
        The cases' numbers in the study.
    values : dict
        Variable name -> SI values, one per case.
    seeds : ndarray of uint64
        Per-case seeds (:func:`guideride.studies.study.case_seeds`).
    base : VehicleParameters
        The nominal vehicle.
    options : dict
        The study's ``[analysis]`` options.
    """

    index: np.ndarray
    values: dict
    seeds: np.ndarray
    base: VehicleParameters
    options: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.index.size)

    def __repr__(self) -> str:
        span = f"{self.index[0]}-{self.index[-1]}" if len(self) else "none"
        return f"CaseBatch: {len(self)} cases ({span}) over {', '.join(self.values)}"

    def subset(self, sel) -> CaseBatch:
        """The cases at positions ``sel`` (a slice or index array)."""
        return CaseBatch(self.index[sel], {k: v[sel] for k, v in self.values.items()},
                         self.seeds[sel], self.base, self.options)

    def vehicles(self) -> list[VehicleParameters]:
        """Each case's vehicle: :func:`guideride.model.nondim.vary` of the base (another
        configuration than AIRTRANS: the base's ``replace``, its parameters checked)."""
        from ..model.nondim import vary

        names = list(self.values)
        cols = [np.asarray(self.values[k], dtype=float) for k in names]
        if _is_table(self.base):
            return [self.base.replace(**{k: float(c[i]) for k, c in zip(names, cols,
                                                                        strict=True)})
                    for i in range(len(self))]
        return [vary(self.base, {k: float(c[i]) for k, c in zip(names, cols, strict=True)})
                for i in range(len(self))]

    def option(self, name: str, default):
        return self.options.get(name, default)


@dataclass(frozen=True)
class AnalysisSpec:
    """A registered analysis.

    Attributes
    ----------
    name : str
    func : callable
        ``func(batch: CaseBatch) -> dict of arrays``.
    units : dict
        Output name -> unit text (stored in the store's attributes).
    dims : dict
        Output name -> names of its trailing dimensions (default ``NAME_dim1`` ...).
    coords : callable or None
        ``coords(options, base) -> {dim: (values, unit)}`` for the trailing dimensions.
    best : tuple
        ``(output, "min" | "max")``: what ``guideride sweep --summary`` ranks by.
    description : str
    version : str
        Names how the analysis computes its numbers (method, default grid and
        quadrature); a study records it in its definition
        (:meth:`guideride.studies.study.Study.definition`), so that a store
        computed another way is not resumed with these numbers. Empty: not recorded.
    options : tuple of str or None
        The ``[analysis]`` keys the analysis reads; a study file giving any other
        key is refused (:func:`check_options`). None: not declared, any key passes
        (an analysis registered without the list).
    """

    name: str
    func: Callable
    units: dict = field(default_factory=dict)
    dims: dict = field(default_factory=dict)
    coords: Callable | None = None
    best: tuple | None = None
    description: str = ""
    version: str = ""
    options: tuple | None = None


ANALYSES: dict[str, AnalysisSpec] = {}


def register(name: str, func: Callable, *, units: Mapping | None = None,
             dims: Mapping | None = None, coords: Callable | None = None,
             best: tuple | None = None, description: str = "",
             version: str = "", options=None) -> AnalysisSpec:
    """Register an analysis under a name a study file can give.

    Parameters
    ----------
    name : str
    func : callable
        ``func(batch: CaseBatch) -> dict`` of arrays with the batch on the first axis.
    units : mapping, optional
        Output -> unit text.
    dims : mapping, optional
        Output -> trailing dimension names.
    coords : callable, optional
        ``coords(options, base) -> {dim: (values, unit)}``.
    best : (str, "min" | "max"), optional
        The output the summary ranks the cases by.
    description : str
    version : str, optional
        How the numbers are computed (see :class:`AnalysisSpec`); recorded in the
        definition of each study that runs it.
    options : iterable of str, optional
        The ``[analysis]`` keys it reads; any other key of a study file is refused.
        Not given: every key passes.

    Returns
    -------
    AnalysisSpec

    Examples
    --------
    >>> import numpy as np
    >>> from guideride.studies import analyses
    >>> spec = analyses.register("mass_ratio", lambda b: {"ratio": np.asarray(
    ...     [v.M / b.base.M for v in b.vehicles()])}, units={"ratio": "-"})
    >>> spec.name in analyses.names()
    True
    """
    if best is not None and best[1] not in ("min", "max"):
        raise ParameterError("best", f"must be (output, 'min' | 'max'), got {best!r}")
    spec = AnalysisSpec(name, func, dict(units or {}), dict(dims or {}), coords, best,
                        description, version,
                        None if options is None else tuple(sorted(options)))
    ANALYSES[name] = spec
    return spec


def check_options(name: str, options: Mapping) -> None:
    """Refuse the ``[analysis]`` keys that the analysis ``name`` does not read.

    Parameters
    ----------
    name : str
        A registered analysis (an unregistered or undeclared one checks nothing).
    options : mapping
        The study's ``[analysis]`` table.

    Raises
    ------
    ParameterError
        (``analysis.KEY``) a key that is misspelt or that this analysis does not
        use, with the allowed keys.

    Examples
    --------
    >>> check_options("stability", {"dof": 4})
    >>> check_options("stability", {"n_freq": 64})
    Traceback (most recent call last):
    ...
    guideride.errors.ParameterError: analysis.n_freq: not an option of the 'stability' ...
    """
    spec = ANALYSES.get(name)
    if spec is None or spec.options is None:
        return
    bad = sorted(k for k in options if k not in spec.options)
    if bad:
        allowed = ", ".join(spec.options) or "none"
        raise ParameterError(f"analysis.{bad[0]}", f"not an option of the {name!r} analysis "
                             f"(misspelt, or used by another analysis); allowed: {allowed}")


def names() -> list[str]:
    """The registered analyses' names."""
    return sorted(ANALYSES)


def get(name: str) -> AnalysisSpec:
    """The analysis of a name, or of ``"package.module:function"`` (imported).

    Raises
    ------
    ParameterError
        Unknown name, or an import path that does not import.
    """
    if name in ANALYSES:
        return ANALYSES[name]
    if ":" in name:
        mod, _, attr = name.partition(":")
        try:
            obj = getattr(importlib.import_module(mod), attr)
        except (ImportError, AttributeError) as exc:
            raise ParameterError("study.analysis", f"cannot import {name!r}: {exc}") from None
        if isinstance(obj, AnalysisSpec):
            return obj
        if not callable(obj):
            raise ParameterError("study.analysis", f"{name!r} is not callable")
        return AnalysisSpec(name, obj, dict(getattr(obj, "units", {}) or {}),
                            dict(getattr(obj, "dims", {}) or {}), None,
                            getattr(obj, "best", None), obj.__doc__ or "")
    raise ParameterError("study.analysis", f"unknown analysis {name!r}; allowed: "
                         f"{', '.join(names())} or 'package.module:function'")


# ----------------------------------------------------------------------
# built-in analyses
def _band(opts) -> tuple[float, float]:
    from ..units import to_si

    band = opts.get("band", [0.5, 80.0])
    if not isinstance(band, (list, tuple)) or len(band) != 2:
        raise ParameterError("analysis.band", f"must be [fmin, fmax] in Hz, got {band!r}")
    lo, hi = (to_si("analysis.band", b, "frequency") for b in band)
    if not 0 < lo < hi:
        raise ParameterError("analysis.band", f"needs 0 < fmin < fmax, got {band!r}")
    return lo, hi


def _dof(opts) -> int:
    dof = opts.get("dof", 6)
    if dof not in (4, 6):
        raise ParameterError("analysis.dof", f"must be 6 or 4, got {dof!r}")
    return int(dof)


def _int_option(opts, name, default, lo):
    v = opts.get(name, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ParameterError(f"analysis.{name}", f"must be an integer >= {lo}, got {v!r}")
    return int(v)


def _models(batch: CaseBatch, dof: int):
    from ..model.equations import linearize

    return [linearize(p, dof=dof) for p in batch.vehicles()]


def _is_table(base) -> bool:
    """A vehicle of a configuration other than AIRTRANS (its own element table)."""
    from ..vehicle.configurations import configuration_of

    return configuration_of(base) != "airtrans"


#: The analyses that take a configuration other than AIRTRANS.
TABLE_ANALYSES = ("rms_wd", "comfort", "stability", "design")
#: The built-in analyses.
_BUILTIN = (*TABLE_ANALYSES, "timedomain")


def require_table_analysis(name: str, base) -> None:
    """Refuse a built-in analysis that applies only to the AIRTRANS for another
    configuration (a registered or ``module:function`` analysis is the user's).

    Parameters
    ----------
    name : str
        The analysis.
    base : ConfigurationParameters
        The study's vehicle.

    Raises
    ------
    ParameterError
        Naming ``study.analysis`` and the configuration.
    """
    if name in _BUILTIN and name not in TABLE_ANALYSES:
        raise ParameterError("study.analysis", f"{name!r} applies only to configuration "
                                               f"'airtrans', not to {base.configuration!r}; "
                                               f"allowed: {', '.join(TABLE_ANALYSES)}")


def _stable_mask(models) -> tuple[np.ndarray, np.ndarray]:
    lam = np.linalg.eigvals(np.stack([m.A for m in models]))
    return np.all(lam.real < 0, axis=1), lam


def spectral_rms(batch: CaseBatch) -> dict:
    """The ``rms_wd`` analysis (see the module docstring): one compiled call per batch,
    :func:`guideride.studies.ride_batch.one_wall_acceleration`."""
    from ..analysis.roughness import roughness_preset
    from ..freqgrid import log_band
    from .ride_batch import one_wall_acceleration

    opts = batch.options
    lo, hi = _band(opts)
    nf = _int_option(opts, "n_freq", DEFAULT_N_FREQ, 16)
    rough = roughness_preset(opts.get("roughness", "airtrans-fig11"))
    dof = _dof(opts)
    if _is_table(batch.base):
        from .design_table import table_one_wall_acceleration

        _refuse_4dof(dof, batch.base)
        refuse_toppling(batch)
        r = table_one_wall_acceleration(batch.base, _table_values(batch), rough,
                                        log_band(lo, hi, nf))
    else:
        r = one_wall_acceleration(batch.base, _vehicle_values(batch), rough,
                                  log_band(lo, hi, nf), dof=dof)
    stable = r["max_real"] < 0
    return {"rms_m_s2": np.sqrt(r["msq"]), "rms_wd_m_s2": np.sqrt(r["msq_wd"]),
            "stable": stable.astype(float),
            "points_per_peak": _points_per_peak(r["eigenvalues"], lo, hi, nf)}


def _refuse_4dof(dof: int, base) -> None:
    if dof == 4:
        raise ParameterError("dof", f"the 4-DOF model (rigid steering links) applies only to "
                                    f"configuration 'airtrans', not to {base.configuration!r}")


def refuse_toppling(batch: CaseBatch) -> None:
    """Refuse a batch of a configuration with roll in which a case topples
    (``k_phi <= M g h``), as the case's vehicle refuses it (the ``stability`` and
    ``comfort`` analyses build each case's vehicle): the executor then records that
    case as failed with the error naming ``k_phi``, in every analysis alike.

    Parameters
    ----------
    batch : CaseBatch
        The cases; their vehicle a configuration other than AIRTRANS.

    Raises
    ------
    ParameterError
        Naming ``k_phi``, the first toppling case's ``k_phi`` [N m/rad] and ``M g h``
        [N m/rad].

    Examples
    --------
    >>> import numpy as np
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> p = generic_bogie_side()
    >>> batch = CaseBatch(base=p, index=np.arange(2), values={"k_phi": np.array([
    ...     2.0 * p.k_phi, 1e3])}, seeds=np.zeros(2, dtype=np.uint64), options={})
    >>> refuse_toppling(batch.subset(slice(0, 1)))
    >>> try:
    ...     refuse_toppling(batch)
    ... except ParameterError as e:
    ...     print(e.name)
    k_phi
    """
    from ..units import G_STANDARD

    base = batch.base
    if not base.roll:
        return
    n = len(batch)
    col = {k: np.asarray(batch.values.get(k, base.values[k]), dtype=float) * np.ones(n)
           for k in ("k_phi", "M", "h")}
    bad = np.flatnonzero(~(col["k_phi"] > col["M"] * G_STANDARD * col["h"]))
    if bad.size:   # the case's vehicle raises the configuration's own error
        i = int(bad[0])
        base.replace(**{k: float(np.asarray(v, dtype=float).reshape(n)[i])
                        for k, v in batch.values.items()})


def _checked_values(batch: CaseBatch, keys) -> dict:
    """The batch's varied values (N,) [SI] by key, every value checked against its key's
    rule in one vectorised pass; the first bad one raises the ParameterError that
    :func:`guideride.vehicle.keys.check_value` gives it."""
    from ..vehicle.keys import SI_RANGE, check_value

    out = {}
    for k, v in batch.values.items():
        a = np.asarray(v, dtype=float).reshape(len(batch))
        rule = keys[k].rule
        ok = np.isfinite(a) & (np.abs(a) <= SI_RANGE[1])
        if rule == "positive":
            ok &= (a > 0) & (a >= SI_RANGE[0])
        elif rule == "nonnegative":
            ok &= a >= 0
        for x in a[~ok]:
            check_value(k, keys[k], float(x))
        out[k] = a
    return out


def _table_values(batch: CaseBatch) -> dict:
    """The cases' parameters (N,) [SI] of another configuration, each checked by its
    key's rules (:class:`~guideride.vehicle.configurations.ConfigurationParameters`:
    the first bad value raises its ParameterError)."""
    keys = batch.base.spec.all_keys(batch.base.roll)
    return _checked_values(batch, keys)


def _vehicle_values(batch: CaseBatch) -> dict:
    """The cases' vehicle parameters (N,) [SI], each checked as the parameter set
    checks it (:func:`guideride.vehicle.keys.check_value`: the first bad value raises its
    ParameterError); Table 3 groups go through :meth:`CaseBatch.vehicles`."""
    from ..model.nondim import classify
    from ..vehicle.parameters import VEHICLE_KEYS

    if not all(classify(k) == ("dimensional", k) for k in batch.values):
        vs = batch.vehicles()
        return {k: np.array([getattr(v, k) for v in vs], dtype=float) for k in VEHICLE_KEYS}
    return _checked_values(batch, VEHICLE_KEYS)


def _spectra(batch: CaseBatch):
    """PSDs of the batch's stable vehicles: (f, psd of the stable ones, stable mask, models)."""
    from ..analysis.roughness import roughness_preset
    from ..analysis.spectra import acceleration_spectrum
    from ..freqgrid import log_band

    opts = batch.options
    lo, hi = _band(opts)
    nf = _int_option(opts, "n_freq", DEFAULT_N_FREQ, 16)
    rough = roughness_preset(opts.get("roughness", "airtrans-fig11"))
    models = _models(batch, _dof(opts))
    stable, lam = _stable_mask(models)
    good = np.flatnonzero(stable)
    f = log_band(lo, hi, nf)
    s = acceleration_spectrum([models[i] for i in good], rough, f) if good.size else None
    return f, s, stable, (lo, hi), _points_per_peak(lam, lo, hi, nf)


#: Default number of log-spaced frequencies of the spectral analyses.
DEFAULT_N_FREQ = 1000
#: How ``rms_wd`` computes (recorded in each study's definition): stores of the
#: per-vehicle path (guideride.linearize + acceleration_spectrum, before this
#: record) agree to about 1e-13 but not bit for bit, and are not resumed.
RMS_WD_VERSION = ("2: compiled one-wall kernel (studies.ride_batch.one_wall_acceleration), "
                  "trapezoid in f on n_freq log-spaced points (default 1000)")
#: How ``design`` computes: the kernel's sums weight output rows by index (the stores
#: made before it was recorded differ in the last bit of some values, and are not resumed).
DESIGN_VERSION = ("2: DesignEvaluator, compiled kernel with indexed weighted sums, "
                  "trapezoid in ln f on n_freq log-spaced points (default 192)")


def _points_per_peak(lam: np.ndarray, lo: float, hi: float, nf: int) -> np.ndarray:
    """Grid points per half-power bandwidth of the sharpest oscillatory mode [-].

    A mode ``lambda = -sigma + j w_d`` has a resonance peak of half-power width
    ``2 sigma / (2 pi)`` [Hz] at ``w_d / (2 pi)``; the log grid's spacing there is
    ``f ln(hi/lo) / (nf - 1)``. Measured on the 386 stable designs of 512 random
    ones (1000 points against 20001): where this is >= 2 the Wd RMS agrees to 3e-6;
    every error above 1e-3 had a value below 0.3."""
    sigma = -lam.real
    fd = np.abs(lam.imag) / (2 * math.pi)
    osc = lam.imag > 1e-9 * np.maximum(np.abs(lam), 1.0)
    spacing = np.clip(fd, lo, hi) * math.log(hi / lo) / (nf - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(osc, np.abs(2 * sigma / (2 * math.pi)) / spacing, np.inf)
    out = ratio.min(axis=1)
    return np.where(np.isfinite(out), out, float(nf))


def comfort(batch: CaseBatch) -> dict:
    """The ``comfort`` analysis: :func:`guideride.comfort.spectral_comfort` of each PSD."""
    from ..comfort import spectral_comfort

    f, s, stable, _, ppp = _spectra(batch)
    n = stable.size
    out = {k: np.full(n, math.nan) for k in COMFORT_OUTPUTS}
    good = np.flatnonzero(stable)
    if good.size:
        c = spectral_comfort(f, np.asarray(s.psd).reshape(good.size, f.size))
        for k in COMFORT_OUTPUTS:
            out[k][good] = np.asarray(c[k], dtype=float).reshape(good.size)
    out["stable"] = stable.astype(float)
    out["points_per_peak"] = ppp
    return out


#: Outputs of the ``comfort`` analysis (from :func:`guideride.comfort.spectral_comfort`).
COMFORT_OUTPUTS = {"a_w": "m/s^2", "a_p95": "m/s^2", "n_mv": "-", "wz": "-", "b_e": "Hz"}


def stability(batch: CaseBatch) -> dict:
    """The ``stability`` analysis (see the module docstring)."""
    models = _models(batch, _dof(batch.options))
    stable, lam = _stable_mask(models)
    absl = np.abs(lam)
    osc = lam.imag > 1e-9 * np.maximum(absl, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(osc, -lam.real / np.where(absl > 0, absl, 1.0), np.inf)
    k = np.argmin(zeta, axis=1)
    rows = np.arange(len(models))
    has = np.isfinite(zeta[rows, k])
    return {"max_real_1_s": lam.real.max(axis=1),
            "min_damping_ratio": np.where(has, zeta[rows, k], math.nan),
            "f_least_damped_hz": np.where(has, lam.imag[rows, k] / (2 * math.pi), math.nan),
            "stable": stable.astype(float)}


_EVALUATORS: dict = {}


def _evaluator(variables: tuple, options: dict, base):
    """A DesignEvaluator per (variables, options, base), built once per process."""
    import json

    from ..vehicle.parameters import dumps_toml
    from .design import DesignEvaluator

    # the vehicle's file text: every value and law (a layout's repr shows its name only)
    key = (variables, json.dumps(options, sort_keys=True, default=str), dumps_toml(base))
    if key not in _EVALUATORS:
        kw = {k: options[k] for k in ("speeds", "ells", "check_speeds", "roughness", "n_freq")
              if k in options}
        if "band" in options:
            kw["band"] = _band(options)
        check_options("design", options)
        _EVALUATORS.clear()
        _EVALUATORS[key] = DesignEvaluator(base, variables, dof=_dof(options), **kw)
    return _EVALUATORS[key]


def design(batch: CaseBatch) -> dict:
    """The ``design`` analysis: an optimizer population through DesignEvaluator."""
    names = tuple(batch.values)
    if _is_table(batch.base):
        refuse_toppling(batch)
    ev = _evaluator(names, batch.options, batch.base)
    r = ev.evaluate(np.stack([np.asarray(batch.values[k], dtype=float) for k in names],
                             axis=1))
    worst = r.wd_rms.reshape(len(batch), -1)
    with np.errstate(invalid="ignore"):
        worst = np.where(np.isnan(worst).any(axis=1), np.nan, worst.max(axis=1))
    return {"wd_rms": r.wd_rms, "guidewheel_force_rms": r.guidewheel_force_rms,
            "steer_rms": r.steer_rms, "max_real": r.max_real, "min_damping": r.min_damping,
            "wd_rms_worst": worst, "stable": r.stable.astype(float)}


def _design_coords(options: dict, base) -> dict:
    probe = (next(k for k in base.spec.all_keys(base.roll) if k not in ("V", "ell")),) \
        if _is_table(base) else ("k1",)
    ev = _evaluator(probe, {k: v for k, v in options.items()}, base)
    return {"speed": (ev.speeds, "m/s"), "ell": (ev.ells, "m"),
            "stability_speed": (np.concatenate([ev.speeds, ev.check_speeds]), "m/s")}


def timedomain(batch: CaseBatch) -> dict:
    """The ``timedomain`` analysis (see the module docstring)."""
    from ..analysis.roughness import roughness_preset
    from ..analysis.timedomain import profiles
    from ..analysis.timedomain.run import simulate
    from ..model.nonlinear import nonlinear_model
    from ..units import to_si
    from ..weighting import wd_magnitude

    opts = batch.options
    T = to_si("analysis.duration", opts.get("duration", 4.0), "time")
    settle = to_si("analysis.settle", opts.get("settle", 1.0), "time")
    dt = to_si("analysis.dt", opts.get("dt", 5e-4), "time")
    if not 0 <= settle < T:
        raise ParameterError("analysis.settle", f"must lie in [0, duration = {T:g} s), got "
                                                f"{settle:g} s")
    walls = opts.get("walls", "one")
    if walls not in ("one", "two"):
        raise ParameterError("analysis.walls", f"must be 'one' or 'two', got {walls!r}")
    coherence = float(opts.get("coherence", 0.0))
    linear = tuple(opts.get("linear", ()))
    rough = roughness_preset(opts.get("roughness", "airtrans-fig11"))
    band = tuple(float(b) for b in opts.get("spatial_band", (0.05, 10.0)))
    dof = _dof(opts)
    vehicles = batch.vehicles()
    models = [nonlinear_model(p, dof=dof, linear=linear) for p in vehicles]
    inputs = []
    for p, seed in zip(vehicles, batch.seeds, strict=True):
        length = max(p.V * T + 2 * p.d1 + 1.0, 1.01 / band[0])
        w = profiles.synthesize(rough, length, band=band, seed=int(seed),
                                coherence=coherence if walls == "two" else 0.0)
        if walls == "one":
            w = profiles.WallProfiles(w.left, profiles.ZeroProfile(), name=w.name)
        inputs.append(w)
    th = simulate(models, inputs, duration=T, dt=dt,
                  outputs=("acceleration", "guidewheel_forces", "contact"))
    keep = th.t >= settle
    y = np.asarray(th.y)[keep]                          # (R, N)
    yc = y - y.mean(axis=0)
    R = y.shape[0]
    Y = np.fft.rfft(yc, axis=0)
    f = np.fft.rfftfreq(R, dt)
    P = 2.0 * np.abs(Y) ** 2 / R ** 2                   # mean-square per bin
    P[0] /= 2.0
    if R % 2 == 0:
        P[-1] /= 2.0
    inb = (f >= 0.5) & (f <= 80.0)
    W2 = np.zeros_like(f)
    W2[inb] = wd_magnitude(f[inb]) ** 2
    F = np.asarray(th.guidewheel_force)[keep]           # (R, 4, N)
    C = np.asarray(th.contact)[keep]
    return {"rms_m_s2": np.sqrt(np.mean(yc ** 2, axis=0)),
            "peak_m_s2": np.max(np.abs(y), axis=0),
            "rms_wd_m_s2": np.sqrt(np.sum(P * W2[:, None], axis=0)),
            "max_guidewheel_force_n": np.max(np.abs(F), axis=(0, 1)),
            "contact_loss_fraction": np.mean(~C.all(axis=1), axis=0)}


#: The ``[analysis]`` keys each built-in analysis reads (any other is refused).
_SPECTRAL_OPTIONS = ("roughness", "band", "n_freq", "dof")
_DESIGN_OPTIONS = ("speeds", "ells", "check_speeds", "roughness", "n_freq", "band", "dof")
_TIMEDOMAIN_OPTIONS = ("duration", "settle", "dt", "walls", "coherence", "linear", "roughness",
                       "spatial_band", "dof")
_PPP = "- (grid points per half-power bandwidth of the sharpest mode; < 2: peak unresolved)"
register("rms_wd", spectral_rms, units={"rms_m_s2": "m/s^2", "rms_wd_m_s2": "m/s^2",
                                        "stable": "1 stable, 0 unstable",
                                        "points_per_peak": _PPP},
         best=("rms_wd_m_s2", "min"), version=RMS_WD_VERSION, options=_SPECTRAL_OPTIONS,
         description="linear spectral RMS and Wd RMS (eqs. 48-50, ISO 2631-1)")
register("comfort", comfort, units={**COMFORT_OUTPUTS, "stable": "1 stable, 0 unstable",
                                    "points_per_peak": _PPP},
         best=("n_mv", "min"), options=_SPECTRAL_OPTIONS,
         description="comfort map: guideride.comfort.spectral_comfort (ISO 2631-1 a_w, "
                     "EN 12299 a_P95 and N_MV, Sperling Wz)")
register("stability", stability, units={"max_real_1_s": "1/s", "min_damping_ratio": "-",
                                        "f_least_damped_hz": "Hz",
                                        "stable": "1 stable, 0 unstable"},
         best=("min_damping_ratio", "max"), options=("dof",),
         description="eigenvalues of the linear model: spectral abscissa, least damping")
register("design", design,
         units={"wd_rms": "m/s^2", "guidewheel_force_rms": "N", "steer_rms": "rad",
                "max_real": "1/s", "min_damping": "-", "wd_rms_worst": "m/s^2",
                "stable": "1 stable at every speed, 0 not"},
         dims={"wd_rms": ("speed", "ell"), "guidewheel_force_rms": ("speed",),
               "steer_rms": ("speed",), "max_real": ("stability_speed",),
               "min_damping": ("stability_speed",)},
         coords=_design_coords, best=("wd_rms_worst", "min"), version=DESIGN_VERSION,
         options=_DESIGN_OPTIONS,
         description="optimizer population: guideride.studies.design.DesignEvaluator")
register("timedomain", timedomain,
         units={"rms_m_s2": "m/s^2", "peak_m_s2": "m/s^2", "rms_wd_m_s2": "m/s^2",
                "max_guidewheel_force_n": "N", "contact_loss_fraction": "-"},
         best=("rms_wd_m_s2", "min"), options=_TIMEDOMAIN_OPTIONS,
         description="nonlinear time domain on synthesized profiles (Part II laws)")
