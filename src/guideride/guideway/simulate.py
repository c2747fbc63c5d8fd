"""The route run: the nonlinear model along a whole route, streamed to NetCDF.

:func:`run_route` integrates the element-table model
(:mod:`guideride.model`; the nonlinear laws of :mod:`guideride.vehicle.law_tables`
by default) along a :class:`~guideride.guideway.route.Route` with the compiled
fixed-step RK4 of :mod:`guideride._kernels.rk4`, the one of :func:`guideride.simulate`
(the route's model packed by :mod:`guideride._kernels.route`):

* **the kinematics are exact**: the speed profile is a chain of pieces of
  constant acceleration (:mod:`guideride.guideway.speed`), so the front
  guidewheels' position ``p(t)`` is known in closed form; the rear ones sample
  the walls at ``p - 2 d1`` (a distance, so the wheelbase delay is right at any
  speed). The tyre terms ``c/V`` and ``c_t/V`` take the speed at each RK4 stage;
* **the grid** is uniform (``dt``, 1e-4 s by default), split at the instants
  where an input jumps (a joint step, the ends of an opening, front and rear)
  and at the start and end of each station dwell, exactly as
  :func:`guideride.simulate` splits its grid;
* **station stops**: through a dwell the steps have zero length, so the lateral
  states are held and the run restarts from them;
* **curves**: the curve terms come from :func:`guideride.model.curving.path_input`
  as element-argument offsets and generalised forces along ``s``;
  a route with curvature or cant needs that module;
* **outputs** are recorded every ``1 / output_rate`` (200 Hz by default) and
  streamed, chunk by chunk, to a NetCDF file (``h5netcdf``, appended along
  ``time``, written to a temporary file renamed at the end), so memory does not
  grow with the number of RK4 steps. What stays in memory is, per record, the
  time, the distance and the passengers' accelerations (8 bytes each), for the
  jerk and the comfort indices computed at the end, and per-section sums for the
  summary.

With kappa = 0, phi = 0 and a constant speed the arithmetic is that of
:func:`guideride.simulate` operation for operation, so the run reproduces it
bitwise at equal ``dt`` (``tests/test_route_simulate.py``).

Outputs (NetCDF variables, against ``time`` with ``s`` [m] of the CG as a
coordinate): ``V``, ``kappa``, ``cant``, ``section``, ``dwelling``; per
passenger position ``a_lat`` (the passenger's unbalanced lateral acceleration:
the model's ``x_m'' + ell psi''`` plus ``V^2 kappa - g phi`` at the passenger's
station, positive left), ``a_rel`` (the model's part alone) and ``jerk``
(d/dt of ``a_lat`` low-passed at ``jerk_cutoff``: a 2nd-order Butterworth run
forwards and backwards, zero phase, -6 dB at the cut-off); per guidewheel
(fl, fr, rl, rr) ``F_wheel`` [N] and ``contact``; ``deflection_f``/``_r``
(guidebar to body at the stops) and ``stop_contact_f``/``_r``; ``theta_f``,
``theta_r`` (steer angles) and ``slip_f``, ``slip_r`` (tyre slip angles);
``cc`` (EN 12299 CC_y(t) per passenger, on its own 1 s axis ``cc_time``).

The vehicle and its compiled model (:mod:`guideride.guideway.vehicle_model`)
and the result (:mod:`guideride.guideway.result`) have their own modules; their
names stay importable from here.
"""

from __future__ import annotations

import math
import shutil
import tempfile
import time as _time
import weakref
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from .._io import track_temporary, untrack_temporary
from .._kernels import route as _k
from ..analysis.timedomain.steplimit import rk4_step_limit
from ..errors import ModelError, ParameterError
from ..model.laws import DeadbandLaw, GuidewheelLaw
from ..model.table import ELEMENT_NAMES
from ..vehicle.parameters import G_STANDARD
from .result import RouteResult
from .route_grid import TimeGrid, curving_alignment, jerk_of, prefetched, step_chunk
from .stream import _Writer
from .vehicle_model import compile_model, route_model, route_vehicle

__all__ = ["run_route", "RouteResult", "compile_model", "route_model"]

_WHEELS = ("fl", "fr", "rl", "rr")
_E = {n: i for i, n in enumerate(ELEMENT_NAMES)}

