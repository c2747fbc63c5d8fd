"""Vehicle parameters: a validated, immutable set in SI, presets, TOML files.

Conventions (used throughout the package)
-----------------------------------------
* Lateral displacements X (``x_f``, ``x_r``, ``x_m``) are positive to the
  vehicle's **left**, looking forward. Yaw ``psi`` is positive nose-left
  (counter-clockwise seen from above). With these, the report's kinematics
  hold as printed: the body point a distance ``a`` ahead of the yaw axis
  moves ``x_m + a psi`` (eq. A.4 ff.), the front tyres' lateral velocity is
  ``x_m' + d2 psi'`` and the rear's ``x_m' - d2 psi'`` (eqs. A.12-A.13).
* Steer angles ``theta_f``, ``theta_r`` are positive in the sense in which
  the report's slip angle ``alpha = theta - (x_m' +/- d2 psi')/V`` (eq. 4,
  A.12) is positive, i.e. a positive steer makes the tyre force
  ``C[alpha]`` push the body to the left (eq. 5).
* Wall inputs ``u1``, ``u2`` (left, right front guidewheel) and ``u3``,
  ``u4`` (left, right rear) are the lateral displacements of the wall
  surfaces, **positive to the left for both walls**. A lateral shift of the
  whole guideway is ``u1 = u2``; a narrowing of the channel is ``u1 = -u2``.
  :func:`guideride.analysis.timedomain.profiles.from_into_channel` converts a surveyed
  "into the channel" profile to this convention.

All values are SI inside: kg, m, s, N, rad. At the boundary a bare number is
SI and a string is parsed with pint (see :mod:`guideride.units`).
"""

from __future__ import annotations

import difflib
import functools
import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ParameterError, ParameterFileError
from ..units import DEG as _DEG
from ..units import FOOT as _FT
from ..units import G_STANDARD, format_si, to_si
from ..units import INCH as _IN
from ..units import LBF as _LBF
from .keys import KeySpec, check_value

_LBF_S2_PER_IN = _LBF / _IN  # [kg] per lbf s^2/in
_LBF_IN_S2 = _LBF * _IN  # [kg m^2] per lbf in s^2


#: The keys of the ``[vehicle]`` table, in the order of Table 1 plus b_w, V, ell.
VEHICLE_KEYS: dict[str, KeySpec] = {
    "M": KeySpec("mass", "positive", "vehicle mass incl. wheel assemblies [kg]"),
    "I": KeySpec("inertia", "positive", "vehicle yaw inertia incl. wheel assemblies [kg m^2]"),
    "m_f": KeySpec("mass", "positive", "front guidebar mass [kg]"),
    "m_r": KeySpec("mass", "positive", "rear guidebar mass [kg]"),
    "I_w": KeySpec("inertia", "positive", "wheel assembly steering inertia [kg m^2]"),
    "d1": KeySpec("length", "positive", "half distance between guidebars [m]"),
    "d2": KeySpec("length", "positive", "half wheelbase [m]"),
    "r1": KeySpec("length", "positive", "steering link radius [m]"),
    "r2": KeySpec("length", "positive", "funk spring coupling radius [m]"),
    "n_f": KeySpec("dimensionless", "positive", "front steering lever ratio [-]"),
    "n_r": KeySpec("dimensionless", "positive", "rear steering lever ratio [-]"),
    "k1": KeySpec("stiffness", "positive", "guidewheel spring stiffness [N/m]"),
    "k2": KeySpec("stiffness", "nonnegative", "guidebar stop stiffness in the linear range [N/m]"),
    "k3": KeySpec("stiffness", "positive", "steering link stiffness [N/m]"),
    "k4": KeySpec("stiffness", "nonnegative", "funk spring stiffness [N/m]"),
    "c": KeySpec("force_per_angle", "positive", "cornering coefficient per wheel assembly [N/rad]"),
    "c_t": KeySpec(
        "torque_per_angle", "nonnegative", "aligning torque coefficient per assembly [N m/rad]"
    ),
    "b_w": KeySpec("damping_per_angle", "nonnegative", "steering damping [N m s/rad]"),
    "V": KeySpec("speed", "positive", "forward speed [m/s]"),
    "ell": KeySpec("length", "any", "passenger position ahead of the yaw axis [m]"),
}


#: Front-rear pairs that a symmetric vehicle has equal (the report's Table 3 groups
#: and its exact-zero statements about G3 = G1 assume them).
SYMMETRIC_PAIRS = (("m_r", "m_f"), ("r2", "r1"), ("n_r", "n_f"))
#: The one relative tolerance by which two of those are "equal".
SYMMETRY_RTOL = 1e-9

