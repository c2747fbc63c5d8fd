"""``guideride route FILE.toml``: run a route file.

Called by the ``route`` command (:mod:`guideride.cli.route`) when a FILE argument
is given. The route file (``docs/routes.md``) sets the alignment, the walls, the
speed, the passengers and the run options; the command line may override the
vehicle (``--params``/``--preset``), the passengers (``--ell``) and the model's
degrees of freedom (``--dof 4``). ``--speed`` is refused: the route's ``[speed]``
table sets the speed.

* default: a text summary on stdout (peak acceleration and jerk against the file's
  limits, per section the guidewheel forces and contact events); progress on stderr;
* ``--json``: the summary as one JSON object
  (:meth:`guideride.guideway.summary.RouteSummary.to_dict` plus ``command``,
  ``route``, ``vehicle``);
* ``--netcdf FILE``: the time histories at the output rate (streamed while running);
* ``--csv FILE``: the same as CSV;
* ``--plot FILE``: one PNG against distance (curvature and cant, speed, lateral
  acceleration, jerk, guidewheel forces, CC);
* ``--steady``: no run; the steady state of each constant-radius section (the
  route's arcs, at the route's speed at their middle) in the curving command's
  ``"sections"`` format (:func:`guideride.analysis.curve_steady.steady_state`, with ``--model``
  and ``--slip``).
"""

from __future__ import annotations

import contextlib
import sys
import warnings
from pathlib import Path

import click

from ..errors import GuiderideError, ParameterError
from ._common import BadInput, check_outputs, echo_json, warn

__all__ = ["run_route_file", "table_route_file", "CSV_KEYS", "TABLE_STEADY_KEYS"]

#: Section keys written to CSV, in order (nested and list entries are left out).
CSV_KEYS = ("radius_m", "curvature_1_m", "speed_m_s", "cant_rad", "model", "slip", "dof",
            "guidewheel_force_front_N", "guidewheel_force_rear_N", "tyre_force_front_N",
            "tyre_force_rear_N", "aligning_torque_front_N_m", "aligning_torque_rear_N_m",
            "steer_front_rad", "steer_rear_rad", "psi_rad", "x_f_m", "x_r_m", "x_m_m",
            "slip_front_rad", "slip_rear_rad", "deflection_front_m", "deflection_rear_m",
            "stop_clearance_m", "passenger_acceleration_m_s2", "ell_m")


#: Section keys of a bogie layout's steady arcs written to CSV (``--steady --csv``).
TABLE_STEADY_KEYS = ("radius_m", "cant_rad", "speed_m_s", "demand_m_s2",
                     "passenger_acceleration_m_s2", "roll_rad", "ell_m")


