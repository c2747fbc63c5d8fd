"""A route run for a layout other than AIRTRANS (the bogie layouts).

:func:`run_table_route` integrates the layout's :class:`~guideride.model.equations.
NonlinearModel` (its element table: the guidewheel law with preload and contact loss,
the tyre laws with their relaxation lag) along a route with the one compiled RK4
(:func:`guideride._kernels.rk4.run_steps`, through :mod:`guideride._kernels.route`,
the same call as the AIRTRANS route run):

* **kinematics**: the speed profile moves the front guidance station (``x_1``, the
  table's first input station); the input at station ``x_i`` reads its wall (or the
  beam) at ``p(t) - (x_1 - x_i)``, the centre of mass is at ``s = p(t) - x_1``;
* **guidance**: ``bogie-side`` has eight inputs, each station's left and right wall
  (a switch frees one wall over its length: its guidewheels lose contact);
  ``bogie-centre`` one input per station, the centre beam
  (:func:`guideride.guideway.route_file.check_guidance` refuses the walls' words);
* **curves**: the curve terms of :func:`guideride.model.table_curving.table_curve_terms`
  (each station's sagitta, heading and cant, the spiral's cant twist between the
  bogie stations), with the route's ``V(s)`` and ``dV/ds``;
* **grid**: uniform ``dt``, split where an input jumps at any station and at the
  station dwells (zero-length steps), as the AIRTRANS route run;
* **outputs** at ``output_rate``: the passengers' lateral acceleration ``a_lat``
  (the table's passenger row at the seat plus ``V^2 (kappa + ell dkappa/ds) - g
  phi``), its jerk (low-passed at ``jerk_cutoff``), the carbody's roll velocity
  against the ground (``phi_c' + V dphi/ds``), each guidewheel's contact force, and
  the states with the table's names; written to NetCDF on request (temporary file
  renamed at the end);
* **P_CT**: EN 12299's comfort on curve transitions
  (:mod:`guideride.comfort.curve_transition`) on every spiral, for each passenger,
  standing and seated.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field

import numpy as np

from .._kernels import route as _k
from ..analysis.timedomain.table_run import state_units
from ..errors import ModelError, ParameterError
from ..model.laws import GuidewheelLaw
from ..units import G_STANDARD
from .route_grid import TimeGrid, curving_alignment, jerk_of, step_chunk
from .vehicle_model import compile_model, route_model

__all__ = ["run_table_route", "check_table_route", "TableRouteResult", "rk4_limit"]


def rk4_limit(model, sigma=()) -> float:
    """The largest stable RK4 step of a model's linearization [s].

    For each eigenvalue ``lambda`` of the straight-path linear model (and ``-V/sigma``
    for each tyre relaxation length ``sigma``), the step ``h`` at which
    ``|R(h lambda)| = 1`` on its ray, ``R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24``.

    Parameters
    ----------
    model : NonlinearModel
        The vehicle model.
    sigma : sequence of float
        The relaxation lengths of its lagged elements [m].

    Examples
    --------
    >>> from guideride.model.equations import NonlinearModel
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> round(rk4_limit(NonlinearModel(generic_bogie_side(), "linear")), 3)   # 2.8 / |lam|
    0.041
    """
    lam = np.asarray(model.linearize().poles(), dtype=complex)
    V = float(model.params.V)
    lam = np.r_[lam, [-V / s for s in sigma if s > 0]]
    lam = lam[np.abs(lam) > 0]

    def grows(z):
        return abs(1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24) > 1.0

    best = math.inf
    for lm in lam:
        if lm.real > 0:  # an unstable mode: no step makes it decay
            continue
        lo, hi = 0.0, 4.0 / abs(lm)
        if not grows(hi * lm):
            continue
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if not grows(mid * lm) else (lo, mid)
        best = min(best, lo)
    return float(best)


@dataclass(eq=False)
class TableRouteResult:
    """The run of a route by a bogie layout.

    Attributes
    ----------
    route : Route
        The route.
    params : ConfigurationParameters
        The vehicle.
    summary : dict
        The JSON-ready summary (:meth:`to_dict`).
    t, s : ndarray, shape (R,)
        Record times [s] and the centre of mass's distance [m].
    a_lat, jerk : ndarray, shape (R, P)
        Each passenger's lateral acceleration [m/s^2] and jerk [m/s^3].
    roll_rate : ndarray, shape (R,)
        The carbody's roll velocity against the ground [rad/s].
    netcdf : str or None
        Where the time histories were written.
    """

    route: object
    params: object
    summary: dict
    t: np.ndarray
    s: np.ndarray
    a_lat: np.ndarray
    jerk: np.ndarray
    roll_rate: np.ndarray
    netcdf: str | None = None
    dataset: object = field(default=None, repr=False)

    def __repr__(self) -> str:
        d = self.summary
        return (f"TableRouteResult: {self.route.name!r}, configuration {d['configuration']}, "
                f"{d['duration_s']:.4g} s, peak |a_lat| {d['peak_acceleration_m_s2']:.4g} "
                f"m/s^2, {len(d['spirals'])} spiral(s) with P_CT")

    def to_dict(self) -> dict:
        """The summary (a copy), JSON-ready."""
        import copy

        return copy.deepcopy(self.summary)

    def to_xarray(self):
        """The time histories as an ``xarray.Dataset`` (what ``--netcdf`` writes)."""
        return self.dataset

    def to_csv(self, path):
        """Write the time histories as CSV, one row per record, with the columns that
        :meth:`guideride.guideway.result.RouteResult.to_csv` makes of :meth:`to_xarray`
        (``states_y_c_``, ``F_wheel_k_g_1l_N``, ...).

        Parameters
        ----------
        path : str or Path
            The file.
        """
        from .result import RouteResult

        return RouteResult.to_csv(_WithStateUnits(self.dataset), path)

    def plot(self, path=None):
        """One figure against distance (:func:`guideride.plotting.table_route.
        plot_table_route`). Returns the figure (saved when ``path`` is given).

        Parameters
        ----------
        path : str or Path, optional
            Where to save it (PNG, atomically).
        """
        from ..plotting import plot_table_route

        return plot_table_route(self, path)


class _WithStateUnits:
    """The dataset with ``states`` split into one variable per state, each with its
    unit (``states_y_c`` [m] ...), for the CSV's column names (``states_y_c_m``, as the
    AIRTRANS CSV's ``x_m_m``)."""

    def __init__(self, ds):
        self.ds = ds

    def to_xarray(self):
        import xarray as xr

        ds = self.ds
        if "states" not in ds or "state_units" not in ds.coords:
            return ds
        out = {}
        for name in ds.data_vars:
            if name != "states":
                out[name] = ds[name]
                continue
            for j, (st, unit) in enumerate(zip(ds["state"].values, ds["state_units"].values,
                                               strict=True)):
                out[f"states_{st}"] = xr.DataArray(ds["states"].values[:, j], dims=("time",),
                                                   attrs={"units": str(unit)})
        return xr.Dataset(out, coords={"time": ds["time"]})


