"""Shared CLI plumbing: vehicle options, output writers, error handling."""

from __future__ import annotations

import contextlib
import os
import re
import sys
from pathlib import Path

import click

from .._io import atomic_write, check_writable, dumps_json, write_csv
from ..errors import GuiderideError
from ..units import to_si
from ..vehicle.configurations import CONFIGURATION_PRESETS
from ..vehicle.parameters import PRESETS, resolve


class BadInput(click.ClickException):
    """Bad input from the command line: exit status 2."""

    exit_code = 2


#: The help of every ``--preset`` option: it lists the choices.
PRESET_HELP = ("Named parameter set: "
               f"{' | '.join([*PRESETS, *CONFIGURATION_PRESETS])} (default airtrans).")


def vehicle_options(f=None, *, dof: bool = True):
    """Add the options every analysis command shares (``dof=False``: without ``--dof``,
    for a command that does not use the model, ``guideride params``)."""
    if f is None:
        return lambda g: vehicle_options(g, dof=dof)
    opts = [
        click.option("--params", "params_file", type=click.Path(dir_okay=False),
                     help="TOML parameter file."),
        click.option("--preset", "preset_name", default=None, help=PRESET_HELP),
        click.option("--speed", default=None,
                     help="Forward speed V, e.g. '25 ft/s' (bare number: m/s)."),
        click.option("--ell", default=None,
                     help="Passenger position ahead of the yaw axis, e.g. '48 in' (bare: m)."),
        click.option("--dof", type=click.Choice(["6", "4"]), default="6", show_default=True,
                     help="6-DOF model or 4-DOF (rigid steering links)."),
    ][: None if dof else -1]
    for o in reversed(opts):
        f = o(f)
    return f


def output_path(ctx, param, value):
    """click callback: refuse an output file whose directory is missing, before any
    work (exit 2, naming the option and the directory; it is never created)."""
    if value:
        from ..errors import ParameterFileError

        try:
            check_writable(value)
        except ParameterFileError as exc:
            raise BadInput(f"--{param.name.replace('_file', '').replace('_', '-')}: {exc}") \
                from None
    return value


def coherence_value(ctx, param, value):
    """click callback: ``--coherence`` must be a finite number in [-1, 1] [-] (exit 2,
    naming the option and the value; the library's message named ``coherence``
    without the value it got for NaN).

    Parameters
    ----------
    ctx, param : click.Context, click.Parameter
        click's callback arguments (unused).
    value : float or None
        The option's value [-] (None: not given).

    Examples
    --------
    >>> coherence_value(None, None, 0.5)
    0.5
    >>> coherence_value(None, None, float("nan"))
    Traceback (most recent call last):
    ...
    guideride.cli._common.BadInput: --coherence: must be a finite real coherence in [-1, 1], got nan
    """
    import math

    if value is not None and not (math.isfinite(value) and -1.0 <= value <= 1.0):
        raise BadInput(f"--coherence: must be a finite real coherence in [-1, 1], got "
                       f"{value!r}")
    return value


def output_options(f):
    f = click.option("--csv", "csv_file", type=click.Path(dir_okay=False), default=None,
                     callback=output_path, help="Write a CSV file.")(f)
    f = click.option("--json", "as_json", is_flag=True, help="Print JSON on stdout.")(f)
    return f


#: A passenger further than this many d1 (half the guidebar spacing) from the yaw axis
#: is outside any plausible carbody: a car's ends overhang its guidebars by a fraction
#: of their spacing (AIRTRANS: a 21 ft body over guidebars 18 ft apart, half-length
#: 1.17 d1), so 1.5 d1 leaves room for any such overhang; '--ell 48' (metres, meant as
#: inches) is 17.5 d1.
CARBODY_HALF_LENGTH_D1 = 1.5
#: Speeds above this [m/s] are warned about (360 km/h: beyond any guideway transit).
SPEED_WARN_M_S = 100.0


