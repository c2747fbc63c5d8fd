"""Time-domain command: ``simulate`` (Part II, eqs. 8-16, Figure 5).

``guideride simulate --model linear|nonlinear --input step|bump|sine|roughness|FILE
[--amplitude Q] [--wavelength Q] [--walls WALLS] [--roughness NAME|FILE]
[--roughness-speed Q] [--spatial-band LO:HI] [--coherence X] [--seed N] [--repeat]
--duration Q [--dt Q] [--save-dt Q] [--method rk4|adaptive]
[--csv FILE | --netcdf FILE] [--plot FILE.png] [--json]``

* ``--walls`` (the one vocabulary of :mod:`guideride.walls`): for a shape
  (step, bump, sine) ``both`` (default: a lateral shift of the guideway),
  ``left``, ``right``, ``narrow``, ``widen``; for ``--input roughness``
  ``left`` (default, as ``spectrum``) or ``right``: one rough wall, the other
  smooth with its guidewheels in contact; ``two``: both rough, independent or
  correlated with ``--coherence``.
* ``--input FILE``: a CSV profile ``s_m,left_m,right_m`` (package convention,
  positive left for both walls); ``--repeat`` repeats it (or a synthesized
  roughness profile) when the run travels further than its length.
* ``--csv`` / ``--netcdf``: streamed to disk in chunks (bounded memory for any
  duration, progress on stderr for long runs), through a temporary file renamed
  at the end; header ``t_s,y_m_s2``, the states in SI, the wall inputs, the
  guidewheel forces ``F_fl_N`` ..., the guidebar deflections, the contact flags.
* ``--json``: a summary ``{"model", "method", "walls", "V_m_s", "ell_m", "dt_s",
  "duration_s", "peak_y_m_s2", "peak_t_s", "rms_y_m_s2", "min_guidewheel_force_N",
  "contact_lost", ...}``.

Defaults: ``--model nonlinear``, ``--input step``, ``--amplitude 0.25 in``
(Figure 5), ``--wavelength 10 ft``; ell and V of the parameter set (48 in and
25 ft/s for the airtrans preset).
"""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np

from ..errors import ModelError, ParameterError
from ..vehicle.configurations import CONFIGURATIONS, spec_of
from ..walls import BEAM, DEFAULT_RANDOM, RANDOM, SHAPES, parse_walls
from . import cli
from ._common import (
    BadInput,
    check_outputs,
    check_plot,
    coherence_value,
    echo_json,
    given_option,
    quantity,
    quantity_text,
    resolve_vehicle,
    shared,
    warn,
)

INPUTS = ("step", "bump", "sine", "roughness")


def _roughness(spec: str, speed=None):
    from ..analysis.roughness import ROUGHNESS_PRESETS, load_roughness_csv, roughness_preset

    if spec in ROUGHNESS_PRESETS:
        if speed is not None:
            raise BadInput("--roughness-speed: applies to a temporal (f_hz) roughness CSV "
                           f"only, not the preset {spec!r}")
        return roughness_preset(spec)
    if Path(spec).is_file():
        V0 = None if speed is None else quantity("roughness_speed", speed, "speed")
        r = load_roughness_csv(spec, speed=V0)
        if r.kind not in ("power", "spatial-table") and r.reference_speed is None:
            raise BadInput(f"--roughness-speed: {spec!r} is a temporal PSD table "
                           "(f_hz,psd_m2_per_hz): give the speed it was measured at, e.g. "
                           "--roughness-speed '25 ft/s'")
        if V0 is not None and r.kind in ("power", "spatial-table"):
            raise BadInput(f"--roughness-speed: applies to a temporal (f_hz) table only; "
                           f"{spec!r} is spatial")
        return r
    raise BadInput(f"--roughness: {spec!r} is neither a preset ({', '.join(ROUGHNESS_PRESETS)}) "
                   "nor a roughness CSV file")


def _band(text: str) -> tuple[float, float]:
    parts = str(text).split(":")
    if len(parts) != 2:
        raise BadInput(f"--spatial-band: expected LO:HI in cycles/m, got {text!r}")
    try:
        return float(parts[0]), float(parts[1])
    except ValueError:
        raise BadInput(f"--spatial-band: LO and HI must be numbers (cycles/m), got "
                       f"{text!r}") from None