def run_route_file(route_file, *, params_file=None, preset_name=None, speed=None, ell=None,
                   dof: int = 6, as_json: bool = False, csv_file=None, model_kind="linear",
                   slip=None, netcdf=None, plot=None, steady: bool = False,
                   progress=True) -> None:
    """Run (or with ``steady`` solve the arcs of) a route file; see the module notes.

    Parameters
    ----------
    route_file : str or Path
        The TOML route file.
    params_file, preset_name : str, optional
        The vehicle instead of the file's ``[vehicle]`` preset or params (its law
        tables, ``tyre`` and the others, still apply).
    speed : str, optional
        Refused (the route sets its speed).
    ell : str, optional
        One passenger position instead of the file's ``[run] passengers`` [m or units].
    dof : {6, 4}
        4 runs the 4-DOF model; 6 keeps the file's ``[run] dof``.
    as_json : bool
        Print the summary as JSON.
    csv_file, netcdf, plot : str, optional
        Output files (time histories as CSV, NetCDF; the figure as PNG).
    model_kind : str
        ``--steady`` only: the laws of the steady state.
    slip : {"complete", "report"}, optional
        The slip angle instead of the file's ``[run] slip`` (default ``"complete"``),
        for the run and for ``--steady``.
    steady : bool
        The steady state of each constant-radius section instead of a run.
    progress : bool
        Progress lines on stderr.
    """
    from ..guideway import load_route
    from ..guideway.route import RouteWarning
    from ..guideway.simulate import route_vehicle, run_route
    from ..units import to_si
    from ._common import resolve_vehicle

    if speed is not None:
        raise BadInput(f"--speed {speed}: a route file sets its own speed ([speed] cruise or "
                       "table); edit the file instead")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RouteWarning)
        route = load_route(route_file)
    for w in caught:
        warn(str(w.message))
    run = dict(route.run)
    if ell is not None:
        try:
            run["passengers"] = (to_si("ell", float(ell), "length") if _is_number(ell)
                                 else to_si("ell", ell, "length"),)
            from ..vehicle.keys import check_value
            from ..vehicle.parameters import VEHICLE_KEYS

            # the parameter set's ell range
            check_value("ell", VEHICLE_KEYS["ell"], run["passengers"][0])
        except ValueError as exc:
            raise BadInput(f"--ell: {exc}") from None
    if int(dof) == 4:
        run["dof"] = 4
    if slip is not None:
        run["slip"] = slip
    if run != route.run:
        import dataclasses

        route = dataclasses.replace(route, run=run)
    base = None
    if params_file is not None or preset_name is not None:
        base = resolve_vehicle(params_file, preset_name)
    with _named(route_file):
        params = route_vehicle(route, base)  # the file's law tables apply to an override
    if getattr(params, "configuration", "airtrans") != "airtrans":  # the bogie layouts
        return table_route_file(route, route_file, params, as_json=as_json,
                                csv_file=csv_file, netcdf=netcdf, plot=plot, steady=steady,
                                progress=progress, model_kind=model_kind)
    check_outputs(_input_files(route_file, params_file, route),
                  {"--csv": csv_file} if steady else
                  {"--csv": csv_file, "--netcdf": netcdf, "--plot": plot})
    if steady:
        with _named(route_file):
            return _steady(route, params, model_kind, run.get("slip", "complete"), as_json,
                           csv_file)
    _check_run_outputs(netcdf, csv_file, plot)
    with _named(route_file):
        res = run_route(route, params, netcdf=netcdf,
                        progress=sys.stderr if progress else None)
    if csv_file is not None:
        res.to_csv(csv_file)
    if plot is not None:
        import matplotlib.pyplot as plt

        fig = res.plot(plot)
        plt.close(fig)
    d = res.summary.to_dict()
    if as_json:
        echo_json({"command": "route", "mode": "run", "route": route.name,
                   "vehicle": res.params.name, **d})
    else:
        click.echo(_text(res, d))


def _check_run_outputs(netcdf, csv_file, plot) -> None:
    """Before a run: the figure's suffix (an unknown one failed after the run) and every
    output's directory writable, each refused naming its option (exit 2)."""
    from .._io import check_writable
    from ._common import check_plot

    check_plot(plot)
    for path, what in ((netcdf, "--netcdf"), (csv_file, "--csv"), (plot, "--plot")):
        if path is not None:
            try:
                check_writable(path)
            except Exception as exc:  # noqa: BLE001 - named and exit 2
                raise BadInput(f"{what} {path}: {exc}") from None


