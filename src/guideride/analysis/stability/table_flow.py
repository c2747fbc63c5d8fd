"""Speed ramps and limit cycles of a layout other than AIRTRANS (the bogie layouts, a
roll vehicle, a model file): its element table on the compiled RK4.

:class:`TablePlant` packs the layout's :class:`~guideride.model.equations.NonlinearModel`
(its own laws: :func:`guideride.model.laws.table_nonlinear_laws`, the guidewheels'
contact gate, the tyres' relaxation lag) with
:func:`guideride.analysis.timedomain.table_pack.pack_table`, as
:func:`guideride.analysis.timedomain.simulate_table` and the table routes do, and
steps it with the one compiled RK4 (:func:`guideride._kernels.route.rk4`, on
:func:`guideride._kernels.rk4.run_steps`) on a straight, smooth guideway (every
input 0). The speed enters the way a route's varying speed does: the model is packed
at a reference speed ``V_ref``, the slip terms ``c/V`` are scaled by ``V_ref / V(t)``
and the lag rates are ``V(t) / sigma`` at every RK4 stage. A layout whose table
depends on the speed otherwise (a model file's gain written with ``V``) cannot run a
ramp, and is refused (:meth:`TablePlant.check_speed_form`).

Everything about the linearization is taken from the same compiled right-hand side:
:meth:`TablePlant.jacobian` is its central-difference Jacobian at the equilibrium
(exact for the linear laws up to round-off; with the lag states where the tyres
lag), so the ramp's modes, the limit cycles' section and the integration are one
model. :class:`TableFlow` is the flow of :mod:`.limit_cycles` (``run``, ``extras``,
``mode_shape``) at one speed.
"""

from __future__ import annotations

import math

import numpy as np

from ..._kernels import route as _kr
from ...errors import ModelError, ParameterError

__all__ = ["TablePlant", "TableFlow"]

#: Most records kept per member of one run (every k-th step beyond).
MAX_RECORDS = 200_000