def check_ranges(p, *, ells=None, speeds=None, given_ell=None, given_speed=None) -> None:
    """Warn, one line each, when a passenger position lies outside the carbody
    (``|ell| > CARBODY_HALF_LENGTH_D1 * d1``, the vehicle's own d1) or a speed exceeds
    :data:`SPEED_WARN_M_S`: values that are allowed but almost surely a unit slip."""
    import numpy as np

    ell = np.atleast_1d(p.ell if ells is None else ells)
    V = np.atleast_1d(p.V if speeds is None else speeds)
    # another layout: its outermost guidance station (l + g_w, a model's largest) for d1
    from ..vehicle.configurations import reach_of

    layout = getattr(p, "configuration", "airtrans") != "airtrans"
    ref, x = (f"({reach_of(p)[1]})", reach_of(p)[0]) if layout else ("d1", p.d1)
    lim = CARBODY_HALF_LENGTH_D1 * x
    far = ell[np.abs(ell) > lim]
    if far.size:
        what = "--ells" if ells is not None else "ell"
        shown = quantity_text(float(far[0]), "m", given_ell if ells is None else None)
        warn(f"{what} = {shown} lies outside the carbody (|ell| > {CARBODY_HALF_LENGTH_D1:g} "
             f"{ref} = {lim:.4g} m for this vehicle); a bare number is in metres")
    fast = V[V > SPEED_WARN_M_S]
    if fast.size:
        what = "--speeds" if speeds is not None else "V"
        shown = quantity_text(float(fast[0]), "m/s", given_speed if speeds is None else None)
        warn(f"{what} = {shown} is above {SPEED_WARN_M_S:g} m/s; a bare number is in m/s")


def quantity_text(si: float, unit: str, given=None, fmt: str = ".4g") -> str:
    """A value as the user gave it: ``"25 ft/s (7.62 m/s)"`` for a value given with a
    unit, ``"7.62 m/s"`` for a bare number or a value not given.

    Examples
    --------
    >>> quantity_text(7.62, "m/s", "25 ft/s")
    '25 ft/s (7.62 m/s)'
    >>> quantity_text(7.62, "m/s", "7.62")
    '7.62 m/s'
    """
    si_text = f"{si:{fmt}} {unit}"
    if given is None or isinstance(_number_or_text(given), float):
        return si_text
    return f"{' '.join(str(given).split())} ({si_text})"


def given_option(name: str):
    """The text of a command line option of the running command (None: not given)."""
    ctx = click.get_current_context(silent=True)
    return None if ctx is None else ctx.params.get(name)


def resolve_vehicle(params_file=None, preset_name=None, speed=None, ell=None):
    """The parameter set of the shared options (file, else preset, then overrides);
    warns on a passenger outside the carbody or a speed above 100 m/s."""
    if params_file is not None and preset_name is not None:
        raise BadInput("--params and --preset: give one or the other, not both")
    overrides = {}
    if speed is not None:
        overrides["V"] = _number_or_text(speed)
    if ell is not None:
        overrides["ell"] = _number_or_text(ell)
    from ..errors import ParameterError

    options = {"V": "--speed", "ell": "--ell"}
    for key, value in overrides.items():  # a bad --speed/--ell is named as typed (was "V:")
        try:
            resolve(**{key: value})
        except ParameterError as exc:
            raise BadInput(f"{options[key]}: {str(exc).split(': ', 1)[-1]}") from None
    p = resolve(params_file=params_file, preset_name=preset_name, **overrides)
    check_ranges(p, given_ell=ell, given_speed=speed)
    return p


#: A bare number as the command line accepts it: ASCII digits only (Python's ``float``
#: also reads other scripts' digits, ``"١٠"``, and underscores, ``"1_0"``).
_BARE_NUMBER = re.compile(r"\s*[+-]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
                          r"|(?i:nan|inf|infinity))\s*", re.ASCII)


def _number_or_text(text):
    """A bare ASCII number as a float, anything else unchanged (a quantity string is
    parsed, and refused, by :func:`guideride.units.to_si`)."""
    if isinstance(text, str) and _BARE_NUMBER.fullmatch(text):
        return float(text)
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return float(text)
    return text


def quantity(name: str, text, dimension: str) -> float:
    """Parse a CLI quantity (bare number: SI) into SI."""
    return to_si(name, _number_or_text(text), dimension)


_COUNT = re.compile(r"\s*[0-9]+\s*", re.ASCII)


