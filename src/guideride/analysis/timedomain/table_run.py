"""The time domain of a vehicle configuration other than AIRTRANS (the bogie layouts).

The equations of motion are those of the element table (:class:`NonlinearModel` on
the layout's table: the ``[guidewheel]`` law with preload and contact loss on the
guidewheels, the ``[tyre]`` laws on the axles), integrated with the classical
fixed-step Runge-Kutta method of the compiled kernel
(:func:`guideride._kernels.rk4.run_steps`, the one integrator of the package). The
tyres' relaxation length ``sigma`` gives each
tyre element a lag state, ``s_lag' = (V / sigma) (s - s_lag)``, whose value the law
sees. Each guidance input follows its wall (or the beam) delayed by its station:
the input at station ``x_i`` reads the profile at ``s = V t - (x_1 - x_i)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import ModelError, ParameterError
from ...model.equations import NonlinearModel
from ...model.laws import GuidewheelLaw, gate_forces, table_nonlinear_laws

__all__ = ["TableRun", "simulate_table", "guidewheel_elements", "state_units"]

#: The most steps one run may take.
MAX_TABLE_STEPS = 2_000_000


@dataclass(frozen=True, repr=False, eq=False)
class TableRun:
    """The time history of a bogie layout's run.

    Attributes
    ----------
    t : ndarray, shape (R,)
        Times [s].
    y : ndarray, shape (R,)
        Lateral acceleration (specific force) at the seat [m/s^2].
    states : ndarray, shape (R, 2 n)
        Coordinates and rates [m, rad, m/s, rad/s].
    inputs : ndarray, shape (R, m)
        Guidance inputs [m].
    guidewheel_force : ndarray, shape (R, W)
        Contact force of each guidewheel [N] (compression positive).
    state_names, input_names, wheel_names : tuple of str
        The names of the columns.
    configuration : str
        The vehicle's configuration.
    dt : float
        The step [s].
    laws : str
        ``"nonlinear"`` or ``"linear"``.
    state_units : tuple of str
        The unit of each state (``m``, ``rad``, ``m/s``, ``rad/s``, from the coordinates'
        kinds); empty where unknown.
    meta : dict
        The run's labels: ``vehicle``, ``V_m_s`` [m/s], ``ell_m`` [m], ``input``
        (the profile's name).
    """

    t: np.ndarray
    y: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    guidewheel_force: np.ndarray
    state_names: tuple
    input_names: tuple
    wheel_names: tuple
    configuration: str
    dt: float
    laws: str
    state_units: tuple = ()
    meta: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        return (f"TableRun: {self.configuration}, {self.laws} laws, {self.t.size} samples, "
                f"dt = {self.dt:.3g} s, peak |y| {self.peak_y:.4g} m/s^2")

    @property
    def peak_y(self) -> float:
        """Largest |y| [m/s^2]."""
        return float(np.max(np.abs(self.y)))

    @property
    def peak_t(self) -> float:
        """When |y| is largest [s]."""
        return float(self.t[int(np.argmax(np.abs(self.y)))])

    @property
    def rms_y(self) -> float:
        """r.m.s. of y [m/s^2]."""
        return float(np.sqrt(np.mean(self.y ** 2)))

    @property
    def min_guidewheel_force(self) -> float:
        """The smallest guidewheel contact force of the run [N]."""
        return float(np.min(self.guidewheel_force))

    @property
    def contact_lost(self) -> bool:
        """Whether a guidewheel left its wall (or the beam) at some time."""
        return bool(np.any(self.guidewheel_force <= 0.0))

    def summary(self) -> dict:
        """The run's numbers, JSON-ready."""
        return {"configuration": self.configuration, "model": self.laws, "dt_s": self.dt,
                "duration_s": float(self.t[-1]), "peak_y_m_s2": self.peak_y,
                "peak_t_s": self.peak_t, "rms_y_m_s2": self.rms_y,
                "min_guidewheel_force_N": self.min_guidewheel_force,
                "contact_lost": self.contact_lost, "samples": int(self.t.size)}

    def plot(self, ax=None, *, what: str = "y", states=(), label: str | None = None):
        """Plot the run against time; returns the axes.

        Parameters
        ----------
        ax : matplotlib axes, optional
            Where to draw; default a new pyplot figure.
        what : {"y", "guidewheel_force"}
            The seat's lateral acceleration, or the guidewheels' contact forces.
        states : sequence of str
            With ``what="y"``: coordinates (:attr:`state_names`) on a right axis.
        label : str, optional
            Legend label of ``y``.
        """
        from ...plotting import plot_table_run

        return plot_table_run(self, ax, what=what, states=states, label=label)

    def to_xarray(self):
        """The history as an ``xarray.Dataset`` on the dimension ``time`` [s], one variable
        per column as the AIRTRANS run's (:meth:`guideride.analysis.timedomain.history.
        TimeHistory.to_xarray`), each with a ``units`` attribute: ``y`` [m/s^2], every
        state by its name (``y_c`` [m], ``psi_c`` [rad], ``y_c_dot`` [m/s], ...), every
        guidance input by its name (``u1l`` ... [m]), each guidewheel's contact force
        ``F_<wheel>`` [N] and flag ``contact_<wheel>``; the configuration, the laws, the
        step and :attr:`meta` as attributes, ``state_names`` (the states in order) and
        ``state_variables`` (their variables: a name taken already, such as a model
        file's coordinate ``y``, gets the prefix ``state_`` or ``input_``).

        Examples
        --------
        >>> from guideride.analysis.timedomain import profiles as pr
        >>> from guideride.vehicle.configurations import generic_bogie_centre
        >>> run = simulate_table(generic_bogie_centre(), pr.step(0.002, walls="left"),
        ...                      duration=0.05)
        >>> ds = run.to_xarray()
        >>> ds["psi_c"].attrs["units"], ds["y_1_dot"].attrs["units"], ds["F_k_g_1l"].attrs
        ('rad', 'm/s', {'units': 'N', 'long_name': 'guidewheel k_g_1l contact force'})
        """
        import xarray as xr

        units = self.state_units or ("",) * len(self.state_names)
        ds = xr.Dataset(coords={"time": ("time", self.t, {"units": "s"})})
        ds["y"] = ("time", self.y, {
            "units": "m/s^2", "long_name": "lateral acceleration (specific force) at the "
            f"seat, ell = {self.meta.get('ell_m', float('nan')):.6g} m"})
        used = {"time", "y"} | {f"{k}_{w}" for k in ("F", "contact") for w in self.wheel_names}

        def own(name, kind):  # a model file may name a coordinate "y" or "time"
            var = name if name not in used else f"{kind}_{name}"
            used.add(var)
            return var

        states = []
        for j, (name, unit) in enumerate(zip(self.state_names, units, strict=True)):
            states.append(own(name, "state"))
            ds[states[-1]] = ("time", self.states[:, j], {
                **({"units": unit} if unit else {}), "long_name": f"state {name}"})
        for j, name in enumerate(self.input_names):
            ds[own(name, "input")] = ("time", self.inputs[:, j], {
                "units": "m", "long_name": f"guidance input {name} (wall or beam), "
                                           "positive left"})
        for j, w in enumerate(self.wheel_names):
            ds[f"F_{w}"] = ("time", self.guidewheel_force[:, j], {
                "units": "N", "long_name": f"guidewheel {w} contact force"})
        for j, w in enumerate(self.wheel_names):
            ds[f"contact_{w}"] = ("time", (self.guidewheel_force[:, j] > 0).astype(np.int8),
                                  {"units": "1", "flag_values": "0 1"})
        ds.attrs.update({"configuration": self.configuration, "laws": self.laws,
                         "dt_s": self.dt, "state_names": " ".join(self.state_names),
                         "state_variables": " ".join(states),
                         **{k: v for k, v in self.meta.items() if v is not None}})
        return ds

    def to_netcdf(self, path):
        """Write :meth:`to_xarray` as NetCDF, atomically (:func:`guideride._io.write_netcdf`).

        Parameters
        ----------
        path : str or os.PathLike
            The file.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from ..._io import write_netcdf

        return write_netcdf(self.to_xarray(), path)

    def save_plot(self, path, *, title: str | None = None):
        """Write the run's figure (:func:`guideride.plotting.timedomain.save_table_run_figure`: the
        seat's acceleration and the guidewheels' forces against time), atomically.

        Parameters
        ----------
        path : str or os.PathLike
            ``.png``, ``.pdf``, ``.svg``, ...
        title : str, optional
            The figure's title.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        from ...plotting.timedomain import save_table_run_figure

        return save_table_run_figure(self, path, title=title)