class TablePlant:
    """A layout's element table packed for the compiled RK4 at the reference speed
    ``params.V``, on a straight, smooth guideway.

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle (its ``V`` is the reference speed).
    laws : {"nonlinear", "linear"}
        The element laws: the table's own (guidewheel preload and contact loss, tyre
        saturation and relaxation), or every law at its slope.
    dof : int
        6 (a table has its own coordinates; 4, the AIRTRANS's rigid steering links, is
        refused).

    Examples
    --------
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> pl = TablePlant(generic_bogie_side(), "linear")
    >>> pl.n, pl.nx, pl.names[:2]
    (7, 14, ('y_c', 'psi_c'))
    """

    def __init__(self, params, laws: str = "nonlinear", dof: int = 6):
        from ...model.equations import NonlinearModel
        from ..timedomain.table_pack import pack_table

        if laws not in ("nonlinear", "linear"):
            raise ParameterError("model", f"must be nonlinear or linear, got {laws!r}")
        self.params, self.laws = params, laws
        self.model = NonlinearModel(params, laws, dof=dof)  # refuses dof 4
        self.pack = cm = pack_table(self.model)
        t = self.model.table
        self.table = t
        self.n, self.nl = cm.n, cm.nl
        self.nx = 2 * cm.n + cm.nl
        self.V_ref = float(cm.V_ref)
        lagged = [t.names[e] for e in range(t.E) if cm.lag_of[e] >= 0]
        order = np.argsort([cm.lag_of[t.names.index(nm)] for nm in lagged])
        self.names = (tuple(t.coordinates) + tuple(f"{c}_dot" for c in t.coordinates)
                      + tuple(f"lag_{lagged[i]}" for i in order))
        self.m = len(t.inputs)

    # ------------------------------------------------------------------
    def check_speed_form(self) -> None:
        """Refuse a table whose speed dependence is more than the slip terms' ``1/V``
        (what a varying speed scales): the table at ``2 V`` must differ from the one at
        ``V`` only in those entries, by exactly one half.

        Raises
        ------
        ParameterError
            A gain, mass or argument row that changes with the speed otherwise.

        Examples
        --------
        >>> from guideride.vehicle.configurations import generic_bogie_centre
        >>> TablePlant(generic_bogie_centre()).check_speed_form()
        """
        from ...model.table import element_table

        p = self.params
        a = self.table
        b = element_table(p.replace(V=2.0 * float(p.V)))
        Av, Av2 = np.asarray(a.a_v, float), np.asarray(b.a_v, float)
        changed = Av2 != Av
        same = (np.array_equal(np.asarray(a.a_z), np.asarray(b.a_z))
                and np.array_equal(np.asarray(a.a_u), np.asarray(b.a_u))
                and np.array_equal(np.asarray(a.b), np.asarray(b.b))
                and np.array_equal(np.asarray(a.mass), np.asarray(b.mass))
                and a.law_gains() == b.law_gains()
                and np.allclose(Av2[changed], 0.5 * Av[changed], rtol=1e-12, atol=0.0))
        if not same:
            raise ParameterError(
                "ramp", f"configuration {a.configuration!r}: its element table depends on "
                        "the speed other than through 1/V slip terms (a gain or row written "
                        "with V), which a varying speed cannot follow; use --limit-cycles "
                        "at fixed speeds")

    def drive(self, V):
        """``fac = V_ref / V`` (...,) and the lag rates ``V / sigma`` (..., nl) [1/s] (one
        zero column without lags).

        Parameters
        ----------
        V : array_like, shape (...,)
            Speeds [m/s], > 0.
        """
        V = np.asarray(V, dtype=float)
        fac = self.V_ref / V
        if self.nl:
            rate = V[..., None] / np.asarray(self.pack.sig, dtype=float)
        else:
            rate = np.zeros(V.shape + (1,))
        return fac, np.ascontiguousarray(rate)

    def evaluate(self, X, V):
        """Derivatives ``D`` (R, nx), element arguments ``S`` (R, E) and forces (R, E)
        (every input 0), from the compiled right-hand side.

        Parameters
        ----------
        X : array_like, shape (R, nx)
            States [m, rad, m/s, rad/s; the lags m or rad].
        V : float or array_like, shape (R,)
            Speeds [m/s].
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        V = np.broadcast_to(np.asarray(V, dtype=float), (X.shape[0],))
        fac, rate = self.drive(V)
        return _kr.evaluate(X, np.zeros((X.shape[0], self.m)), np.ascontiguousarray(fac), rate,
                            np.zeros((1, self.pack.E)), np.zeros((1, self.n)),
                            *self.pack.args)

    def equilibrium(self, V: float) -> np.ndarray:
        """The straight-guideway equilibrium state (nx,): 0 where the right-hand side
        vanishes there (a symmetric layout), else found by Newton on the coordinates
        (the rates 0, each lag at its static argument).

        Parameters
        ----------
        V : float
            Speed [m/s].

        Raises
        ------
        ModelError
            No equilibrium found.
        """
        x = np.zeros(self.nx)
        if np.all(self.evaluate(x, V)[0][0] == 0.0):
            return x
        from scipy.optimize import root

        def f(z):
            xx = np.zeros(self.nx)
            xx[: self.n] = z
            if self.nl:  # each lag at its static argument
                xx[2 * self.n:] = self._static_lags(xx, V)
            return self.evaluate(xx, V)[0][0, self.n:2 * self.n]

        sol = root(f, np.zeros(self.n), method="hybr", options={"xtol": 1e-15})
        a0 = float(np.max(np.abs(f(np.zeros(self.n)))))
        if not float(np.max(np.abs(f(sol.x)))) <= 1e-8 * max(1.0, a0):
            raise ModelError("no straight-guideway equilibrium found for the layout")
        x[: self.n] = sol.x
        if self.nl:
            x[2 * self.n:] = self._static_lags(x, V)
        return x

    def _static_lags(self, x, V):
        xx = np.array(x, dtype=float)
        xx[2 * self.n:] = 0.0
        D = self.evaluate(xx, V)[0][0]
        _, rate = self.drive(np.array([V]))
        return D[2 * self.n:] / rate[0]

    def jacobian(self, V: float, x=None, rel: float = 1e-7) -> np.ndarray:
        """The Jacobian (nx, nx) of the compiled right-hand side, by central
        differences (one batch).

        Parameters
        ----------
        V : float
            Speed [m/s].
        x : array_like, shape (nx,), optional
            The state; default the equilibrium.
        rel : float
            Each perturbation relative to ``max(1, |x_j|)``.

        Examples
        --------
        >>> from guideride.vehicle.configurations import generic_bogie_side
        >>> pl = TablePlant(generic_bogie_side(), "linear")
        >>> A = pl.model.linearize().A
        >>> bool(np.allclose(pl.jacobian(15.0), A, rtol=1e-6, atol=1e-6 * abs(A).max()))
        True
        """
        x0 = self.equilibrium(V) if x is None else np.asarray(x, dtype=float)
        h = rel * np.maximum(1.0, np.abs(x0))
        X = np.repeat(x0[None, :], 2 * self.nx, axis=0)
        i = np.arange(self.nx)
        X[i, i] += h
        X[self.nx + i, i] -= h
        D = self.evaluate(X, np.full(2 * self.nx, float(V)))[0]
        return ((D[: self.nx] - D[self.nx:]) / (2.0 * h[:, None])).T

    def step(self, speeds) -> float:
        """An RK4 step [s]: at most 1 ms, 0.5 / the largest eigenvalue modulus, 0.2 /
        the largest lag rate (as :func:`~guideride.analysis.timedomain.simulate_table`).

        Parameters
        ----------
        speeds : sequence of float
            The speeds of the run [m/s] (the slip terms' ``c/V`` at the lowest, the
            lags' ``V/sigma`` at the highest are checked).
        """
        lam = max(float(np.max(np.abs(np.linalg.eigvals(self.jacobian(v)))))
                  for v in (min(speeds), max(speeds)))
        h = min(1e-3, 0.5 / lam) if lam > 0 else 1e-3
        if self.nl:
            h = min(h, 0.2 / float(np.max(self.drive(np.array([max(speeds)]))[1])))
        return h

    def run(self, x0, h, V_st, *, every: int = 1):
        """Classical RK4 on the compiled kernel; returns the states after every
        ``every``-th step, the initial and the last one (R, nx), and the last state
        (nx,).

        Parameters
        ----------
        x0 : array_like, shape (nx,)
            The initial state.
        h : ndarray, shape (K,)
            The steps [s].
        V_st : ndarray, shape (K, 3)
            The speed at each step's start, middle and end [m/s].
        every : int
            Record every ``every``-th step.

        Raises
        ------
        ModelError
            The state became non-finite.
        """
        K = int(h.size)
        fac, rate = self.drive(V_st)
        keep = np.arange(K + 1) % every == 0
        keep[-1] = True
        slot = np.where(keep, np.cumsum(keep) - 1, -1).astype(np.int64)
        X, x_end, status = _kr.rk4(np.asarray(x0, dtype=float), np.ascontiguousarray(h),
                                   np.zeros((K, 3, self.m)), np.ascontiguousarray(fac), rate,
                                   np.zeros((1, 3, self.pack.E)), np.zeros((1, 3, self.n)),
                                   slot, int(keep.sum()), *self.pack.args)
        if status:
            raise ModelError(f"the state became non-finite after {status - 1} RK4 steps "
                             "(the motion grew without bound)")
        return X, x_end

    def outputs(self, X, V) -> dict:
        """The passenger's lateral acceleration ``y`` (R,) [m/s^2], each guidewheel's
        contact force ``guidewheel_force`` (R, W) [N] and ``wheel_names``.

        Parameters
        ----------
        X : array_like, shape (R, nx)
            States.
        V : float or array_like, shape (R,)
            Speeds [m/s].
        """
        from ..timedomain.table_run import guidewheel_elements

        D, S, _ = self.evaluate(X, V)
        n = self.n
        pz, pv, pa = (np.asarray(r, dtype=float) for r in self.table.passenger)
        ell_row = float(self.params.ell) * np.asarray(self.table.ell_row, dtype=float)
        y = X[:, :n] @ pz + X[:, n:2 * n] @ pv + D[:, n:2 * n] @ (pa + ell_row)
        wheels, wheel_forces = guidewheel_elements(self.params, self.model)
        return {"y": y, "guidewheel_force": wheel_forces(S),
                "wheel_names": tuple(self.table.names[e] for e in wheels)}


class TableFlow:
    """A layout at one speed on a straight, smooth guideway: the flow of
    :func:`.limit_cycles.find_cycles` for an element table (the batch's members one
    compiled run each).

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle at its speed ``V``.
    laws : {"nonlinear", "linear"}
        The element laws.
    dof : int
        6 (as :class:`TablePlant`).

    Examples
    --------
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> fl = TableFlow(generic_bogie_centre().replace(V=10.0))
    >>> fl.nx, fl.names[-1]
    (14, 'phi_c')
    """

    def __init__(self, params, laws: str = "nonlinear", dof: int = 6):
        from ..timedomain.steplimit import nice_step

        self.plant = pl = TablePlant(params, laws, dof)
        self.params, self.laws = params, laws
        self.V = float(params.V)
        self.n, self.nx, self.names = pl.n, pl.nx, tuple(pl.table.coordinates)
        self.x_eq = pl.equilibrium(self.V)
        self.h = nice_step(min(1e-3, 0.1 * 2.8 / float(np.max(np.abs(
            np.linalg.eigvals(pl.jacobian(self.V, self.x_eq)))))))

    def run(self, X0, T: float, *, step: float | None = None):
        """Integrate for ``T``: record times (R,) [s], states (R, nx, N).

        Parameters
        ----------
        X0 : array_like, shape (nx, N)
            The initial states (each column one compiled run).
        T : float
            Duration [s].
        step : float, optional
            The largest step [s]; default :attr:`h`.
        """
        X0 = np.asarray(X0, dtype=float)
        h0 = self.h if step is None else step
        m = max(1, int(math.ceil(T / h0 - 1e-9)))
        hs = np.full(m, T / m)
        V_st = np.full((m, 3), self.V)
        out = np.empty((m + 1,) + X0.shape)
        for j in range(X0.shape[1]):
            out[:, :, j], _ = self.plant.run(X0[:, j], hs, V_st)
        return np.arange(m + 1) * (T / m), out

    def extras(self, X0, T: float) -> dict:
        """Half peak-to-peak over one run: ``passenger_m_s2`` and ``guidewheel_force_n``
        (one per guidewheel), with ``guidewheel_force_min_n`` and ``guidewheel_names``.

        Parameters
        ----------
        X0 : array_like, shape (nx, 1)
            The start (a cycle's section state).
        T : float
            Duration [s] (its period).
        """
        _, R = self.run(X0, T)
        o = self.plant.outputs(R[:, :, 0], self.V)
        y, gw = o["y"], o["guidewheel_force"]
        return {"passenger_m_s2": float(0.5 * (y.max() - y.min())),
                "guidewheel_force_n": (0.5 * (gw.max(axis=0) - gw.min(axis=0))).tolist(),
                "guidewheel_force_min_n": gw.min(axis=0).tolist(),
                "guidewheel_names": list(o["wheel_names"])}

    def starts(self, D):
        """States (nx, N) about the equilibrium, each lag state at its static argument.

        Parameters
        ----------
        D : array_like, shape (2 n, N)
            Displacements and rates (a :meth:`mode_shape` of the linear laws, which
            have no lags).
        """
        D = np.asarray(D, dtype=float)
        X = np.repeat(self.x_eq[:, None], D.shape[1], axis=1)
        X[: 2 * self.n] += D[: 2 * self.n]
        if self.plant.nl:
            for j in range(X.shape[1]):
                X[2 * self.n:, j] = self.plant._static_lags(X[:, j], self.V)
        return X

    def mode_shape(self):
        """The real part of the least-damped oscillatory mode of the linearization at
        the equilibrium, scaled to a largest displacement of 1, and the index of that
        displacement (the section coordinate)."""
        lam, vec = np.linalg.eig(self.plant.jacobian(self.V, self.x_eq))
        osc = np.flatnonzero(lam.imag > 1e-9)
        if osc.size == 0:
            raise ParameterError("limit-cycles", f"the layout has no oscillatory mode at "
                                                 f"{self.V:g} m/s")
        k = osc[np.argmax(lam.real[osc])]
        v = vec[:, k]
        c = int(np.argmax(np.abs(v[: self.n])))
        v = v / v[c]
        return np.real(v), c