def _front_station(table) -> float:
    return float(np.max(np.asarray(table.input_stations)))


class _Inputs:
    """Stage inputs of a table route: the walls at each station, the speed factors, the
    path terms along s."""

    def __init__(self, cm, wp, kin, table, path):
        self.cm, self.wp, self.kin, self.path = cm, wp, kin, path
        x = np.asarray(table.input_stations, dtype=float)
        self.xf = float(x.max())
        self.lag = self.xf - x
        self.sides = table.input_sides
        self.sig = np.asarray(cm.sig, dtype=float)

    def at(self, t, side):
        """``u`` (K, m), ``fac`` (K,), ``rate`` (K, nl), ``off`` (K, E), ``acc`` (K, n),
        ``s`` (K,) and ``V`` (K,) at times ``t`` (K,), the walls' ``side`` limit."""
        cm = self.cm
        pf, V, _ = self.kin.state(t)
        u = np.empty((t.size, self.lag.size))
        for i, sd in enumerate(self.sides):
            prof = self.wp.right if sd == "right" else self.wp.left
            u[:, i] = prof(pf - self.lag[i], side)
        with np.errstate(divide="ignore"):
            fac = np.where(V > 0, cm.V_ref / np.where(V > 0, V, 1.0), 0.0)
        rate = V[:, None] / self.sig[None, :] if cm.nl else np.zeros((t.size, 1))
        s = pf - self.xf
        if self.path is None:
            off, acc = np.zeros((t.size, cm.E)), np.zeros((t.size, cm.n))
        else:
            ps = self.path["s"]
            off = np.stack([np.interp(s, ps, c) for c in self.path["off"].T], axis=-1)
            force = np.stack([np.interp(s, ps, c) for c in self.path["force"].T], axis=-1)
            acc = force @ self.path["Minv"].T
        return u, fac, np.ascontiguousarray(rate), off, acc, s, V

    def steps(self, ta, tm, tb):
        st = [self.at(tt, sd) for tt, sd in ((ta, "right"), (tm, "right"), (tb, "left"))]
        return tuple(np.ascontiguousarray(np.stack([x[j] for x in st], axis=1))
                     for j in range(5))