def _state_columns(p, state_names) -> list[str]:
    """CSV column names of a table run's states, with units from the coordinates' kinds
    (``y_c_m``, ``psi_c_rad``, ``y_c_dot_m_s``, ``psi_c_dot_rad_s``), as the AIRTRANS
    columns have."""
    from ..analysis.timedomain.table_run import state_units
    from ..model.table import element_table

    t = element_table(p)
    names = list(t.coordinates) + [f"{c}_dot" for c in t.coordinates]
    unit = dict(zip(names, state_units(t), strict=True))
    return [f"{n}_{unit[n].replace('/', '_')}" if unit.get(n) else n for n in state_names]


def _simulate_table(p, config, prof, walls, model_kind, dof, method, T, dt, save_dt, as_json,
                    csv_file, netcdf_file, plot_file):
    """``simulate`` of a bogie layout (:func:`guideride.analysis.timedomain.table_run.
    simulate_table`)."""
    from .._io import write_csv
    from ..analysis.timedomain.table_run import simulate_table

    for what, given in (("--dof 4", dof == 4), ("--method adaptive", method != "rk4")):
        if given:
            raise BadInput(f"{what} applies only to configuration 'airtrans', not to "
                           f"{config.name!r}")
    every = 1
    if save_dt is not None:
        if dt is None:
            raise BadInput("--save-dt: give --dt too for configuration "
                           f"{config.name!r} (a multiple of it)")
        every = round(save_dt / dt)
        if every < 1 or abs(every * dt - save_dt) > 1e-9 * save_dt:
            raise BadInput(f"--save-dt: must be a multiple of --dt, got {save_dt:g} s and "
                           f"{dt:g} s")
    try:
        with np.errstate(all="ignore"):
            run = simulate_table(p, prof, duration=T, dt=dt, laws=model_kind,
                                 save_every=every)
    except (ParameterError, ModelError) as exc:
        raise BadInput(_cli_words(str(exc))) from None
    summary = {"model": model_kind, "configuration": config.name, "vehicle": p.name,
               "method": "rk4", "input": prof.name, "walls": walls, "dt_s": run.dt,
               "duration_s": T, "V_m_s": p.V, "ell_m": p.ell, "peak_y_m_s2": run.peak_y,
               "peak_t_s": run.peak_t, "rms_y_m_s2": run.rms_y,
               "min_guidewheel_force_N": run.min_guidewheel_force,
               "contact_lost": run.contact_lost, "samples": int(run.t.size)}
    if csv_file:
        cols = ["t_s", "y_m_s2", *_state_columns(p, run.state_names),
                *(f"{u}_m" for u in run.input_names),
                *(f"F_{w}_N" for w in run.wheel_names)]
        write_csv(csv_file, cols, np.column_stack([run.t, run.y, run.states, run.inputs,
                                                   run.guidewheel_force]).tolist())
    if netcdf_file:
        run.to_netcdf(netcdf_file)
    if plot_file:
        run.save_plot(plot_file, title=f"{p.name}: {model_kind} laws, {prof.name}")
    if as_json:
        echo_json(summary)
    elif not (csv_file or netcdf_file):
        click.echo(f"simulate: {model_kind}, configuration {config.name}, {p.name}, "
                   f"{prof.name}; walls: {walls}; V = "
                   f"{quantity_text(p.V, 'm/s', given_option('speed'))}, ell = "
                   f"{quantity_text(p.ell, 'm', given_option('ell'))}")
        for k, v in summary.items():
            click.echo(f"{k:>26} = {v:.6g}" if isinstance(v, float) else f"{k:>26} = {v}")


def _walls_label(walls: str, coherence, rough: bool) -> str:
    if rough and walls in ("left", "right"):
        return f"one rough wall ({walls}), the other smooth"
    if walls == "two":
        return "two independent walls" if not coherence else f"two walls, coherence {coherence:g}"
    return walls


#: Which configurations take the walls' words and which the beam's (simulate --walls).
_WALLED = ", ".join(n for n, c in CONFIGURATIONS.items() if not c.beam)
_BEAMED = ", ".join(n for n, c in CONFIGURATIONS.items() if c.beam)


@cli.command("simulate")
@shared
@click.option("--model", "model_kind", type=click.Choice(["linear", "nonlinear"]),
              default="nonlinear", show_default=True, help="Linear (eq. 18) or nonlinear model.")
@click.option("--input", "input_kind", default="step", show_default=True,
              help="step | bump | sine | roughness | a CSV file s_m,left_m,right_m.")
@click.option("--amplitude", default="0.25 in", show_default=True,
              help="Step height / bump height / sine amplitude (bare number: m).")
@click.option("--wavelength", default="10 ft", show_default=True,
              help="Bump length or sine wavelength (bare number: m).")