# ----------------------------------------------------------------------
def _progress(msg, stream):
    if stream is not None:
        print(msg, file=stream, flush=True)


def _rk4_limit(model) -> float:
    out = rk4_step_limit(model)
    return float(out[0] if isinstance(out, tuple) else getattr(out, "dt", out))


def run_route(route, params=None, *, netcdf=None, x0=None, seed=None, walls=None,
              progress=None, chunk_steps: int = 50_000, model=None):
    """Run a route and summarise it.

    Parameters
    ----------
    route : Route
        From :func:`guideride.guideway.load_route` or ``loads_route``.
    params : VehicleParameters, optional
        The vehicle; default the route's ``[vehicle]`` (preset airtrans).
    netcdf : str or Path, optional
        Where to stream the time histories; default a temporary file kept with
        the result.
    x0 : array_like, optional
        Initial state ``(q, q')`` (and lag states); default the static
        equilibrium for the inputs at the start (zero on a smooth straight start).
    seed : int, optional
        Roughness seed (default the route's ``[run] seed``).
    walls : WallProfiles, optional
        Wall inputs to use instead of the route's own (tests, studies).
    progress : file, optional
        Where progress lines go (the CLI passes ``sys.stderr``).
    chunk_steps : int
        RK4 steps per chunk (memory about 0.3 kB per step, 0.7 kB on a curved route).
    model : NonlinearModel, optional
        The model to run instead of the route's ``[run] model``.

    Returns
    -------
    RouteResult or TableRouteResult
        A bogie layout's vehicle (a ``ConfigurationParameters``) is run by
        :func:`guideride.guideway.table_route.run_table_route` (``x0``, ``seed``,
        ``walls`` and ``model`` apply to the AIRTRANS only).

    Raises
    ------
    ParameterError
        ``run.dt`` beyond the RK4 limit, a speed below ``speed.v_min`` without
        tyre lag, ...
    ModelError
        A curved route without :mod:`guideride.model.curving`; non-finite states.
    """
    from . import speed as SP
    from .route_file import check_run
    from .summary import Accumulator, summarize

    t_start = _time.perf_counter()
    check_run(route)
    if params is None:
        params = route_vehicle(route)
    if getattr(params, "configuration", "airtrans") != "airtrans":  # a bogie layout
        return _run_layout(route, params, netcdf=netcdf, x0=x0, seed=seed, walls=walls,
                           progress=progress, chunk_steps=chunk_steps, model=model)
    run = route.run
    prof = route.speed_profile(start=-params.d1)
    if model is None and prof.constant and params.V != float(prof.v0[0]):
        # the model's reference speed is the route's: c/V is then exact at every stage
        params = params.replace(V=float(prof.v0[0]))
    mdl = route_model(params, route.run) if model is None else model
    cm = compile_model(mdl)
    p = mdl.params
    d1 = p.d1
    dt = float(run["dt"])
    kin = prof.kinematics(shift=d1)
    # the crawl-speed rule
    from ..vehicle.law_tables import law_parameters

    lp = law_parameters(p)
    sigma = lp.tyre.relaxation_length
    v_min = route.speed.get("v_min")  # None only on a line without station stops
    low = [] if v_min is None else SP.check_crawl(prof, v_min, sigma)
    # the step against the RK4 limit at the lowest speed the run sees above V_min
    ends = np.sqrt(np.maximum(prof.v0 ** 2 + 2.0 * prof.a * (prof.s1 - prof.s0), 0.0))
    allv = np.r_[prof.v0, ends]
    v_low = float(np.min(allv[allv > 0]))
    if v_min is not None:
        v_low = max(v_min, v_low)
    mdl_low = route_model(p.replace(V=v_low), run) if model is None else None
    hmax = _rk4_limit(mdl_low if mdl_low is not None else mdl)
    if dt > hmax:
        raise ParameterError("run.dt", f"dt = {dt:g} s is beyond the RK4 stability limit "
                             f"{hmax:.4g} s of the model at V = {v_low:.4g} m/s (the lowest "
                             f"speed of the route above V_min); use dt <= {hmax:.3g} s")
    # curves
    align = route.alignment()
    path = None if align.is_straight else _path_arrays(p, align, prof, mdl)
    wp = route.walls(seed) if walls is None else walls
    # -- the time grid (as guideride.simulate builds it) --
    T = kin.duration
    n_uni = int(math.ceil(T / dt - 1e-9))
    rate = float(run["output_rate"])
    every = int(round(1.0 / (rate * dt)))
    if every < 1 or abs(every * dt * rate - 1.0) > 1e-9:
        raise ParameterError("run.output_rate", f"1 / output_rate must be a multiple of dt = "
                             f"{dt:g} s, got {rate:g} Hz")
    jumps = _jumps(wp, kin, d1, T)
    grid = TimeGrid(n_uni, dt, T, every, jumps)
    # dwell steps have zero length
    dwell_iv = [(kin.t1[k], kin.t1[k] + kin.dwell[k]) for k in range(kin.t1.size)
                if kin.dwell[k] > 0]
    # -- initial state --
    nx = 2 * cm.n + cm.nl
    stager = _Stager(cm, wp, kin, d1, path)
    x = _initial(cm, wp, kin, d1, path, x0, nx)
    # -- output writer --
    tmpdir = None
    if netcdf is None:
        tmpdir = tempfile.mkdtemp(prefix="guideride-route-")
        track_temporary(tmpdir)  # removed on SIGTERM too (the CLI's handler)
        out_path = Path(tmpdir) / "route.nc"
    else:
        out_path = Path(netcdf)
    passengers = np.asarray(run["passengers"], dtype=float)
    acc = Accumulator(route, mdl, passengers)
    writer = _Buffered(_Writer(out_path, route, p, passengers, {**run, "slip": mdl.slip},
                               tmp=netcdf is not None))
    ix = cm.n - 2
    gw_law = mdl.laws["k1"]
    k2_law = mdl.laws["k2"]
    free = k2_law.free_travel if isinstance(k2_law, DeadbandLaw) else math.inf
    if isinstance(gw_law, GuidewheelLaw):
        nominal = None
    else:
        from ..model.laws import nonlinear_laws

        nominal = nonlinear_laws(p)["k1"].nominal_force
    _progress(f"route {route.name!r}: {route.length:g} m, {T:.4g} s of travel, "
              f"{grid.n_steps} RK4 steps of {dt:g} s, outputs at {rate:g} Hz -> "
              + (str(out_path) if netcdf is not None else "no file kept (--netcdf FILE "
                 "keeps the time histories)"),
              progress)
    # the next chunk's stage inputs are computed in this thread while a chunk integrates
    pool = ThreadPoolExecutor(1, thread_name_prefix="guideride-stage")
    try:
        nsteps = grid.n_steps
        done = 0
        last_report = _time.perf_counter()
        for g, sl, inputs in prefetched(grid.chunks(chunk_steps), stager, pool):
            X, x, tr, n_steps = step_chunk(x, g, sl, dwell_iv, stager, cm.args, inputs)
            if tr.size:
                _record(cm, stager, kin, d1, tr, X, passengers, ix, route, align, dwell_iv,
                        gw_law, nominal, free, writer, acc)
            done += n_steps
            now = _time.perf_counter()
            if progress is not None and (now - last_report > 2.0 or done == nsteps):
                last_report = now
                pf, _, _ = kin.state(np.array([g[-1]]))
                _progress(f"  t = {g[-1]:.4g} / {T:.4g} s, s = {pf[0] - d1:.6g} m "
                          f"({100.0 * done / nsteps:.0f} %)", progress)
        pool.shutdown()
        res = acc.finish()
        jerk = jerk_of(res["a"], rate, run["jerk_cutoff"])
        comfort, cc_t, cc = _comfort(res["t"], res["a"], passengers)
        writer.finish(jerk, cc_t, cc)
    except BaseException:
        pool.shutdown(cancel_futures=True)
        writer.abort()
        if tmpdir is not None:
            _remove_tmpdir(tmpdir)
        raise
    slip = mdl.slip
    stab = SP.unstable_stretches(p, prof, dof=mdl.dof, slip=slip)
    chk_lo, chk_hi = SP.stability_check_range(prof)
    v_lowest = float(min(prof.v0.min(), prof.v1.min()))
    check = {"speed_min_m_s": chk_lo, "speed_max_m_s": chk_hi,
             "model": f"linearised at the local speed, straight path, quasi-static tyre, "
                      f"slip {slip}",
             "unchecked": (f"V < {chk_lo:g} m/s (at the station stops)"
                           if v_lowest < chk_lo else "none")}
    meta = {"dt_s": dt, "output_rate_hz": rate, "model": run.get("model", "nonlinear"),
            "slip": slip, "stability_check": check, "dof": mdl.dof, "duration_s": T,
            "seconds": _time.perf_counter() - t_start,
            "rk4_steps": int(grid.n_steps), "v_min_m_s": v_min,
            # V^2 is linear on each piece: the extremes are at the ends
            "speed_min_m_s": float(min(prof.v0.min(), prof.v1.min())),
            "speed_max_m_s": float(max(prof.v0.max(), prof.v1.max())),
            "passengers_m": [float(x_) for x_ in passengers],
            "below_v_min": [list(x_) for x_ in low], "tyre_relaxation_length_m": sigma,
            "jerk_cutoff_hz": run["jerk_cutoff"], "walls": wp.name,
            "curve_terms": "none (straight route)" if path is None else path["source"]}
    summary = summarize(route, res, jerk, comfort, passengers, stab, meta)
    result = RouteResult(route, p, out_path, summary, res["t"], res["s"], res["a"], jerk,
                         res["events"], comfort, meta)
    if tmpdir is not None:  # the temporary file lives as long as the result
        result._tmpdir = weakref.finalize(result, _remove_tmpdir, tmpdir)
    return result


