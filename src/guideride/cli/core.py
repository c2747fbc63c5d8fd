"""Core commands: params, modes, nondim."""

from __future__ import annotations

import click

from ..analysis.modal import modes as compute_modes
from ..model.equations import linearize
from ..model.nondim import nondimensional
from ..vehicle.parameters import dumps_toml
from . import cli
from ._common import (
    atomic_write,
    check_outputs,
    echo_json,
    output_path,
    quantity_text,
    resolve_vehicle,
    shared,
    vehicle_options,
    write_csv,
)


@cli.command("params")
@vehicle_options(dof=False)
@click.option("--out", "out_file", type=click.Path(dir_okay=False), default=None,
              callback=output_path,
              help="Write the TOML to a file instead of stdout (an existing file is replaced "
                   "atomically; never the --params file).")
def params_cmd(params_file, preset_name, speed, ell, out_file):
    """Print the resolved parameter set as a TOML parameter file.

    The output is in SI with units and preset = "none"; read back
    (--params FILE) it gives the identical set.
    """
    check_outputs({"--params": params_file}, {"--out": out_file})
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    text = dumps_toml(p)
    if out_file:
        atomic_write(out_file, text)
    else:
        click.echo(text, nl=False)


@cli.command("modes")
@shared
@click.option("--plot", "plot_file", default=None, type=click.Path(dir_okay=False),
              callback=output_path,
              help="Draw each undamped mode in plan view (bodies and guidewheels on the "
                   "guideway, any layout; a roll coordinate in each panel's title) to "
                   "FILE.png/.pdf/.svg.")
@click.option("--animate", "animate_file", default=None, type=click.Path(dir_okay=False),
              callback=output_path,
              help="Animate the modes in plan view to FILE.gif (Pillow) or FILE.mp4 "
                   "(ffmpeg).")
def modes_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file, plot_file,
              animate_file):
    """Undamped and damped modes (report Tables 5, 6 and 7).

    Undamped: frequencies and normalised shapes from M^-1 K (eq. 36), Table 5
    (6-DOF) or Table 6 (--dof 4). Damped: frequency |Im lambda| and damping
    ratio |Re lambda|/|lambda| of each complex pair of eigenvalues of A, real
    eigenvalues as rates (Table 7). --json prints {"dof", "undamped", "damped",
    "speed_m_s", "vehicle"}. --plot FILE draws each undamped mode in plan view (the
    bodies, guidewheels and tyres displaced by its shape, on the sidewalls or the
    centre beam, for any layout; displacements exaggerated, lateral sizes schematic;
    a roll coordinate, which cannot be seen from above, is given in each panel's
    title, positive left side down); --animate FILE.gif or FILE.mp4 animates them.
    """
    _check_mode_figures(plot_file, animate_file)
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    lin = linearize(p, int(dof))
    m = compute_modes(lin)
    _mode_figures(lin, plot_file, animate_file)
    if csv_file:
        names = list(m.coordinate_names)
        rows = []
        for u in m.undamped:
            osc = u.kind == "oscillatory"
            rows.append(["undamped", u.mode, u.kind, u.frequency_hz if osc else "",
                         u.omega_bar if osc else "", "", "" if osc else u.rate_1_s,
                         *[u.shape[n] for n in names]])
        for d in m.damped:
            osc = d.kind == "oscillatory"
            rows.append(["damped", d.mode, d.kind, d.frequency_hz if osc else "",
                         d.omega_bar if osc else "", d.damping_ratio if osc else "",
                         "" if osc else d.rate_1_s, *["" for _ in names]])
        write_csv(csv_file, ["table", "mode", "kind", "frequency_hz", "omega_bar",
                             "damping_ratio", "rate_1_s", *[f"shape_{n}" for n in names]],
                  rows)
    if as_json or csv_file:
        for a, b in m.near_pairs():
            click.echo(f"note: undamped modes {a} and {b} lie within 1 % in frequency; "
                       "compare their shapes as a subspace", err=True)
    if as_json:
        echo_json({**m.to_dict(), "speed_m_s": p.V, "vehicle": p.name})
    elif not csv_file:
        click.echo(f"# {p.name}, V = {quantity_text(p.V, 'm/s', speed)} (the modes do not "
                   "depend on ell)")
        click.echo(m.table())


def _check_mode_figures(plot_file, animate_file) -> None:
    """Refuse a figure or animation that cannot be written, before any work."""
    from ..plotting import animation_writer, figure_format

    if plot_file:
        figure_format(plot_file, name="--plot")
    if animate_file:
        animation_writer(animate_file, name="--animate")


def _mode_figures(lin, plot_file, animate_file) -> None:
    """``modes --plot`` / ``--animate``: :mod:`guideride.analysis.mode_plan`."""
    if not (plot_file or animate_file):
        return
    from ..analysis.mode_plan import animate_mode_plan, plot_mode_plan

    if plot_file:
        plot_mode_plan(lin, plot_file)
    if animate_file:
        animate_mode_plan(lin, animate_file)


@cli.command("nondim")
@shared
def nondim_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file):
    """The twelve non-dimensional groups (Table 3) with x* and w* (Table 4).

    Defined for a front-rear symmetric vehicle (m_r = m_f, r1 = r2, n_f = n_r)
    only. --json prints {"K3", "K4", "d1", "r", "n", "I_w", "I", "B_w", "M",
    "C", "C_t", "V", "x_star_m", "w_star_rad_s", "speed_m_s"}.
    """
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    g = {**nondimensional(p).to_dict(), "speed_m_s": p.V}
    if csv_file:
        write_csv(csv_file, ["group", "value"], list(g.items()))
    if as_json:
        echo_json(g)
    elif not csv_file:
        for k, v in g.items():
            click.echo(f"{k:>14} = {v:.6g}")
