"""The linearisation of each contact state, and its eigenvalues over a speed sweep.

The nonlinear vehicle switches between *contact states*: each guidewheel on its wall
or off it, each guidebar on its stop or free, and (where the tyres have a relaxation
length) the tyres' slip lagged or quasi-static. In one state every element law is
taken with its slope there, from the law tables (:func:`guideride.model.laws.nonlinear_laws`):

* a guidewheel in contact has the slope of its law on the straight path (``k1``); one
  off its wall has slope 0 (the K1 law is flat there);
* a guidebar stop not touched has the slope inside its free band (``k2``, 0 for
  AIRTRANS); a stop touched has the slope beyond it (``k2`` plus the stop's stiffness);
* the other laws (steering links, funk spring, tyres, damper) their slope at 0;
* a lagged tyre adds its lag state ``l`` (one per axle: the force ``C`` and the
  aligning torque ``C_t`` of an axle see the same lagged slip), with
  ``(sigma / V) l' + l = alpha``, ``alpha`` the kinematic slip angle of the element table.

The state's model is ``M q'' = P b diag(k) s`` with the elements of the element table
(:func:`guideride.model.element_table`), and its eigenvalues are those of the
first-order system in ``(q, q', l)``.

**What the table is not.** Such a state is generally *not an equilibrium*: a guidebar
on its stop, or a wheel off its wall, is a place the motion passes through, and the
vehicle switches between states. The eigenvalues of one state describe how the motion
would grow or decay if it stayed in that state; they do not settle the stability of the
switching system (a switching system can be unstable with every state stable, and
stable with some unstable). Use the table as an explanation of what the time domain
shows, not as a proof.

The all-contact, no-stop, no-lag state is today's linear model (:func:`guideride.linearize`).

Another layout (the bogie layouts, a model file's vehicle) has its contact elements found
from its element table and laws (:mod:`.contact_tables`); :func:`contact_state_table`,
:func:`contact_state_matrix` and :func:`all_contact_states` hand such a vehicle over to it.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError
from ...model.equations import NonlinearModel
from ...model.laws import nonlinear_laws
from ...model.table import ELEMENT_NAMES, SLIPS, STATE_NAMES_4, STATE_NAMES_6, x_star
from ...units import FOOT
from ...vehicle.configurations import configuration_of
from ...vehicle.law_tables import law_parameters
from ...vehicle.parameters import VehicleParameters

__all__ = ["ContactState", "ContactStateTable", "all_contact_states", "contact_state_matrix",
           "contact_state_table", "WHEELS", "STOPS", "TYRES"]

#: The guidewheels, by their K1 elements (``k1_fl`` ...): front/rear, left/right.
WHEELS = ("fl", "fr", "rl", "rr")
#: The guidebar stops (``k2_f``, ``k2_r``).
STOPS = ("front", "rear")
#: The tyres (axles) whose slip can lag (``c_f``/``c_t_f``, ``c_r``/``c_t_r``).
TYRES = ("front", "rear")
_AXLE = {"front": "f", "rear": "r"}
#: The mirror image (left <-> right) of each guidewheel.
MIRROR = {"fl": "fr", "fr": "fl", "rl": "rr", "rr": "rl"}
#: A real part within this fraction of the largest |eigenvalue| of the state counts as
#: neutral (0), not growing: the free lateral motion of a vehicle without contact has
#: eigenvalues at 0 that rounding moves by about this much.
NEUTRAL_RTOL = 1e-7


@dataclass(frozen=True, order=True)
class ContactState:
    """One contact state (see the module notes).

    Attributes
    ----------
    contact : tuple of str
        The guidewheels on their walls, of :data:`WHEELS` (``"fl"`` front left, ...).
    stops : tuple of str
        The guidebar stops touched, of :data:`STOPS`.
    lagged : tuple of str
        The tyres whose slip lags (relaxation length), of :data:`TYRES`.
    """

    contact: tuple = WHEELS
    stops: tuple = ()
    lagged: tuple = ()

    def __post_init__(self):
        for name, allowed in (("contact", WHEELS), ("stops", STOPS), ("lagged", TYRES)):
            v = tuple(getattr(self, name))
            bad = [x for x in v if x not in allowed]
            if bad or len(set(v)) != len(v):
                raise ParameterError(name, f"must be distinct names of {', '.join(allowed)}; "
                                           f"got {v!r}")
            object.__setattr__(self, name, tuple(x for x in allowed if x in v))

    @property
    def label(self) -> str:
        """A short name: ``"wheels fl,fr,rl,rr; stops -; lag -"``."""
        return (f"wheels {','.join(self.contact) or '-'}; stops {','.join(self.stops) or '-'}; "
                f"lag {','.join(self.lagged) or '-'}")

    def mirrored(self) -> ContactState:
        """The mirror image (left and right guidewheels swapped)."""
        return ContactState(tuple(MIRROR[w] for w in self.contact), self.stops, self.lagged)

    def to_dict(self) -> dict:
        """``contact``, ``stops``, ``lagged`` as lists."""
        return {"contact": list(self.contact), "stops": list(self.stops),
                "lagged": list(self.lagged)}


def _subsets(names):
    return [tuple(c) for r in range(len(names), -1, -1)
            for c in itertools.combinations(names, r)]


def _relaxation_length(params: VehicleParameters) -> float:
    return float(law_parameters(params).tyre.relaxation_length)


def all_contact_states(params: VehicleParameters) -> list[ContactState]:
    """Every contact state of a vehicle: 16 wheel sets x 4 stop sets, x 4 lag sets
    where the tyres have a relaxation length (else no tyre lags). Another layout's
    (a bogie layout, a model file's): :func:`.contact_tables.table_contact_states`.

    Parameters
    ----------
    params : VehicleParameters
        The vehicle (its ``[tyre] relaxation_length`` decides whether tyres can lag).

    Examples
    --------
    >>> import guideride as gr
    >>> len(all_contact_states(gr.airtrans()))
    64
    >>> all_contact_states(gr.airtrans())[0].label
    'wheels fl,fr,rl,rr; stops -; lag -'
    """
    if configuration_of(params) != "airtrans":  # any other element table
        from .contact_tables import table_contact_states

        return list(table_contact_states(params))
    lags = _subsets(TYRES)[::-1] if _relaxation_length(params) > 0 else [()]
    return [ContactState(w, s, lg) for lg in lags for s in _subsets(STOPS)[::-1]
            for w in _subsets(WHEELS)]


def _slopes(model: NonlinearModel, state: ContactState) -> np.ndarray:
    """Each element's slope in the state, shape (E,)."""
    k = np.zeros(len(ELEMENT_NAMES))
    for i, (name, law_name) in enumerate(zip(ELEMENT_NAMES, model.table.laws, strict=True)):
        if not model.active[i]:
            continue
        law = model.laws[law_name]
        if law_name == "k1":
            k[i] = float(law.slope(0.0)) if name[3:] in state.contact else 0.0
        elif law_name == "k2":
            touched = {"f": "front", "r": "rear"}[name[-1]] in state.stops
            breaks = getattr(law, "breaks", ())
            # beyond the free band: the slope at (and past) the last break
            k[i] = float(law.slope(breaks[-1] if touched and breaks else 0.0))
        else:
            k[i] = float(law.slope(0.0))
    return k


def _check(params, dof, slip):
    if dof not in (6, 4):
        raise ParameterError("dof", f"must be 6 or 4, got {dof!r}")
    if slip not in SLIPS:
        raise ParameterError("slip", f"must be one of {', '.join(SLIPS)}; got {slip!r}")
    if not (np.isfinite(params.V) and params.V > 0):
        raise ParameterError("V", f"the speed must be > 0 m/s, got {params.V!r}")


def contact_state_matrix(params: VehicleParameters, state: ContactState | None = None, *,
                         dof: int = 6, slip: str = "report") -> np.ndarray:
    """The state matrix of one contact state at the vehicle's speed ``params.V``
    (another layout's: :func:`.contact_tables.table_state_matrix`).

    Parameters
    ----------
    params : VehicleParameters
        The vehicle (its law tables give the slopes, its ``V`` [m/s] the speed).
    state : ContactState, optional
        Default: every wheel in contact, no stop touched, no lag (today's linear model).
    dof : {6, 4}
        The model (4: rigid steering links).
    slip : {"report", "complete"}
        The slip angle (:func:`guideride.model.element_table`).

    Returns
    -------
    ndarray, shape (2 n + L, 2 n + L)
        ``A`` of ``x' = A x`` with ``x = (q, q', l)`` [1/s and mixed units], ``L`` the
        number of lagged tyres.

    Examples
    --------
    >>> import numpy as np, guideride as gr
    >>> A = contact_state_matrix(gr.airtrans())
    >>> bool(np.allclose(A, gr.linearize(gr.airtrans()).A))
    True
    """
    if configuration_of(params) != "airtrans":  # any other element table
        from .contact_tables import table_state_matrix

        return table_state_matrix(params, state, dof=dof, slip=slip)
    state = ContactState() if state is None else state
    _check(params, dof, slip)
    model = NonlinearModel(params, nonlinear_laws(params), dof=dof, slip=slip)
    return _matrices(state_parts([model]), _slopes(model, state), state, [params.V],
                     _relaxation_length(params))[0]


def state_parts(models):
    """What the state matrices over the speeds share: ``n``, ``M^-1``, ``P b``, ``a_z T``,
    and ``a_v T`` at each speed, shape (S, E, n) (only the slip rows depend on V)."""
    m0 = models[0]
    t = m0.table
    Av = np.stack([m.table.a_v @ m.T for m in models])
    return (m0.n, np.linalg.inv(m0.M), m0.P @ t.b, t.a_z @ m0.T, Av)


def _matrices(parts, k, state, V, sigma) -> np.ndarray:
    """The state matrices at the speeds ``V`` (S,), shape (S, 2 n + L, 2 n + L)."""
    lagged_elems = []
    for tyre in state.lagged:
        ax = _AXLE[tyre]
        lagged_elems.append([ELEMENT_NAMES.index(f"c_{ax}"), ELEMENT_NAMES.index(f"c_t_{ax}")])
    if state.lagged and not sigma > 0:
        raise ParameterError("lagged", "the tyres have no relaxation length ([tyre] "
                                       "relaxation_length = 0): no tyre can lag")
    return lag_matrices(parts, k, lagged_elems, V, [sigma] * len(lagged_elems))


def lag_matrices(parts, k, lagged_elems, V, sigmas) -> np.ndarray:
    """The state matrices of one contact state at the speeds ``V`` (S,) [m/s], shape
    (S, 2 n + L, 2 n + L), from the slopes ``k`` (E,) and the lagged tyres.

    Parameters
    ----------
    parts : tuple
        What the speeds share (``n``, ``M^-1``, ``P b``, ``a_z T``, ``a_v T`` per speed).
    k : ndarray, shape (E,)
        Each element's slope in the state [N or N m per element unit].
    lagged_elems : list of list of int
        The elements of each lagged tyre (they share one lag state: their argument rows
        are the same; the first one's is used).
    V : ndarray, shape (S,)
        The speeds [m/s].
    sigmas : list of float
        Each lagged tyre's relaxation length [m].
    """
    n, Minv, Pb, Az, Av = parts
    V = np.asarray(V, dtype=float)
    Bk = Pb * k[None, :]                               # (n, E)
    quasi = np.ones(k.size, dtype=bool)
    for els in lagged_elems:
        quasi[els] = False
    L = len(lagged_elems)
    A = np.zeros((V.size, 2 * n + L, 2 * n + L))
    A[:, :n, n:2 * n] = np.eye(n)
    MB = Minv @ Bk[:, quasi]
    A[:, n:2 * n, :n] = MB @ Az[quasi]
    A[:, n:2 * n, n:2 * n] = MB @ Av[:, quasi]
    for j, els in enumerate(lagged_elems):
        rate = V / sigmas[j]
        A[:, n:2 * n, 2 * n + j] = Minv @ Bk[:, els].sum(axis=1)
        e = els[0]  # the force's and the torque's slip are the same row of the table
        A[:, 2 * n + j, :n] = rate[:, None] * Az[e]
        A[:, 2 * n + j, n:2 * n] = rate[:, None] * Av[:, e]
        A[:, 2 * n + j, 2 * n + j] = -rate
    return A


def _normalization(params, dof) -> np.ndarray:
    p, xs = params, x_star(params)
    full = {"x_f": 1 / xs, "x_r": 1 / xs, "theta_f": p.r1 / (p.n_f * xs),
            "theta_r": p.r1 / (p.n_r * xs), "x_m": 1 / xs, "psi": p.d2 / xs}
    names = STATE_NAMES_6 if dof == 6 else STATE_NAMES_4
    return np.array([full[s] for s in names])


@dataclass(frozen=True, eq=False)
class ContactStateTable:
    """The eigenvalues of every contact state over a speed sweep.

    Attributes
    ----------
    states : tuple of ContactState
        The states, all wheels in contact first.
    speeds : ndarray, shape (npts,)
        The speed sweep [m/s].
    max_real : ndarray, shape (nstates, npts)
        Largest real part of each state's eigenvalues at each speed [1/s]; a real part
        within :data:`NEUTRAL_RTOL` of the state's largest |eigenvalue| is taken as 0.
    worst_mode : tuple of str
        For each state, the eigenvalue of the largest real part over the sweep: its
        frequency (or "real") and its two largest coordinates (normalised as Table 2).
    worst_speed : ndarray, shape (nstates,)
        Where that largest real part occurs [m/s].
    dof : int
        6 or 4.
    slip : str
        The slip angle.
    vehicle : str
        The vehicle's name.
    relaxation_length : float
        The tyres' relaxation length [m] (0: no state lags; a layout's largest).
    elements : dict, optional
        A layout other than AIRTRANS (:mod:`.contact_tables`): its contact elements,
        each label -> its element names (``wheels``, ``stops``, ``tyres``) and the
        ``mirror`` image of each wheel (``None``: the table has no mirror symmetry).
    folded : int
        How many states were left out as the mirror image of one listed.
    mirrors : tuple, optional
        For each state, the ``contact`` of its mirror image, where it was folded
        into this one (``None``: its own mirror image, or none folded).
    enumeration : str
        What the enumeration left out beyond the mirror images ("" where nothing).
    """

    states: tuple
    speeds: np.ndarray
    max_real: np.ndarray
    worst_mode: tuple
    worst_speed: np.ndarray
    dof: int
    slip: str
    vehicle: str
    relaxation_length: float = 0.0
    elements: dict | None = None
    folded: int = 0
    mirrors: tuple | None = None
    enumeration: str = ""

    NOTE = ("a contact state is generally not an equilibrium, and its eigenvalues do not "
            "settle the stability of the switching system: an explanation, not a proof")

    @property
    def peak(self) -> np.ndarray:
        """Largest real part of each state over the sweep [1/s], shape (nstates,)."""
        return self.max_real.max(axis=1)

    @property
    def unstable(self) -> np.ndarray:
        """Whether each state has a growing eigenvalue somewhere in the sweep."""
        return self.peak > 0

    def unstable_speeds(self, i: int) -> list[list[float]]:
        """The bands of the sweep where state ``i`` grows, as ``[lo, hi]`` grid speeds [m/s].

        Parameters
        ----------
        i : int
            Index into :attr:`states`.
        """
        g = self.max_real[i] > 0
        bands, start = [], None
        for k, u in enumerate(g):
            if u and start is None:
                start = k
            if start is not None and (not u or k == g.size - 1):
                end = k if u else k - 1
                bands.append([float(self.speeds[start]), float(self.speeds[end])])
                start = None
        return bands

    def index(self, state: ContactState) -> int:
        """The row of a state.

        Parameters
        ----------
        state : ContactState
            One of :attr:`states`.
        """
        return self.states.index(state)

    def __repr__(self) -> str:
        v = self.speeds
        folded = "" if self.elements is None else \
            f" ({self.folded} mirror images folded)"
        return (f"ContactStateTable: {self.vehicle!r} {self.dof}-DOF, slip {self.slip}, "
                f"{len(self.states)} states{folded}, V {v[0]:.4g}-{v[-1]:.4g} m/s "
                f"({v.size} pts), {int(self.unstable.sum())} with a growing mode")

    def to_dict(self) -> dict:
        """The CLI's JSON: ``vehicle``, ``dof``, ``slip``, ``speeds_m_s``, ``note`` and
        ``states`` (each ``contact``, ``stops``, ``lagged``, ``max_real_1_s``,
        ``at_speed_m_s``, ``mode``, ``unstable_speeds_m_s``: bands ``[lo, hi]`` of grid
        speeds). A layout other than AIRTRANS adds ``contact_elements``,
        ``folded_mirror_images``, ``enumeration`` and each state's ``mirror``."""
        out = {
            "vehicle": self.vehicle, "dof": self.dof, "slip": self.slip,
            "relaxation_length_m": self.relaxation_length,
            "speeds_m_s": self.speeds.tolist(), "note": self.NOTE,
            "states": [{**s.to_dict(), "max_real_1_s": float(self.peak[i]),
                        "at_speed_m_s": float(self.worst_speed[i]),
                        "mode": self.worst_mode[i],
                        "unstable_speeds_m_s": self.unstable_speeds(i)}
                       for i, s in enumerate(self.states)]}
        if self.elements is not None:
            out.update(contact_elements=self.elements, folded_mirror_images=self.folded,
                       enumeration=self.enumeration or "every combination")
            for i, row in enumerate(out["states"]):
                row["mirror"] = None if self.mirrors is None else self.mirrors[i]
        return out

    def to_xarray(self):
        """``max_real`` [1/s] over (``state``, ``speed``) as an ``xarray.Dataset``.

        Examples
        --------
        >>> import guideride as gr
        >>> t = contact_state_table(gr.airtrans(), speeds=[5.0, 10.0])
        >>> t.to_xarray()["max_real"].shape
        (64, 2)
        """
        import xarray as xr

        return xr.Dataset(
            {"max_real": (("state", "speed"), self.max_real, {"units": "1/s"})},
            coords={"state": [s.label for s in self.states],
                    "speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={"dof": self.dof, "slip": self.slip, "note": self.NOTE})

    def plot(self, ax=None, *, only_growing: bool = True):
        """The largest real part of each state against speed
        (:func:`guideride.plotting.plot_contact_states`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new pyplot figure by default.
        only_growing : bool
            Only the states that grow somewhere in the sweep.

        Returns
        -------
        matplotlib.axes.Axes
        """
        from ...plotting import plot_contact_states

        return plot_contact_states(self, ax, only_growing=only_growing)

    def table(self, *, only_unstable: bool = False) -> str:
        """The table as text: one line per state.

        Parameters
        ----------
        only_unstable : bool
            List only the states with a growing mode.
        """
        wc, ws, wl = (max(w, 1 + max((len(",".join(getattr(s, a))) for s in self.states),
                                     default=0))
                      for w, a in ((12, "contact"), (11, "stops"), (11, "lagged")))
        lines = [repr(self), f"note: {self.NOTE}", *self._layout_lines(),
                 f"{'contact':<{wc}} {'stops':<{ws}} {'lagged':<{wl}} {'max Re [1/s]':>12} "
                 f"{'at [m/s]':>9}  mode / unstable speeds [m/s]"]
        for i, s in enumerate(self.states):
            if only_unstable and not self.unstable[i]:
                continue
            bands = self.unstable_speeds(i)
            where = ("unstable " + ", ".join(f"{a:.4g}-{b:.4g}" for a, b in bands)
                     if bands else "stable" if self.peak[i] < 0 else "neutral")
            lines.append(f"{','.join(s.contact) or '-':<{wc}} {','.join(s.stops) or '-':<{ws}} "
                         f"{','.join(s.lagged) or '-':<{wl}} {self.peak[i]:12.4g} "
                         f"{self.worst_speed[i]:9.4g}  {self.worst_mode[i]}; {where}")
        return "\n".join(lines)

    def _layout_lines(self) -> list[str]:
        """A layout's contact elements, what was folded and what the enumeration left out."""
        if self.elements is None:
            return []
        e = self.elements
        out = []
        for kind, words in (("wheels", "guidewheels (contact)"), ("stops", "stops"),
                            ("tyres", "tyres that can lag")):
            items = e[kind]
            out.append(f"{words}: " + (", ".join(
                f"{k} = {'/'.join(v) if isinstance(v, list) else v}"
                for k, v in items.items()) if items else "none"))
        if not (e["wheels"] or e["stops"] or e["tyres"]):
            out.append("no contact elements: the table has the one all-linear state")
        mirror = "no mirror symmetry found" if e["mirror"] is None else \
            f"{self.folded} mirror images (left <-> right) folded: the same matrix"
        out.append(f"{mirror}; enumeration: {self.enumeration or 'every combination'}")
        return out


def _describe(lam: complex, vec: np.ndarray, S: np.ndarray, names) -> str:
    n = S.size
    amp = np.abs(vec[:n]) * S
    top = [names[j] for j in np.argsort(-amp)[:2] if amp[j] > 1e-3 * amp.max()]
    kind = f"{abs(lam.imag) / (2 * np.pi):.3g} Hz" if abs(lam.imag) > 1e-9 * abs(lam) \
        else "real"
    return f"{kind} ({'/'.join(top)})"


def contact_state_table(params: VehicleParameters, speeds=None, *, dof: int = 6,
                        slip: str = "report", states=None) -> ContactStateTable:
    """The eigenvalues of each contact state (:func:`all_contact_states`) over a speed sweep
    (another layout's: :func:`.contact_tables.table_contact_state_table`, the mirror images
    folded).

    Parameters
    ----------
    params : VehicleParameters
        The vehicle and its law tables.
    speeds : array_like, optional
        The speeds [m/s], each > 0; default 200 points from 0.5 to 100 ft/s.
    dof : {6, 4}
        The model.
    slip : {"report", "complete"}
        The slip angle (:func:`guideride.model.element_table`).
    states : sequence of ContactState, optional
        Default all of :func:`all_contact_states`.

    Returns
    -------
    ContactStateTable

    Examples
    --------
    >>> import guideride as gr
    >>> t = contact_state_table(gr.airtrans(), speeds=[1.0, 5.0])
    >>> t.to_dict()["states"][0]["unstable_speeds_m_s"]  # today's linear model
    [[1.0, 1.0]]
    """
    V = (np.linspace(0.5, 100.0, 200) * FOOT if speeds is None
         else np.atleast_1d(np.asarray(speeds, dtype=float)))
    if V.ndim != 1 or V.size == 0 or not np.all(np.isfinite(V)) or np.any(V <= 0):
        raise ParameterError("speeds", f"must be finite speeds > 0 m/s, got {V!r}")
    _check(params.replace(V=float(V[0])), dof, slip)
    if configuration_of(params) != "airtrans":  # any other element table
        from .contact_tables import table_contact_state_table

        return table_contact_state_table(params, V, dof=dof, slip=slip, states=states)
    states = tuple(all_contact_states(params) if states is None else states)
    sigma = _relaxation_length(params)
    models = []
    for v in V:
        pv = params.replace(V=float(v))
        models.append(NonlinearModel(pv, nonlinear_laws(pv), dof=dof, slip=slip))
    parts = state_parts(models)
    S = _normalization(params, dof)
    names = STATE_NAMES_6 if dof == 6 else STATE_NAMES_4
    g, worst_mode, worst_speed = sweep_states(
        (_matrices(parts, _slopes(models[0], s), s, V, sigma) for s in states), len(states),
        V, S, names)
    return ContactStateTable(states, V, g, worst_mode, worst_speed, dof, slip,
                             params.name, sigma)


def sweep_states(matrices, count: int, V: np.ndarray, S: np.ndarray, names):
    """The largest real part of each state's eigenvalues over the speeds, and its worst mode.

    Parameters
    ----------
    matrices : iterable of ndarray, shape (S, N, N)
        Each state's matrices at the speeds ``V``.
    count : int
        How many states.
    V : ndarray, shape (S,)
        The speeds [m/s].
    S : ndarray, shape (n,)
        The coordinates' normalisation (the mode's description).
    names : tuple of str
        The coordinates.

    Returns
    -------
    max_real : ndarray, shape (count, S)
        [1/s], a real part within :data:`NEUTRAL_RTOL` of the largest |eigenvalue| as 0.
    worst_mode : tuple of str
    worst_speed : ndarray, shape (count,)
        [m/s].
    """
    g = np.empty((count, V.size))
    worst_mode, worst_speed = [], np.empty(count)
    for i, A in enumerate(matrices):
        lam = np.linalg.eigvals(A)
        re = lam.real.copy()
        scale = np.abs(lam).max(axis=1, keepdims=True)
        re[np.abs(re) <= NEUTRAL_RTOL * scale] = 0.0
        j = np.argmax(re, axis=1)
        g[i] = re[np.arange(V.size), j]
        kk = int(np.argmax(g[i]))
        worst_speed[i] = V[kk]
        lk, vk = np.linalg.eig(A[kk])  # the eigenvector of the worst one only
        jj = int(np.argmin(np.abs(lk - lam[kk, j[kk]])))
        worst_mode.append(_describe(complex(lk[jj]), vk[:, jj], S, names))
    return g, tuple(worst_mode), worst_speed