def _run_layout(route, params, *, netcdf, x0, seed, walls, progress, chunk_steps, model):
    """:func:`run_route` of a bogie layout: :func:`guideride.guideway.table_route.
    run_table_route` (the options it has no use for refused, naming them)."""
    from .table_route import run_table_route

    for name, value in (("x0", x0), ("seed", seed), ("walls", walls), ("model", model)):
        if value is not None:
            raise ParameterError(name, f"applies to configuration 'airtrans' only, not to "
                                       f"{params.configuration!r} (the route's own walls "
                                       "and [run] model are run)")
    return run_table_route(route, params, netcdf=netcdf, progress=progress,
                           chunk_steps=chunk_steps)


def _remove_tmpdir(tmpdir: str) -> None:
    """Remove a run's temporary directory and forget it (it was tracked for SIGTERM)."""
    shutil.rmtree(tmpdir, ignore_errors=True)
    untrack_temporary(tmpdir)


# ----------------------------------------------------------------------
def _jumps(wp, kin, d1, T):
    """Times in (0, T) where an input jumps (front and rear) or a dwell starts or ends.

    Also sets ``kin.snap``: for a varying speed, the exact station of the wheels at each
    jump time, so that a step's end (left limit) and the next step's start (right limit)
    see the wall on each side of the jump whatever the round-off of ``p(t)``."""
    s_end = float(kin.state(np.array([T]))[0][0])
    d = []
    snap_t, snap_f, snap_r = [], [], []
    const = kin.t0.size == 1 and kin.a[0] == 0.0 and kin.p0[0] == 0.0
    for prof in (wp.left, wp.right):
        js = np.asarray(prof.discontinuities_until(s_end), dtype=float)
        if js.size:
            if const:
                V = kin.v0[0]
                d.extend(js / V)  # as guideride.simulate computes them
                d.extend((js + 2.0 * d1) / V)
            else:
                tf = kin.time_at(js)
                tr = kin.time_at(js + 2.0 * d1)
                d.extend(tf)
                d.extend(tr)
                snap_t.extend(tf)
                snap_f.extend(js)
                snap_r.extend(np.full(js.size, np.nan))
                snap_t.extend(tr)
                snap_f.extend(np.full(js.size, np.nan))
                snap_r.extend(js)
    for k in range(kin.t1.size):
        if kin.dwell[k] > 0:
            d.extend([kin.t1[k], kin.t1[k] + kin.dwell[k]])
    d = np.asarray(d, dtype=float)
    d = np.unique(d[np.isfinite(d)])
    st = np.asarray(snap_t, dtype=float)
    ok = np.isfinite(st)
    order = np.argsort(st[ok])
    object.__setattr__(kin, "snap", (st[ok][order], np.asarray(snap_f)[ok][order],
                                     np.asarray(snap_r)[ok][order]))
    return d[(d > 0) & (d < T)]