@dataclass(frozen=True)
class VehicleParameters:
    """The linear system parameters of a guideway vehicle (report Table 1), in SI.

    Immutable and validated on construction. Use :meth:`replace` (or
    :func:`dataclasses.replace`) for a modified copy; it accepts strings with
    units.

    Parameters
    ----------
    M : float
        Vehicle mass, including the wheel assemblies [kg].
    I : float
        Vehicle yaw moment of inertia, including wheel assemblies [kg m^2].
    m_f, m_r : float
        Front and rear guidebar masses [kg].
    I_w : float
        Wheel assembly moment of inertia about its steering axis [kg m^2].
    d1 : float
        Half the distance between the guidebars (guidewheels) [m].
    d2 : float
        Half the wheelbase [m].
    r1 : float
        Steering link coupling radius [m].
    r2 : float
        Funk spring coupling radius [m].
    n_f, n_r : float
        Front and rear steering lever ratios [-].
    k1 : float
        Guidewheel spring stiffness, per guidewheel [N/m].
    k2 : float
        Guidebar stop stiffness in the linear range (0 inside the free band) [N/m].
    k3 : float
        Steering link stiffness [N/m].
    k4 : float
        Funk spring stiffness [N/m] (enters as ``r2**2 k4``).
    c : float
        Tyre cornering coefficient per wheel assembly (two tyres) [N/rad].
    c_t : float
        Tyre aligning torque coefficient per wheel assembly [N m/rad].
    b_w : float
        Steering assembly viscous damping [N m s/rad].
    V : float
        Forward speed [m/s].
    ell : float
        Passenger position ahead of the yaw axis [m] (eq. 15).
    name : str
        A label (the preset's name, or ``"custom"``); not compared.
    laws : object, optional
        Element-law parameters (:class:`guideride.vehicle.law_tables.LawParameters`) of the
        TOML tables beyond ``[vehicle]``; ``None`` means the documented
        defaults.
    """

    M: float
    I: float  # noqa: E741
    m_f: float
    m_r: float
    I_w: float
    d1: float
    d2: float
    r1: float
    r2: float
    n_f: float
    n_r: float
    k1: float
    k2: float
    k3: float
    k4: float
    c: float
    c_t: float
    b_w: float
    V: float
    ell: float
    name: str = field(default="custom", compare=False)
    #: Element-law parameters (:class:`guideride.vehicle.law_tables.LawParameters`) of the
    #: TOML tables [guidewheel] ... [guideway]; ``None`` = the documented
    #: defaults (:data:`guideride.vehicle.law_tables.ASSUMPTIONS`).
    laws: Any = field(default=None, repr=False)

    def __post_init__(self):
        for key in VEHICLE_KEYS:
            object.__setattr__(self, key, check_value(key, VEHICLE_KEYS[key],
                                                        getattr(self, key)))
        if not isinstance(self.name, str):
            raise ParameterError("name", f"must be a string, got {self.name!r}")

    # -- construction -------------------------------------------------
    @classmethod
    def from_mapping(cls, values: dict[str, Any], *, name: str = "custom",
                     base: VehicleParameters | None = None) -> VehicleParameters:
        """Build from a mapping of keys to numbers (SI) or unit strings.

        Parameters
        ----------
        values : dict
            Keys of :data:`VEHICLE_KEYS`; values are SI numbers or strings
            with units (``"400 lbf/in"``).
        name : str
            Label of the result.
        base : VehicleParameters, optional
            Keys missing from ``values`` come from ``base`` (and its element-law
            parameters ``laws``). Without a base every key is required.

        Raises
        ------
        ParameterError
            Unknown key (with a suggestion), missing key, wrong dimension,
            value out of range.
        """
        if not isinstance(values, Mapping):
            raise ParameterError("vehicle", f"must be a table of parameters, got {values!r}")
        unknown = [k for k in values if k not in VEHICLE_KEYS]
        if unknown:
            k = str(unknown[0])
            raise ParameterError(
                k, f"unknown vehicle parameter{_did_you_mean(k, VEHICLE_KEYS)}. "
                   f"Allowed: {', '.join(VEHICLE_KEYS)}"
            )
        if base is None:
            missing = [k for k in VEHICLE_KEYS if k not in values]
            if missing:
                also = f" (also missing: {', '.join(missing[1:])})" if missing[1:] else ""
                raise ParameterError(
                    missing[0], "missing; with preset = \"none\" every vehicle key is "
                                f"required{also}"
                )
        out = {}
        for key, spec in VEHICLE_KEYS.items():
            if key in values:
                out[key] = check_value(key, spec, to_si(key, values[key], spec.dimension),
                                       values[key])
            else:
                out[key] = getattr(base, key)
        return cls(**out, name=name, laws=None if base is None else base.laws)

    def replace(self, **changes) -> VehicleParameters:
        """A copy with some parameters changed.

        Parameters
        ----------
        **changes
            Keys of :data:`VEHICLE_KEYS` with SI numbers or unit strings
            (``k1="400 lbf/in"``).
        """
        return VehicleParameters.from_mapping(changes, name=self.name, base=self)

    def to_dict(self) -> dict[str, float]:
        """The parameters as a dict of SI floats."""
        return {k: getattr(self, k) for k in VEHICLE_KEYS}

    @property
    def symmetric(self) -> bool:
        """True when front and rear are alike (m_r = m_f, r1 = r2, n_f = n_r) within
        :data:`SYMMETRY_RTOL`."""
        return not self.asymmetries()

    def asymmetries(self) -> list[tuple[str, str]]:
        """The front-rear pairs that differ by more than :data:`SYMMETRY_RTOL`.

        Examples
        --------
        >>> airtrans().replace(m_r="600 lbf s^2/in").asymmetries()
        [('m_r', 'm_f')]
        """
        return [(a, b) for a, b in SYMMETRIC_PAIRS
                if not math.isclose(getattr(self, a), getattr(self, b), rel_tol=SYMMETRY_RTOL)]

    @property
    def tau(self) -> float:
        """Front-to-rear guidewheel delay ``2 d1 / V`` [s] (eqs. 43-46, ERRATA)."""
        return 2.0 * self.d1 / self.V

    def to_toml(self) -> str:
        """The set as a parameter file (``preset = "none"``, SI with units)."""
        return dumps_toml(self)