def parse_values(text, option: str, dimension: str | None, *, default_n: int,
                 min_n: int = 1, max_n: int = 10_000, sort: bool = False):
    """The one syntax of a list of values on the command line (``--speeds``, ``--ells``,
    ``--vary NAME=...``): ``LO:HI[:N]``, N linearly spaced values from LO to HI
    (``default_n`` without N), or ``V1,V2,...``; each value a quantity (bare: SI), or
    a plain number where ``dimension`` is None (a non-dimensional group).

    Parameters
    ----------
    text : str
        The option's value (after ``NAME=`` for ``--vary``).
    option : str
        The option (and name) for the messages, e.g. ``"--speeds"``, ``"--vary k1"``.
    dimension : str or None
        A key of :data:`guideride.units.DIMENSIONS`, or None for plain numbers.
    default_n, min_n, max_n : int
        N without ``:N``; the fewest and most values allowed.
    sort : bool
        Sort a list and drop repeats (a sweep that needs increasing values).

    Returns
    -------
    numpy.ndarray
        The values in SI.

    Examples
    --------
    >>> parse_values("10 ft/s:30 ft/s:3", "--speeds", "speed", default_n=7).round(3).tolist()
    [3.048, 6.096, 9.144]
    >>> parse_values("5, 2", "--speeds", "speed", default_n=7, sort=True).tolist()
    [2.0, 5.0]
    """
    import numpy as np

    text = str(text)
    parts = [t.strip() for t in text.split(":")]

    def value(t):
        if dimension is None:
            v = _number_or_text(t)
            if not isinstance(v, float):
                raise BadInput(f"{option}: a non-dimensional group takes plain numbers, "
                               f"got {t!r}")
            if not np.isfinite(v):
                raise BadInput(f"{option}: must be finite, got {t!r}")
            return v
        return quantity(option, t, dimension)

    if len(parts) in (2, 3):
        if not all(parts[:2]):
            raise BadInput(f"{option}: expected LO:HI[:N] or V1,V2,..., got {text!r}")
        n = default_n
        if len(parts) == 3:
            if not _COUNT.fullmatch(parts[2]):
                raise BadInput(f"{option}: N must be a whole number from {min_n} to {max_n}, "
                               f"got {parts[2]!r}")
            n = int(parts[2])
        if not min_n <= n <= max_n:
            raise BadInput(f"{option}: N must be {min_n} to {max_n}, got {n}")
        lo, hi = value(parts[0]), value(parts[1])
        if not lo < hi:
            raise BadInput(f"{option}: need LO < HI, got {text!r}")
        return np.linspace(lo, hi, n)
    if len(parts) != 1:
        raise BadInput(f"{option}: expected LO:HI[:N] or V1,V2,..., got {text!r}")
    items = [t.strip() for t in text.split(",")]
    if any(t == "" for t in items):
        raise BadInput(f"{option}: empty entry in {text!r}")
    values = np.array([value(t) for t in items])
    if sort:
        values = np.unique(values)
    if not min_n <= values.size <= max_n:
        raise BadInput(f"{option}: give {min_n} to {max_n} values, got {values.size}")
    return values


def echo_json(obj) -> None:
    """Print one JSON object to stdout (the package's one JSON writer)."""
    click.echo(dumps_json(obj))


#: The warnings of the command that :func:`run_main` is running, held until it ends:
#: printed when it succeeds, dropped when it refuses its input (exit 2 and one line,
#: the error's), so that a file that warns and then fails prints only the error.
_PENDING: list[str] | None = None


def warn(msg: str) -> None:
    """One ``warning: ...`` line on stderr: held to the end of the command under
    :func:`run_main` (printed if it succeeds), at once elsewhere."""
    if _PENDING is None:
        click.echo(f"warning: {msg}", err=True)
    else:
        _PENDING.append(msg)


def _one_line(msg) -> str:
    """A message as one line (the stderr contract)."""
    return " ".join(str(msg).split())


def as_typed(exc, argv) -> str:
    """The message of *exc*, named after the option the user typed when its parameter
    is one (``walls: ...`` reads ``--walls: ...`` after ``--walls left``).

    Examples
    --------
    >>> from guideride.errors import ParameterError
    >>> as_typed(ParameterError("walls", "'left' is not one of beam"), ["--walls", "left"])
    "--walls: 'left' is not one of beam"
    >>> as_typed(ParameterError("walls", "bad"), ["--preset", "airtrans"])
    'walls: bad'
    """
    text, name = str(exc), getattr(exc, "name", None)
    if isinstance(name, str) and name and text.startswith(name + ": "):
        option = "--" + name.replace("_", "-")
        if any(a == option or str(a).startswith(option + "=") for a in argv or ()):
            return option + text[len(name):]
    return text