class _Stager:
    """The stage inputs of a run, computed in one compiled call per chunk
    (:func:`guideride._kernels.stage.stage_inputs`), with the arithmetic of
    :func:`_stage` (bitwise the same); a wall that has no compiled form falls back to
    :func:`_stage` for the whole run."""

    def __init__(self, cm, wp, kin, d1, path):
        from .._kernels import stage as KS

        self.cm, self.wp, self.kin, self.d1, self.path = cm, wp, kin, d1, path
        self.K = KS
        self.walls = (KS.compile_wall(wp.left), KS.compile_wall(wp.right))
        self.compiled = all(w is not None for w in self.walls)
        # walls of roughness and bumps only have no left limit that differs from the
        # right one: a step's end is then the next step's start, its inputs computed once
        self.shared_ends = self.compiled and all(
            bool(np.isin(w[0], (KS.ZERO, KS.SAMPLED, KS.BUMP)).all()) for w in self.walls)
        self._snap = (None, None)
        self.kin_arrays = tuple(np.ascontiguousarray(a, dtype=float) for a in
                                (kin.t0, kin.p0, kin.v0, kin.a, kin.t1, kin.dwell))
        self.sig = np.ascontiguousarray(cm.sig, dtype=float)
        if path is None:
            self.ps, self.poff, self.pforce = np.zeros(1), np.zeros((1, 1)), np.zeros((1, 1))
        else:
            self.ps = np.ascontiguousarray(path["s"], dtype=float)
            self.poff = np.ascontiguousarray(path["off"], dtype=float)
            self.pforce = np.ascontiguousarray(path["force"], dtype=float)

    @property
    def snap(self):
        """``kin.snap`` (set by :func:`_jumps`) as contiguous arrays."""
        snap = getattr(self.kin, "snap", None)
        if self._snap[0] is not snap:
            arr = (np.zeros(0), np.zeros(0), np.zeros(0)) if snap is None or not snap[0].size \
                else tuple(np.ascontiguousarray(a, dtype=float) for a in snap)
            self._snap = (snap, arr)
        return self._snap[1]

    def at(self, T, left):
        """Inputs at the times ``T`` (K, J), the walls' left limit where ``left`` (J,):
        ``u`` (K, J, 4), ``fac`` (K, J), ``rate`` (K, J, L), and for a path ``off``
        (J, K, E) and the forces interpolated along s (J, K, F), else ``None``."""
        cm = self.cm
        K, J = T.shape
        u = np.empty((K, J, 4))
        fac = np.empty((K, J))
        rate = np.empty((K, J, max(cm.nl, 1)))
        s_cg = np.empty((K, J))
        on = self.path is not None
        off = np.empty((J, K, self.poff.shape[1]) if on else (1, 1, 1))
        force = np.empty((J, K, self.pforce.shape[1]) if on else (1, 1, 1))
        self.K.stage_inputs(np.ascontiguousarray(T, dtype=float), np.asarray(left, np.bool_),
                            float(self.d1), float(cm.V_ref), self.sig, int(cm.nl),
                            *self.kin_arrays, *self.snap, self.walls[0], self.walls[1], on,
                            self.ps, self.poff, self.pforce, u, fac, rate, s_cg, off, force)
        return u, fac, rate, (off if on else None), (force if on else None)

    def points(self, t):
        """The inputs at the times ``t`` (R,), right limits, as :func:`_stage` returns
        them: ``u`` (R, 4), ``fac`` (R,), ``rate`` (R, L), ``off`` (R, E) and ``acc``
        (R, n) or ``None`` without a path."""
        if not self.compiled:
            return _stage(self.cm, self.wp, self.kin, self.d1, self.path, t, "right")
        u, fac, rate, off, force = self.at(np.asarray(t, dtype=float)[:, None], (False,))
        if self.path is None:
            return u[:, 0], fac[:, 0], rate[:, 0], None, None
        return u[:, 0], fac[:, 0], rate[:, 0], off[0], force[0] @ self.path["MinvP"].T

    def _shared(self, ta, tm, tb):
        """:meth:`at` of the stages ``(ta, tm, tb)`` (K,) of consecutive steps (``tb[k] ==
        ta[k + 1]``) with the shared ends computed once: K + 1 ends and K middles in one
        call instead of 3 K points, the same values (each point is computed on its own,
        and these walls have no left limit), in :meth:`at`'s layout."""
        K = ta.size
        T = np.empty((2 * K + 1, 1))
        T[:K, 0] = ta
        T[K, 0] = tb[-1]
        T[K + 1:, 0] = tm
        pts = self.at(T, (False,))
        out = []
        for i, a in enumerate(pts):
            if a is None:
                out.append(None)
                continue
            if i < 3:  # (M, 1, ...) -> (K, 3, ...)
                a = a[:, 0]
                st = np.empty((K, 3) + a.shape[1:])
                st[:, 0], st[:, 1], st[:, 2] = a[:K], a[K + 1:], a[1:K + 1]
            else:  # (1, M, ...) -> (3, K, ...)
                a = a[0]
                st = np.empty((3, K) + a.shape[1:])
                st[0], st[1], st[2] = a[:K], a[K + 1:], a[1:K + 1]
            out.append(st)
        return tuple(out)

    def steps(self, ta, tm, tb):
        """The RK4 stage inputs of the steps ``[ta, tb]``: ``u_st``, ``fac_st``,
        ``rate_st``, ``off_st``, ``acc_st`` of shape (K, 3, ...)."""
        cm = self.cm
        if not self.compiled:
            st = [_stage(cm, self.wp, self.kin, self.d1, self.path, tt, side)
                  for tt, side in ((ta, "right"), (tm, "right"), (tb, "left"))]
            u_st = np.ascontiguousarray(np.stack([s_[0] for s_ in st], axis=1))
            fac_st = np.ascontiguousarray(np.stack([s_[1] for s_ in st], axis=1))
            rate_st = np.ascontiguousarray(np.stack([s_[2] for s_ in st], axis=1))
            if self.path is None:
                return u_st, fac_st, rate_st, np.zeros((1, 3, cm.E)), np.zeros((1, 3, cm.n))
            off_st = np.ascontiguousarray(np.stack([s_[3] for s_ in st], axis=1))
            acc_st = np.ascontiguousarray(np.stack([s_[4] for s_ in st], axis=1))
            return u_st, fac_st, rate_st, off_st, acc_st
        if self.shared_ends and ta.size and np.array_equal(ta[1:], tb[:-1]):
            u, fac, rate, off, force = self._shared(ta, tm, tb)
        else:
            T = np.stack([ta, tm, tb], axis=1)
            u, fac, rate, off, force = self.at(T, (False, False, True))
        if self.path is None:
            return u, fac, rate, np.zeros((1, 3, cm.E)), np.zeros((1, 3, cm.n))
        MT = self.path["MinvP"].T
        acc = np.stack([force[j] @ MT for j in range(3)], axis=1)
        return (u, fac, rate, np.ascontiguousarray(off.transpose(1, 0, 2)),
                np.ascontiguousarray(acc))


