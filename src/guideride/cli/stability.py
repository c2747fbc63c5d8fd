"""``guideride stability``: critical speeds, unstable bands and stability maps.

``guideride stability [--speeds LO:HI[:N]] [--vary NAME=LO:HI[:N]|NAME=V1,V2] ... --json``

* ``--speeds``: the speed sweep, linearly spaced; units allowed on each end
  (``"0.5 ft/s:100 ft/s:200"``; a bare number is m/s); N defaults to 200.
  Default 0.5-100 ft/s.
* ``--vary NAME=LO:HI[:N]``: a vehicle parameter or Table 3 group with the
  sensitivity command's naming (:func:`guideride.model.nondim.classify`),
  values with units (bare: SI), linearly spaced, N defaults to 50. The
  critical values are found at the speed of ``--speed`` (default the
  vehicle's) and refined to 1e-6 relative. A second ``--vary`` gives a
  two-parameter map (x: the first, y: the second).

Each mode is named by an identity that does not depend on the sweep: its
damped mode number in ``guideride modes`` at the vehicle's speed V (the
reference, tracked to even when the sweep does not reach it), its frequency
there and its two largest coordinates with their words, those of ``guideride
modes`` (no two modes alike: where two would share them, the next coordinate too),
e.g. ``mode 6 (17.88 Hz at V = 7.62 m/s = 25 ft/s; theta_f/theta_r: wheel-assembly
steer, opposed; front wheel-assembly lateral opposed to front steer)``. The text
output's first line echoes the vehicle's speed and the sweeps as given.

``--json`` keys: ``vehicle``, ``dof``, ``speeds_m_s``, ``max_real_1_s``,
``critical_speeds_m_s``, ``unstable_bands_m_s``, ``crossings``, ``reference``,
``modes`` (each ``mode``, ``dominant``, ``identity``, ``frequency_hz`` and
``damping_ratio`` along the sweep, ``min_damping_ratio``); with ``--vary`` also
``critical_values`` (``name``, ``values_si``, ``speed_m_s``, ``crossings``) and
``vary`` (the sweep's ``values_si``, ``max_real_1_s``, ``unstable_bands_si``); with
two, ``map``
(``x``, ``y``: ``name``, ``values_si``; ``max_real_1_s`` rows along y).
``--csv`` writes the speed sweep; ``--plot FILE`` the damping against speed
(or the map); ``--root-locus FILE`` the root locus against speed.
"""

from __future__ import annotations

import click
import numpy as np

from ..analysis import stability as st
from ..errors import ParameterError
from ..units import FOOT
from . import cli
from ._common import (
    BadInput,
    check_writable,
    echo_json,
    parse_values,
    quantity,
    quantity_text,
    resolve_vehicle,
    shared,
    write_csv,
)

#: Largest number of points of one axis.
MAX_POINTS = 5000
#: Largest number of points of a map.
MAX_MAP_POINTS = 250_000


def _range(text: str, option: str, dimension: str | None, default_n: int):
    """``LO:HI[:N]`` or ``V1,V2,...`` (the one syntax of ``_common.parse_values``),
    sorted: a track needs increasing values."""
    return parse_values(text, option, dimension, default_n=default_n, min_n=2,
                        max_n=MAX_POINTS, sort=True)


def _vary_axis(text: str):
    from ..model.nondim import classify
    from ..vehicle.parameters import VEHICLE_KEYS

    if "=" not in text:
        raise BadInput(f"--vary: expected NAME=LO:HI[:N] or NAME=V1,V2,..., got {text!r}")
    name, rng = (t.strip() for t in text.split("=", 1))
    kind, key = classify(name)  # ParameterError (exit 2) naming the allowed names
    dim = VEHICLE_KEYS[key].dimension if kind == "dimensional" else None
    return name, _range(rng, f"--vary {name}", dim, 50)


