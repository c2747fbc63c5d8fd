"""Core commands: params, modes, nondim."""

from __future__ import annotations

import click

from ..model import linearize
from ..modes import modes as compute_modes
from ..nondim import nondimensional
from ..parameters import dumps_toml
from . import cli
from ._common import atomic_write, echo_json, resolve_vehicle, shared, vehicle_options, write_csv


@cli.command("params")
@vehicle_options
@click.option("--out", "out_file", type=click.Path(dir_okay=False), default=None,
              help="Write the TOML to a file instead of stdout.")
def params_cmd(params_file, preset_name, speed, ell, dof, out_file):
    """Print the resolved parameter set as a TOML parameter file (SI with units)."""
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    text = dumps_toml(p)
    if out_file:
        atomic_write(out_file, text)
    else:
        click.echo(text, nl=False)


@cli.command("modes")
@shared
def modes_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file):
    """Undamped (eq. 36) and damped modes, as Tables 5-7."""
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    m = compute_modes(linearize(p, int(dof)))
    if csv_file:
        names = list(m.coordinate_names)
        rows = []
        for u, d in zip(m.undamped, m.damped, strict=False):
            rows.append([u.mode, u.kind, u.frequency_hz, u.omega_bar,
                         *[u.shape[n] for n in names], d.kind, d.frequency_hz,
                         d.damping_ratio])
        write_csv(csv_file, ["mode", "kind", "frequency_hz", "omega_bar",
                             *[f"shape_{n}" for n in names], "damped_kind",
                             "damped_frequency_hz", "damping_ratio"], rows)
    if as_json:
        echo_json(m.to_dict())
    elif not csv_file:
        click.echo(m.table())


@cli.command("nondim")
@shared
def nondim_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file):
    """The twelve non-dimensional groups (Table 3) with x* and w* (Table 4)."""
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    g = nondimensional(p).to_dict()
    if csv_file:
        write_csv(csv_file, ["group", "value"], list(g.items()))
    if as_json:
        echo_json(g)
    elif not csv_file:
        for k, v in g.items():
            click.echo(f"{k:>14} = {v:.6g}")
