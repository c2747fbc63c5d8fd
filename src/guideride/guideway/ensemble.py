"""Ensembles of route runs: roughness seeds x vehicles in one call, on all cores.

:func:`run_ensemble` runs :func:`guideride.guideway.run_route` for every pair of a
roughness seed and a vehicle, in a pool of worker processes (one per core by
default; ``fork`` where the platform has it, so the workers start with the compiled
kernels loaded). The first member runs in this process before the pool starts, so
that the kernels are compiled (or loaded from numba's cache) once, here, and the
forked workers inherit them instead of each compiling them cold (a spawned worker
then finds the cache warm). Each member is exactly the run that ``run_route(route,
vehicle, seed=seed)`` makes on its own: the same arithmetic, the same summary. What
comes back per member is its :class:`~guideride.guideway.summary.RouteSummary` and
its ``meta`` (a few kB: memory does not grow with the route's length); the time
histories are streamed to disk only where ``netcdf_dir`` asks for them.

A vehicle of a table layout (``bogie-side``, ``bogie-centre``, a model file's) runs
:func:`guideride.guideway.table_route.run_table_route` with the member's seed; its
summary is the table route's (``configuration``, ``state_names``, P_CT, ...), read by
the ensemble through :class:`TableMemberSummary`, and its NetCDF is the table route's
(``states`` by the table's state names, their units in ``state_units``). Its contact
losses are counted from the guidewheels' contact records (each time a wheel leaves its
wall or the beam); it has no guidebar stops, so its ``stop_contacts`` are NaN.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ParameterError

__all__ = ["run_ensemble", "RouteEnsemble", "TableMemberSummary"]


@dataclass
class RouteEnsemble:
    """What :func:`run_ensemble` returns.

    Attributes
    ----------
    seeds : list of int
        The roughness seeds, in order.
    vehicles : list of str
        The vehicles' names, in order.
    members : list of dict
        One per (vehicle, seed), vehicle-major: ``seed``, ``vehicle`` (its index),
        ``summary`` (a :class:`~guideride.guideway.summary.RouteSummary`), ``meta``
        (the run's ``meta``), ``netcdf`` (the file written, or ``None``).
    workers : int
        Worker processes used (1: in this process).
    seconds : float
        Wall-clock time of the whole ensemble [s].
    """

    seeds: list
    vehicles: list
    members: list = field(repr=False)
    workers: int = 1
    seconds: float = 0.0

    def __repr__(self) -> str:
        return (f"RouteEnsemble({len(self.seeds)} seeds x {len(self.vehicles)} vehicles, "
                f"{self.workers} workers, {self.seconds:.3g} s)")

    @property
    def summaries(self) -> list:
        """The members' summaries, in member order (vehicle-major)."""
        return [m["summary"] for m in self.members]

    @property
    def meta(self) -> list:
        """The members' ``meta`` dicts, in member order (vehicle-major)."""
        return [m["meta"] for m in self.members]

    def table(self) -> dict:
        """The members' headline numbers as arrays of shape (vehicles, seeds):
        ``peak_acceleration_m_s2`` and ``peak_jerk_m_s3`` (the largest magnitudes over
        the passengers), ``contact_losses``, ``stop_contacts`` (NaN for a table layout,
        which has no guidebar stops), ``rk4_steps`` and ``seconds`` (each member's own
        wall-clock time [s]).

        Examples
        --------
        >>> RouteEnsemble([1], ["airtrans"], [], 1, 0.5).table()["rk4_steps"].shape
        (1, 1)
        """
        V, S = len(self.vehicles), len(self.seeds)
        keys = ("peak_acceleration_m_s2", "peak_jerk_m_s3", "contact_losses",
                "stop_contacts", "rk4_steps", "seconds")
        out = {k: np.full((V, S), math.nan) for k in keys}
        col = {s: j for j, s in enumerate(self.seeds)}
        for m in self.members:
            i, j = m["vehicle"], col[m["seed"]]
            sm = m["summary"]
            out["peak_acceleration_m_s2"][i, j] = abs(sm.peak_acceleration["value_m_s2"])
            out["peak_jerk_m_s3"][i, j] = abs(sm.peak_jerk["value_m_s3"])
            out["contact_losses"][i, j] = sum(e["kind"] == "contact_loss" for e in sm.events)
            out["stop_contacts"][i, j] = (  # a table layout has no guidebar stops
                math.nan if isinstance(sm, TableMemberSummary)
                else sum(e["kind"] == "stop_contact" for e in sm.events))
            out["rk4_steps"][i, j] = m["meta"].get("rk4_steps", math.nan)
            out["seconds"][i, j] = m["meta"].get("seconds", math.nan)
        return out

    def to_xarray(self):
        """The members' headline numbers (:meth:`table`) as an :class:`xarray.Dataset`
        with dimensions ``vehicle`` and ``seed``, and each section's largest
        ``|a|`` and ``|jerk|`` (dimension ``section`` too); the ensemble's size,
        workers and wall-clock time as attributes (SI).

        Examples
        --------
        >>> ds = RouteEnsemble([1, 2], ["airtrans"], [], 1, 0.5).to_xarray()
        >>> dict(ds.sizes)
        {'vehicle': 1, 'seed': 2, 'section': 0}
        """
        import xarray as xr

        units = {"peak_acceleration_m_s2": "m/s^2", "peak_jerk_m_s3": "m/s^3",
                 "seconds": "s"}
        dims = ("vehicle", "seed")
        data = {k: (dims, v, {"units": units[k]} if k in units else {})
                for k, v in self.table().items()}
        names = []
        if self.members:
            names = [s["name"] for s in self.members[0]["summary"].sections]
        col = {s: j for j, s in enumerate(self.seeds)}
        for key, unit in (("max_abs_acceleration_m_s2", "m/s^2"),
                          ("max_abs_jerk_m_s3", "m/s^3")):
            a = np.full((len(self.vehicles), len(self.seeds), len(names)), math.nan)
            for m in self.members:
                for k, sec in enumerate(m["summary"].sections[:len(names)]):
                    a[m["vehicle"], col[m["seed"]], k] = sec.get(key, math.nan)
            data[f"section_{key}"] = (dims + ("section",), a, {"units": unit})
        attrs = {"members": len(self.members), "workers": self.workers,
                 "seconds": self.seconds}
        layouts = self.layouts()
        if layouts:  # a table layout's: its configuration and state names, per vehicle
            attrs["configuration"] = " ".join(c for c, _ in layouts.values())
            for i, (_, st) in layouts.items():
                attrs[f"state_names_vehicle_{i}"] = " ".join(st)
        return xr.Dataset(data, coords={"vehicle": list(self.vehicles),
                                        "seed": list(self.seeds), "section": names},
                          attrs=attrs)

    def layouts(self) -> dict:
        """The table layouts' vehicles: vehicle index -> (configuration, state names);
        empty where every vehicle is an AIRTRANS.

        Examples
        --------
        >>> RouteEnsemble([1], ["airtrans"], [], 1, 0.5).layouts()
        {}
        """
        out = {}
        for m in self.members:
            meta = m["meta"]
            if "state_names" in meta and m["vehicle"] not in out:
                out[m["vehicle"]] = (meta["configuration"], list(meta["state_names"]))
        return dict(sorted(out.items()))

    def plot(self, path=None):
        """The distribution over the seeds of each vehicle's peak ``|a|`` and peak
        ``|jerk|`` (empirical cumulative distributions), with the route's limits where
        the members' summaries give them; saved to ``path`` where given
        (:func:`guideride.plotting.plot_route_ensemble`).

        Parameters
        ----------
        path : str or Path, optional
            Where to save the figure (PNG, PDF, ... by its suffix).

        Returns
        -------
        matplotlib.figure.Figure

        Examples
        --------
        >>> fig = RouteEnsemble([1], ["airtrans"], [], 1, 0.5).plot()
        >>> len(fig.axes)
        2
        """
        from ..plotting import plot_route_ensemble

        limits = {}
        if self.members:
            sm = self.members[0]["summary"]
            for key, peak in (("acceleration", sm.peak_acceleration),
                              ("jerk", sm.peak_jerk)):
                lim = [v for k, v in peak.items() if k.startswith("limit_")]
                limits[key] = float(lim[0]) if lim else None
        return plot_route_ensemble(self, path, limits)

    def to_dict(self) -> dict:
        """The ensemble as plain data (each member's summary as its ``to_dict()``).

        Examples
        --------
        >>> RouteEnsemble([1], ["airtrans"], [], 1, 0.5).to_dict()["workers"]
        1
        """
        return {"seeds": list(self.seeds), "vehicles": list(self.vehicles),
                "workers": self.workers, "seconds": self.seconds,
                "members": [{"seed": m["seed"], "vehicle": m["vehicle"],
                             "netcdf": None if m["netcdf"] is None else str(m["netcdf"]),
                             "summary": m["summary"].to_dict(), "meta": m["meta"]}
                            for m in self.members]}


@dataclass
class TableMemberSummary:
    """A table layout member's summary, read as the ensemble reads a
    :class:`~guideride.guideway.summary.RouteSummary`.

    Attributes
    ----------
    summary : dict
        The table route's summary (:meth:`TableRouteResult.to_dict`).
    peak_acceleration, peak_jerk : dict
        ``value_m_s2`` / ``value_m_s3`` (the largest magnitude over the passengers) and
        the route's ``limit_m_s2`` / ``limit_m_s3`` where it sets one.
    events : list of dict
        One ``{"kind": "contact_loss", "where": wheel}`` per time a guidewheel left its
        wall (or the beam).
    sections : list of dict
        Per section ``name``, ``max_abs_acceleration_m_s2`` and ``max_abs_jerk_m_s3``.

    Examples
    --------
    >>> TableMemberSummary.of({"peak_acceleration_m_s2": 0.5, "peak_jerk_m_s3": 0.2,
    ...                        "limits": {}, "sections": []}, {}).peak_jerk
    {'value_m_s3': 0.2}
    """

    summary: dict
    peak_acceleration: dict
    peak_jerk: dict
    events: list
    sections: list

    @classmethod
    def of(cls, summary: dict, losses: dict) -> TableMemberSummary:
        """From a table route's summary and each wheel's number of contact losses.

        Parameters
        ----------
        summary : dict
            :meth:`TableRouteResult.to_dict`.
        losses : dict
            Wheel name -> how many times it left its wall.

        Returns
        -------
        TableMemberSummary
        """
        lim = summary.get("limits", {})
        pa = {"value_m_s2": float(summary["peak_acceleration_m_s2"])}
        pj = {"value_m_s3": float(summary["peak_jerk_m_s3"])}
        if "acceleration" in lim:
            pa["limit_m_s2"] = float(lim["acceleration"]["limit"])
        if "jerk" in lim:
            pj["limit_m_s3"] = float(lim["jerk"]["limit"])
        events = [{"kind": "contact_loss", "where": w} for w, k in losses.items()
                  for _ in range(int(k))]
        sections = [{"name": d["section"],
                     "max_abs_acceleration_m_s2": d.get("peak_acceleration_m_s2", math.nan),
                     "max_abs_jerk_m_s3": d.get("peak_jerk_m_s3", math.nan)}
                    for d in summary.get("sections", [])]
        return cls(summary, pa, pj, events, sections)

    def to_dict(self) -> dict:
        """The table route's summary with ``contact_losses`` (a copy), JSON-ready.

        Returns
        -------
        dict
        """
        import copy

        return {**copy.deepcopy(self.summary),
                "contact_losses": sum(e["kind"] == "contact_loss" for e in self.events)}


def _contact_losses(ds) -> dict:
    """Wheel name -> how many times its contact record goes from touching to not (or
    starts off its wall)."""
    c = np.asarray(ds["contact"].values, dtype=bool)
    lost = (~c[:1]).astype(int).sum(axis=0) + (c[:-1] & ~c[1:]).sum(axis=0)
    return {str(w): int(k) for w, k in zip(ds["wheel"].values, lost, strict=True)}


def _member(job):
    route, params, seed, path, vi = job
    if getattr(params, "configuration", "airtrans") != "airtrans":
        from .table_route import run_table_route

        res = run_table_route(route, params, seed=seed, netcdf=path)
        summary = TableMemberSummary.of(res.to_dict(), _contact_losses(res.dataset))
        meta = {"rk4_steps": res.summary["rk4_steps"], "seconds": res.summary["seconds"],
                "configuration": res.summary["configuration"],
                "state_names": list(res.summary["state_names"])}
        return {"seed": seed, "vehicle": vi, "summary": summary, "meta": meta,
                "netcdf": path}
    from .simulate import run_route

    res = run_route(route, params, seed=seed, netcdf=path)
    return {"seed": seed, "vehicle": vi, "summary": res.summary, "meta": res.meta,
            "netcdf": path}


def _context():
    methods = mp.get_all_start_methods()
    return mp.get_context("fork" if "fork" in methods else "spawn")


def run_ensemble(route, *, seeds, vehicles=None, workers=None, netcdf_dir=None,
                 progress=None):
    """Run a route for every roughness seed and vehicle, on all cores.

    Parameters
    ----------
    route : Route
        From :func:`guideride.guideway.load_route` or ``loads_route``.
    seeds : sequence of int
        Roughness seeds (at least one; each gives independent wall realisations).
    vehicles : sequence of VehicleParameters, optional
        The vehicles (default the route's ``[vehicle]``); any layout (a bogie layout's
        or a model file's vehicle runs the table route).
    workers : int, optional
        Worker processes (default one per core, at most one per member; 1 runs
        the members in this process).
    netcdf_dir : str or Path, optional
        A directory to write each member's time histories to, as
        ``seed-<seed>-vehicle-<index>.nc`` (none of which may exist yet); default
        none written.
    progress : file, optional
        Where one line per finished member goes (the CLI passes ``sys.stderr``).

    Returns
    -------
    RouteEnsemble

    Raises
    ------
    ParameterError
        No seeds, a seed that is not an integer, ``workers < 1``, an output file that
        exists already; and whatever :func:`run_route` (or, for a table layout,
        :func:`~guideride.guideway.table_route.run_table_route`) raises for a member.

    Examples
    --------
    >>> from guideride.guideway import loads_route
    >>> r = loads_route('''
    ... [speed]
    ... cruise = "10 m/s"
    ... [run]
    ... jerk_cutoff = "2 Hz"
    ... [[section]]
    ... type = "tangent"
    ... length = "2 m"
    ... roughness = { left = "airtrans-800ft" }
    ... ''')
    >>> ens = run_ensemble(r, seeds=[1, 2], workers=1)
    >>> ens.seeds, len(ens.summaries)
    ([1, 2], 2)
    """
    from .vehicle_model import route_vehicle

    t0 = time.perf_counter()
    seeds = list(seeds)
    if not seeds:
        raise ParameterError("seeds", "needs at least one roughness seed, got none")
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)):
            raise ParameterError("seeds", f"must be integers, got {s!r}")
    seeds = [int(s) for s in seeds]
    vehicles = [route_vehicle(route)] if vehicles is None else list(vehicles)
    if not vehicles:
        raise ParameterError("vehicles", "needs at least one vehicle, got none")
    n = len(seeds) * len(vehicles)
    if workers is None:
        workers = min(os.cpu_count() or 1, n)
    elif isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError("workers", f"must be an integer >= 1, got {workers!r}")
    workers = min(workers, n)
    jobs = []
    out_dir = None if netcdf_dir is None else Path(netcdf_dir)
    if out_dir is not None and not out_dir.is_dir():
        raise ParameterError("netcdf_dir", f"{str(out_dir)!r} is not a directory")
    for vi, veh in enumerate(vehicles):
        for s in seeds:
            path = None
            if out_dir is not None:
                path = out_dir / f"seed-{s}-vehicle-{vi}.nc"
                if path.exists():
                    raise ParameterError("netcdf_dir", f"{str(path)!r} exists already; "
                                         "give an empty directory (no file is overwritten)")
            jobs.append((route, veh, s, path, vi))
    done = []

    def report(m):
        done.append(m)
        if progress is not None:
            a = abs(m["summary"].peak_acceleration["value_m_s2"])
            print(f"  member {len(done)}/{n}: vehicle {m['vehicle']}, seed {m['seed']}: peak "
                  f"|a| {a:.4g} m/s^2 ({time.perf_counter() - t0:.1f} s)", file=progress,
                  flush=True)
        return m

    # the first member here: the kernels are compiled (or loaded from the cache) once, in
    # this process, and the workers forked after it inherit them
    members = [report(_member(jobs[0]))]
    if workers == 1 or n == 1:
        members += [report(_member(j)) for j in jobs[1:]]
    else:
        with ProcessPoolExecutor(max_workers=min(workers, n - 1),
                                 mp_context=_context()) as ex:
            futs = {ex.submit(_member, j): i for i, j in enumerate(jobs[1:], start=1)}
            got = {}
            for f in as_completed(futs):
                got[futs[f]] = report(f.result())
        members += [got[i] for i in range(1, n)]
    return RouteEnsemble(seeds, [getattr(v, "name", f"vehicle {i}") for i, v in
                                 enumerate(vehicles)], members, workers,
                         time.perf_counter() - t0)