def _modes(tr: st.EigenTrack) -> list[dict]:
    d = tr.to_dict()
    mins = tr.min_damping()
    return [{**m, "min_damping_ratio": md["damping_ratio"], "min_damping_at_si": md["at"]}
            for m, md in zip(d["modes"], mins, strict=True)]


@cli.command("stability")
@shared
@click.option("--contact-states", is_flag=True, expose_value=False,
              callback=lambda ctx, param, value: ctx.meta.__setitem__(CONTACT_STATES, value),
              help="The eigenvalues of each contact state (guidewheels in contact, "
                   "guidebar or bump stops touched, tyres lagged; any layout, mirror "
                   "images folded) over --speeds: not equilibria, an explanation and not "
                   "a proof of the switching system's stability.")
@click.option("--speeds", default=None,
              help="Speed sweep LO:HI[:N], linear, or V1,V2,... (bare numbers m/s; default "
                   "'0.5 ft/s:100 ft/s:200').")
@click.option("--vary", "vary", multiple=True,
              help="NAME=LO:HI[:N] or NAME=V1,V2,...: a parameter or Table 3 group "
                   "(sensitivity naming; bare numbers SI; N default 50), at --speed. "
                   "Twice: a map.")
@click.option("--plot", "plot_file", default=None, type=click.Path(dir_okay=False),
              help="Write the damping against speed (or the map) to FILE.png/.pdf/.svg.")
@click.option("--root-locus", "locus_file", default=None, type=click.Path(dir_okay=False),
              help="Write the root locus against speed to FILE.png/.pdf/.svg.")
@click.option("--ramp", "ramp", default=None,
              help="START:END speeds of a speed ramp on a straight guideway (units allowed, "
                   "bare m/s), e.g. '3 m/s:0.3 m/s': where the envelope grows.")
@click.option("--rate", "rate", default=None,
              help="The ramp's rate (units allowed, bare m/s^2; default '5 km/h/s').")
@click.option("--model", "law_model", default=None,
              help="The ramp's or limit cycles' laws: nonlinear (default) or linear.")
@click.option("--amplitude", "amplitude", default=None,
              help="The initial disturbance: each mode's largest displacement, a length "
                   "or an angle as that coordinate is ('5 mm', '20 mrad'; bare: m or rad), "
                   "< 1 m; ramp default 1e-4, limit cycles the largest of the set, "
                   "default 5e-3 (5 mrad of the preset's guidebar yaw).")
@click.option("--limit-cycles", "limit_cycles", is_flag=True, default=False,
              help="The limit cycles at each speed of --speeds LO:HI:N (both sweep "
                   "directions) and their Floquet multipliers.")