# ----------------------------------------------------------------------
# Presets
def airtrans() -> VehicleParameters:
    """The Dallas/Fort Worth AIRTRANS vehicle (report Table 1), with ERRATA.

    Values are those of Table 1, converted to SI, with these resolutions
    (``docs/errata.md``):

    * ``c`` = 2 x 600 lbf/deg and ``c_t`` = 2 x 2000 in lbf/deg: Table 1 is
      per tyre; the model's C, C_t act on an assembly of two tyres (text after
      eq. A.15). Only these reproduce Table 4 (C-bar 228) and Table 5.
    * ``k4`` = 300 lbf/in, not Table 1's 400: Table 4's K4-bar = 0.75 with
      r2 = 8 in; it fits Table 5 better.
    * ``b_w`` backed out of Table 4's B_w-bar = 0.814 = b_w / (r^2 m_f w*),
      i.e. b_w = 0.814 r^2 sqrt(k1 m_f) (about 1197 in lbf s/rad).
    * ``m_f = m_r`` = 510 lbf / g: the printed "510 lbf" are weights.
    * ``M`` = 37.5 lbf s^2/in (Table 1); g = 9.80665 m/s^2.
    * ``V`` = 25 ft/s (full speed), ``ell`` = 48 in (Figure 5).
    """
    m_f = 510.0 * _LBF / G_STANDARD
    k1 = 400.0 * _LBF / _IN
    r = 8.0 * _IN
    b_w = 0.814 * r * r * math.sqrt(k1 * m_f)
    return VehicleParameters(
        M=37.5 * _LBF_S2_PER_IN,
        I=197_700.0 * _LBF_IN_S2,
        m_f=m_f,
        m_r=m_f,
        I_w=323.0 * _LBF_IN_S2,
        d1=108.0 * _IN,
        d2=85.0 * _IN,
        r1=r,
        r2=r,
        n_f=0.35,
        n_r=0.35,
        k1=k1,
        k2=0.0,
        k3=40_000.0 * _LBF / _IN,
        k4=300.0 * _LBF / _IN,
        c=2 * 600.0 * _LBF / _DEG,
        c_t=2 * 2000.0 * _LBF * _IN / _DEG,
        b_w=b_w,
        V=25.0 * _FT,
        ell=48.0 * _IN,
        name="airtrans",
    )


PRESETS = {"airtrans": airtrans}
"""Named parameter sets: name -> factory returning :class:`VehicleParameters`."""


