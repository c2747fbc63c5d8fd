"""``guideride route FILE.toml --seeds N [--workers W] [--out DIR]``: a route's ensemble.

Called by the ``route`` command (:mod:`guideride.cli.route`) when ``--seeds`` is given
with a route FILE. It runs the route for ``N`` roughness seeds (the file's ``[run]
seed`` and the ``N - 1`` after it, so that the first member is the file's own run; or
``A:B``, the seeds ``A`` to ``B``) with :func:`guideride.guideway.run_ensemble`, on
``W`` worker processes (default one per core):

* progress on stderr, one line per finished member;
* default: a text table (per seed: peak ``|a_lat|``, peak ``|jerk|``, contact losses,
  stop contacts) and the statistics over the seeds on stdout; ``--json``: one JSON
  object with ``members`` and ``statistics``;
* ``--out DIR``: each member's time histories streamed to
  ``DIR/seed-<seed>-vehicle-0.nc`` while it runs, and the ensemble's table as
  ``DIR/ensemble.nc`` (:meth:`~guideride.guideway.RouteEnsemble.to_xarray`) and
  ``DIR/ensemble.json``. ``DIR`` is made if it does not exist (its parent must); no
  file in it is overwritten. Memory does not grow with the route's length: what a
  member sends back is its summary;
* ``--plot FILE``: the distribution of the peaks over the seeds
  (:meth:`~guideride.guideway.RouteEnsemble.plot`).

Every layout runs: a bogie layout's (or a model file's) vehicle runs the table route
for each seed; its members' NetCDF files are the table route's (``states`` by the
table's state names, units in ``state_units``), its JSON adds ``configuration`` and
``state_names``, and its ``stop_contacts`` are ``null`` (it has no guidebar stops).
"""

from __future__ import annotations

import math
import os
import re
import sys
import warnings
from pathlib import Path

import click
import numpy as np

from ._common import BadInput, echo_json, warn

__all__ = ["run_route_ensemble", "parse_seeds", "parse_workers"]

#: The most members one command runs.
MAX_SEEDS = 100_000


def parse_seeds(text, first: int) -> list:
    """The seeds of ``--seeds``: ``N`` (``first`` and the ``N - 1`` after it) or ``A:B``
    (``A`` to ``B``, inclusive).

    Parameters
    ----------
    text : str
        The option's value.
    first : int
        The route file's ``[run] seed``.

    Examples
    --------
    >>> parse_seeds("3", 7)
    [7, 8, 9]
    >>> parse_seeds("10:12", 1)
    [10, 11, 12]
    >>> try:
    ...     parse_seeds("0", 1)
    ... except BadInput as exc:
    ...     print(exc.message[:38])
    --seeds: must be a number of seeds N >
    """
    s = str(text).strip()
    allowed = "a number of seeds N >= 1 or a range A:B of integers (A <= B)"
    m = re.fullmatch(r"(-?\d+)\s*:\s*(-?\d+)", s)
    if m:
        a, b = int(m.group(1)), int(m.group(2))
        if a > b:
            raise BadInput(f"--seeds: must be {allowed}, got {text!r}")
        seeds = list(range(a, b + 1)) if b - a < MAX_SEEDS else None
    elif re.fullmatch(r"\d+", s) and int(s) >= 1:
        seeds = list(range(first, first + int(s))) if int(s) <= MAX_SEEDS else None
    else:
        raise BadInput(f"--seeds: must be {allowed}, got {text!r}")
    if seeds is None:
        raise BadInput(f"--seeds: at most {MAX_SEEDS} seeds, got {text!r}")
    return seeds


def parse_workers(text) -> int | None:
    """``--workers W``: an integer >= 1 (``None``: not given, one per core).

    Parameters
    ----------
    text : str or None
        The option's value.

    Examples
    --------
    >>> parse_workers("2"), parse_workers(None)
    (2, None)
    """
    if text is None:
        return None
    s = str(text).strip()
    if not re.fullmatch(r"\d+", s) or int(s) < 1:
        raise BadInput(f"--workers: must be an integer >= 1 (worker processes; default one "
                       f"per core, {os.cpu_count() or 1} here), got {text!r}")
    return int(s)