def stability_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file, speeds, vary,
                  plot_file, locus_file, ramp, rate, law_model, amplitude, limit_cycles):
    """Critical speeds, unstable bands and damping of each mode; --vary for critical
    parameter values and maps; --ramp for a speed ramp; --limit-cycles for the
    bifurcation diagram."""
    if ramp is not None or limit_cycles:
        return _nonlinear_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file,
                              speeds, vary, plot_file, locus_file, ramp, rate, law_model,
                              amplitude, limit_cycles)
    for opt, val, applies in (("--rate", rate, "--ramp"),
                              ("--model", law_model, "--ramp or --limit-cycles"),
                              ("--amplitude", amplitude, "--ramp or --limit-cycles")):
        if val is not None:
            raise BadInput(f"{opt}: applies to {applies} only, got {val!r} without it")
    if len(vary) > 2:
        raise BadInput(f"--vary: give at most two (a map), got {len(vary)}")
    for path, opt in ((plot_file, "--plot"), (locus_file, "--root-locus")):
        _check_figure(path, opt)
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    dof = int(dof)
    V = (_range(speeds, "--speeds", "speed", 200) if speeds is not None
         else np.linspace(0.5, 100.0, 200) * FOOT)
    if V[0] <= 0:
        raise ParameterError("--speeds", f"the speeds must be > 0 m/s, got {V[0]:g}")
    _computable(V)
    if click.get_current_context().meta.get(CONTACT_STATES):
        return _contact_states(p, V, dof, as_json, vary, csv_file, plot_file, locus_file)
    axes = [_vary_axis(t) for t in vary]
    if len(axes) == 2 and axes[0][0] == axes[1][0]:
        raise BadInput(f"--vary: a map needs two different quantities, got {axes[0][0]} twice")
    for name, values in axes:
        if name == "V" and np.any(values <= 0):
            raise ParameterError("V", f"the speeds must be > 0 m/s, got {values[0]:g}")
    if len(axes) == 2 and axes[0][1].size * axes[1][1].size > MAX_MAP_POINTS:
        raise BadInput(f"--vary: a map of at most {MAX_MAP_POINTS} points, got "
                       f"{axes[0][1].size} x {axes[1][1].size}")
    tr = st.track(p, name="V", values=V, dof=dof)
    out = {"vehicle": p.name, "dof": dof, "speeds_m_s": tr.values.tolist(),
           "max_real_1_s": tr.max_real.tolist(),
           "critical_speeds_m_s": [c.value for c in tr.crossings],
           "unstable_bands_m_s": [list(b) for b in tr.unstable_bands],
           "crossings": [c.to_dict() for c in tr.crossings],
           "reference": tr.to_dict()["reference"], "modes": _modes(tr)}
    vt = smap = None
    if axes:
        name, values = axes[0]
        vt = st.track(p, name=name, values=values, dof=dof)
        out["critical_values"] = {"name": name, "values_si": [c.value for c in vt.crossings],
                                  "speed_m_s": p.V if name != "V" else None,
                                  "crossings": [c.to_dict() for c in vt.crossings]}
        out["vary"] = {"name": name, "values_si": vt.values.tolist(),
                       "max_real_1_s": vt.max_real.tolist(),
                       "unstable_bands_si": [list(b) for b in vt.unstable_bands],
                       "modes": _modes(vt)}
    if len(axes) == 2:
        (xn, xv), (yn, yv) = axes
        click.echo(f"stability map: {xv.size} x {yv.size} = {xv.size * yv.size} vehicles ...",
                   err=True)
        smap = st.stability_map(p, x=(xn, xv), y=(yn, yv), dof=dof)
        out["map"] = smap.to_dict()
    if csv_file:
        header = ["speed_m_s", "max_real_1_s"]
        cols = [tr.values, tr.max_real]
        for j in tr.mode_branches:
            lab = tr.labels[j].split(" (")[0].replace(" ", "_")
            header += [f"{lab}_frequency_hz", f"{lab}_damping_ratio"]
            cols += [tr.frequency_hz[:, j], tr.damping_ratio[:, j]]
        write_csv(csv_file, header, np.column_stack(cols).tolist())
    if plot_file:
        from ..plotting import new_axes, save_figure

        fig, ax = new_axes()
        (smap.plot if smap is not None else tr.plot)(ax)
        save_figure(fig, plot_file)
    if locus_file:
        from ..plotting import new_axes, save_figure

        fig, ax = new_axes()
        tr.plot_root_locus(ax)
        save_figure(fig, locus_file)
    if as_json:
        echo_json(out)
        return
    parts = [_given_range("--speeds", speeds, tr.values, "m/s")]
    parts += [_given_range("--vary", text, values, _unit_of(name))
              for text, (name, values) in zip(vary, axes, strict=True)]
    click.echo(_header(p, dof, speed, *parts))
    _print_text(tr, vt, smap)


def _unit_of(name: str) -> str:
    unit = st.sweep_unit(name)
    return "(-)" if unit == "1" else unit


#: Where ``--contact-states`` leaves its flag (``ctx.meta``), so that the command's
#: signature stays that of the other options.
CONTACT_STATES = "guideride.stability.contact_states"


