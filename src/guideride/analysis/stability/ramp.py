"""Speed ramps: the critical speeds in one run, as GENSYS and SIMPACK find them.

:func:`speed_ramp` integrates the vehicle on a straight, smooth guideway while its speed
changes at a constant rate ``r`` [m/s^2], from a small disturbance in each mode, and
reports where the oscillation's envelope grows.

The run is :func:`guideride.analysis.timedomain.simulate` with a speed profile (a
:class:`~guideride.model.path.PathInput`, the route machinery's varying speed: every
``c/V`` slip term uses the current speed), in segments of at most a factor 2 in speed,
each with the fixed RK4 step that the step limit over its own speeds allows, the state
carried from one segment to the next. A layout other than AIRTRANS (a bogie layout, a
roll vehicle, a model file) runs its element table on the same compiled RK4
(:class:`~.table_flow.TablePlant`: the slip terms scaled by ``V_ref / V(t)``, the lag
rates ``V(t) / sigma`` at every stage), its modes those of the kernel's own Jacobian
(with the tyres' lag states where they lag); the envelope, the growth rate and the
tolerance below are the same.

The envelope
------------
At each recorded instant the state ``x`` is projected on the modes of the model
linearized (about the straight-guideway equilibrium) at the current speed ``V(t)``:
``y_k = w_k^H x`` (``w_k`` the left eigenvectors, ``w_k^H v_j = delta_kj``), the right
eigenvector ``v_k`` scaled so that its largest displacement is 1 m (or 1 rad). The
envelope of mode ``k`` is ``A_k = 2 |y_k|`` [m or rad]: the amplitude of that
coordinate in the mode. This separates modes of nearly equal frequency (the preset's
two 18 Hz modes beat with a period of about 6 s), which no peak detector on one
coordinate can do in a ramp of a second or two.

The growth rate and the tolerance of a ramp's critical speed
------------------------------------------------------------
For a slowly varying system the modal coordinate obeys (WKB, first order in ``r``)::

    d ln A_k / dt = sigma_k(V(t)) - kappa_k(V) dV/dt + (beats with the other modes),
    kappa_k = Re(w_k^H dv_k/dV)   [s/m],

``sigma_k = Re lambda_k`` the frozen-speed growth rate. The shape term ``kappa_k`` is
computed from the eigenvectors and removed: ``ln A~_k = ln A_k + int kappa_k dV``.
The growth rate is measured over a window of ``T_w`` [s] centred on each instant::

    sigma^(t) = [ln A~_k(t + T_w/2) - ln A~_k(t - T_w/2)] / T_w
              = (1/T_w) int_window sigma_k(V(t')) dt'  (+ the beats' average),

the window's mean of ``sigma_k``. By the mean value theorem that mean is
``sigma_k(V(t*))`` for some ``t*`` in the window, so where ``sigma^`` changes sign,
``sigma_k`` is zero at a speed within ``r T_w / 2`` of the window's centre speed
``V(t)``. A detector that attributed ``sigma^`` to the window's end (a causal
estimate) would lag by ``r T_w / 2`` exactly (for ``sigma_k`` linear in ``V``); this
one attributes it to the centre, which removes the lag to first order and leaves
the bound. The crossing is interpolated between records ``dt_rec`` apart, so the
tolerance of each critical speed found is::

    dV_c = r (T_w / 2 + dt_rec)     [m/s]

(:attr:`RampResult.tolerance_m_s`). ``T_w`` should span a few periods of the modes
that matter, so that what is left of the beats averages out: by default
``T_w = 0.1 s`` (two periods of the 18 Hz mode). At 5 km/h/s (1.39 m/s^2) and
``T_w = 0.1 s``, ``dV_c`` is about 0.07 m/s; at 1 km/h/s about 0.014 m/s.

With the linear laws (``model="linear"``: every law of
:func:`guideride.model.laws.nonlinear_laws` replaced by its slope) the ramp finds the
eigenvalue critical speeds within ``dV_c``; with the nonlinear laws the envelope
shows what the laws do to the growth at finite amplitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import ParameterError
from ...model.nonlinear import nonlinear_model
from ...model.path import PathInput
from ...model.table import ELEMENT_NAMES
from ...units import to_si
from ...vehicle.configurations import configuration_of
from ...vehicle.parameters import VehicleParameters

__all__ = ["RampResult", "speed_ramp", "RAMP_MODELS", "LAW_GROUPS"]

#: The law groups that ``model="linear"`` keeps linear (all of them).
LAW_GROUPS = ("k1", "k2", "k4", "c", "c_t", "b_w")
#: The ramp's models.
RAMP_MODELS = ("nonlinear", "linear")
#: Most simulated time of one ramp [s].
MAX_RAMP_SECONDS = 600.0
#: A mode's growth counts where its envelope is at least this fraction of the largest.
RELEVANT = 1e-3
#: The default measurement window T_w [s].
DEFAULT_WINDOW = 0.1
#: The initial disturbance must be below this [m or rad] (the limit cycles' bound of an
#: unbounded motion: no guideway vehicle's guidance moves a metre).
MAX_AMPLITUDE = 1.0


@dataclass(frozen=True)
class RampResult:
    """A speed ramp's envelope and the speed bands where it grows.

    Attributes
    ----------
    t : ndarray, shape (R,)
        Recorded times [s].
    speed : ndarray, shape (R,)
        Speed at each record [m/s].
    amplitude : ndarray, shape (R,)
        The envelope: the largest modal amplitude ``max_k A_k`` [m or rad].
    modal : ndarray, shape (R, K)
        Each oscillatory mode's envelope ``A_k`` [m or rad].
    growth : ndarray, shape (R, K)
        Each mode's measured growth rate ``sigma^`` [1/s] (NaN within ``T_w / 2``
        of the ends, where the window does not fit).
    frequency_hz : ndarray, shape (K,)
        Each mode's frequency at the start speed [Hz].
    growth_bands : list of (float, float)
        Speed bands where an envelope grows [m/s], low to high.
    critical_speeds : list of float
        The band ends inside the ramp (where a growth rate changes sign) [m/s].
    rate : float
        Ramp rate [m/s^2] (> 0).
    window : float
        Measurement window ``T_w`` [s].
    tolerance_m_s : float
        ``r (T_w / 2 + dt_rec)`` [m/s]: how far a critical speed found may be from the
        frozen-speed one.
    meta : dict
        ``model``, ``vehicle``, ``dof``, ``v_start``, ``v_end``, ``segments`` (each
        ``(v0, v1, dt)``), ``disturbance``.
    """

    t: np.ndarray
    speed: np.ndarray
    amplitude: np.ndarray
    modal: np.ndarray
    growth: np.ndarray
    frequency_hz: np.ndarray
    growth_bands: list
    critical_speeds: list
    rate: float
    window: float
    tolerance_m_s: float
    meta: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        bands = ", ".join(f"{a:.4g}-{b:.4g}" for a, b in self.growth_bands) or "none"
        return (f"RampResult: {self.meta.get('model', '?')} laws, "
                f"{self.meta.get('v_start', 0):.4g} -> {self.meta.get('v_end', 0):.4g} m/s at "
                f"{self.rate:.4g} m/s^2, growth bands [{bands}] m/s "
                f"(+/- {self.tolerance_m_s:.2g} m/s)")

    def to_dict(self, max_points: int = 2000) -> dict:
        """The JSON form: ``growth_bands_m_s``, ``critical_speeds_m_s``,
        ``tolerance_m_s``, ``rate_m_s2``, ``window_s``, ``envelope`` (``speed_m_s``,
        ``amplitude``, ``t_s``) and ``modes`` (``frequency_hz``, ``growth_bands_m_s``,
        ``amplitude``).

        Parameters
        ----------
        max_points : int
            Most records of the envelope (every k-th record beyond).
        """
        step = max(1, int(math.ceil(self.t.size / max_points)))
        sl = slice(None, None, step)
        modes = []
        for k, f in enumerate(self.frequency_hz):
            modes.append({"frequency_hz": float(f),
                          "growth_bands_m_s": [list(b) for b in _merge(
                              _bands(self.speed, self.growth[:, k], self._relevant(k)),
                              self.tolerance_m_s)],
                          "amplitude": _finite_list(self.modal[sl, k])})
        return {"model": self.meta.get("model"), "vehicle": self.meta.get("vehicle"),
                "dof": self.meta.get("dof"), "v_start_m_s": self.meta.get("v_start"),
                "v_end_m_s": self.meta.get("v_end"), "rate_m_s2": self.rate,
                "window_s": self.window, "tolerance_m_s": self.tolerance_m_s,
                "growth_bands_m_s": [list(b) for b in self.growth_bands],
                "critical_speeds_m_s": list(self.critical_speeds),
                "segments": [list(s) for s in self.meta.get("segments", [])],
                "envelope": {"t_s": self.t[sl].tolist(), "speed_m_s": self.speed[sl].tolist(),
                             "amplitude": _finite_list(self.amplitude[sl])},
                "modes": modes}

    def _relevant(self, k: int) -> np.ndarray:
        return self.modal[:, k] >= RELEVANT * self.amplitude

    def to_xarray(self):
        """The envelope as an :class:`xarray.Dataset` on the time axis."""
        import xarray as xr

        return xr.Dataset(
            {"speed": ("t", self.speed, {"units": "m/s"}),
             "amplitude": ("t", self.amplitude, {"units": "m or rad"}),
             "modal_amplitude": (("t", "mode"), self.modal, {"units": "m or rad"}),
             "growth_rate": (("t", "mode"), self.growth, {"units": "1/s"})},
            coords={"t": ("t", self.t, {"units": "s"}),
                    "frequency": ("mode", self.frequency_hz, {"units": "Hz"})},
            attrs={"rate_m_s2": self.rate, "window_s": self.window,
                   "tolerance_m_s": self.tolerance_m_s,
                   "model": str(self.meta.get("model"))})

    def plot(self, path=None):
        """The envelope and the growth rate against speed.

        Parameters
        ----------
        path : str or Path, optional
            Also write the figure there (.png, .pdf, .svg; atomically).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...plotting import plot_speed_ramp

        return plot_speed_ramp(self, path)