class _Buffered:
    """The NetCDF writer, appended to in blocks of at least ``rows`` records: a file
    append costs about the same for 1,000 records as for 30,000 (h5netcdf's
    per-variable work), so the chunks' records are gathered first (about 0.3 kB a
    record). The data written are the same."""

    def __init__(self, writer, rows: int = 32_768):
        self.writer, self.rows = writer, rows
        self.buf, self.n = [], 0

    def append(self, t, out):
        self.buf.append((np.array(t, copy=True), {k: np.array(v, copy=True)
                                                  for k, v in out.items()}))
        self.n += t.size
        if self.n >= self.rows:
            self.flush()

    def flush(self):
        if not self.buf:
            return
        if len(self.buf) == 1:
            t, out = self.buf[0]
        else:
            t = np.concatenate([b[0] for b in self.buf])
            out = {k: np.concatenate([b[1][k] for b in self.buf]) for k in self.buf[0][1]}
        self.buf, self.n = [], 0
        self.writer.append(t, out)

    def finish(self, *args):
        self.flush()
        return self.writer.finish(*args)

    def abort(self):
        self.buf, self.n = [], 0
        return self.writer.abort()


def _stage(cm, wp, kin, d1, path, t, side):
    """Inputs at times t: u (K,4), fac (K,), rate (K,L), off (K,E), acc (K,n)."""
    pf, V, _ = kin.state(t)
    pr = pf - 2.0 * d1
    snap = getattr(kin, "snap", None)
    if snap is not None and snap[0].size:
        st, sf, sr = snap
        i = np.clip(np.searchsorted(st, t), 0, st.size - 1)
        hit = st[i] == t
        if np.any(hit):
            pf = np.where(hit & np.isfinite(sf[i]), sf[i], pf)
            pr = np.where(hit & np.isfinite(sr[i]), sr[i], pr)
    u = np.stack([wp.left(pf, side), wp.right(pf, side), wp.left(pr, side),
                  wp.right(pr, side)], axis=-1)
    with np.errstate(divide="ignore"):
        fac = np.where(V > 0, cm.V_ref / np.where(V > 0, V, 1.0), 0.0)
    rate = V[:, None] / cm.sig[None, :] if cm.nl else np.zeros((t.size, 1))
    if path is None:
        return u, fac, rate, None, None
    s_cg = pf - d1
    off, acc = _path_at(path, s_cg, V)
    return u, fac, np.ascontiguousarray(rate), off, acc