def _out_dir(out) -> Path | None:
    if out is None:
        return None
    d = Path(out)
    if d.exists() and not d.is_dir():
        raise BadInput(f"--out {out}: exists and is not a directory; give a directory for the "
                       "members' NetCDF files")
    if not d.exists():
        if not d.parent.is_dir():
            raise BadInput(f"--out {out}: its parent directory {str(d.parent)!r} does not "
                           "exist")
        try:
            d.mkdir()
        except OSError as exc:
            raise BadInput(f"--out {out}: cannot make the directory "
                           f"({exc.strerror or exc})") from None
    for name in ("ensemble.nc", "ensemble.json"):
        if (d / name).exists():
            raise BadInput(f"--out {out}: {name} exists already; give an empty directory "
                           "(no file is overwritten)")
    return d


def _stats(v) -> dict:
    v = v[np.isfinite(v)]
    if not v.size:
        return {"mean": None, "std": None, "min": None, "p50": None, "p95": None, "max": None}
    return {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1 else 0.0,
            "min": float(v.min()), "p50": float(np.percentile(v, 50)),
            "p95": float(np.percentile(v, 95)), "max": float(v.max())}


def run_route_ensemble(route_file, *, seeds, workers=None, out=None, params_file=None,
                       preset_name=None, speed=None, ell=None, dof: int = 6, slip=None,
                       as_json: bool = False, plot=None, progress: bool = True) -> None:
    """Run a route file's ensemble over roughness seeds; see the module notes.

    Parameters
    ----------
    route_file : str or Path
        The TOML route file.
    seeds : str
        ``--seeds``: ``N`` or ``A:B``.
    workers : str, optional
        ``--workers``: worker processes.
    out : str, optional
        ``--out``: the directory of the members' NetCDF files and the ensemble's table.
    params_file, preset_name : str, optional
        The vehicle instead of the file's.
    speed, ell : str, optional
        Refused (the route sets its speed and passengers).
    dof : {6, 4}
        4 runs the 4-DOF model.
    slip : {"complete", "report"}, optional
        The slip angle instead of the file's ``[run] slip``.
    as_json : bool
        Print the ensemble as JSON.
    plot : str, optional
        The figure's file.
    progress : bool
        Progress lines on stderr.
    """
    import dataclasses

    from .._io import write_json, write_netcdf
    from ..errors import GuiderideError
    from ..guideway import load_route, run_ensemble
    from ..guideway.route import RouteWarning
    from ..guideway.simulate import route_vehicle
    from ._common import check_plot, resolve_vehicle

    for opt, val, why in (("--speed", speed, "a route file sets its own speed"),
                          ("--ell", ell, "the file's [run] passengers apply")):
        if val is not None:
            raise BadInput(f"{opt} {val}: not with --seeds ({why}); edit the file instead")
    w = parse_workers(workers)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RouteWarning)
        route = load_route(route_file)
    for msg in {str(c.message) for c in caught}:
        warn(msg)
    seed0 = route.run.get("seed", 1)
    seed_list = parse_seeds(seeds, int(1 if seed0 is None else seed0))
    run = dict(route.run)
    if int(dof) == 4:
        run["dof"] = 4
    if slip is not None:
        run["slip"] = slip
    if run != route.run:
        route = dataclasses.replace(route, run=run)
    base = None
    if params_file is not None or preset_name is not None:
        base = resolve_vehicle(params_file, preset_name)
    name = Path(route_file).name
    try:
        params = route_vehicle(route, base)
    except GuiderideError as exc:
        raise BadInput(f"{name}: {exc}") from None
    config = getattr(params, "configuration", "airtrans")
    if config != "airtrans":  # a bad file is refused before --out DIR or any line
        from ..guideway.table_route import check_table_route

        try:
            check_table_route(route, params)
        except GuiderideError as exc:
            raise BadInput(f"{name}: {exc}") from None
    check_plot(plot)
    out_dir = _out_dir(out)
    if out_dir is not None:
        for s in seed_list:
            f = out_dir / f"seed-{s}-vehicle-0.nc"
            if f.exists():
                raise BadInput(f"--out {out}: {f.name} exists already; give an empty "
                               "directory (no file is overwritten)")
    nw = min(w or (os.cpu_count() or 1), len(seed_list))
    if progress:
        click.echo(f"route {route.name!r}: {len(seed_list)} roughness seeds "
                   f"({seed_list[0]}..{seed_list[-1]}) on {nw} worker(s)"
                   + (f" -> {out_dir}" if out_dir is not None else ""), err=True)
    try:
        ens = run_ensemble(route, seeds=seed_list, vehicles=[params], workers=nw,
                           netcdf_dir=out_dir, progress=sys.stderr if progress else None)
    except GuiderideError as exc:
        raise BadInput(f"{name}: {exc}") from None
    tab = ens.table()
    members = []
    for j, s in enumerate(seed_list):
        members.append({"seed": s, **{k: _num(tab[k][0, j]) for k in tab},
                        "netcdf": (None if out_dir is None else
                                   str(out_dir / f"seed-{s}-vehicle-0.nc"))})
    stats = {k: _stats(tab[k][0]) for k in ("peak_acceleration_m_s2", "peak_jerk_m_s3",
                                            "contact_losses", "stop_contacts")}
    doc = {"command": "route", "mode": "ensemble", "route": route.name,
           "vehicle": params.name, "seeds": seed_list, "workers": ens.workers,
           "seconds": ens.seconds, "members": members, "statistics": stats}
    if config != "airtrans":  # a table layout: its configuration and state names
        doc["configuration"], doc["state_names"] = ens.layouts()[0]
    if out_dir is not None:
        write_netcdf(ens.to_xarray(), out_dir / "ensemble.nc")
        write_json(out_dir / "ensemble.json", doc)
    if plot is not None:
        import matplotlib.pyplot as plt

        plt.close(ens.plot(plot))
    if as_json:
        echo_json(doc)
    else:
        click.echo(_text(doc))