def _finite_list(a) -> list:
    return [float(v) if np.isfinite(v) else None for v in np.asarray(a, dtype=float)]


def _bands(V, g, ok) -> list[tuple[float, float]]:
    """Speed bands [m/s] where ``g > 0`` (and ``ok``), the ends interpolated."""
    pos = (g > 0) & ok & np.isfinite(g)
    out = []
    i, n = 0, V.size
    while i < n:
        if not pos[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and pos[j + 1]:
            j += 1
        a = _cross(V, g, i - 1, i) if i > 0 and np.isfinite(g[i - 1]) else V[i]
        b = _cross(V, g, j, j + 1) if j + 1 < n and np.isfinite(g[j + 1]) else V[j]
        out.append((float(min(a, b)), float(max(a, b))))
        i = j + 1
    return out


def _cross(V, g, i, j) -> float:
    gi, gj = g[i], g[j]
    if gi == gj:
        return float(V[i])
    w = gi / (gi - gj)
    return float(V[i] + w * (V[j] - V[i]))


def _merge(bands, gap: float = 0.0) -> list[tuple[float, float]]:
    """Union of bands; bands less than ``gap`` apart are one (they cannot be told apart
    within the tolerance)."""
    out: list[list[float]] = []
    for a, b in sorted(bands):
        if out and a <= out[-1][1] + gap:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(float(a), float(b)) for a, b in out]