def state_units(table) -> list:
    """The unit of each state of a table (coordinates, then rates): ``m``, ``rad``,
    ``m/s``, ``rad/s`` from the coordinates' kinds.

    Parameters
    ----------
    table : ElementTable
        The layout's table.

    Returns
    -------
    list of str

    Examples
    --------
    >>> from guideride.model.table import element_table
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> state_units(element_table(generic_bogie_side()))[:2]
    ['m', 'rad']
    """
    from ...model.model_file import COORDINATE_KINDS

    unit = [COORDINATE_KINDS.get(k, "1") for k in table.kinds]
    return unit + [f"{u}/s" for u in unit]


def _inputs_at(profiles, table, V: float, t) -> np.ndarray:
    """The guidance inputs (R, m) at the times ``t`` (R,): the input at station ``x_i``
    reads its wall (or the beam) at ``s = V t - (x_1 - x_i)``."""
    x = np.asarray(table.input_stations)
    lag = x[0] - x
    t = np.asarray(t, dtype=float)
    out = np.empty((t.size, x.size))
    for i, side in enumerate(table.input_sides):
        prof = profiles.right if side == "right" else profiles.left
        out[:, i] = prof(V * t - lag[i])
    return out


def simulate_table(params, profiles, *, duration: float, dt: float | None = None,
                   laws: str = "nonlinear", save_every: int = 1) -> TableRun:
    """Run a bogie layout over wall (or beam) profiles.

    The model is packed by :func:`guideride.analysis.timedomain.table_pack.pack_table` and
    integrated by the one compiled RK4, :func:`guideride._kernels.rk4.run_steps`
    (through :mod:`guideride._kernels.route`, one vehicle, at the constant speed
    ``V``). A guidewheel damper acts only while its wheel is in contact
    (:attr:`~guideride.model.elements.ElementTable.contact_gate`, with a nonlinear
    guidewheel law): the kernel's contact gate.

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle (a bogie layout, or a model file's).
    profiles : WallProfiles
        The inputs (:mod:`guideride.analysis.timedomain.profiles`); a layout guided by a
        centre beam reads the beam from the ``left`` profile.
    duration : float
        Simulated time [s] (> 0).
    dt : float, optional
        Step [s]; default from the fastest eigenvalue of the linear model and the
        tyres' relaxation (at most 1 ms).
    laws : {"nonlinear", "linear"}
        The element laws.
    save_every : int
        Keep every ``save_every``-th step.

    Returns
    -------
    TableRun

    Examples
    --------
    >>> from guideride.analysis.timedomain import profiles as pr
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> run = simulate_table(generic_bogie_centre(), pr.step(0.005, walls="left"),
    ...                      duration=0.2)
    >>> run.contact_lost, run.states.shape[1]
    (False, 14)
    """
    from ..._kernels import route as _kr
    from .table_pack import pack_table

    nm = NonlinearModel(params, laws)
    t_ = nm.table
    n, E = t_.n, t_.E
    T, save_every = _run_length(duration, save_every)
    V = params.V
    cm = pack_table(nm)
    nl = cm.nl
    rate = V / np.asarray(cm.sig, dtype=float) if nl else np.zeros(1)
    lin = nm.linearize()
    dt, steps = _step(lin, dt, float(np.max(rate)) if nl else 0.0, T)
    # the static equilibrium for the inputs at t = 0 (the linear stiffness, the laws'
    # forces at the inputs' arguments)
    groups = {}
    for e, law in enumerate(t_.laws):
        groups.setdefault(law, []).append(e)
    s0 = t_.a_u @ _inputs_at(profiles, t_, V, [0.0])[0] + nm.arg_offset
    nx = 2 * n + nl
    x = np.zeros(nx)
    if np.any(s0 != 0.0):
        F0 = np.empty(E)
        for k, idx in groups.items():
            F0[idx] = nm.laws[k].force(s0[idx])
        if t_.contact_gate is not None:
            gate_forces(t_, nm.laws, s0, F0)
        x[:n] = np.linalg.solve(lin.K, t_.b @ F0 + nm.external_force)
        if nl:
            lagged = np.nonzero(cm.lag_of >= 0)[0]
            x[2 * n + cm.lag_of[lagged]] = (t_.a_z @ x[:n] + s0)[lagged]
    # the stage inputs: each step's start, middle and end, as t = k dt
    ta = np.arange(steps) * dt
    tm = ta + 0.5 * dt
    tb = ta + dt
    u_st = np.stack([_inputs_at(profiles, t_, V, tt) for tt in (ta, tm, tb)], axis=1)
    ones = np.ones((steps, 3))
    rate_st = np.broadcast_to(rate, (steps, 3, rate.size))
    no_off, no_acc = np.zeros((1, 3, E)), np.zeros((1, 3, n))
    keep = np.arange(steps + 1) % save_every == 0
    rec_slot = np.where(keep, np.cumsum(keep) - 1, -1).astype(np.int64)
    R = int(keep.sum())
    X, _, status = _kr.rk4(x, np.full(steps, dt), u_st, ones, rate_st, no_off, no_acc,
                           rec_slot, R, *cm.args)
    if status:
        raise ModelError(f"the state became non-finite at t = {status * dt:.4g} s: the "
                         "inputs are too large for the model, or dt too long")
    k_rec = np.nonzero(keep)[0]
    ts = k_rec * dt
    U = _inputs_at(profiles, t_, V, ts)
    D, S, _ = _kr.evaluate(X, U, np.ones(R), np.broadcast_to(rate, (R, rate.size)),
                           np.zeros((1, E)), np.zeros((1, n)), *cm.args)
    pz, pv, pa = t_.passenger
    ell_row = params.ell * np.asarray(t_.ell_row)
    Y = X[:, :n] @ pz + X[:, n:2 * n] @ pv + D[:, n:2 * n] @ (pa + ell_row)
    wheels, wheel_forces = _wheels(params, nm, groups)
    W = wheel_forces(S)
    meta = {"vehicle": getattr(params, "name", None), "V_m_s": float(V),
            "ell_m": float(params.ell), "input": getattr(profiles, "name", None)}
    return TableRun(t=ts, y=Y, states=np.ascontiguousarray(X[:, :2 * n]), inputs=U,
                    guidewheel_force=W,
                    state_names=tuple(t_.coordinates) + tuple(f"{c}_dot" for c in
                                                                t_.coordinates),
                    input_names=t_.inputs, wheel_names=tuple(t_.names[e] for e in wheels),
                    configuration=t_.configuration, dt=dt, laws=laws,
                    state_units=tuple(state_units(t_)), meta=meta)