def _path(p, table, route, prof, mdl):
    from ..model import curving, table_curving

    ca = curving_alignment(curving, route.alignment())
    reach = float(np.max(np.abs(np.r_[table.input_stations, table.coordinate_stations])))
    s = table_curving.table_path_stations(p, ca, ds=0.1, length=route.length + 2 * reach)
    V = prof.speed(s)
    i = np.clip(np.searchsorted(prof.s1, s, side="left"), 0, prof.s0.size - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        dV = np.where(V > 0, prof.a[i] / np.where(V > 0, V, 1.0), 0.0)
    off, force = table_curving.table_curve_terms(p, ca, s, speed=np.maximum(V, 1e-9), dspeed=dV)
    return {"s": s, "off": off, "force": force, "Minv": np.linalg.inv(mdl.M), "alignment": ca}


def _initial(cm, inputs, nx):
    n = cm.n
    u, fac, rate, off, acc, _, _ = inputs.at(np.array([0.0]), "left")

    def rhs(xx):
        D, _, _ = _k.evaluate(xx[None, :], u, fac, rate, off, acc, *cm.args)
        return D[0]

    def settle(xx):
        if cm.nl:
            lagged = np.nonzero(cm.lag_of >= 0)[0]
            xx[2 * n:] = 0.0
            D = rhs(xx)
            xx[2 * n + cm.lag_of[lagged]] = D[2 * n + cm.lag_of[lagged]] / np.maximum(
                rate[0], 1e-300)
        return xx

    x = np.zeros(nx)
    if np.all(rhs(settle(x.copy()))[n:2 * n] == 0.0):
        return settle(x)
    from scipy.optimize import root

    def f(q):
        xx = np.zeros(nx)
        xx[:n] = q
        return rhs(settle(xx))[n:2 * n]

    a0 = float(np.max(np.abs(f(np.zeros(n)))))
    sol = root(f, np.zeros(n), method="hybr", options={"xtol": 1e-15})
    r = float(np.max(np.abs(f(sol.x))))
    if not r <= 1e-8 * max(1.0, a0):
        raise ModelError(f"no static equilibrium found for the inputs at the route's start "
                         f"(residual {r:.3g}); start the route on a smooth tangent")
    x[:n] = sol.x
    return settle(x)


def check_table_route(route, params) -> None:
    """Check a route and a bogie layout's vehicle as :func:`run_table_route` does before
    it integrates (the run's keys, the guidance's vocabulary, the model, ``run.dt``
    against the RK4 stability limit, ``run.output_rate``), without running it: an
    ensemble refuses a bad file before it writes anything.

    Parameters
    ----------
    route : Route
        The route.
    params : ConfigurationParameters
        The vehicle.

    Raises
    ------
    ParameterError
        What :func:`run_table_route` would raise before its first step.

    Examples
    --------
    >>> from guideride.guideway import loads_route
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> r = loads_route('''
    ... [vehicle]
    ... preset = "generic-bogie-centre"
    ... [run]
    ... dt = "0.05 s"
    ... output_rate = "20 Hz"
    ... jerk_cutoff = "2 Hz"
    ... [speed]
    ... cruise = "10 m/s"
    ... [[section]]
    ... type = "tangent"
    ... length = "5 m"
    ... ''')
    >>> try:
    ...     check_table_route(r, generic_bogie_centre())
    ... except ParameterError as exc:
    ...     print(str(exc)[:53])
    run.dt: dt = 0.05 s is beyond the RK4 stability limit
    """
    _setup(route, params)


def _setup(route, params) -> dict:
    """What :func:`run_table_route` checks and builds before the time grid."""
    from ..model.table import element_table
    from ..vehicle.law_tables import law_parameters
    from . import speed as SP
    from .route_file import check_guidance, check_run

    check_run(route)
    config = params.configuration
    check_guidance(route, config)
    table = element_table(params)
    xf = _front_station(table)
    run = route.run
    prof = route.speed_profile(start=-xf)
    if prof.constant and params.V != float(prof.v0[0]):
        params = params.replace(V=float(prof.v0[0]))
    mdl = route_model(params, run)
    cm = compile_model(mdl)
    p = mdl.params
    table = mdl.table
    dt = float(run["dt"])
    kin = prof.kinematics(shift=xf)
    sigma = law_parameters(p).tyre.relaxation_length
    v_min = route.speed.get("v_min")
    if v_min is not None:
        SP.check_crawl(prof, v_min, sigma)
    ends = np.sqrt(np.maximum(prof.v0 ** 2 + 2.0 * prof.a * (prof.s1 - prof.s0), 0.0))
    allv = np.r_[prof.v0, ends]
    v_hi = float(np.max(allv))
    v_low = float(np.min(allv[allv > 0]))
    if v_min is not None:
        v_low = max(v_min, v_low)
    hmax = min(rk4_limit(route_model(p.replace(V=v), run), [sigma] if cm.nl else [])
               for v in {v_low, v_hi})
    if dt > hmax:
        raise ParameterError("run.dt", f"dt = {dt:g} s is beyond the RK4 stability limit "
                                       f"{hmax:.4g} s of configuration {config!r} between "
                                       f"{v_low:.4g} and {v_hi:.4g} m/s; use dt <= "
                                       f"{hmax:.3g} s")
    rate_hz = float(run["output_rate"])
    every = int(round(1.0 / (rate_hz * dt)))
    if every < 1 or abs(every * dt * rate_hz - 1.0) > 1e-9:
        raise ParameterError("run.output_rate", f"1 / output_rate must be a multiple of dt = "
                                                f"{dt:g} s, got {rate_hz:g} Hz")
    return {"config": config, "xf": xf, "prof": prof, "mdl": mdl, "cm": cm, "dt": dt,
            "kin": kin, "sigma": sigma, "rate_hz": rate_hz, "every": every}


def run_table_route(route, params, *, netcdf=None, progress=None,
                    chunk_steps: int = 50_000, seed=None) -> TableRouteResult:
    """Run a route with a bogie layout (see the module notes).

    Parameters
    ----------
    route : Route
        From :func:`guideride.guideway.load_route`.
    params : ConfigurationParameters
        The vehicle (:func:`guideride.guideway.vehicle_model.route_vehicle`).
    netcdf : str or Path, optional
        Where to write the time histories (NetCDF); none by default.
    progress : file, optional
        Where progress lines go.
    chunk_steps : int
        RK4 steps per compiled call.
    seed : int, optional
        Seed of the roughness realisations (default the file's ``[run] seed``; an
        ensemble member's, :func:`guideride.guideway.run_ensemble`).

    Returns
    -------
    TableRouteResult
    """
    from ..comfort.curve_transition import curve_transition_comfort

    t_start = _time.perf_counter()
    su = _setup(route, params)
    config, run, prof, mdl, cm = su["config"], route.run, su["prof"], su["mdl"], su["cm"]
    p, table, dt, kin, sigma = mdl.params, mdl.table, su["dt"], su["kin"], su["sigma"]
    align = route.alignment()
    path = None if align.is_straight else _path(p, table, route, prof, mdl)
    wp = route.walls(seed)
    inputs = _Inputs(cm, wp, kin, table, path)
    # the time grid: split where an input jumps at any station and at the dwells
    T = kin.duration
    n_uni = int(math.ceil(T / dt - 1e-9))
    rate_hz, every = su["rate_hz"], su["every"]
    s_end = float(kin.state(np.array([T]))[0][0])
    jumps = []
    for prof_w in {id(wp.left): wp.left, id(wp.right): wp.right}.values():
        js = np.asarray(prof_w.discontinuities_until(s_end), dtype=float)
        for d in np.unique(inputs.lag):
            if js.size:
                jumps.extend(kin.time_at(js + d))
    for k in range(kin.t1.size):
        if kin.dwell[k] > 0:
            jumps.extend([kin.t1[k], kin.t1[k] + kin.dwell[k]])
    jumps = np.unique(np.asarray(jumps, dtype=float))
    jumps = jumps[np.isfinite(jumps) & (jumps > 0) & (jumps < T)]
    grid = TimeGrid(n_uni, dt, T, every, jumps)
    dwell_iv = [(kin.t1[k], kin.t1[k] + kin.dwell[k]) for k in range(kin.t1.size)
                if kin.dwell[k] > 0]
    n = cm.n
    nx = 2 * n + cm.nl
    x = _initial(cm, inputs, nx)
    passengers = np.asarray(run["passengers"], dtype=float)
    pz, pv, pa = (np.asarray(r) for r in table.passenger)
    ell_row = np.asarray(table.ell_row)
    roll_j = table.coordinates.index("phi_c") if "phi_c" in table.coordinates else None
    wheels = np.array([e for e, law in enumerate(table.laws) if law == "k_g"], dtype=int)
    gw = mdl.laws["k_g"]
    if not isinstance(gw, GuidewheelLaw):
        from ..model.laws import table_nonlinear_laws

        nominal = table_nonlinear_laws(p, table)["k_g"].nominal_force
    ca = path["alignment"] if path is not None else None
    rec = {k: [] for k in ("t", "s", "V", "a_lat", "a_rel", "roll_rate", "F_wheel", "states",
                           "u", "dwelling")}
    if progress is not None:
        print(f"route {route.name!r}: configuration {config}, {route.length:g} m, {T:.4g} s, "
              f"{grid.n_steps} RK4 steps of {dt:g} s", file=progress, flush=True)
    for g, sl in grid.chunks(chunk_steps):
        X, x, tr, _ = step_chunk(x, g, sl, dwell_iv, inputs, cm.args)
        if not tr.size:
            continue
        u, fac, rate, off, acc, s, V = inputs.at(tr, "right")
        D, S, _ = _k.evaluate(np.ascontiguousarray(X), u, fac, rate, off, acc, *cm.args)
        dwelling = np.zeros(tr.size, bool)
        for a, b in dwell_iv:
            dwelling |= (tr > a) & (tr < b)
        q, qd, qdd = X[:, :n], X[:, n:2 * n], D[:, n:2 * n]
        base = q @ pz + qd @ pv + qdd @ pa
        a_rel = base[:, None] + passengers[None, :] * (qdd @ ell_row)[:, None]
        a_rel[dwelling] = 0.0
        kap = align.kappa(s)[:, None] + passengers[None, :] * align.dkappa(s)[:, None]
        a_lat = a_rel + V[:, None] ** 2 * kap - G_STANDARD * align.cant(s)[:, None]
        roll = (qd[:, roll_j] if roll_j is not None else 0.0) + (
            V * ca.cant_slope(s) if ca is not None else 0.0)
        sw = S[:, wheels]
        Fw = gw.wheel_force(sw) if isinstance(gw, GuidewheelLaw) else \
            nominal - float(gw.slope(0.0)) * sw
        for k, v in (("t", tr), ("s", s), ("V", V), ("a_lat", a_lat), ("a_rel", a_rel),
                     ("roll_rate", np.broadcast_to(roll, tr.shape)), ("F_wheel", Fw),
                     ("states", X[:, :2 * n]), ("u", u), ("dwelling", dwelling)):
            rec[k].append(np.array(v, copy=True))
    R = {k: np.concatenate(v) for k, v in rec.items()}
    jerk = jerk_of(R["a_lat"], rate_hz, run["jerk_cutoff"])
    wheel_names = tuple(table.names[e] for e in wheels)
    summary = _summary(route, p, table, R, jerk, passengers, wheel_names, dt, grid, rate_hz,
                       sigma, curve_transition_comfort, t_start)
    ds = _dataset(route, p, table, R, jerk, passengers, wheel_names, summary)
    out = None
    if netcdf is not None:
        from .._io import write_netcdf

        out = str(write_netcdf(ds, netcdf))
        summary["netcdf"] = out
    return TableRouteResult(route, p, summary, R["t"], R["s"], R["a_lat"], jerk,
                            R["roll_rate"], out, ds)


def _uniform(t):
    dt = t[1] - t[0] if t.size > 1 else 1.0
    return np.abs((t - t[0]) / dt - np.round((t - t[0]) / dt)) < 1e-6


def _summary(route, p, table, R, jerk, passengers, wheel_names, dt, grid, rate_hz, sigma,
             pct_fn, t_start):
    t, s = R["t"], R["s"]
    a = R["a_lat"]
    F = R["F_wheel"]
    contact = F > 0.0
    lim = route.limits
    on = _uniform(t)
    spirals = []
    sections = []
    for sec in route.sections:
        m = (s >= sec.start) & (s < sec.end)
        d = {"section": sec.label, "section_index": sec.index, "kind": sec.kind,
             "s_start_m": sec.start, "s_end_m": sec.end}
        if m.any():
            d.update({"peak_acceleration_m_s2": float(np.max(np.abs(a[m]))),
                      "peak_jerk_m_s3": float(np.max(np.abs(jerk[m]))),
                      "min_guidewheel_force_N": float(np.min(F[m])),
                      "wheels_off_wall": [w for j, w in enumerate(wheel_names)
                                          if not np.all(contact[m, j])],
                      "max_roll_velocity_rad_s": float(np.max(np.abs(R["roll_rate"][m])))})
            if "phi_c" in table.coordinates:
                j = table.coordinates.index("phi_c")
                d["max_roll_rad"] = float(np.max(np.abs(R["states"][m, j])))
        if sec.kind == "spiral":
            # the cant twist between the bogie stations, which the roll spring sees
            from ..model import curving, table_curving

            ss = np.linspace(sec.start, sec.end, 201)
            tw = float(np.max(np.abs(table_curving.cant_twist(
                p, curving_alignment(curving, route.alignment()), ss))))
            d["cant_twist_max_rad"] = tw
            if p.roll:
                d["twist_moment_max_N_m"] = p.k_phi * tw / 4.0
            d["pct"] = []
            for k, ell in enumerate(passengers):
                # when the passenger (at ell ahead of the centre of mass) is on the spiral
                ts = t[on]
                sp = s[on] + ell
                i0, i1 = np.searchsorted(sp, sec.start), np.searchsorted(sp, sec.end)
                if i0 >= ts.size or i1 <= i0 or ts.size < 3:
                    continue
                t0 = float(ts[i0])
                t1 = float(ts[min(i1, ts.size - 1)])
                if not t1 > t0:
                    continue
                r = pct_fn(ts, a[on, k], R["roll_rate"][on], t0, t1)
                e = {"passenger_m": float(ell), **r.to_dict()}
                d["pct"].append(e)
                spirals.append({"section": sec.label, "section_index": sec.index, **e})
        sections.append(d)
    lost = [w for j, w in enumerate(wheel_names) if not np.all(contact[:, j])]
    peak_a = float(np.max(np.abs(a))) if a.size else 0.0
    peak_j = float(np.max(np.abs(jerk))) if jerk.size else 0.0
    out = {"configuration": p.configuration, "roll": bool(p.roll),
           "state_names": list(table.coordinates) + [f"{c}_dot" for c in table.coordinates],
           "input_names": list(table.inputs), "wheel_names": list(wheel_names),
           "duration_s": float(t[-1]) if t.size else 0.0, "dt_s": dt,
           "rk4_steps": int(grid.n_steps), "output_rate_hz": rate_hz,
           "passengers_m": [float(x) for x in passengers],
           "tyre_relaxation_length_m": float(sigma), "model": route.run.get("model"),
           "peak_acceleration_m_s2": peak_a, "peak_jerk_m_s3": peak_j,
           "min_guidewheel_force_N": float(np.min(F)) if F.size else None,
           "contact_lost": bool(lost), "wheels_off_wall": lost,
           "limits": {k: {"limit": v, "peak": peak_a if k == "acceleration" else peak_j,
                          "exceeded": bool((peak_a if k == "acceleration" else peak_j) > v)}
                      for k, v in lim.items()},
           "sections": sections, "spirals": spirals,
           "pct_source": "EN 12299:2009 comfort on curve transitions "
                         "(guideride.comfort.curve_transition: constants and their source)",
           "seconds": _time.perf_counter() - t_start, "netcdf": None}
    return out


def _dataset(route, p, table, R, jerk, passengers, wheel_names, summary):
    import xarray as xr

    names = summary["state_names"]
    return xr.Dataset(
        {"s": (("time",), R["s"], {"units": "m"}), "V": (("time",), R["V"], {"units": "m/s"}),
         "kappa": (("time",), route.alignment().kappa(R["s"]), {"units": "1/m"}),
         "cant": (("time",), route.alignment().cant(R["s"]), {"units": "rad"}),
         "section": (("time",), route.section_at(R["s"])),
         "dwelling": (("time",), R["dwelling"]),
         "a_lat": (("time", "passenger"), R["a_lat"], {"units": "m/s^2"}),
         "a_rel": (("time", "passenger"), R["a_rel"], {"units": "m/s^2"}),
         "jerk": (("time", "passenger"), jerk, {"units": "m/s^3"}),
         "roll_rate": (("time",), R["roll_rate"], {"units": "rad/s"}),
         "F_wheel": (("time", "wheel"), R["F_wheel"], {"units": "N"}),
         "contact": (("time", "wheel"), R["F_wheel"] > 0.0),
         "states": (("time", "state"), R["states"], {
             "long_name": "coordinates and rates, by the table's state names; units in "
                          "the coordinate state_units"}),
         "u": (("time", "input"), R["u"], {"units": "m"})},
        coords={"time": R["t"], "passenger": [float(x) for x in passengers],
                "state": names, "state_units": (("state",), state_units(table)),
                "input": list(table.inputs), "wheel": list(wheel_names)},
        attrs={"route": route.name, "vehicle": p.name, "configuration": p.configuration,
               "roll": int(bool(p.roll)), "dt_s": summary["dt_s"]})