def _model(params: VehicleParameters, V: float, laws: str, dof: int):
    lin = LAW_GROUPS if laws == "linear" else ()
    return nonlinear_model(params.replace(V=float(V)), dof, linear=lin, curve=False)


def _modes(model, oscillatory: bool = True):
    """Modes of the linearization: eigenvalues (K,), right vectors (nx, K) scaled to a
    largest displacement of 1, left vectors (K, nx); the oscillatory ones (one of each
    pair), or every one with ``Im >= 0`` (a mode that turns overdamped along a ramp)."""
    return _modes_of(model.linearize().A, model.dof, oscillatory)


def _modes_of(A, n: int, oscillatory: bool = True):
    """:func:`_modes` of the state matrix ``A`` whose first ``n`` states are the
    displacements."""
    lam, vec = np.linalg.eig(A)
    W = np.linalg.inv(vec)
    keep = np.flatnonzero(lam.imag > 1e-9 if oscillatory else lam.imag >= 0)
    keep = keep[np.argsort(lam.imag[keep])]
    V = vec[:, keep]
    s = V[:n][np.argmax(np.abs(V[:n]), axis=0), np.arange(keep.size)]
    return lam[keep], V / s, W[keep] * s[:, None]


def _match(prev_vec, vec) -> np.ndarray:
    """Order of the columns of ``vec`` that follows ``prev_vec`` (largest MAC)."""
    from scipy.optimize import linear_sum_assignment

    num = np.abs(prev_vec.conj().T @ vec) ** 2
    den = np.outer(np.sum(np.abs(prev_vec) ** 2, 0), np.sum(np.abs(vec) ** 2, 0))
    row, col = linear_sum_assignment(-num / den)
    return col[np.argsort(row)]