def _run_length(duration, save_every) -> tuple[float, int]:
    """The checked duration [s] and ``save_every``."""
    T = float(duration)
    if not (np.isfinite(T) and T > 0):
        raise ParameterError("duration", f"must be > 0 s, got {duration!r}")
    save_every = int(save_every)
    if save_every < 1:
        raise ParameterError("save_every", f"must be an integer >= 1, got {save_every!r}")
    return T, save_every


def _step(lin, dt, rate_max: float, T: float) -> tuple[float, int]:
    """The step [s] (default from the fastest eigenvalue and the tyres' relaxation
    ``rate_max`` [1/s], at most 1 ms) and the number of steps of a run of ``T`` [s]."""
    if dt is None:
        lam = float(np.max(np.abs(lin.poles())))
        dt = min([1e-3, 0.5 / lam] + ([0.2 / rate_max] if rate_max > 0 else []))
    dt = float(dt)
    if not (np.isfinite(dt) and dt > 0):
        raise ParameterError("dt", f"must be > 0 s, got {dt!r}")
    steps = int(np.ceil(T / dt - 1e-9))
    if steps > MAX_TABLE_STEPS:
        raise ParameterError("duration", f"{steps} steps of {dt:.3g} s; at most "
                                         f"{MAX_TABLE_STEPS}: shorten the run")
    return dt, steps


