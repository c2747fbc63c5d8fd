"""Limit cycles and their Floquet multipliers (the bifurcation diagram against speed,
which sweeps :func:`find_cycles` over the speeds, is in :mod:`.bifurcation`).

The search is brute force on a *flow*, an object that integrates a batch of states
for a time: :class:`RhsFlow` for any right-hand side ``f(x)`` (fixed-step RK4,
vectorized over the batch), :class:`VehicleFlow` for a vehicle on a straight, smooth
guideway at one speed (:func:`guideride.analysis.timedomain.simulate`, the compiled
RK4, the members of the batch an ensemble).

At one speed (:func:`find_cycles`)
----------------------------------
* Each start (a set of initial amplitudes, and the last state of the previous speed
  in a sweep) is integrated in blocks; on each block the Poincare section
  ``{q_c' = 0, q_c'' < 0}`` (the maxima of the section coordinate ``q_c``) is found,
  the state there interpolated between the records.
* The motion is *periodic* when the last three section points agree to ``rtol``
  (relative to the cycle's size) and so do the two last return times (the period
  ``T``); it has *died out* when its amplitude falls below ``1e-9`` of the start's
  (or of ``floor``); it is *unbounded* beyond ``ceiling``; otherwise, after
  ``max_time``, *unsettled* (its amplitude is still reported).
* Of a periodic motion the amplitude of each coordinate (half the peak-to-peak over
  one period), and for a vehicle those at the passenger (lateral acceleration) and
  of the guidewheel forces.

A periodic motion is then refined by Newton's method on the section (:func:`shoot`),
so that the cycle's amplitude does not carry the error ``rtol / (1 - |mu|)`` that the
periodicity test leaves where the multipliers are near 1.

Floquet multipliers
-------------------
The monodromy matrix ``M = d phi_T / d x`` at a section point ``x*`` is found by
central finite differences, ``M e_j = (phi_T(x* + h_j e_j) - phi_T(x* - h_j e_j)) /
(2 h_j)``, all ``2 nx + 1`` runs one batch. Its eigenvalues are the multipliers; one
is 1 (the flow's own direction, reported as ``trivial``); the cycle is stable when
every other has ``|mu| < 1``.

The Rayleigh oscillator, the test with an analytic answer
---------------------------------------------------------
One mass on a unit spring with a rate element whose law is
``F(v) = mu (v - v^3 / 3)`` (:class:`RayleighLaw`)::

    x'' + x = mu (x' - x'^3 / 3).

Averaging (``x = a cos t``, the energy fed per cycle ``int F(x') x' dt = pi a^2 mu
(1 - a^2 / 4)`` must vanish) gives the amplitude ``a = 2 + O(mu^2)`` and the period
``2 pi + O(mu^2)``. The product of the two multipliers is ``exp(int_0^T div f dt)``
(Liouville), with ``div f = F'(x') = mu (1 - x'^2)``; on the cycle ``x' = -2 sin t``,
so ``int_0^{2 pi} mu (1 - 4 sin^2 t) dt = -2 pi mu``. The trivial multiplier is 1,
so the other is::

    mu_2 = exp(-2 pi mu) (1 + O(mu^2)),

the first-order value that :func:`rayleigh` is checked against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ... import _deprecated
from ...errors import ModelError, ParameterError
from ...vehicle.parameters import VehicleParameters

__all__ = ["RayleighLaw", "RhsFlow", "VehicleFlow", "Cycle", "Outcome", "find_cycles",
           "monodromy", "shoot", "continue_cycle", "rayleigh"]


# ----------------------------------------------------------------------
# flows
@dataclass(frozen=True)
class RayleighLaw:
    """The rate law ``F(v) = mu (v - v^3 / 3)`` [N] of velocity ``v`` [m/s].

    Examples
    --------
    >>> law = RayleighLaw(0.1)
    >>> float(law.force(1.0)), float(law.slope(0.0))
    (0.06666666666666668, 0.1)
    """

    mu: float

    def force(self, v):
        """Force [N] at velocity ``v`` [m/s]."""
        v = np.asarray(v, dtype=float)
        return self.mu * (v - v ** 3 / 3.0)

    def slope(self, v=0.0):
        """dF/dv [N s/m] at ``v`` [m/s]."""
        v = np.asarray(v, dtype=float)
        return self.mu * (1.0 - v * v)


class RhsFlow:
    """The flow of ``x' = f(x)`` by fixed-step RK4, vectorized over a batch.

    Parameters
    ----------
    rhs : callable
        ``rhs(X) -> X'`` for ``X`` of shape (nx, N).
    n : int
        Number of coordinates (the state is ``(q, q')``, ``nx = 2 n``).
    h : float
        The largest step [s].
    names : sequence of str, optional
        The coordinates' names.

    Examples
    --------
    >>> fl = RhsFlow(lambda X: np.stack([X[1], -X[0]]), 1, 0.01)
    >>> t, X = fl.run(np.array([[1.0], [0.0]]), np.pi)
    >>> round(float(X[-1, 0, 0]), 6)
    -1.0
    """

    def __init__(self, rhs, n: int, h: float, names=None):
        self.rhs, self.n, self.h = rhs, int(n), float(h)
        self.names = tuple(names) if names is not None else tuple(f"q{i}" for i in range(n))

    @property
    def nx(self) -> int:
        return 2 * self.n

    def run(self, X0, T: float, *, step: float | None = None):
        """Integrate ``X0`` (nx, N) for ``T`` [s]: record times (R,), states (R, nx, N)."""
        h0 = self.h if step is None else step
        m = max(1, int(math.ceil(T / h0 - 1e-9)))
        h = T / m
        X = np.array(X0, dtype=float)
        out = np.empty((m + 1,) + X.shape)
        out[0] = X
        f = self.rhs
        for i in range(m):
            k1 = f(X)
            k2 = f(X + 0.5 * h * k1)
            k3 = f(X + 0.5 * h * k2)
            k4 = f(X + h * k3)
            X = X + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            out[i + 1] = X
        return np.arange(m + 1) * h, out

    def extras(self, X0, T: float) -> dict:
        """Amplitudes of the outputs beyond the states over one period (none here)."""
        return {}


class VehicleFlow:
    """A vehicle on a straight, smooth guideway at one speed, integrated by
    :func:`guideride.analysis.timedomain.simulate` (the batch an ensemble).

    Parameters
    ----------
    params : VehicleParameters
        The vehicle at its speed ``V``.
    laws : {"nonlinear", "linear"}
        The element laws (``"linear"``: every law at its slope).
    dof : {6, 4}
        Degrees of freedom.

    Examples
    --------
    >>> import guideride as gr
    >>> fl = VehicleFlow(gr.airtrans().replace(V=1.2))
    >>> fl.nx, fl.h
    (12, 0.001)
    """

    def __init__(self, params: VehicleParameters, laws: str = "nonlinear", dof: int = 6):
        from ...model.nonlinear import nonlinear_model
        from ..timedomain.profiles import WallProfiles, ZeroProfile
        from ..timedomain.steplimit import nice_step, rk4_step_limit
        from .ramp import LAW_GROUPS

        if laws not in ("nonlinear", "linear"):
            raise ParameterError("model", f"must be nonlinear or linear, got {laws!r}")
        self.params, self.laws, self.dof = params, laws, int(dof)
        self.model = nonlinear_model(params, self.dof,
                                     linear=LAW_GROUPS if laws == "linear" else (),
                                     curve=False)
        self.n = self.dof
        self.h = nice_step(min(1e-3, 0.1 * rk4_step_limit(self.model).dt))
        self.zero = WallProfiles(ZeroProfile(), ZeroProfile(), name="smooth")
        from ...model.table import STATE_NAMES_6

        self.names = STATE_NAMES_6 if self.dof == 6 else tuple(f"q{i}" for i in range(4))

    @property
    def nx(self) -> int:
        return 2 * self.n

    def _sim(self, X0, T, step, outputs):
        from ..timedomain.run import simulate

        X0 = np.asarray(X0, dtype=float)
        N = X0.shape[1]
        h = self.h if step is None else step
        m = max(1, int(math.ceil(T / h - 1e-9)))
        return simulate([self.model] * N, self.zero, duration=T, dt=T / m, x0=X0,
                        outputs=outputs, max_steps=50_000_000)

    def run(self, X0, T: float, *, step: float | None = None):
        """Integrate ``X0`` (nx, N) for ``T`` [s]: record times (R,), states (R, nx, N)."""
        th = self._sim(X0, T, step, ["states"])
        return th.t, th.states

    def extras(self, X0, T: float) -> dict:
        """Half peak-to-peak over ``T`` [s] from ``X0`` (nx, 1): ``passenger_m_s2`` and
        ``guidewheel_force_n`` (4, the four wheels)."""
        th = self._sim(X0, T, None, ["acceleration", "guidewheel_forces"])
        y = th.y[..., 0]
        gw = th.guidewheel_force[..., 0]
        return {"passenger_m_s2": float(0.5 * (y.max() - y.min())),
                "guidewheel_force_n": (0.5 * (gw.max(axis=0) - gw.min(axis=0))).tolist(),
                "guidewheel_force_min_n": gw.min(axis=0).tolist()}

    def mode_shape(self):
        """The real part of the least-damped oscillatory mode of the linearization at
        the straight-guideway equilibrium, scaled to a largest displacement of 1, and
        the index of that displacement (the section coordinate)."""
        lam, vec = np.linalg.eig(self.model.linearize().A)
        osc = np.flatnonzero(lam.imag > 1e-9)
        k = osc[np.argmax(lam.real[osc])]
        v = vec[:, k]
        c = int(np.argmax(np.abs(v[: self.n])))
        v = v / v[c]
        return np.real(v), c


# ----------------------------------------------------------------------
@dataclass
class Cycle:
    """One periodic motion found.

    Attributes
    ----------
    period : float
        [s].
    amplitude : ndarray, shape (n,)
        Half the peak-to-peak of each coordinate over one period [m or rad].
    state : ndarray, shape (nx,)
        The state on the Poincare section [m, rad, m/s, rad/s].
    multipliers : ndarray of complex
        Floquet multipliers, the trivial one (nearest 1) first.
    extras : dict
        ``passenger_m_s2``, ``guidewheel_force_n`` (a vehicle).
    """

    period: float
    amplitude: np.ndarray
    state: np.ndarray
    multipliers: np.ndarray = field(default_factory=lambda: np.empty(0, complex))
    extras: dict = field(default_factory=dict)

    @property
    def stable(self) -> bool:
        """Every multiplier but the trivial one inside the unit circle."""
        return bool(np.all(np.abs(self.multipliers[1:]) < 1.0))

    @property
    def largest_multiplier(self) -> complex:
        """The nontrivial multiplier of largest modulus."""
        m = self.multipliers[1:]
        return complex(m[np.argmax(np.abs(m))]) if m.size else complex("nan")

    def __repr__(self) -> str:
        return (f"Cycle: period {self.period:.6g} s, largest amplitude "
                f"{float(np.max(self.amplitude)):.4g}, largest nontrivial multiplier "
                f"{abs(self.largest_multiplier):.5g} ({'stable' if self.stable else 'unstable'})")

    def to_xarray(self):
        """The amplitudes (``coordinate``) and the multipliers (``multiplier``: real and
        imaginary parts) as an :class:`xarray.Dataset`."""
        import xarray as xr

        m = np.asarray(self.multipliers)
        return xr.Dataset(
            {"amplitude": ("coordinate", self.amplitude, {"units": "m or rad"}),
             "multiplier_real": ("multiplier", m.real),
             "multiplier_imag": ("multiplier", m.imag)},
            coords={"coordinate": np.arange(self.amplitude.size),
                    "multiplier": np.arange(m.size)},
            attrs={"period_s": self.period, "stable": int(self.stable)})

    def plot(self, ax=None):
        """The multipliers in the complex plane, with the unit circle.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure by default.

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ...plotting import plot_floquet

        return plot_floquet(self, ax)

    def to_dict(self, names=None) -> dict:
        """The JSON form: ``period_s``, ``frequency_hz``, ``amplitude`` (by name),
        ``stable``, ``multipliers`` ([re, im] pairs), ``largest_multiplier_abs`` and the
        extras.

        Parameters
        ----------
        names : sequence of str, optional
            The coordinates' names (default ``q0``, ``q1``, ...).
        """
        names = names or [f"q{i}" for i in range(self.amplitude.size)]
        return {"period_s": self.period, "frequency_hz": 1.0 / self.period,
                "amplitude": dict(zip(names, self.amplitude.tolist(), strict=True)),
                "stable": self.stable,
                "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
                "largest_multiplier_abs": float(abs(self.largest_multiplier)),
                **self.extras}


@dataclass
class Outcome:
    """Where one start went: ``kind`` is ``"cycle"``, ``"equilibrium"``, ``"unbounded"``
    or ``"unsettled"``; ``cycle`` (a cycle), ``amplitude`` (the last block's half
    peak-to-peak per coordinate), ``time`` [s] integrated, ``start`` (a label) and
    ``state`` (the last state)."""

    kind: str
    amplitude: np.ndarray
    time: float
    start: str
    state: np.ndarray
    cycle: Cycle | None = None


def _sections(t, X, c, n):
    """Section points (maxima of q_c): times (m,) and states (m, nx) for one member."""
    v = X[:, n + c]
    i = np.flatnonzero((v[:-1] > 0) & (v[1:] <= 0))
    i = i[(i >= 1) & (i + 2 < t.size)]
    if i.size == 0:
        return np.empty(0), np.empty((0, X.shape[1]))
    # the crossing of the cubic through records i-1 .. i+2 (Newton from the linear
    # one), and the state there by the same cubic: error O(h^4)
    ts = np.empty(i.size)
    xs = np.empty((i.size, X.shape[1]))
    for m, k in enumerate(i):
        tk = t[k - 1:k + 3]
        vk = v[k - 1:k + 3]
        tau = t[k] + vk[1] / (vk[1] - vk[2]) * (t[k + 1] - t[k])
        for _ in range(8):
            L, dL = _lagrange(tk, tau)
            f, df = L @ vk, dL @ vk
            if df == 0:
                break
            step = f / df
            tau = min(max(tau - step, t[k]), t[k + 1])
            if abs(step) < 1e-14 * max(1.0, abs(tau)):
                break
        L, _ = _lagrange(tk, tau)
        ts[m] = tau
        xs[m] = L @ X[k - 1:k + 3]
    return ts, xs


def _lagrange(tk, tau):
    """Weights of the cubic through the nodes ``tk`` (4) at ``tau``, and of its
    derivative."""
    L = np.ones(4)
    dL = np.zeros(4)
    for a in range(4):
        others = [b for b in range(4) if b != a]
        den = np.prod([tk[a] - tk[b] for b in others])
        L[a] = np.prod([tau - tk[b] for b in others]) / den
        dL[a] = sum(np.prod([tau - tk[b] for b in others if b != e]) for e in others) / den
    return L, dL


def monodromy(flow, x, T: float, *, rel: float = 1e-6, scale=None) -> np.ndarray:
    """The monodromy matrix ``d phi_T / d x`` at ``x`` (nx,) by central differences.

    Parameters
    ----------
    flow : RhsFlow or VehicleFlow
        The flow.
    x : ndarray, shape (nx,)
        A state on the cycle.
    T : float
        The period [s].
    rel : float
        Each perturbation, relative to its component's scale.
    scale : array_like, shape (nx,), optional
        Each component's scale (the largest value on the cycle); default the largest
        ``|x|`` of its half (``q`` or ``q'``).

    Examples
    --------
    >>> fl = RhsFlow(lambda X: np.stack([X[1], -X[0]]), 1, 0.01)
    >>> M = monodromy(fl, np.array([1.0, 0.0]), 2 * np.pi)
    >>> bool(np.allclose(M, np.eye(2), atol=1e-6))
    True
    """
    x = np.asarray(x, dtype=float)
    nx = x.size
    n = flow.n  # the coordinates (a lagged table has its lag states beyond 2 n)
    if scale is None:
        big = max(float(np.max(np.abs(x))), 1e-12)
        sq = max(np.max(np.abs(x[:n])), 1e-3 * big)
        sv = max(np.max(np.abs(x[n:])), 1e-3 * big)
        scale = np.r_[np.full(n, sq), np.full(nx - n, sv)]
    hj = rel * np.asarray(scale, dtype=float)
    X0 = np.repeat(x[:, None], 2 * nx, axis=1)
    X0[np.arange(nx), np.arange(nx)] += hj
    X0[np.arange(nx), nx + np.arange(nx)] -= hj
    _, X = flow.run(X0, T)
    XT = X[-1]
    return (XT[:, :nx] - XT[:, nx:]) / (2.0 * hj)


def _multipliers(M) -> np.ndarray:
    mu = np.linalg.eigvals(M)
    i = int(np.argmin(np.abs(mu - 1.0)))
    rest = np.delete(mu, i)
    rest = rest[np.argsort(-np.abs(rest))]
    return np.r_[mu[i], rest]


def find_cycles(flow, starts, *, section: int = 0, labels=None, block: float = 5.0,
                max_time: float = 200.0, rtol: float = 1e-5, floor: float = 1e-12,
                ceiling: float = 1e6, floquet: bool = True) -> list[Outcome]:
    """Integrate each start until its motion is periodic, dies out or runs away.

    Parameters
    ----------
    flow : RhsFlow or VehicleFlow
        The flow.
    starts : ndarray, shape (nx, N)
        The initial states.
    section : int
        The section coordinate ``c`` (the section is the maxima of ``q_c``).
    labels : sequence of str, optional
        A label for each start.
    block : float
        Integrated time between checks [s].
    max_time : float
        Most time integrated per start [s].
    rtol : float
        The periodicity test's tolerance (section points and return times).
    floor : float
        An amplitude [m or rad] below which the motion has died out (with ``1e-6``
        of the start's amplitude).
    ceiling : float
        An amplitude [m or rad] beyond which the motion is unbounded.
    floquet : bool
        Compute each cycle's multipliers.

    Returns
    -------
    list of Outcome

    Examples
    --------
    >>> fl = rayleigh(0.1)
    >>> out = find_cycles(fl, np.array([[0.5], [0.0]]), block=30.0)
    >>> out[0].kind, round(float(out[0].cycle.amplitude[0]), 2)
    ('cycle', 2.0)
    """
    X = np.array(starts, dtype=float)
    nx, N = X.shape
    n = flow.n
    labels = list(labels) if labels is not None else [f"start {j}" for j in range(N)]
    a0 = np.max(np.abs(X[:n]), axis=0)
    done: list[Outcome | None] = [None] * N
    hist: list[list[float]] = [[] for _ in range(N)]
    active = np.arange(N)
    elapsed = 0.0
    while active.size:
        t, R = flow.run(X[:, active], block)
        elapsed += block
        X[:, active] = R[-1]
        still = []
        for jj, j in enumerate(active):
            Rj = R[:, :, jj]
            amp = 0.5 * (Rj[:, :n].max(axis=0) - Rj[:, :n].min(axis=0))
            big = float(np.max(np.abs(Rj[-1, :n])))
            if not np.all(np.isfinite(Rj)) or big > ceiling:
                done[j] = Outcome("unbounded", amp, elapsed, labels[j], Rj[-1].copy())
                continue
            hist[j].append(float(amp.max()))
            h3 = hist[j][-4:]
            decaying = len(h3) == 4 and all(b < 0.9 * a for a, b in
                                            zip(h3[:-1], h3[1:], strict=True))
            if amp.max() < max(floor, 1e-6 * a0[j]) or (decaying and
                                                        amp.max() < 1e-3 * a0[j]):
                done[j] = Outcome("equilibrium", amp, elapsed, labels[j], Rj[-1].copy())
                continue
            ts, xs = _sections(t, Rj, section, n)
            if ts.size >= 4:
                tail = Rj[t >= ts[-4]]  # the last three periods
                at = 0.5 * (tail[:, :n].max(axis=0) - tail[:, :n].min(axis=0))
                if at.max() < max(floor, 1e-6 * a0[j]):  # died out within the block
                    done[j] = Outcome("equilibrium", at, elapsed, labels[j], Rj[-1].copy())
                    continue
                scale = np.r_[np.full(n, at.max()),
                              np.full(nx - n, max(np.abs(tail[:, n:]).max(), 1e-300))]
                d1 = np.max(np.abs(xs[-1] - xs[-2]) / scale)
                d2 = np.max(np.abs(xs[-2] - xs[-3]) / scale)
                T1, T2 = ts[-1] - ts[-2], ts[-2] - ts[-3]
                if max(d1, d2) < rtol and abs(T1 - T2) < rtol * T1:
                    cyc = _cycle(flow, xs[-1], T1, floquet, section)
                    done[j] = Outcome("cycle", cyc.amplitude, elapsed, labels[j],
                                      cyc.state.copy(), cyc)
                    continue
            if elapsed >= max_time:
                done[j] = Outcome("unsettled", amp, elapsed, labels[j], Rj[-1].copy())
                continue
            still.append(j)
        active = np.asarray(still, dtype=int)
    return done  # type: ignore[return-value]


def _cycle(flow, x, T, floquet, section: int = 0, iters: int = 4) -> Cycle:
    n = flow.n
    _, R = flow.run(x[:, None], T)
    Rj = R[:, :, 0]
    big = np.abs(Rj).max(axis=0)
    scale = np.maximum(big, 1e-3 * np.r_[np.full(n, big[:n].max()),
                                         np.full(big.size - n, big[n:].max())])
    x, T, err = shoot(flow, x, T, section, scale, iters=iters)
    _, R = flow.run(x[:, None], T)
    Rj = R[:, :, 0]
    amp = 0.5 * (Rj[:, :n].max(axis=0) - Rj[:, :n].min(axis=0))
    mult = (_multipliers(monodromy(flow, x, T, scale=scale)) if floquet
            else np.empty(0, complex))
    return Cycle(period=float(T), amplitude=amp, state=np.array(x, dtype=float),
                 multipliers=mult, extras={**flow.extras(x[:, None], T),
                                           "shooting_residual": float(err)})


def continue_cycle(flows, x, T: float, *, section: int = 0, iters: int = 12,
                   tol: float = 1e-8) -> list:
    """Follow one periodic orbit along a sequence of flows (a parameter stepped) by
    shooting, stable or not: natural continuation, each flow's orbit refined by
    :func:`shoot` from the previous one's section state and period.

    Brute force (:func:`find_cycles`) reaches only stable cycles; shooting converges to
    any periodic orbit near its guess, so an unstable branch (the orbit that separates
    an equilibrium from a stable cycle, say) is found from a guess near it and followed
    from there. The continuation stops where shooting no longer converges (a fold of
    the branch, a step too long, the orbit shrunk to the equilibrium): the rest of the
    list is ``None``.

    Parameters
    ----------
    flows : sequence of RhsFlow or VehicleFlow or TableFlow
        The flows, in the order of the parameter.
    x : array_like, shape (nx,)
        A guess of the first orbit's state on the section ``q_c' = 0``.
    T : float
        A guess of its period [s].
    section : int
        The section coordinate ``c``.
    iters : int
        Most Newton steps at each flow.
    tol : float
        The shooting residual (relative) below which an orbit is accepted.

    Returns
    -------
    list of Cycle or None
        One per flow: the orbit with its amplitudes and Floquet multipliers (its
        ``extras["shooting_residual"]``), or None.

    Examples
    --------
    >>> fls = [RhsFlow(_rayleigh_rhs(RayleighLaw(-m)), 1, 0.01) for m in (0.1, 0.05)]
    >>> cs = continue_cycle(fls, np.array([2.0, 0.0]), 2 * np.pi)
    >>> [round(float(c.amplitude[0]), 2) for c in cs], [c.stable for c in cs]
    ([2.0, 2.0], [False, False])
    """
    out: list = []
    x = np.asarray(x, dtype=float)
    T = float(T)
    amp0 = None
    for fl in flows:
        if x is None:
            out.append(None)
            continue
        try:
            cyc = _cycle(fl, x, T, True, section, iters=iters)
        except (FloatingPointError, np.linalg.LinAlgError, ModelError):
            cyc = None
        ok = (cyc is not None and np.all(np.isfinite(cyc.state))
              and cyc.extras["shooting_residual"] < tol)
        if ok:
            a = float(np.max(cyc.amplitude))
            amp0 = a if amp0 is None else amp0
            ok = a > 1e-6 * amp0  # not the equilibrium (a trivial periodic orbit)
        if not ok:
            out.append(None)
            x = None
            continue
        out.append(cyc)
        x, T = cyc.state, cyc.period
    return out


def shoot(flow, x, T: float, section: int, scale, *, iters: int = 4, tol: float = 1e-10):
    """Refine a periodic orbit by Newton's method on the section (shooting).

    Unknowns the section state ``x`` and the period ``T``; equations
    ``phi_T(x) - x = 0`` and ``q_c'(x) = 0`` (the phase on the section), with the
    Jacobian ``[[M - I, f(x)], [e_c^T, 0]]`` (``M`` the monodromy matrix, ``f`` the
    vector field). A step is kept only if it lowers the residual.

    Parameters
    ----------
    flow : RhsFlow or VehicleFlow
        The flow.
    x : ndarray, shape (nx,)
        A state near the orbit, on the section.
    T : float
        Its period [s].
    section : int
        The section coordinate ``c``.
    scale : array_like, shape (nx,)
        Each component's scale (the residual is measured relative to it).
    iters : int
        Most Newton steps.
    tol : float
        Stop below this relative residual.

    Returns
    -------
    x, T, residual : ndarray, float, float
        The refined orbit's section state, period [s] and relative residual
        ``max |phi_T(x) - x| / scale``.

    Examples
    --------
    >>> fl = rayleigh(0.1)
    >>> x, T, err = shoot(fl, np.array([2.1, 0.0]), 6.3, 0, np.array([2.0, 2.0]))
    >>> round(float(x[0]), 3), round(T, 3), bool(err < 1e-8)
    (2.002, 6.287, True)
    """
    x = np.array(x, dtype=float)
    scale = np.asarray(scale, dtype=float)
    n, nx = flow.n, x.size
    j = n + section

    def resid(x, T):
        t, R = flow.run(x[:, None], T)
        # the vector field at phi_T(x), from the cubic through the last four records
        _, dL = _lagrange(t[-4:], t[-1])
        return R[-1, :, 0] - x, dL @ R[-4:, :, 0]

    r, f = resid(x, T)
    err = float(np.max(np.abs(r) / scale))
    for _ in range(iters):
        if err < tol:
            break
        M = monodromy(flow, x, T, scale=scale)
        J = np.zeros((nx + 1, nx + 1))
        J[:nx, :nx] = M - np.eye(nx)
        J[:nx, nx] = f
        J[nx, j] = 1.0
        S = np.r_[scale, T]
        rows = np.r_[scale, scale[j]]
        try:
            sol = np.linalg.solve(J * S[None, :] / rows[:, None],
                                  -np.r_[r, x[j]] / rows) * S
        except np.linalg.LinAlgError:
            break
        xn, Tn = x + sol[:nx], T + sol[nx]
        if not Tn > 0:
            break
        rn, fn = resid(xn, Tn)
        en = float(np.max(np.abs(rn) / scale))
        if not en < err:
            break
        x, T, r, f, err = xn, Tn, rn, fn, en
    return x, float(T), err


def rayleigh(mu: float, h: float = 0.01) -> RhsFlow:
    """The one-mass Rayleigh oscillator: unit mass and spring, a rate element with the
    law ``F(v) = mu (v - v^3 / 3)`` (:class:`RayleighLaw`): ``x'' + x = F(x')``.

    Its limit cycle has the amplitude ``2 + O(mu^2)`` and the nontrivial Floquet
    multiplier ``exp(-2 pi mu)`` to first order in ``mu`` (module docstring).

    Parameters
    ----------
    mu : float
        The law's coefficient [N s/m], > 0.
    h : float
        The RK4 step [s].

    Examples
    --------
    >>> fl = rayleigh(0.05)
    >>> float(fl.law.slope(0.0))
    0.05
    """
    if not (np.isfinite(mu) and mu > 0):
        raise ParameterError("mu", f"must be finite and > 0, got {mu!r}")
    law = RayleighLaw(float(mu))
    fl = RhsFlow(_rayleigh_rhs(law), 1, h, names=("x",))
    fl.law = law
    return fl


def _rayleigh_rhs(law):
    """``x'' + x = F(x')``: the right-hand side of a batch ``X`` (2, N)."""
    def rhs(X):
        return np.stack([X[1], -X[0] + law.force(X[1])])

    return rhs


def __getattr__(name):  # the bifurcation diagram moved to .bifurcation, for one release
    return _deprecated.moved_name(__name__, name)