def _contact_states(p, V, dof, as_json, vary, csv_file, plot_file, locus_file) -> None:
    """``--contact-states``: the table of :mod:`guideride.analysis.stability.contact_states`
    (any layout: :mod:`guideride.analysis.stability.contact_tables`)."""
    from ..analysis.stability.contact_states import contact_state_table

    for given, opt in ((vary, "--vary"), (locus_file, "--root-locus")):
        if given:
            raise BadInput(f"--contact-states: cannot be combined with {opt} (it takes "
                           "--speeds, --dof, --json, --csv, --plot and the vehicle options)")
    t = contact_state_table(p, V, dof=dof)
    if plot_file:
        from ..plotting import new_axes, save_figure

        fig, ax = new_axes()
        t.plot(ax)
        save_figure(fig, plot_file)
    if csv_file:
        d = t.to_dict()["states"]
        write_csv(csv_file, ["contact", "stops", "lagged", "max_real_1_s", "at_speed_m_s",
                             "mode", "unstable_speeds_m_s"],
                  [[" ".join(r["contact"]), " ".join(r["stops"]), " ".join(r["lagged"]),
                    r["max_real_1_s"], r["at_speed_m_s"], r["mode"],
                    " ".join(f"{a:.6g}-{b:.6g}" for a, b in r["unstable_speeds_m_s"])]
                   for r in d])
    if as_json:
        echo_json(t.to_dict())
        return
    click.echo(t.table())
    if t.elements is None and not t.relaxation_length > 0:
        click.echo("  (no lagged states: the tyres have no relaxation length; give one "
                   "with [tyre] relaxation_length in --params FILE)")


def _print_text(tr, vt, smap) -> None:
    click.echo(repr(tr))
    if tr.crossings:
        for c in tr.crossings:
            click.echo(f"  critical speed {c.value:.7g} m/s ({c.value / FOOT:.7g} ft/s), "
                       f"{c.direction}, {c.mode}, {c.frequency_hz:.4g} Hz")
    else:
        click.echo("  no critical speed in the sweep")
    click.echo("  smallest damping ratio of each mode (each named by its number in `guideride "
               "modes`, its frequency and its two largest coordinates at the vehicle's speed):")
    rows = sorted(zip(tr.mode_branches, tr.min_damping(), strict=True),
                  key=lambda r: tr.identities[r[0]]["number"] if tr.identities else r[0])
    for _, d in rows:
        click.echo(f"    zeta {d['damping_ratio']:+.4f} at {d['at']:<7.4g} m/s  {d['mode']}")
    if vt is not None:
        click.echo(repr(vt))
        for c in vt.crossings:
            click.echo(f"  critical {vt.name} = {c.value:.7g} (SI), {c.direction}, {c.mode}")
        if not vt.crossings:
            click.echo(f"  no critical value of {vt.name} in the sweep")
    if smap is not None:
        click.echo(repr(smap))


def _airtrans_only(p, option: str) -> None:
    """Refuse *option* for a vehicle other than the AIRTRANS layout, in one line that
    names the option and the configuration (its analyses need that layout's elements)."""
    from ..vehicle.configurations import configuration_of

    name = configuration_of(p)
    if name != "airtrans":
        raise BadInput(f"{option} applies only to configuration 'airtrans' so far, not to "
                       f"{name!r}")