def table_route_file(route, route_file, params, *, as_json=False, csv_file=None, netcdf=None,
                     plot=None, steady=False, progress=True, model_kind="linear"):
    """``route FILE`` for a bogie layout: the nonlinear run
    (:func:`guideride.guideway.table_route.run_table_route`), its summary as text or
    JSON (with EN 12299's P_CT on every spiral) and, with ``--netcdf``, the time
    histories with the table's state names.

    Parameters
    ----------
    route : Route
        The loaded route.
    route_file : str
        Its file (named in errors).
    params : ConfigurationParameters
        The vehicle.
    as_json : bool
        Print the summary as JSON.
    csv_file, netcdf, plot : str, optional
        Output files (time histories as CSV, NetCDF; the figure as PNG).
    steady : bool
        ``--steady``: each arc's steady state (the felt acceleration at the seat, the
        roll) instead of a run.
    progress : bool
        A progress line on stderr.
    model_kind : str
        ``--steady`` only: the laws of the steady state.

    Examples
    --------
    >>> table_route_file.__name__
    'table_route_file'
    """
    import sys

    from ..guideway.table_route import run_table_route

    config = params.configuration
    if steady:
        if route.run.get("slip", "complete") != "complete":
            raise BadInput(f"--slip report applies only to configuration 'airtrans'; "
                           f"configuration {config!r} has the complete slip")
        check_outputs(_input_files(route_file, None, route), {"--csv": csv_file})
        with _named(route_file):
            return _steady(route, params, model_kind, "complete", as_json, csv_file)
    check_outputs(_input_files(route_file, None, route), {"--netcdf": netcdf,
                                                          "--csv": csv_file, "--plot": plot})
    _check_run_outputs(netcdf, csv_file, plot)
    with _named(route_file):
        res = run_table_route(route, params, netcdf=netcdf,
                              progress=sys.stderr if progress else None)
    if csv_file is not None:
        res.to_csv(csv_file)
    if plot is not None:
        import matplotlib.pyplot as plt

        plt.close(res.plot(plot))
    d = res.to_dict()
    if as_json:
        echo_json({"command": "route", "mode": "run", "route": route.name,
                   "vehicle": params.name, **d})
        return
    lines = [f"# route {route.name!r}: {params.name}, configuration {config}"
             f"{' with roll' if d['roll'] else ''}, {d['duration_s']:.4g} s, "
             f"{d['rk4_steps']} RK4 steps of {d['dt_s']:g} s",
             f"peak lateral acceleration {d['peak_acceleration_m_s2']:.4g} m/s^2, peak jerk "
             f"{d['peak_jerk_m_s3']:.4g} m/s^3, smallest guidewheel force "
             f"{d['min_guidewheel_force_N']:.4g} N",
             f"guidewheels off the {'beam' if params.spec.beam else 'wall'}: "
             f"{', '.join(d['wheels_off_wall']) or 'none'}"]
    for k, v in d["limits"].items():
        lines.append(f"limit {k}: {v['peak']:.4g} against {v['limit']:.4g}"
                     f"{' EXCEEDED' if v['exceeded'] else ''}")
    for sec in d["sections"]:
        if "peak_acceleration_m_s2" not in sec:
            continue
        lines.append(f"{sec['section']:>16}: peak |a| {sec['peak_acceleration_m_s2']:.4g} "
                     f"m/s^2, jerk {sec['peak_jerk_m_s3']:.4g} m/s^3, wheels off: "
                     f"{', '.join(sec['wheels_off_wall']) or 'none'}")
        for e in sec.get("pct", []):
            lines.append(f"{'':>16}  P_CT at ell = {e['passenger_m']:.4g} m: "
                         f"{e['pct_standing_percent']:.3g} % standing, "
                         f"{e['pct_seated_percent']:.3g} % seated (EN 12299)")
    if res.netcdf:
        lines.append(f"time histories: {res.netcdf}")
    click.echo("\n".join(lines))


@contextlib.contextmanager
def _named(route_file):
    """Errors raised while solving or running the route name its file, as the loader's do
    (``line.toml: run.dt: ...``; a bad ``[run] dt`` is found only against the vehicle)."""
    name = Path(route_file).name
    try:
        yield
    except GuiderideError as exc:
        if str(exc).startswith(f"{name}: "):
            raise
        if isinstance(exc, ParameterError):
            msg = str(exc).removeprefix(f"{exc.name}: ")
            raise type(exc)(f"{name}: {exc.name}", msg) from None
        try:
            named = type(exc)(f"{name}: {exc}")
        except TypeError:  # an error class with other arguments
            named = GuiderideError(f"{name}: {exc}")
        raise named from None


def _input_files(route_file, params_file, route) -> dict:
    """Every file the run reads: the route file, the vehicle's parameter file and each
    section's PSD table or measured profile (no output may overwrite one of them)."""
    files = {"route": str(route_file), "--params": params_file}
    if route.vehicle.get("params"):
        files["[vehicle] params"] = str(route.base_dir / route.vehicle["params"])
    for sec in route.sections:
        for wall, spec in sorted(sec.roughness.items()):
            for kind in ("psd", "profile"):
                if isinstance(spec, dict) and spec.get(kind):
                    files[f"section[{sec.index}].roughness.{wall}.{kind}"] = str(
                        route.base_dir / spec[kind])
    return files


