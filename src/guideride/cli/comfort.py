"""``guideride comfort``: ride comfort by ISO 2631-1/-4, EN 12299 and Sperling.

``guideride comfort --record FILE.csv``
    Evaluate a record: ``t_s,a_m_s2`` (lateral), ``t_s,ax_m_s2,ay_m_s2,az_m_s2``
    or the CSV of ``guideride simulate`` (``t_s,y_m_s2,...``).
``guideride comfort --roughness PRESET|omega2|omega2.8|FILE [vehicle options] [--walls ...]``
    Predict from the linear model's lateral spectrum at the vehicle's ``ell``
    (``--ell`` to move the passenger) and speed.
``... --map [--speeds LO:HI[:N] | V1,V2,...] [--ells LO:HI[:N] | L1,L2,...]``
    The comfort map over speeds x passenger positions (units allowed, e.g.
    ``--speeds "10 ft/s:50 ft/s:9"``; bare numbers SI), with ``--plot`` a heat map
    and ``--netcdf`` the labelled grid.

``--json`` prints one object: the schema of docs/comfort.md (``source``, ``a_w_m_s2``,
..., ``notes``), or for ``--map`` the grid. ``--csv FILE``: CC(t) of a record, the
numbers of a prediction, or the map in long form. ``--plot FILE``: CC(t), the
weighted PSD, or the heat map. Bad input exits 2 with one line on stderr.
ISO 2631-4 applies the ISO 2631-1 methods to guideway transit without limits.
"""

from __future__ import annotations

import click
import numpy as np

from ..vehicle.configurations import spec_of
from ..walls import BEAM, DEFAULT_RANDOM, RANDOM
from . import cli
from ._common import (
    ROUGHNESS_HELP,
    BadInput,
    check_ranges,
    coherence_value,
    echo_json,
    output_path,
    parse_values,
    quantity_text,
    resolve_vehicle,
    shared,
    write_csv,
)

#: Largest number of points (speeds x positions) of ``--map``, as ``stability --vary``'s.
MAX_MAP_POINTS = 250_000


def _walls_label(walls: str, coherence) -> str:
    """The walls of a prediction in words (as ``guideride spectrum`` says them)."""
    from ..comfort.spectral import walls_label

    return walls_label(walls, coherence)


def _grid_option(text, name: str, dimension: str, default_n: int) -> np.ndarray | None:
    """``A:B[:N]`` (N linearly spaced, A and B quantities) or ``V1,V2,...`` (the one
    syntax of :func:`guideride.cli._common.parse_values`)."""
    if text is None:
        return None
    return parse_values(text, name, dimension, default_n=default_n)


def _check_grid(p, values, key: str, option: str) -> None:
    """Each map value passes the parameter set's own check of ``key`` (as ``--speed`` /
    ``--ell`` do), refused naming ``option``."""
    from ..errors import ParameterError

    for v in [] if values is None else values:
        try:
            p.replace(**{key: float(v)})
        except ParameterError as exc:
            msg = str(exc).split(": ", 1)[-1]
            raise BadInput(f"{option}: {msg}") from None


def _summary_lines(d: dict, head: str) -> list[str]:
    def g(v, fmt=".4g"):
        return "-" if v is None else format(v, fmt)

    lines = [head,
             f"ISO 2631-1  a_w = {g(d['a_w_m_s2'])} m/s^2 (Wd, lateral)   MTVV = "
             f"{g(d['mtvv_m_s2'])} m/s^2   VDV = {g(d['vdv_m_s1_75'])} m/s^1.75   crest factor = "
             f"{g(d['crest_factor'], '.3g')}",
             f"            a_v = {g(d['a_v_m_s2'])} m/s^2 (k = 1): "
             f"{' / '.join(d['iso2631_reactions'])}",
             f"EN 12299    a_YP95 = {', '.join(format(v, '.4g') for v in d['a_yp95_m_s2']) or '-'}"
             f" m/s^2   N_MV ({d['n_mv_axes']}) max = {g(d['n_mv_max'], '.3g')}: "
             f"{d['en12299_class'] or '-'}",
             f"Sperling    Wz_y = {g(d['sperling_wz_y'], '.3g')}"]
    for k, a in d["axes"].items():
        lines.append(f"axis {k}      a_w = {g(a['a_w_m_s2'])} m/s^2 ({a['iso2631_weighting']}), "
                     f"P95 = {', '.join(format(v, '.4g') for v in a['a_p95_m_s2']) or '-'} "
                     f"m/s^2 ({a['en12299_weighting']}), Wz = {g(a['sperling_wz'], '.3g')}")
    lines += [f"note ({k}): {v}" for k, v in d["notes"].items()]
    return lines