def run_main(group, argv=None) -> int:
    """Run the click group with the project's exit-status contract.

    Parameters
    ----------
    group : click.Group
        The ``guideride`` group.
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 on success; 2 for bad input (a usage error or a
        :class:`~guideride.errors.GuiderideError`: one line on stderr naming
        the parameter, no traceback); 1 for any other failure.
    """
    import warnings

    global _PENDING
    outer, _PENDING = _PENDING, []
    try:
        with warnings.catch_warnings(record=True) as caught, _terminate_cleanly():
            warnings.simplefilter("always")
            rc = _run(group, argv)
        pending = _PENDING
    finally:
        _PENDING = outer
    if rc == 0:
        for msg in pending:
            warn(msg)
        if caught:
            _library_warnings(caught)
    return rc


@contextlib.contextmanager
def _terminate_cleanly():
    """While the CLI runs, SIGTERM removes the run's temporary files
    (:func:`guideride._io.remove_temporaries`), says so in one line and exits with 143
    (128 + SIGTERM, as a shell reports it). Killed outright, a route run left its
    temporary NetCDF behind. No finished output is touched: outputs are renamed into
    place only when complete. The previous handler is restored afterwards; off the
    main thread nothing changes.

    The handler does its work itself rather than raising into the main thread: an
    exception raised by a signal handler is lost when it lands in a weakref callback
    or a ``__del__``, and surfaces as a ``SystemError`` from inside a compiled call.
    """
    import signal
    import sys
    import threading

    from .._io import remove_temporaries

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        remove_temporaries()
        print("guideride: terminated (SIGTERM)", file=sys.stderr, flush=True)
        os._exit(143)

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _library_warnings(caught) -> None:
    """The libraries' warnings of a successful run as one line of our own (the stderr
    contract: a run prints its own warnings, nothing from the libraries)."""
    first = caught[0]
    more = f" (and {len(caught) - 1} more)" if len(caught) > 1 else ""
    warn(f"a computation reported {first.category.__name__}: {_one_line(first.message)}{more}; "
         "check the output for overflow or loss of precision")


def _run(group, argv) -> int:
    no_args_help = getattr(click.exceptions, "NoArgsIsHelpError", None)
    try:
        group.main(args=argv, prog_name="guideride", standalone_mode=False)
    except click.exceptions.Abort as exc:
        # click turns Ctrl-C (KeyboardInterrupt) inside a command into Abort: say what
        # happened, as the commands that catch it themselves do
        click.echo("guideride: interrupted" if _interrupt_in_chain(exc) else
                   "guideride: aborted", err=True)
        return 1
    except click.exceptions.Exit as exc:
        return int(exc.exit_code or 0)
    except click.ClickException as exc:
        if no_args_help is not None and isinstance(exc, no_args_help):
            click.echo(exc.ctx.get_help() if exc.ctx is not None else exc.format_message())
            return 0
        # usage errors (exit 2) and BadInput
        click.echo(f"guideride: error: {_one_line(exc.format_message())}", err=True)
        return 2 if exc.exit_code == 2 else (exc.exit_code or 1)
    except GuiderideError as exc:
        typed = sys.argv[1:] if argv is None else argv
        click.echo(f"guideride: error: {_one_line(as_typed(exc, typed))}", err=True)
        return 2
    except KeyboardInterrupt:
        click.echo("guideride: interrupted", err=True)
        return 1
    except BrokenPipeError:  # pragma: no cover
        return 1
    except Exception as exc:  # noqa: BLE001 - the contract: exit 1 with a message
        hint = missing_extra(exc)
        if hint is not None:  # an optional dependency that is not installed: exit 2
            click.echo(f"guideride: error: {hint}", err=True)
            return 2
        if _interrupt_in_chain(exc):  # Ctrl-C inside a compiled call: a SystemError
            click.echo("guideride: interrupted", err=True)
            return 1
        click.echo(f"guideride: failed: {type(exc).__name__}: {_one_line(exc)}", err=True)
        return 1
    return 0


#: The optional dependencies: top-level module -> the extra of pyproject.toml that
#: installs it (README lists which command needs which).
OPTIONAL_EXTRAS = {"pymoo": "design", "control": "control", "dask": "scale",
                   "distributed": "scale", "zarr": "scale", "panel": "explore",
                   "bokeh": "explore"}