def _did_you_mean(word: str, allowed) -> str:
    close = difflib.get_close_matches(str(word), list(allowed), n=1)
    return f"; did you mean '{close[0]}'?" if close else ""


def preset(name: str) -> VehicleParameters:
    """A named parameter set (see :data:`PRESETS`).

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS` (``"airtrans"``).

    Raises
    ------
    ParameterError
        Unknown name (with a suggestion). ``"none"`` is only meaningful as
        ``preset = "none"`` in a parameter file.
    """
    from .configurations import CONFIGURATION_PRESETS

    if isinstance(name, str) and name in CONFIGURATION_PRESETS:
        return CONFIGURATION_PRESETS[name]()
    try:
        return PRESETS[name]()
    except (KeyError, TypeError):
        if name == "none":
            raise ParameterError(
                "preset", "'none' names no parameter set; use preset = \"none\" in a "
                          f"parameter file that gives every [vehicle] key. Presets: "
                          f"{', '.join(PRESETS)}"
            ) from None
        every = [*PRESETS, *CONFIGURATION_PRESETS]
        raise ParameterError(
            "preset", f"unknown preset {name!r}{_did_you_mean(name, every)}. "
                      f"Allowed: {', '.join(every)}"
        ) from None


# ----------------------------------------------------------------------
# TOML
#: Tables a parameter file may have beyond ``[vehicle]``: table name -> an
#: object with two methods,
#:
#: * ``apply(params, table, *, base_preset) -> VehicleParameters``: validate
#:   the table's dict (raise :class:`ParameterError` naming the key) and
#:   return the parameter set carrying it;
#: * ``dump(params) -> list[str]``: the TOML lines of the table (header
#:   included), such that reading them back with :func:`loads_parameters`
#:   gives the identical set.
#:
#: The modules whose ``TOML_TABLES`` dict (table name -> hook) extends the parameter
#: file. They are read on first use (:func:`extra_tables`): importing a module has no
#: side effect on the file format.
TABLE_MODULES = ("guideride.vehicle.law_tables",)


@functools.cache
def extra_tables() -> dict[str, Any]:
    """The TOML tables beyond ``[vehicle]``, name -> hook (see above), in file order.

    Examples
    --------
    >>> list(extra_tables())[:2]
    ['guidewheel', 'guidebar_stop']
    """
    import importlib

    out: dict[str, Any] = {}
    for module in TABLE_MODULES:
        out.update(importlib.import_module(module).TOML_TABLES)
    return out


def load_parameters(path: str | os.PathLike) -> VehicleParameters:
    """Read a TOML parameter file.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Notes
    -----
    The file has an optional top-level ``preset = "airtrans"`` (the default)
    or ``"none"``, and a ``[vehicle]`` table whose keys are those of
    :data:`VEHICLE_KEYS`; values are SI numbers or strings with units.
    Keys not given come from the preset; with ``preset = "none"`` all are
    required.

    A top-level ``configuration = "bogie-side"`` (or ``"bogie-centre"``) with
    ``roll = true|false`` beside it reads a vehicle of that layout
    (:mod:`guideride.vehicle.configurations`): its ``[vehicle]`` keys are the
    layout's, ``preset`` is ``"none"`` (the default: every key required) or one of
    its made-up presets (``generic-bogie-side``, ``generic-bogie-centre``, which
    also imply their configuration). No ``configuration`` means ``"airtrans"``.

    Raises
    ------
    ParameterFileError
        The file is missing or not valid TOML, or has unknown tables/keys.
    ParameterError
        A value is missing, of the wrong dimension or out of range.
    """
    from .._io import read_text

    p = Path(path)
    text = read_text(p, what="parameter file")
    return loads_parameters(text, source=str(p))