@cli.command("comfort")
@shared
@click.option("--record", "record_file", type=click.Path(dir_okay=False), default=None,
              help="Acceleration record CSV: t_s,a_m_s2 | t_s,ax_m_s2,ay_m_s2,az_m_s2 | "
                   "guideride simulate's CSV.")
@click.option("--roughness", "roughness", default=None,
              help="For a prediction: " + ROUGHNESS_HELP)
@click.option("--roughness-constant", "rconst", default=None,
              help="A for omega2, K for omega2.8 (bare number: SI).")
@click.option("--roughness-speed", "rspeed", default=None,
              help="Speed at which a temporal (f_hz) roughness table was measured.")
@click.option("--walls", default=None, metavar="|".join(RANDOM + BEAM),
              help="As for guideride spectrum: left | right: one rough wall, the other "
                   f"smooth (eq. 48; one = left); two: both rough (eq. 47), independent "
                   f"unless --coherence; beam: the centre guide beam (the default and the "
                   f"only word of configuration bogie-centre).  [default: {DEFAULT_RANDOM}, "
                   f"beam for bogie-centre]")
@click.option("--coherence", default=None, type=float, callback=coherence_value,
              help="Real signed coherence of the two walls in [-1, 1] (with --walls two; "
                   "default 0, independent).")
@click.option("--map", "do_map", is_flag=True,
              help="Comfort map over --speeds x --ells (a prediction).")
@click.option("--speeds", default=None,
              help="Map speeds: LO:HI[:N] (N default 7) or V1,V2,... (default 7 from V/2 "
                   "to 2V).")
@click.option("--ells", default=None,
              help="Map passenger positions: LO:HI[:N] (N default 9) or L1,L2,... (default "
                   "9 from -d1 to d1).")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False), default=None,
              help="Write a figure: CC(t), the weighted PSD, or the map's heat map.")
@click.option("--netcdf", "netcdf_file", type=click.Path(dir_okay=False), default=None,
              callback=output_path,
              help="Write the result's labelled data (to_xarray) as NetCDF.")