@click.option("--walls", default=None,
              help=f"Two-wall configurations ({_WALLED}): shapes "
                   f"{'|'.join(SHAPES)} (default both: a lateral shift); --input roughness: "
                   f"{'|'.join(RANDOM)} (default {DEFAULT_RANDOM}, as spectrum: one rough "
                   "wall, the other smooth; two: both rough). Centre-beam configurations "
                   f"({_BEAMED}): {'|'.join(BEAM)} only (the default).")
@click.option("--roughness", "roughness", default="airtrans-800ft", show_default=True,
              help="Roughness preset or CSV for --input roughness.")
@click.option("--roughness-speed", "roughness_speed", default=None,
              help="Speed at which a temporal (f_hz) roughness CSV was measured.")
@click.option("--spatial-band", "band", default="0.05:10", show_default=True,
              help="Synthesis band Omega_min:Omega_max [cycles/m] for --input roughness.")
@click.option("--coherence", default=None, type=float, callback=coherence_value,
              help="Real signed wall-to-wall coherence in [-1, 1] for --input roughness "
                   "--walls two (as spectrum --coherence); default 0.")
@click.option("--seed", default=None, type=click.IntRange(min=0),
              help="Random seed for --input roughness (an integer >= 0).")
@click.option("--repeat", is_flag=True, help="Repeat a finite profile beyond its end.")
@click.option("--duration", required=True, help="Simulated time, e.g. '2 s' (bare: s).")
@click.option("--dt", default=None, help="RK4 step (bare: s); default from the model.")
@click.option("--save-dt", "save_dt", default=None, help="Output spacing (multiple of dt).")
@click.option("--method", type=click.Choice(["rk4", "adaptive"]), default="rk4",
              show_default=True, help="Compiled fixed-step RK4 or solve_ivp with events.")
@click.option("--netcdf", "netcdf_file", type=click.Path(dir_okay=False), default=None,
              help="Write NetCDF (streamed for the AIRTRANS; a table layout's run: one "
                   "variable per state, input and guidewheel, with units).")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False), default=None,
              help="Write a figure of y(t) (a table layout's: y at the seat and the "
                   "guidewheel forces).")