def _say(progress, i: int, edges, r: float) -> None:
    """One line of progress before segment ``i`` of the run."""
    if progress is not None:
        a, b = edges[i], edges[i + 1]
        progress(f"speed ramp: segment {i + 1} of {len(edges) - 1}, {a:.4g} -> {b:.4g} m/s "
                 f"({abs(b - a) / r:.3g} s of motion)")


def _airtrans_run(params, model, dof, edges, x, r, sgn, lo, progress=None):
    """The AIRTRANS ramp: :func:`~guideride.analysis.timedomain.simulate` with a speed
    profile, segment by segment. Returns ``t`` (R,), ``V`` (R,), the states (R, nx, K)
    and the segments ``(v0, v1, dt)``."""
    from ..timedomain.profiles import WallProfiles, ZeroProfile
    from ..timedomain.run import simulate

    K = x.shape[1]
    zero = WallProfiles(ZeroProfile(), ZeroProfile(), name="smooth")
    t_all, v_all, X_all, segs = [], [], [], []
    t_off = 0.0
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        _say(progress, i, edges, r)
        mdl = _model(params, a, model, dof)
        Ts = abs(b - a) / r
        s_end = abs(b * b - a * a) / (2 * r)
        s = np.linspace(0.0, s_end * 1.05, 401)
        spd = np.sqrt(np.maximum(a * a + sgn * 2 * r * s, (0.5 * lo) ** 2))
        path = PathInput(s=s, arg_offset=np.zeros((s.size, len(ELEMENT_NAMES))),
                         force=np.zeros((s.size, 6)), speed=spd, name="ramp")
        th = simulate([mdl] * K, zero, duration=Ts, x0=x[: 2 * dof], path=path,
                      outputs=["states"])
        segs.append((float(a), float(b), float(th.meta["dt"])))
        first = 0 if not t_all else 1
        t_all.append(th.t[first:] + t_off)
        v_all.append(th.speed[first:])
        X_all.append(th.states[first:])
        x = th.states[-1]
        t_off += float(th.t[-1])
    Vt = np.concatenate(v_all)
    if Vt.ndim > 1:
        Vt = Vt[:, 0]
    return np.concatenate(t_all), Vt, np.concatenate(X_all), segs