def comfort_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file, record_file,
                roughness, rconst, rspeed, walls, coherence, do_map, speeds, ells, plot_file,
                netcdf_file):
    """Ride comfort by ISO 2631-1/-4, EN 12299 and Sperling, from a record or predicted
    from the linear model's lateral spectrum (ISO 2631-4: no absolute limits)."""
    from .._io import write_netcdf
    from ..comfort import comfort_map, from_record, predict
    from ..walls import parse_walls
    from ._common import check_outputs, check_plot, roughness_from_options, save_plot

    check_plot(plot_file)
    check_outputs({"--record": record_file, "--roughness": roughness},
                   {"--csv": csv_file, "--plot": plot_file, "--netcdf": netcdf_file})
    if record_file is not None:
        dof_given = (click.get_current_context().get_parameter_source("dof")
                     != click.core.ParameterSource.DEFAULT)
        given = [o for o, v in (("--roughness", roughness), ("--map", do_map or None),
                                ("--speeds", speeds), ("--ells", ells), ("--params", params_file),
                                ("--preset", preset_name), ("--speed", speed), ("--ell", ell),
                                ("--dof", dof if dof_given else None),
                                ("--roughness-constant", rconst), ("--roughness-speed", rspeed),
                                ("--walls", walls), ("--coherence", coherence))
                 if v is not None]
        if given:
            raise BadInput(f"{given[0]} applies to a prediction, not to --record (a record "
                           "is evaluated as measured: its speed, seat and guideway are in it)")
        result = from_record(record_file)
        d = result.to_dict()
        if csv_file:  # CC(t) per axis, from the labelled form
            ds = result.to_xarray()
            ks = [str(k) for k in ds["axis"].values]
            cc = ds["cc"].values if "cc" in ds else np.zeros((len(ks), 0))
            t = ds["time"].values if "time" in ds.coords else np.zeros(0)
            write_csv(csv_file, ["t_s"] + [f"cc_{k}_m_s2" for k in ks],
                      np.column_stack([t, cc.T]).tolist())
        head = (f"# record {result.name}: {','.join(result.axes)}, "
                f"{result.meta['fs_hz']:.6g} Hz, {result.meta['duration_s']:.6g} s; "
                "weighting exact in frequency (FFT)")
    else:
        if roughness is None:
            raise BadInput("give --record FILE.csv, or --roughness for a prediction from the "
                           "vehicle options")
        w = None if walls is None else parse_walls(walls, RANDOM + BEAM, name="--walls")
        if w == "two" and coherence is None:
            coherence = 0.0   # independent walls, as guideride spectrum
        if w != "two" and coherence is not None:
            raise BadInput("--coherence applies to --walls two only")
        if not do_map and (speeds is not None or ells is not None):
            raise BadInput("--speeds and --ells apply to --map only")
        p = resolve_vehicle(params_file, preset_name, speed, ell)
        config = spec_of(p)  # a model file's vehicle has its own
        if w is None:
            w = "beam" if config.beam else DEFAULT_RANDOM
        shown_dof = dof
        if config.name != "airtrans":
            shown_dof = len(config.coordinates(p.roll))
            if do_map:
                raise BadInput(f"--map applies only to configuration 'airtrans' so far, not "
                               f"to {config.name!r}")
        r = roughness_from_options(roughness, rconst, rspeed)
        kw = dict(walls=w, coherence=coherence)
        if do_map:
            V = _grid_option(speeds, "--speeds", "speed", 7)
            L = _grid_option(ells, "--ells", "length", 9)
            if V is not None and np.any(V <= 0):
                raise BadInput(f"--speeds: must be > 0 m/s, got {float(V[V <= 0][0]):g}")
            _check_grid(p, V, "V", "--speeds")
            _check_grid(p, L, "ell", "--ells")
            check_ranges(p, ells=L, speeds=V)  # a warning each: outside the car, > 100 m/s
            nv, nl = (7 if V is None else len(V)), (9 if L is None else len(L))
            if nv * nl > MAX_MAP_POINTS:  # 10000 x 10000 ran for minutes without a word
                raise BadInput(f"--speeds, --ells: a map of at most {MAX_MAP_POINTS} points, "
                               f"got {nv} x {nl}")
            click.echo(f"comfort map: {len(V) if V is not None else 7} speeds x "
                       f"{len(L) if L is not None else 9} positions ...", err=True)
            m = comfort_map(p, r, speeds=V, ells=L, dof=int(dof), **kw)
            if plot_file:
                save_plot(plot_file, lambda ax: m.plot(ax=ax))
            if netcdf_file:
                write_netcdf(m.to_xarray(), netcdf_file)
            if csv_file:  # long form (one row per speed and position), from the labelled form
                ds = m.to_xarray()
                names = list(ds.data_vars)
                vv, ee = np.meshgrid(ds["speed"].values, ds["ell"].values, indexing="ij")
                cols = [vv.ravel(), ee.ravel()] + [ds[k].values.ravel() for k in names]
                write_csv(csv_file, ["speed_m_s", "ell_m"]
                          + [k + {"m/s^2": "_m_s2", "Hz": "_hz"}.get(ds[k].attrs["units"], "")
                             for k in names],
                          np.column_stack(cols).tolist())
            if as_json:
                echo_json(m.to_dict())
            elif not csv_file:
                wst = m.worst()
                click.echo(f"# {m.name}; {p.name}, {shown_dof}-DOF; a_w [m/s^2] (ISO 2631-1 Wd), "
                           "rows: speed V [m/s], columns: ell [m]")
                click.echo(f"{'V / ell':>10} " + " ".join(f"{e:9.4g}" for e in m.ell))
                for v, row in zip(m.speed, m.values["a_w"], strict=True):
                    click.echo(f"{v:10.4g} " + " ".join(f"{x:9.4g}" for x in row))
                if wst["speed_m_s"] is not None:
                    click.echo(f"worst: ell = {wst['ell_m']:.4g} m at V = {wst['speed_m_s']:.4g}"
                               f" m/s (a_w = {wst['a_w_m_s2']:.4g} m/s^2, N_MV = "
                               f"{wst['n_mv']:.3g})")
                for k, v in m.notes.items():
                    click.echo(f"note ({k}): {v}")
            return
        result = predict(p, r, ell=None, dof=int(dof), **kw)
        d = result.to_dict()
        if csv_file:  # one row, from the labelled form
            ds = result.to_xarray().sel(axis="y")
            write_csv(csv_file, ["speed_m_s", "ell_m", "a_w_m_s2", "a_v_m_s2", "a_yp95_m_s2",
                                 "n_mv", "sperling_wz_y"],
                      [[ds.attrs["speed_m_s"], ds.attrs["ell_m"], float(ds["a_w"]),
                        ds.attrs["a_v_m_s2"], float(ds["p95"][0]), float(ds["n_mv"][0]),
                        float(ds["sperling_wz"])]])
        nw = _walls_label(w, coherence)
        head = (f"# prediction: {p.name}, {shown_dof}-DOF, V = {quantity_text(p.V, 'm/s', speed)}, "
                f"ell = {quantity_text(p.ell, 'm', ell)}, "
                f"{nw}; {r.describe()}")
    if plot_file:
        save_plot(plot_file, lambda ax: result.plot(ax=ax))
    if netcdf_file:
        write_netcdf(result.to_xarray(), netcdf_file)
    if as_json:
        echo_json(d)
    elif not csv_file:
        for line in _summary_lines(d, head):
            click.echo(line)