def loads_parameters(text: str, *, source: str = "<string>") -> VehicleParameters:
    """Parse the text of a TOML parameter file (see :func:`load_parameters`).

    Parameters
    ----------
    text : str
        The TOML text.
    source : str
        Where it came from, for error messages.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterFileError(f"{source}: not valid TOML ({exc})") from None
    if "element" in data and "coordinate" in data and not isinstance(data.get("model"), str):
        name = Path(source).name if not source.startswith("<") else "FILE"
        raise ParameterFileError(
            f"{source}: this is a model file (it has [[coordinate]] and [[element]] "
            f"tables), not a vehicle file; write a vehicle file holding "
            f"model = \"{name}\" (and a [vehicle] table for any changed parameters), "
            f"or read it with guideride vehicle --model {source}")
    for key in data:
        if key not in _TOP_KEYS and key not in extra_tables():
            allowed = [*_TOP_KEYS, *extra_tables()]
            raise ParameterFileError(
                f"{source}: unknown table or key {key!r}{_did_you_mean(key, allowed)}. "
                f"Allowed: {', '.join(allowed)}"
            )
    try:
        return _parameters_from_data(data, source)
    except ParameterError as exc:  # name the file: "q.toml: radius_m: unknown ..."
        if source.startswith("<"):
            raise
        text = str(exc)
        msg = text[len(f"{exc.name}: "):] if text.startswith(f"{exc.name}: ") else text
        raise type(exc)(f"{source}: {exc.name}", msg) from None


def _parameters_from_data(data: dict, source: str) -> VehicleParameters:
    from .configurations import CONFIGURATION_PRESETS

    if "model" in data:  # a model file's vehicle (guideride.model.model_vehicle)
        reader = FILE_FORMS.get("model")
        if reader is None:
            raise ParameterFileError(f"{source}: model = ... needs guideride.model "
                                     "(import guideride first)")
        return reader(data, source)

    config = data.pop("configuration", None)
    roll = data.pop("roll", None)
    preset_name = data.get("preset", "airtrans")
    if config is None and isinstance(preset_name, str) and preset_name in CONFIGURATION_PRESETS:
        config = CONFIGURATION_PRESETS[preset_name]().configuration
    if config is not None and config != "airtrans":
        return _loads_configuration(config, roll, data, source)
    if roll is not None:
        raise ParameterError("roll", f"applies only to the bogie configurations, not to "
                                     f"configuration 'airtrans'; got roll = {roll!r}")
    preset_name = data.pop("preset", "airtrans")
    if not isinstance(preset_name, str):
        raise ParameterError("preset", f"must be a string, got {preset_name!r}")
    base = None if preset_name == "none" else preset(preset_name)
    vehicle = data.pop("vehicle", {})
    if not isinstance(vehicle, dict):
        raise ParameterFileError(f"{source}: 'vehicle' must be a table [vehicle], "
                                 f"got {vehicle!r}")
    extras = dict(data)
    # a custom vehicle is labelled with its file's name (a string source: "custom")
    label = "custom" if source.startswith("<") else os.path.basename(source)
    params = VehicleParameters.from_mapping(
        vehicle, name=preset_name if base is not None and not vehicle else label, base=base
    )
    for key, value in extras.items():
        params = extra_tables()[key].apply(params, value, base_preset=preset_name)
    return params


#: The top-level keys of a vehicle file (the tables come after them).
_TOP_KEYS = ("preset", "vehicle", "configuration", "roll", "model")


#: Readers of a vehicle file's other forms, by their top-level key, registered by the
#: layer that builds them (``model``: :mod:`guideride.model.model_vehicle`, which the
#: model layer's package imports). Each takes the file's data (dict) and its source (str).
FILE_FORMS: dict = {}


def register_file_form(key: str, reader) -> None:
    """Read a vehicle file with the top-level ``key`` through ``reader``.

    The vehicle layer reads parameter sets; a form that needs a layer above it (a
    model file's vehicle needs the model layer) is registered by that layer, so that
    imports point one way.

    Parameters
    ----------
    key : str
        The top-level key (one of the file's allowed keys).
    reader : callable
        ``reader(data, source)``: the vehicle.

    Examples
    --------
    >>> import guideride.model  # registers "model"
    >>> "model" in FILE_FORMS
    True
    """
    if key not in _TOP_KEYS:
        raise ValueError(f"{key!r} is not a top-level key of a vehicle file")
    FILE_FORMS[key] = reader


def _loads_configuration(config, roll, data: dict, source: str):
    """A vehicle file of a configuration other than AIRTRANS (see :func:`load_parameters`)."""
    from .configurations import (
        CONFIGURATION_PRESETS,
        ConfigurationParameters,
        configuration,
    )

    cfg = configuration(config)
    preset_name = data.pop("preset", "none")
    if not isinstance(preset_name, str):
        raise ParameterError("preset", f"must be a string, got {preset_name!r}")
    base = None
    if preset_name != "none":
        base = preset(preset_name)
        if getattr(base, "configuration", "airtrans") != cfg.name:
            fits = [n for n, f in CONFIGURATION_PRESETS.items()
                    if f().configuration == cfg.name]
            raise ParameterError(
                "preset", f"{preset_name!r} is not a {cfg.name!r} vehicle; with configuration "
                          f"= {cfg.name!r} use preset = \"none\" or one of {', '.join(fits)}")
    if roll is None:
        if base is None:
            raise ParameterError("roll", f"missing; configuration {cfg.name!r} needs roll = "
                                         "true or false next to it")
        roll = base.roll
    if not isinstance(roll, bool):
        raise ParameterError("roll", f"must be true or false, got {roll!r}")
    vehicle = data.pop("vehicle", {})
    if not isinstance(vehicle, dict):
        raise ParameterFileError(f"{source}: 'vehicle' must be a table [vehicle], "
                                 f"got {vehicle!r}")
    for key in data:
        if key not in _CONFIGURATION_TABLES:
            raise ParameterFileError(
                f"{source}: table [{key}] does not apply to configuration {cfg.name!r}; "
                f"allowed: {', '.join([*_TOP_KEYS, *_CONFIGURATION_TABLES])}")
    keys = cfg.all_keys(roll)
    values = {k: v for k, v in (base.values.items() if base is not None else ())
              if k in keys}
    values.update(vehicle)
    same = base is not None and not vehicle and roll == base.roll
    made_up = base is not None and base.made_up
    name = preset_name if same else "custom"
    if made_up and not same:   # the user's file, based on the made-up preset
        from .configurations import MADE_UP_NOTE

        own = "custom" if source.startswith("<") else Path(source).name
        name = f"{own} (from {preset_name}: {MADE_UP_NOTE})"
    params = ConfigurationParameters(cfg.name, roll, values, name=name, made_up=made_up)
    for key, value in data.items():
        params = extra_tables()[key].apply(params, value, base_preset=preset_name)
    return params


#: The law tables a bogie layout's vehicle file may have (the guidewheels' and the
#: tyres' laws, :func:`guideride.model.laws.table_nonlinear_laws`).
_CONFIGURATION_TABLES = ("guidewheel", "tyre")


def dumps_toml(params: VehicleParameters) -> str:
    """Write a parameter set as TOML, ``preset = "none"``, SI with units.

    Parameters
    ----------
    params : VehicleParameters
        The set to write (its registered extra tables too).

    Notes
    -----
    Every float is written with ``repr`` so that reading the text back gives
    the identical set. Each vehicle key is followed by a comment saying what it is
    (its description in :data:`VEHICLE_KEYS`).
    """
    if hasattr(params, "configuration"):
        text = params.to_toml()
        if params.laws is not None:
            for name in _CONFIGURATION_TABLES:
                text += "\n" + "\n".join(extra_tables()[name].dump(params)) + "\n"
        return text
    lines = [
        "# guideride parameter file (SI units). Read with guideride.load_parameters().",
        'preset = "none"',
        "",
        "[vehicle]",
    ]
    for key, spec in VEHICLE_KEYS.items():
        v = format_si(getattr(params, key), spec.dimension)
        line = f"{key} = {v!r}" if isinstance(v, float) else f'{key} = "{v}"'
        lines.append(f"{line}  # {spec.doc}")  # what the key is, from the table
    for _name, table in extra_tables().items():
        lines.extend(["", *table.dump(params)])
    return "\n".join(lines) + "\n"


def resolve(params: VehicleParameters | None = None, *, preset_name: str | None = None,
            params_file: str | os.PathLike | None = None, **overrides) -> VehicleParameters:
    """Resolve a parameter set the way every CLI command does.

    Precedence: ``params`` object, else ``params_file``, else ``preset_name``
    (default ``"airtrans"``); then ``overrides`` (e.g. ``V="30 ft/s"``).

    Parameters
    ----------
    params : VehicleParameters, optional
        A parameter set to start from.
    preset_name : str, optional
        A key of :data:`PRESETS`.
    params_file : str or os.PathLike, optional
        A TOML parameter file.
    **overrides
        Vehicle keys with SI numbers or unit strings; ``None`` values are ignored.
    """
    if params is None:
        if params_file is not None:
            params = load_parameters(params_file)
        else:
            params = preset(preset_name or "airtrans")
    overrides = {k: v for k, v in overrides.items() if v is not None}
    if overrides:
        params = params.replace(**overrides)
    return params


__all__ = [
    "G_STANDARD",
    "VEHICLE_KEYS",
    "VehicleParameters",
    "airtrans",
    "PRESETS",
    "preset",
    "load_parameters",
    "loads_parameters",
    "dumps_toml",
    "resolve",
]