def _initial(cm, wp, kin, d1, path, x0, nx):
    n = cm.n
    if x0 is not None:
        x = np.asarray(x0, dtype=float).ravel()
        if x.size == 2 * n and cm.nl:
            x = np.r_[x, np.zeros(cm.nl)]
        if x.size != nx:
            raise ParameterError("x0", f"must have {2 * n} (or {nx}) values, got {x.size}")
        return np.ascontiguousarray(x)
    x = np.zeros(nx)
    t0 = np.array([0.0])
    u, fac, rate, off, acc = _stage(cm, wp, kin, d1, path, t0, "left")
    off = np.zeros((1, cm.E)) if off is None else off
    acc = np.zeros((1, n)) if acc is None else acc

    def rhs(xx):
        D, S, _ = _k.evaluate(xx[None, :], u, fac, rate, off, acc, *cm.args)
        return D[0], S[0]

    def settle(xx):
        # lag states at their arguments
        for e in np.nonzero(cm.lag_of >= 0)[0]:
            xx[2 * n + cm.lag_of[e]] = 0.0
        if cm.nl:
            D, _ = rhs(xx)
            xx[2 * n:] = xx[2 * n:] + D[2 * n:] / np.maximum(rate[0], 1e-300)
        return xx

    D, _ = rhs(x)
    if np.all(D[n:2 * n] == 0.0):
        return settle(x)
    from scipy.optimize import root

    def f(q):
        xx = np.zeros(nx)
        xx[:n] = q
        xx = settle(xx)
        return rhs(xx)[0][n:2 * n]

    a0 = f(np.zeros(n))
    best = None
    for meth in ("hybr", "lm"):
        sol = root(f, np.zeros(n), method=meth, options={"xtol": 1e-15})
        r = float(np.max(np.abs(f(sol.x))))
        if best is None or r < best[0]:
            best = (r, sol)
    r, sol = best
    if not r <= 1e-8 * max(1.0, float(np.max(np.abs(a0)))):
        raise ModelError(f"no static equilibrium found for the inputs at the route's start "
                         f"(residual {r:.3g} m/s^2): {sol.message}; give x0")
    x[:n] = sol.x
    return settle(x)