def _table_run(plant, edges, x, r, sgn, progress=None):
    """A table layout's ramp: :meth:`~.table_flow.TablePlant.run` (the compiled RK4)
    with the speed ``V(t) = a + sgn r t`` at every stage, segment by segment (each
    with the step of its own speeds), each member (a column of ``x``) one run. Returns
    as :func:`_airtrans_run`."""
    from ..timedomain.steplimit import nice_step
    from .table_flow import MAX_RECORDS

    K = x.shape[1]
    t_all, v_all, X_all, segs = [], [], [], []
    t_off = 0.0
    for i, (a, b) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        _say(progress, i, edges, r)
        dt = nice_step(plant.step((a, b)))
        Ts = abs(b - a) / r
        m = max(1, int(math.ceil(Ts / dt - 1e-9)))
        h = Ts / m
        tau = np.arange(m) * h
        V_st = a + sgn * r * np.stack([tau, tau + 0.5 * h, tau + h], axis=1)
        every = max(1, int(math.ceil(m / MAX_RECORDS)))
        runs = [plant.run(x[:, k], np.full(m, h), V_st, every=every) for k in range(K)]
        steps = np.r_[np.arange(0, m + 1, every), [m] if m % every else []]
        tl = steps * h
        first = 0 if not t_all else 1
        segs.append((float(a), float(b), float(h)))
        t_all.append(tl[first:] + t_off)
        v_all.append((a + sgn * r * tl)[first:])
        X_all.append(np.stack([R for R, _ in runs], axis=-1)[first:])
        x = np.stack([xe for _, xe in runs], axis=1)
        t_off += Ts
    return np.concatenate(t_all), np.concatenate(v_all), np.concatenate(X_all), segs