def guidewheel_elements(params, nm):
    """The guidewheel elements of a layout's model and the function of the element
    arguments ``S`` (..., E) that gives their contact forces [N] (compression positive).

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle.
    nm : NonlinearModel
        Its model (nonlinear or linear laws).

    Examples
    --------
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> p = generic_bogie_centre()
    >>> wheels, forces = guidewheel_elements(p, NonlinearModel(p, "linear"))
    >>> wheels.size, forces(np.zeros(27)).shape
    (8, (8,))
    """
    groups = {}
    for e, law in enumerate(nm.table.laws):
        groups.setdefault(law, []).append(e)
    return _wheels(params, nm, groups)


def _wheels(params, nm, groups):
    """The guidewheel elements (every group whose nonlinear law is a guidewheel's: k_g
    of the bogie layouts, a model file's [law.<group>] of type guidewheel) and the
    function of the arguments ``S`` (..., E) that gives their contact forces [N]."""
    t_ = nm.table
    own = table_nonlinear_laws(params, t_)
    wheel_groups = [k for k in groups if isinstance(own.get(k), GuidewheelLaw)]
    wheels = np.array(sorted(e for k in wheel_groups for e in groups[k]), dtype=int)

    def wheel_forces(S):
        S = np.asarray(S, dtype=float)
        out = np.empty(S.shape[:-1] + (wheels.size,))
        for j, e in enumerate(wheels):
            law = nm.laws[t_.laws[e]]
            if isinstance(law, GuidewheelLaw):
                out[..., j] = law.wheel_force(S[..., e])
            else:  # linear laws: the spring about the preloaded wheel's nominal force
                out[..., j] = own[t_.laws[e]].nominal_force - float(law.slope(0.0)) * S[..., e]
        return out

    return wheels, wheel_forces