def missing_extra(exc: BaseException, what: str | None = None) -> str | None:
    """The one-line message for an optional dependency that is not installed, or None.

    Every command that meets a missing optional package says which extra installs it
    and exits 2 (:func:`run_main` asks this of every failure).

    Parameters
    ----------
    exc : BaseException
        The failure; its chain (``__cause__``, ``__context__``) is searched for an
        ``ImportError`` of a module of :data:`OPTIONAL_EXTRAS`.
    what : str, optional
        What needs it, for the message (default: the module).

    Returns
    -------
    str or None

    Examples
    --------
    >>> print(missing_extra(ModuleNotFoundError("No module named 'pymoo'", name="pymoo")))
    this needs pymoo, an optional dependency: pip install 'guideride[design]' (from a clone: ...)
    >>> missing_extra(ValueError("x")) is None
    True
    """
    seen = set()
    e = exc
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if isinstance(e, ImportError):
            top = (e.name or "").split(".")[0]
            if top in OPTIONAL_EXTRAS:
                extra = OPTIONAL_EXTRAS[top]
                return (f"{what or 'this'} needs {top}, an optional dependency: pip install "
                        f"'guideride[{extra}]' (from a clone: pip install '.[{extra}]')")
        e = e.__cause__ or e.__context__
    return None


def _interrupt_in_chain(exc: BaseException) -> bool:
    """Whether a KeyboardInterrupt caused ``exc``: Ctrl-C while numba's compiled code
    runs surfaces as ``SystemError: ... returned a result with an exception set``,
    with the KeyboardInterrupt as its cause."""
    seen = set()
    e = exc
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if isinstance(e, KeyboardInterrupt):
            return True
        e = e.__cause__ or e.__context__
    return False


def check_outputs(inputs: dict, outputs: dict) -> None:
    """Refuse an output file that is one of the input files (it would be overwritten: the
    user's file lost) or that two outputs share.

    Parameters
    ----------
    inputs : dict
        What the input is (``"--record"``, ``"--roughness"``) -> its path or None.
    outputs : dict
        The output option (``"--csv"``) -> its path or None.

    Examples
    --------
    >>> check_outputs({"--input": None}, {"--csv": None, "--plot": None})
    """
    import os

    def same(a, b):
        try:
            return os.path.samefile(a, b)
        except OSError:
            return os.path.abspath(a) == os.path.abspath(b)

    outs = [(o, v) for o, v in outputs.items() if v]
    for o, v in outs:
        for i, src in inputs.items():
            if src and os.path.isfile(src) and same(v, src):
                raise BadInput(f"{o}: {v!r} is the {i} file; writing it would overwrite the "
                               "input: give another file name")
    for k, (o, v) in enumerate(outs):
        for o2, v2 in outs[k + 1:]:
            if same(v, v2):
                raise BadInput(f"{o2}: {v2!r} is also the {o} file; give each output its own "
                               "file name")


def check_plot(path) -> None:
    """Refuse an unknown ``--plot`` image suffix before any work (exit 2)."""
    if path:
        from ..plotting import figure_format

        figure_format(path, name="--plot")
        try:
            check_writable(path)
        except GuiderideError as exc:
            raise BadInput(f"--plot: {exc}") from None


def save_plot(path, draw) -> None:
    from ..plotting import new_axes, save_figure

    fig, ax = new_axes()
    draw(ax)
    save_figure(fig, path)


def _roughness_names() -> tuple[str, ...]:
    from ..analysis.roughness import preset_names

    return tuple(preset_names())


def roughness_help() -> str:
    """The help of every ``--roughness`` option: one vocabulary for every command
    (spectrum, comfort, route files, :func:`guideride.analysis.spectra.acceleration_spectrum`)."""
    return ("omega2 | omega2.8 (with --roughness-constant) | a preset: "
            f"{' | '.join(_roughness_names())} | FILE.csv (header f_hz,psd_m2_per_hz or "
            "n_cycles_per_m,psd_m3).")


#: The one ``--roughness`` vocabulary of every command (spectrum, comfort, routes...).
ROUGHNESS_HELP = roughness_help()