def _nonlinear_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file, speeds, vary,
                   plot_file, locus_file, ramp, rate, law_model, amplitude, limit_cycles):
    """``--ramp`` and ``--limit-cycles``: the nonlinear analyses of one vehicle."""

    if ramp is not None and limit_cycles:
        raise BadInput("--ramp: give --ramp or --limit-cycles, not both")
    if click.get_current_context().meta.get(CONTACT_STATES):
        raise BadInput("--contact-states: give --contact-states, --ramp or --limit-cycles, "
                       "one at a time")
    if int(dof) != 6:
        raise BadInput(f"--dof: --ramp and --limit-cycles run the 6-DOF model (a layout "
                       f"its own), not the 4-DOF one, got {dof}")
    for opt, val in (("--vary", vary), ("--root-locus", locus_file)):
        if val:
            raise BadInput(f"{opt}: does not apply to --ramp or --limit-cycles, got {val!r}")
    law_model = "nonlinear" if law_model is None else str(law_model).strip()
    if law_model not in ("nonlinear", "linear"):
        raise BadInput(f"--model: must be nonlinear or linear, got {law_model!r}")
    _check_figure(plot_file, "--plot")
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    dof = int(dof)
    if ramp is not None:
        if speeds is not None:
            raise BadInput(f"--speeds: does not apply to --ramp (its speeds are START:END), "
                           f"got {speeds!r}")
        parts = [t.strip() for t in str(ramp).split(":")]
        if len(parts) != 2 or not all(parts):
            raise BadInput(f"--ramp: expected START:END (two speeds), got {ramp!r}")
        v0, v1 = (quantity("--ramp", t, "speed") for t in parts)
        r = quantity("--rate", "5 km/h/s" if rate is None else rate, "acceleration")
        amp = 1e-4 if amplitude is None else _amplitude_of(amplitude)
        _positive("--rate", r, "m/s^2")
        _amplitude(amp)
        try:
            res = st.speed_ramp(p, v0, v1, r, model=law_model, dof=dof, amplitude=amp,
                                progress=_Progress())
        except ParameterError as e:
            raise BadInput(_as_option(e, "--ramp")) from None
        if csv_file:
            header = ["t_s", "speed_m_s", "amplitude"] + [
                f"mode_{f:.4g}_hz_amplitude" for f in res.frequency_hz]
            write_csv(csv_file, header,
                      np.column_stack([res.t, res.speed, res.amplitude, res.modal]).tolist())
        if plot_file:
            res.plot(plot_file)
        if as_json:
            echo_json(res.to_dict())
            return None
        click.echo(_header(p, res.meta["dof"], speed, f"--ramp {' '.join(str(ramp).split())} "
                           f"({v0:.4g} to {v1:.4g} m/s)", "--rate " + quantity_text(
                               r, "m/s^2", "5 km/h/s" if rate is None else rate)))
        click.echo(repr(res))
        for c in res.critical_speeds:
            click.echo(f"  growth rate changes sign at {c:.5g} m/s (+/- "
                       f"{res.tolerance_m_s:.2g} m/s)")
        return None
    if rate is not None:
        raise BadInput(f"--rate: applies to --ramp only, got {rate!r}")
    if speeds is None:
        raise BadInput("--limit-cycles: needs --speeds LO:HI:N")
    V = _range(speeds, "--speeds", "speed", 11)
    if V[0] <= 0:
        raise BadInput(f"--speeds: the speeds must be > 0 m/s, got {V[0]:g}")
    _computable(V)
    if V.size > MAX_CYCLE_SPEEDS:
        raise BadInput(f"--speeds: at most {MAX_CYCLE_SPEEDS} speeds for --limit-cycles, got "
                       f"{V.size}")
    amp = 5e-3 if amplitude is None else _amplitude_of(amplitude)
    _amplitude(amp)
    try:
        res = st.bifurcation_diagram(p, V, model=law_model, dof=dof, amplitude=amp,
                                     progress=_Progress())
    except ParameterError as e:
        raise BadInput(_as_option(e, "--limit-cycles")) from None
    if csv_file:
        rows = res.rows()
        write_csv(csv_file, list(rows[0]), [list(r.values()) for r in rows])
    if plot_file:
        res.plot(plot_file)
    if as_json:
        echo_json(res.to_dict())
        return None
    click.echo(_header(p, res.meta["dof"], speed, _given_range("--speeds", speeds, V, "m/s")))
    click.echo(repr(res))
    for line in res.summary_lines():
        click.echo("  " + line)
    return None


#: Most speeds of one --limit-cycles sweep.
MAX_CYCLE_SPEEDS = 200