def speed_ramp(params: VehicleParameters, v_start, v_end, rate, *, model: str = "nonlinear",
               dof: int = 6, amplitude=1e-4, window=None, grid: int = 400,
               progress=None) -> RampResult:
    """Run a speed ramp on a straight guideway and find where the envelope grows.

    Parameters
    ----------
    params : VehicleParameters or ConfigurationParameters or ModelVehicle
        The vehicle (its ``V`` is not used): the AIRTRANS, or any element table whose
        speed dependence is its ``1/V`` slip terms.
    v_start, v_end : float or str
        Start and end speed [m/s] (``"3 m/s"``, ``"10 km/h"``), > 0, different.
    rate : float or str
        Ramp rate [m/s^2] (``"5 km/h/s"``), > 0 (the sign follows start and end).
    model : {"nonlinear", "linear"}
        The element laws: the vehicle's (Part II), or every law at its slope.
    dof : {6}
        Degrees of freedom: the AIRTRANS runs its 6-DOF model (4 is refused: the
        simulated states are those of the 6-DOF coordinates); a table has its own.
    amplitude : float or str
        The initial disturbance: each oscillatory mode of the start speed at this
        largest displacement [m] (or rad), > 0 and < :data:`MAX_AMPLITUDE`. Default
        0.1 mm.
    window : float or str, optional
        The measurement window ``T_w`` [s]; default :data:`DEFAULT_WINDOW`.
    grid : int
        Speeds at which the modes are computed along the ramp (each record uses the
        nearest).
    progress : callable, optional
        Called with one line of text before each segment of the run.

    Returns
    -------
    RampResult

    Raises
    ------
    ParameterError
        A speed not > 0, equal speeds, a rate not > 0, a ramp longer than
        ``MAX_RAMP_SECONDS``, a ramp shorter than twice the window, an amplitude not in
        (0, ``MAX_AMPLITUDE``), ``dof=4``, an unknown model, a table whose gains or rows
        depend on the speed otherwise than as ``1/V``.

    Examples
    --------
    >>> import guideride as gr
    >>> r = speed_ramp(gr.airtrans(), "3 m/s", "0.3 m/s", "5 km/h/s", model="linear")
    >>> [[round(a, 1), round(b, 1)] for a, b in r.growth_bands]
    [[0.7, 2.2]]
    >>> round(r.tolerance_m_s, 3)
    0.071

    References
    ----------
    Eigenvalue critical speeds: :func:`guideride.analysis.stability.track`.
    """
    if model not in RAMP_MODELS:
        raise ParameterError("model", f"must be one of {', '.join(RAMP_MODELS)}, got {model!r}")
    v0 = to_si("ramp", v_start, "speed")
    v1 = to_si("ramp", v_end, "speed")
    r = to_si("rate", rate, "acceleration")
    if not (np.isfinite(v0) and np.isfinite(v1) and v0 > 0 and v1 > 0):
        raise ParameterError("ramp", f"the speeds must be finite and > 0 m/s, got {v0:g} and "
                                     f"{v1:g} m/s")
    if v0 == v1:
        raise ParameterError("ramp", f"the start and end speeds must differ, got {v0:g} m/s "
                                     "twice")
    if not (np.isfinite(r) and r > 0):
        raise ParameterError("rate", f"must be finite and > 0 m/s^2, got {r:g} m/s^2")
    T = abs(v1 - v0) / r
    if T > MAX_RAMP_SECONDS:
        raise ParameterError("rate", f"the ramp {v0:g} -> {v1:g} m/s at {r:g} m/s^2 takes "
                                     f"{T:.4g} s, more than {MAX_RAMP_SECONDS:g} s: use a "
                                     "larger rate or a shorter ramp")
    amp = to_si("amplitude", amplitude, "length")
    if not (np.isfinite(amp) and 0 < amp < MAX_AMPLITUDE):
        raise ParameterError("amplitude", f"must be finite, > 0 and < {MAX_AMPLITUDE:g} m, "
                                          f"got {amp:g} m")
    Tw = DEFAULT_WINDOW if window is None else to_si("window", window, "time")
    if not (np.isfinite(Tw) and Tw > 0):
        raise ParameterError("window", f"must be finite and > 0 s, got {Tw:g} s")
    if Tw > 0.5 * T:
        raise ParameterError("ramp", f"the ramp {v0:g} -> {v1:g} m/s at {r:g} m/s^2 lasts "
                                     f"{T:.3g} s, less than twice the growth rate's window "
                                     f"of {Tw:g} s: use a wider ramp or a smaller rate")
    if configuration_of(params) == "airtrans" and int(dof) != 6:
        raise ParameterError("dof", f"the speed ramp runs the 6-DOF model only, got {dof!r}")
    sgn = 1.0 if v1 > v0 else -1.0
    lo, hi = min(v0, v1), max(v0, v1)
    plant = None
    if configuration_of(params) != "airtrans":
        from .table_flow import TablePlant

        plant = TablePlant(params.replace(V=v0), model, dof)
        plant.check_speed_form()
        dof = plant.n

        def modes_at(V, oscillatory=True):
            return _modes_of(plant.jacobian(V), plant.n, oscillatory)
    else:
        def modes_at(V, oscillatory=True):
            return _modes(_model(params, V, model, dof), oscillatory)

    if progress is not None:
        progress(f"speed ramp: {v0:.4g} -> {v1:.4g} m/s at {r:.4g} m/s^2, {T:.3g} s of "
                 "motion: the modes along it")
    # the modes along the ramp, followed by their shapes
    Vg = np.linspace(v0, v1, int(grid))
    lam0, vec0, W0 = modes_at(v0)
    if lam0.size == 0:
        raise ParameterError("ramp", f"the vehicle has no oscillatory mode at {v0:g} m/s")
    K = lam0.size
    lams = np.empty((Vg.size, K), complex)
    vecs = np.empty((Vg.size, vec0.shape[0], K), complex)
    Ws = np.empty((Vg.size, K, vec0.shape[0]), complex)
    lams[0], vecs[0], Ws[0] = lam0, vec0, W0
    for i in range(1, Vg.size):
        lam, vec, W = modes_at(Vg[i], oscillatory=False)
        o = _match(vecs[i - 1], vec)
        lam, vec, W = lam[o], vec[:, o], W[o]
        # keep the phase of each shape continuous (kappa is a phase-free real part, but
        # the left/right pair must change together)
        ph = np.sum(vecs[i - 1].conj() * vec, axis=0)
        ph = ph / np.where(np.abs(ph) > 0, np.abs(ph), 1.0)
        lams[i], vecs[i], Ws[i] = lam, vec / ph, W * ph[:, None]
    # kappa_k = Re(w_k^H dv_k/dV), and its integral along the ramp
    dv = np.gradient(vecs, Vg, axis=0)
    kappa = np.real(np.einsum("gkx,gxk->gk", Ws, dv))
    kint = np.concatenate([np.zeros((1, K)),
                           np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * np.diff(Vg)[:, None],
                                     axis=0)])

    # the run, in segments of at most a factor 2 in speed; one member per mode, each
    # started in its own mode, so that the modes' envelopes do not feed one another
    nseg = max(1, int(math.ceil(math.log2(hi / lo) - 1e-12)))
    edges = v0 * (v1 / v0) ** (np.arange(nseg + 1) / nseg)
    x = np.stack([amp * np.real(vec0[:, k]) for k in range(K)], axis=1)
    if plant is None:
        t, Vt, X, segs = _airtrans_run(params, model, dof, edges, x, r, sgn, lo,
                                      progress)
    else:  # about the straight-guideway equilibrium (0 for a symmetric layout; at rest
        # the 1/V terms multiply zero rates, so it does not change along the ramp)
        x_eq = plant.equilibrium(v0)
        t, Vt, X, segs = _table_run(plant, edges, x + x_eq[:, None], r, sgn, progress)
        X = X - x_eq[None, :, None]
    # each member's own mode, projected with the modes of the nearest grid speed
    gi = np.clip(np.rint((Vt - v0) / (v1 - v0) * (Vg.size - 1)).astype(int), 0, Vg.size - 1)
    y = np.einsum("rkx,rxk->rk", Ws[gi], X)
    A = 2.0 * np.abs(y)
    with np.errstate(divide="ignore"):
        lnA = np.log(A)
    # the shape term, at the record's own speed (interpolated)
    kr = np.stack([np.interp(sgn * Vt, sgn * Vg, kint[:, k]) for k in range(K)], axis=1)
    lnT = lnA + kr
    dt_rec = float(np.median(np.diff(t)))
    half = Tw / 2
    ta, tb = t - half, t + half
    ok = (ta >= t[0]) & (tb <= t[-1])
    g = np.full((t.size, K), np.nan)
    for k in range(K):
        la = np.interp(ta[ok], t, lnT[:, k])
        lb = np.interp(tb[ok], t, lnT[:, k])
        g[ok, k] = (lb - la) / Tw
    amp_env = A.max(axis=1)
    bands = []
    crit = []
    for k in range(K):
        rel = A[:, k] >= RELEVANT * amp_env
        bk = _bands(Vt, g[:, k], rel)
        bands.extend(bk)
    bands = _merge(bands, r * (half + dt_rec))
    v_in = (lo + (half + dt_rec) * r, hi - (half + dt_rec) * r)
    for a, b in bands:
        for c in (a, b):
            if v_in[0] < c < v_in[1]:
                crit.append(c)
    meta = {"model": model, "vehicle": params.name, "dof": dof, "v_start": v0, "v_end": v1,
            "segments": segs, "disturbance": amp}
    return RampResult(t=t, speed=Vt, amplitude=amp_env, modal=A, growth=g,
                      frequency_hz=lam0.imag / (2 * math.pi), growth_bands=bands,
                      critical_speeds=sorted(crit), rate=r, window=Tw,
                      tolerance_m_s=r * (half + dt_rec), meta=meta)