#: Largest ``--roughness-constant`` in SI: A [m] of omega2, K [m^0.2] of omega2.8. One
#: metre is far rougher than any guideway (the report's A is 1.2e-6 m, ISO 8608 class E
#: 4.1e-5 m) and keeps every spectrum, r.m.s. and comfort number finite.
ROUGHNESS_CONSTANT_MAX = 1.0


def roughness_from_options(kind: str, constant, rspeed):
    """The roughness of the ``--roughness``, ``--roughness-constant`` and
    ``--roughness-speed`` options (one vocabulary for every command).

    Examples
    --------
    >>> roughness_from_options("iso8608-C", None, None).name
    'iso8608-C'
    >>> try:
    ...     roughness_from_options("omega2", "1e308", None)
    ... except BadInput as exc:
    ...     print(exc.format_message())
    --roughness-constant: A of omega2 must be > 0 and <= 1 m, got '1e308'
    """
    from ..analysis.roughness import load_roughness_csv, omega2, omega28
    from ..errors import ParameterError

    names = _roughness_names()
    if rspeed is not None and (kind in ("omega2", "omega2.8") or kind in names):
        raise BadInput(f"--roughness-speed applies to a temporal (f_hz) roughness table "
                       f"only, not {kind!r}")
    if kind in ("omega2", "omega2.8"):
        if constant is None:
            what = "A, e.g. '4.0e-6 ft'" if kind == "omega2" else "K, e.g. '5.7e-5 in^2/ft^1.8'"
            raise BadInput(f"--roughness {kind} needs --roughness-constant ({what})")
        sym, unit = ("A", "m") if kind == "omega2" else ("K", "m^0.2")
        allowed = f"{sym} of {kind} must be > 0 and <= {ROUGHNESS_CONSTANT_MAX:g} {unit}"
        c = _number_or_text(constant)
        try:
            r = omega2(c) if kind == "omega2" else omega28(c)
        except ParameterError as exc:
            if "must be finite and > 0" not in str(exc):
                raise BadInput(f"--roughness-constant: {str(exc).split(': ', 1)[-1]}") \
                    from None
            raise BadInput(f"--roughness-constant: {allowed}, got {constant!r}") from None
        if not r.constant <= ROUGHNESS_CONSTANT_MAX:
            raise BadInput(f"--roughness-constant: {allowed}, got {constant!r}")
        return r
    if constant is not None:
        raise BadInput(f"--roughness-constant applies to omega2 / omega2.8 only, not {kind!r}")
    if kind in names:
        from ..analysis.roughness import roughness_preset

        return roughness_preset(kind)
    path = Path(kind)
    if path.suffix.lower() == ".csv" or path.exists():
        return load_roughness_csv(path, speed=None if rspeed is None else _number_or_text(rspeed))
    raise BadInput(f"--roughness: unknown model {kind!r}; allowed: omega2, omega2.8, "
                   f"{', '.join(names)}, or a CSV file")


#: The options of the commands that name files they read (never to be overwritten).
INPUT_FILE_OPTIONS = {"params_file": "--params", "record_file": "--record",
                      "route_file": "route", "measured_file": "--measured",
                      "study_file": "study", "problem_file": "problem"}


def _guard_outputs(f):
    """Wrap a command so that no output file option names one of its input files."""
    import functools

    @functools.wraps(f)
    def wrapper(*args, **kwargs):
        inputs = {opt: kwargs.get(key) for key, opt in INPUT_FILE_OPTIONS.items()}
        outputs = {f"--{key[:-5].replace('_', '-')}": v for key, v in kwargs.items()
                   if key.endswith("_file") and key not in INPUT_FILE_OPTIONS
                   and isinstance(v, str)}
        check_outputs(inputs, outputs)
        return f(*args, **kwargs)

    return wrapper


def shared(f):
    """Decorator: vehicle options + output options; no output may overwrite an input."""
    return output_options(vehicle_options(_guard_outputs(f)))


__all__ = ["BadInput", "PRESET_HELP",
           "vehicle_options", "parse_values", "check_ranges", "quantity_text",
           "given_option", "output_options", "shared", "resolve_vehicle",
           "quantity", "echo_json", "dumps_json", "atomic_write", "write_csv", "warn",
           "run_main", "output_path", "coherence_value", "check_outputs", "check_plot", "save_plot",
           "roughness_from_options", "roughness_help", "missing_extra", "OPTIONAL_EXTRAS",
           "ROUGHNESS_HELP"]