def _header(p, dof: int, speed, *parts: str) -> str:
    """The text output's first line: the vehicle, and every value in the unit it was
    given (``V = 25 ft/s (7.62 m/s)``; a sweep's text as given, with its range in SI)."""
    return "# " + ", ".join([p.name, f"{dof}-DOF", f"V = {quantity_text(p.V, 'm/s', speed)}",
                             *parts])


def _given_range(option: str, given, values, unit: str) -> str:
    """``--speeds 1 ft/s:60 ft/s:40 (0.3048 to 18.29 m/s, 40 values)``; the default
    range when the option was not given."""
    span = f"{values[0]:.4g} to {values[-1]:.4g} {unit}, {len(values)} values"
    if given is None:
        return f"{option} (default) {span}"
    return f"{option} {' '.join(str(given).split())} ({span})"


#: The option that each library parameter of the ramp and the limit cycles comes from.
_OPTION_OF = {"ramp": "--ramp", "V": "--ramp", "rate": "--rate", "amplitude": "--amplitude",
              "model": "--model", "dof": "--dof", "speeds": "--speeds"}


def _as_option(e: ParameterError, default: str) -> str:
    """The library's error as the option's: ``--rate: ...`` for the parameter
    ``rate``; another parameter's (a vehicle law's) under ``default``."""
    opt = _OPTION_OF.get(e.name)
    if opt is None:
        return f"{default}: {e}"
    text = str(e)
    return f"{opt}: {text[len(e.name) + 2:] if text.startswith(e.name + ': ') else text}"


def _computable(V) -> None:
    """``--speeds`` inside the range the model computes with (the vehicle keys' range,
    :data:`guideride.vehicle.keys.SI_RANGE`), named as the option (it was ``V: ...``)."""
    from ..vehicle.keys import SI_RANGE

    out = V[(V < SI_RANGE[0]) | (V > SI_RANGE[1])]
    if out.size:
        raise BadInput(f"--speeds: {out[0]:.6g} m/s is outside what the model can compute "
                       f"with ({SI_RANGE[0]:g} to {SI_RANGE[1]:g} m/s)")


def _check_figure(path, option: str) -> None:
    """Refuse a figure file before any work: an unknown image suffix, or a directory
    that does not exist (exit 2, naming the option)."""
    if path:
        from ..errors import GuiderideError
        from ..plotting import figure_format

        figure_format(path, name=option)
        try:
            check_writable(path)
        except GuiderideError as exc:
            raise BadInput(f"{option}: {exc}") from None


class _Progress:
    """Progress lines on stderr (stdout stays the result), once the input is accepted
    (a refusal stays one line); the first says that a first run compiles."""

    def __init__(self):
        self.first = True

    def __call__(self, line: str) -> None:
        if self.first:
            line += " (a first run compiles the kernels: 1-3 min)"
            self.first = False
        click.echo(line, err=True)


def _amplitude_of(text) -> float:
    """``--amplitude`` in SI: a length [m] or an angle [rad], the unit of the coordinate
    it is the largest displacement of (the preset's section ``theta_f`` or ``theta_r`` is
    an angle); a bare number is SI, either."""
    from ..errors import UnitError

    try:
        return quantity("--amplitude", text, "length")
    except UnitError:
        try:
            return quantity("--amplitude", text, "angle")
        except UnitError:
            raise BadInput(f"--amplitude: must be a length or an angle (the displaced "
                           f"coordinate's unit, m or rad: e.g. '5 mm', '20 mrad', "
                           f"'1 deg'), got {text!r}") from None


def _amplitude(value: float) -> None:
    """``--amplitude``: finite, > 0 and below the bound of an unbounded motion."""
    top = st.bifurcation.CEILING
    if not (np.isfinite(value) and 0 < value < top):
        raise BadInput(f"--amplitude: must be finite, > 0 and < {top:g} m or rad (the bound "
                       f"of an unbounded motion), got {value:g} (SI: m or rad)")


def _positive(option: str, value: float, unit: str) -> None:
    if not (np.isfinite(value) and value > 0):
        raise BadInput(f"{option}: must be finite and > 0 {unit}, got {value:g} {unit}")