def _record(cm, stager, kin, d1, tr, X, passengers, ix, route, align, dwell_iv, gw_law,
            nominal, free, writer, acc):
    n = cm.n
    u, fac, rate, off, pacc = stager.points(tr)
    if off is None:
        off = np.zeros((1, cm.E))
        pacc = np.zeros((1, n))
    D, S, _ = _k.evaluate(np.ascontiguousarray(X), np.ascontiguousarray(u), fac,
                          np.ascontiguousarray(rate), np.ascontiguousarray(off),
                          np.ascontiguousarray(pacc), *cm.args)
    pf, V, _ = kin.state(tr)
    dwelling = np.zeros(tr.size, bool)
    for a, b in dwell_iv:
        dwelling |= (tr > a) & (tr < b)
    s = pf - d1
    T6 = np.asarray(cm.model.T)
    Z = X[:, :n] @ T6.T
    a_rel = D[:, n + ix][:, None] + passengers[None, :] * D[:, n + ix + 1][:, None]
    a_rel[dwelling] = 0.0
    # as guideride.model.curving.passenger_acceleration, at the current speed:
    # a = x_m'' + ell psi'' + V^2 (kappa(s) + ell dkappa/ds(s)) - g phi(s)
    kap = align.kappa(s)[:, None] + passengers[None, :] * align.dkappa(s)[:, None]
    a_lat = a_rel + V[:, None] ** 2 * kap - G_STANDARD * align.cant(s)[:, None]
    sk = S[:, :4]
    if nominal is None:
        F = gw_law.wheel_force(sk)
        C = gw_law.in_contact(sk)
    else:
        F = nominal - float(gw_law.slope(0.0)) * sk
        C = F > 0
    defl = S[:, 4:6]
    stop = np.abs(defl) > free
    out = {"s": s, "V": V, "kappa": align.kappa(s), "cant": align.cant(s),
           "section": route.section_at(s), "dwelling": dwelling, "a_lat": a_lat,
           "a_rel": a_rel, "F_wheel": F, "contact": C, "deflection_f": defl[:, 0],
           "deflection_r": defl[:, 1], "stop_contact_f": stop[:, 0],
           "stop_contact_r": stop[:, 1], "theta_f": Z[:, 2], "theta_r": Z[:, 3],
           "slip_f": S[:, _E["c_f"]], "slip_r": S[:, _E["c_r"]], "x_m": Z[:, 4],
           "psi": Z[:, 5], "u": u}
    writer.append(tr, out)
    acc.add(tr, out)