def simulate_cmd(params_file, preset_name, speed, ell, dof, as_json, csv_file, model_kind,
                 input_kind, amplitude, wavelength, walls, roughness, roughness_speed, band,
                 coherence, seed,
                 repeat, duration, dt, save_dt, method, netcdf_file, plot_file):
    """Time history of the lateral acceleration and the states for wall profiles
    (the report's Runge-Kutta solution, Figure 5)."""
    from .._io import check_writable
    from ..analysis.timedomain import profiles as pr
    from ..analysis.timedomain.stream import simulate_to_file
    from ..model.equations import linearize
    from ..model.nonlinear import nonlinear_model
    from ..vehicle.law_tables import DEFAULT_LAWS, law_parameters

    if csv_file and netcdf_file:
        raise BadInput("--csv and --netcdf: give one or the other")
    for f in (csv_file, netcdf_file):
        if f:
            check_writable(f)
    check_plot(plot_file)  # its suffix too: --plot out.txt wrote a PNG named out.txt
    check_outputs({"--input": input_kind if input_kind not in ("step", "bump", "sine",
                                                                "roughness") else None,
                   "--roughness": roughness if input_kind == "roughness" else None,
                   "--params": params_file},
                  {"--csv": csv_file, "--netcdf": netcdf_file, "--plot": plot_file})
    p = resolve_vehicle(params_file, preset_name, speed, ell)
    config = spec_of(p)  # a model file's vehicle has its own
    beam_walls = None
    if config.beam:  # the beam's one word; the profile's left side carries it
        beam_walls = parse_walls("beam" if walls is None else walls, BEAM, name="--walls",
                                 context=f"configuration {config.name!r}")
        walls = "left"
    T = quantity("--duration", duration, "time")
    if not T > 0:
        raise BadInput(f"--duration: must be > 0 s, got {duration!r}")
    dtv = None if dt is None else quantity("--dt", dt, "time")
    sdt = None if save_dt is None else quantity("--save-dt", save_dt, "time")
    _refuse_unused(input_kind)
    A = quantity("--amplitude", amplitude, "length")
    lam = quantity("--wavelength", wavelength, "length")
    if input_kind in ("bump", "sine") and not lam > 0:
        raise BadInput(f"--wavelength: must be > 0 m for --input {input_kind}, got "
                       f"{wavelength!r}")
    rough = input_kind == "roughness"
    if rough:
        walls = parse_walls(DEFAULT_RANDOM if walls is None else walls, RANDOM, name="--walls")
        if walls == "two" and coherence is None:
            coherence = 0.0
        if walls != "two" and coherence is not None:
            raise BadInput("--coherence applies to --walls two only (one rough wall has no "
                           "coherence)")
    else:
        if coherence is not None:
            raise BadInput("--coherence applies to --input roughness --walls two only")
        if input_kind in ("step", "bump", "sine"):
            walls = parse_walls("both" if walls is None else walls, SHAPES, name="--walls")
        elif walls is not None:
            raise BadInput("--walls applies to step, bump, sine and roughness inputs; a "
                           "profile file gives both walls")
    if input_kind == "step":
        prof = pr.step(A, walls=walls)
    elif input_kind == "bump":
        prof = pr.bump(A, lam, walls=walls)
    elif input_kind == "sine":
        prof = pr.sine(A, lam, walls=walls)
    elif rough:
        r = _roughness(roughness, roughness_speed)
        lo_hi = _band(band)
        # long enough for the run and for the band's longest wavelength
        L = max(p.V * T * 1.001 + 1.0, 2.0 / lo_hi[0] if lo_hi[0] > 0 else 0.0)
        prof = pr.synthesize(r, L, band=lo_hi, coherence=coherence or 0.0, seed=seed,
                             repeat=repeat, walls=walls)
    else:
        path = Path(input_kind)
        if not path.is_file():
            raise BadInput(f"--input: {input_kind!r} is not one of {', '.join(INPUTS)} and "
                           "not an existing CSV file")
        prof = pr.load_profile_csv(path, repeat=repeat)
        walls = "file"
    d = int(dof)
    if beam_walls is not None and prof.name.endswith("(left)"):
        import dataclasses

        prof = dataclasses.replace(prof, name=prof.name[: -len("(left)")] + "(beam)",
                                   walls="beam")
    if config.name != "airtrans":
        return _simulate_table(p, config, prof, beam_walls or walls, model_kind, d, method, T,
                               dtv, sdt, as_json, csv_file, netcdf_file, plot_file)
    model = linearize(p, d) if model_kind == "linear" else nonlinear_model(p, d)
    if model_kind == "linear" and law_parameters(p) != DEFAULT_LAWS:
        warn("--model linear is the linearisation at the straight-path equilibrium (eq. 18); "
             "the element-law tables of the parameter file ([guidewheel] ... [guideway]: gap, "
             "curve radius, stops) apply to --model nonlinear only")
    poles = (model if model_kind == "linear" else model.linearize()).poles()
    lam_max = max(poles, key=lambda z: z.real)
    if lam_max.real > 1e-6 * np.max(np.abs(poles)):  # growing; a floating guidebar's 0 is not
        warn(f"the {model_kind} model is unstable at the straight-path equilibrium "
             f"(eigenvalue {lam_max.real:.4g}{lam_max.imag:+.4g}j 1/s): the response grows")
    if input_kind in ("bump", "sine") and method == "rk4":
        _check_resolved(model, prof, T, dtv, sdt, lam, p.V, input_kind)
    out_file = csv_file or netcdf_file
    unstable = lam_max.real > 1e-6 * np.max(np.abs(poles))
    try:
        with np.errstate(all="ignore"):
            st = simulate_to_file(model, prof, out_file,
                                  format=None if out_file is None else
                                  ("csv" if csv_file else "netcdf"),
                                  keep_y=plot_file is not None, duration=T, dt=dtv,
                                  method=method, save_dt=sdt)
    except ParameterError as exc:
        raise BadInput(_cli_words(str(exc))) from None
    except ModelError as exc:
        if "non-finite" not in str(exc):
            raise
        if unstable:
            raise BadInput(f"the unstable {model_kind} model's response grew without bound "
                           f"({exc})") from None
        what = (f"--amplitude {amplitude}" if input_kind in ("step", "bump", "sine")
                else f"--input {input_kind}")
        raise BadInput(f"{what}: {exc}") from None
    if plot_file:
        _plot(st, plot_file, model_kind, prof.name)
    summary = {
        "model": model_kind, "dof": d, "method": method, "input": prof.name,
        "walls": walls, "coherence": coherence if rough and walls == "two" else None,
        "dt_s": st.meta["dt"], "duration_s": T, "V_m_s": p.V, "ell_m": st.meta["ell"],
        "peak_y_m_s2": st.peak.value, "peak_t_s": st.peak.time, "rms_y_m_s2": st.rms_y,
        "min_guidewheel_force_N": st.min_guidewheel_force,
        "contact_lost": st.contact_lost,
        "max_guidebar_deflection_m": st.max_deflection,
        "samples": st.samples,
    }
    if summary["coherence"] is None:
        del summary["coherence"]
    if as_json:
        echo_json(summary)
    elif not out_file:
        click.echo(f"simulate: {model_kind} {d}-DOF, {prof.name}; walls: "
                   f"{_walls_label(walls, coherence, rough)}; V = "
                   f"{quantity_text(p.V, 'm/s', speed)}, "
                   f"ell = {quantity_text(st.meta['ell'], 'm', ell)}")
        for k, v in summary.items():
            click.echo(f"{k:>26} = {v:.6g}" if isinstance(v, float) else f"{k:>26} = {v}")