def _is_number(x) -> bool:
    try:
        float(x)
    except (TypeError, ValueError):
        return False
    return True


def _arc_speeds(prof, a, b):
    """The highest speed of the profile on [a, b], where it is, and the lowest speed
    [m/s, m, m/s]: ``V^2`` is linear on each piece, so both are at an end of the arc or
    of a piece within it."""
    import numpy as np

    s = np.unique(np.r_[a, b, prof.s0[(prof.s0 > a) & (prof.s0 < b)],
                        prof.s1[(prof.s1 > a) & (prof.s1 < b)]])
    v = prof.speed(s)
    k = int(np.argmax(v))
    return float(v[k]), float(s[k]), float(v.min())


def _steady(route, params, model_kind, slip, as_json, csv_file):
    from .._io import write_csv
    from ..analysis import curve_steady

    prof = route.speed_profile()
    table = getattr(params, "configuration", "airtrans") != "airtrans"
    out = []
    for sec in route.sections:
        if sec.kind != "arc":
            continue
        V, s_at, v_lo = _arc_speeds(prof, sec.start, sec.end)
        R = sec.radius if sec.direction == "left" else -sec.radius
        if table:
            st = curve_steady.steady_state(params.replace(V=V), R, sec.cant, model=model_kind)
        else:
            st = curve_steady.steady_state(params.replace(V=V), R, sec.cant, model=model_kind,
                                           slip=slip, dof=route.run.get("dof", 6))
        for w in getattr(st, "warnings", ()):
            if not w.startswith("adverse cant"):  # the route's loader has said it
                warn(f"section[{sec.index}]: {w}")
        stops = [x.name for x in route.speed.get("stations", ())
                 if sec.start <= x.at <= sec.end]
        if v_lo == V:
            basis = "the arc's speed (constant along it)"
        else:
            basis = (f"the arc's highest speed, at s = {s_at:.6g} m (V = {v_lo:.4g} to "
                     f"{V:.4g} m/s along the arc"
                     + (f"; station stop {', '.join(stops)} on it)" if stops else ")"))
        d = {"section": sec.label, "section_index": sec.index, "s_start_m": sec.start,
             "s_end_m": sec.end, "speed_at": basis, "speed_at_s_m": s_at, **st.to_dict()}
        out.append(d)
    if csv_file is not None:
        keys = ["section", "s_start_m", "s_end_m", "speed_at_s_m",
                *(TABLE_STEADY_KEYS if table else CSV_KEYS)]
        write_csv(csv_file, keys, [[d.get(k) for k in keys] for d in out])
    if as_json:
        echo_json({"command": "route", "mode": "steady", "route": route.name,
                   "vehicle": params.name, "slip": slip, "sections": out})
    elif csv_file is None:
        click.echo(f"# route {route.name!r}: steady state of each arc, {params.name}, "
                   f"{model_kind} laws, slip {slip}")
        if not out:
            click.echo("# no constant-radius section (arc) on this route")
        for d in out:
            if table:
                roll = "" if d["roll_rad"] is None else f", roll {d['roll_rad']:.4g} rad"
                click.echo(f"{d['section']}: R = {d['radius_m']:.6g} m, V = "
                           f"{d['speed_m_s']:.4g} m/s ({d['speed_at']}), passenger "
                           f"{d['passenger_acceleration_m_s2']:.4g} m/s^2 at the seat{roll}")
                continue
            click.echo(f"{d['section']}: R = {d['radius_m']:.6g} m, V = {d['speed_m_s']:.4g} "
                       f"m/s ({d['speed_at']}), guidewheel front/rear "
                       f"{d['guidewheel_force_front_N']:.5g} / "
                       f"{d['guidewheel_force_rear_N']:.5g} N, passenger "
                       f"{d['passenger_acceleration_m_s2']:.4g} m/s^2")