# ----------------------------------------------------------------------
def _path_arrays(p, align, prof, mdl):
    """The curve terms along s from :func:`guideride.model.curving.curve_terms`,
    with the speed profile's ``V(s)`` and ``dV/ds`` at every station."""
    from ..model import curving

    ca = curving_alignment(curving, align)
    s = _path_grid(align, prof, p, curving)
    V = prof.speed(s)
    i = np.clip(np.searchsorted(prof.s1, s, side="left"), 0, prof.s0.size - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        dV = np.where(V > 0, prof.a[i] / np.where(V > 0, V, 1.0), 0.0)
    off, force, _ = curving.curve_terms(p, ca, s, dof=mdl.dof, speed=V, dspeed=dV)
    return {"s": s, "off": np.asarray(off, dtype=float), "force": np.asarray(force, dtype=float),
            "MinvP": np.linalg.inv(mdl.M) @ mdl.P, "alignment": ca,
            "source": "guideride.model.curving.curve_terms with the route's V(s) and dV/ds"}


def _path_grid(align, prof, p, curving):
    lo, hi = prof.s0[0] - 2.0 * p.d1, prof.s1[-1] + 2.0 * p.d1
    step = 0.1
    grid = np.arange(lo, hi + step, step)
    from ..model.table import coordinate_stations

    zst, ust = coordinate_stations(p)
    kinks = (align.s[:, None] - np.unique(np.r_[zst, ust, 0.0])[None, :]).ravel()
    kinks = np.r_[kinks, prof.s0, prof.s1]
    kinks = kinks[(kinks > lo) & (kinks < hi)]
    return np.unique(np.r_[grid, kinks, kinks + 1e-6])


def _path_at(path, s_cg, V):
    s = path["s"]

    def interp(a):
        return np.stack([np.interp(s_cg, s, a[:, j]) for j in range(a.shape[1])], axis=-1)

    off = interp(path["off"])
    acc = interp(path["force"]) @ path["MinvP"].T
    return np.ascontiguousarray(off), np.ascontiguousarray(acc)


# ----------------------------------------------------------------------
def _comfort(t, a, passengers):
    from .. import comfort as C

    out, ccs = [], []
    cc_t = np.empty(0)
    # the uniform records only (the last one, at the end of the run, may be off the grid)
    dt = t[1] - t[0] if t.size > 1 else 1.0
    on = np.abs((t - t[0]) / dt - np.round((t - t[0]) / dt)) < 1e-6
    t, a = t[on], a[on]
    if t.size < 16:
        return [None] * len(passengers), cc_t, np.empty((0, len(passengers)))
    from ..errors import ParameterError as _PE

    for j in range(len(passengers)):
        try:
            r = C.from_record((t - t[0], a[:, j]))
        except _PE:  # a record too short for the standards' windows
            return [None] * len(passengers), cc_t, np.empty((0, len(passengers)))
        out.append(r)
        cc = np.asarray(r.y.cc, dtype=float)
        ccs.append(cc)
    m = min(c.size for c in ccs)
    cc_t = t[0] + 5.0 + np.arange(m) * 1.0
    return out, cc_t, np.stack([c[:m] for c in ccs], axis=-1) if m else \
        np.empty((0, len(passengers)))