# which input each option shapes: an option given for another input is refused (it was
# silently ignored: --amplitude 1e200 --input roughness ran at the preset's roughness)
_APPLIES = {"amplitude": ("step", "bump", "sine"), "wavelength": ("bump", "sine"),
            "roughness": ("roughness",), "roughness_speed": ("roughness",),
            "band": ("roughness",), "seed": ("roughness",),
            "repeat": ("roughness", "file")}
_OPTION = {"band": "--spatial-band", "roughness_speed": "--roughness-speed"}


def _refuse_unused(input_kind: str) -> None:
    """Refuse an option given on the command line that the input does not use."""
    from click.core import ParameterSource

    ctx = click.get_current_context()
    kind = input_kind if input_kind in INPUTS else "file"
    for name, kinds in _APPLIES.items():
        src = ctx.get_parameter_source(name)
        if src in (ParameterSource.COMMANDLINE, ParameterSource.ENVIRONMENT) \
                and kind not in kinds:
            opt = _OPTION.get(name, f"--{name}")
            shown = "a profile file" if kind == "file" else f"--input {kind}"
            allowed = ", ".join("a profile file" if k == "file" else k for k in kinds)
            raise BadInput(f"{opt}: does not apply to {shown} (it shapes {allowed} only)")


def _check_resolved(model, prof, T, dt, save_dt, lam, V, kind) -> None:
    """Refuse a bump or sine shorter than 4 RK4 steps: the integrator samples the
    input at its stages, so a faster input is aliased, silently wrong (a 1 mm sine
    at 7.62 m/s with dt = 1 ms peaked 20 times the converged value)."""
    from ..analysis.timedomain.run import plan

    try:
        step = plan(model, prof, duration=T, dt=dt, save_dt=save_dt).dt
    except ParameterError as exc:
        raise BadInput(_cli_words(str(exc))) from None
    tau = lam / V  # [s] the bump's duration or the sine's period
    if tau < 4.0 * step:
        raise BadInput(f"--wavelength: the {kind} of {lam:.4g} m lasts {tau:.3g} s at "
                       f"V = {V:.4g} m/s, under 4 RK4 steps of dt = {step:.3g} s (its "
                       f"samples would alias); give --dt {tau / 10:.2g} s or less, or a "
                       "longer --wavelength")


def _cli_words(msg: str) -> str:
    """A library message in the CLI's option names."""
    if "max_steps" in msg:
        if msg.startswith("dt: duration / dt"):  # the step count: --duration and --dt
            msg = "--duration, --dt: " + msg.removeprefix("dt: ")
        msg = msg.replace("give a shorter duration, a dt up to",
                          "give a shorter --duration, a --dt up to")
        msg = msg.replace(", or a larger max_steps", "")
    for lib, opt in (("dt: ", "--dt: "), ("save_dt: ", "--save-dt: "),
                     ("duration: ", "--duration: ")):
        if msg.startswith(lib):
            msg = opt + msg.removeprefix(lib)
    return msg


def _plot(st, path, model_kind, name):
    import matplotlib

    matplotlib.use("Agg")
    import io

    import matplotlib.pyplot as plt

    from ._common import atomic_write

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(st.t, st.y, lw=1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"y at ell = {st.meta.get('ell', 0):.3g} m [m/s^2]")
    ax.grid(True, alpha=0.3)
    ax.set_title(f"{model_kind} model, {name}")
    from ..plotting import figure_format

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=figure_format(path, name="--plot"), dpi=120,
                    bbox_inches="tight")
    finally:
        plt.close(fig)
    atomic_write(path, buf.getvalue())