def _text(res, d) -> str:
    r = res.route
    pa, pj = d["peak_acceleration"], d["peak_jerk"]
    meta = res.meta

    def lim(p, unit, shown):
        if p.get("limit") == "no limit set":
            return "no limit set"
        v = p.get(f"limit_{unit}")
        return f"limit {v:.4g} {shown}, {'EXCEEDED' if p.get('exceeded') else 'within'}"

    lines = [f"# route {r.name!r}: {r.length:.6g} m, {meta['duration_s']:.4g} s, "
             f"{res.params.name}, {meta['model']} laws, slip {meta.get('slip', 'report')}, "
             f"{meta['dof']}-DOF, dt {meta['dt_s']:g} s, outputs {meta['output_rate_hz']:g} Hz, "
             f"jerk low-pass {meta['jerk_cutoff_hz']:g} Hz, {_speed_words(meta)}, ell = "
             + ", ".join(f"{x:.4g}" for x in meta.get("passengers_m", ())) + " m",
             f"peak |a| {abs(pa['value_m_s2']):.4g} m/s^2 at s = {pa['s_m']:.6g} m "
             f"(ell = {pa['passenger_m']:.4g} m, {pa['section']}; "
             f"{lim(pa, 'm_s2', 'm/s^2')})",
             f"peak |jerk| {abs(pj['value_m_s3']):.4g} m/s^3 at s = {pj['s_m']:.6g} m "
             f"({pj['section']}; {lim(pj, 'm_s3', 'm/s^3')})",
             f"worst section: {d['worst_section']['name']} ({d['worst_section']['criterion']})"]
    for c in d.get("comfort", ()):
        if c.get("a_w_m_s2") is None and c.get("n_mv_max") is None:
            lines.append(f"comfort at ell = {c['passenger_m']:.4g} m: "
                         f"{c.get('note', 'not computed')}")
            continue
        parts = [f"ISO 2631-1 a_w {c['a_w_m_s2']:.3g} m/s^2" if c.get("a_w_m_s2") is not None
                 else None,
                 f"EN 12299 N_MV {c['n_mv_max']:.3g}" if c.get("n_mv_max") is not None else None,
                 f"({c['en12299_class']})" if c.get("en12299_class") else None]
        lines.append(f"comfort at ell = {c['passenger_m']:.4g} m: "
                     + " ".join(x for x in parts if x))
    lines.append(f"{'section':>24} {'max|a| [m/s^2]':>14} {'max|j| [m/s^3]':>14} "
                 f"{'Fmax fl/fr/rl/rr [N]':>27} {'losses':>6} {'stops':>5}")
    for s in d["sections"]:
        fm = s["guidewheel_force_max_N"]
        a_ = s.get("max_abs_acceleration_m_s2")
        j_ = s.get("max_abs_jerk_m_s3")
        lines.append(f"{s['name'][:24]:>24} {'-' if a_ is None else f'{a_:.3g}':>14} "
                     f"{'-' if j_ is None else f'{j_:.3g}':>14} "
                     f"{'/'.join(f'{fm[w]:.0f}' for w in ('fl', 'fr', 'rl', 'rr')):>27} "
                     f"{s['contact_losses']:6d} {s['stop_contacts']:5d}")
    chk = meta.get("stability_check")
    if chk:
        lines.append(f"stability checked at V = {chk['speed_min_m_s']:.4g} to "
                     f"{chk['speed_max_m_s']:.4g} m/s ({chk['model']}); unchecked: "
                     f"{chk['unchecked']}")
    for u in d["unstable_stretches"]:
        lines.append(f"unstable (linearised at the local speed): s = {u['s_start_m']:.6g} to "
                     f"{u['s_end_m']:.6g} m, V = {u['speed_min_m_s']:.3g}-"
                     f"{u['speed_max_m_s']:.3g} m/s: {u['modes'][0]}")
    return "\n".join(lines)


def _speed_words(meta) -> str:
    """``V = lo to hi m/s`` of a run's meta (station stops give lo = 0)."""
    lo, hi = meta.get("speed_min_m_s"), meta.get("speed_max_m_s")
    if lo is None:
        return "V as the route's speed profile"
    return f"V = {lo:.4g} m/s" if lo == hi else f"V = {lo:.4g} to {hi:.4g} m/s"