def _num(v):
    v = float(v)
    if not math.isfinite(v):
        return None
    return int(v) if v.is_integer() and abs(v) < 2 ** 53 else v


def _text(doc) -> str:
    lines = [f"# route {doc['route']!r}, vehicle {doc['vehicle']}: {len(doc['seeds'])} "
             f"roughness seeds on {doc['workers']} worker(s), {doc['seconds']:.3g} s",
             f"{'seed':>8} {'peak |a| [m/s^2]':>17} {'peak |jerk| [m/s^3]':>20} "
             f"{'contact losses':>15} {'stop contacts':>14}"]
    for m in doc["members"]:
        lines.append(f"{m['seed']:>8} {_f(m['peak_acceleration_m_s2']):>17} "
                     f"{_f(m['peak_jerk_m_s3']):>20} {_f(m['contact_losses']):>15} "
                     f"{_f(m['stop_contacts']):>14}")
    for key, label in (("peak_acceleration_m_s2", "peak |a| [m/s^2]"),
                       ("peak_jerk_m_s3", "peak |jerk| [m/s^3]")):
        s = doc["statistics"][key]
        lines.append(f"# {label} over the seeds: mean {_f(s['mean'])}, std {_f(s['std'])}, "
                     f"median {_f(s['p50'])}, 95th percentile {_f(s['p95'])}, max "
                     f"{_f(s['max'])}")
    return "\n".join(lines)


def _f(v) -> str:
    return "-" if v is None else (f"{v:d}" if isinstance(v, int) else f"{v:.4g}")
