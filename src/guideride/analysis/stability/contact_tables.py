"""The contact states of any element table (the bogie layouts, model files).

:mod:`.contact_states` lists the AIRTRANS vehicle's contact states by name. Here the
contact elements are found from a layout's element table and its nonlinear laws
(:func:`guideride.model.laws.table_nonlinear_laws`, the laws a
:class:`~guideride.model.equations.NonlinearModel` takes):

* **guidewheels** (on the wall or off it): the elements whose law is a
  :class:`~guideride.model.laws.GuidewheelLaw`. A wheel in contact has its law's slope
  on the straight path (its ``k1`` segment); a wheel off its wall has slope 0, and so
  has every element gated by that wheel's contact (a guidewheel's radial damper ``c_g``,
  :attr:`~guideride.model.elements.ElementTable.contact_gate`);
* **stops** (touched or free): the elements whose law is a dead band
  (:class:`~guideride.model.laws.DeadbandLaw`: the bogie layouts' secondary lateral bump
  stop ``sy_clearance``/``k_sy_stop``, a guidebar stop). Free: the slope inside the band;
  touched: the slope beyond it;
* **tyres** (lagged or quasi-static): the elements whose law is a
  :class:`~guideride.model.laws.SaturatingLaw` with a relaxation length ``sigma > 0``,
  one lag state per set of them with the same argument rows (an axle's force and
  aligning torque see the same lagged slip), ``(sigma / V) l' + l = alpha``;
* every other element keeps its law's slope at 0.

A state's matrix is built as the AIRTRANS one is (:func:`lag_matrices`, which
:mod:`.contact_states` uses too), and the table is a :class:`ContactStateTable` (the
AIRTRANS one's type) with the same JSON keys.
A table without contact elements has the one all-linear state.

**Mirror images.** Where each guidewheel has a partner with the opposite argument and
distribution rows under the same law (the left and the right wheel of a station), a
state and its mirror image (every wheel swapped with its partner) have the same matrix:
``b_e k a_e`` is the same for both. Only the first of the two is listed (the count of
those folded is in the output). A bogie layout's 8 guidewheels give 256 wheel sets, 136
after folding.

**Bounded.** Where the combinations exceed :data:`MAX_STATES`, the tyres' lag sets are
limited to none, each tyre alone and all, then the stops' the same way; the output says
so (``enumeration``). Beyond that the layout is refused.

The same caveat as the AIRTRANS table holds: a contact state is generally not an
equilibrium, and its eigenvalues do not settle the stability of the switching system.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError
from ...model.equations import NonlinearModel
from ...model.laws import DeadbandLaw, GuidewheelLaw, SaturatingLaw

__all__ = ["ContactStateTable", "ContactElements", "TableContactState", "MAX_STATES",
           "NEUTRAL_RTOL", "contact_elements", "table_contact_states", "table_state_matrix",
           "table_contact_state_table", "lag_matrices", "state_parts", "sweep_states"]

#: The most states a table enumerates (after folding the mirror images).
MAX_STATES = 4096
#: A real part within this fraction of the largest |eigenvalue| of the state counts as
#: neutral (0), not growing: the free lateral motion of a vehicle without contact has
#: eigenvalues at 0 that rounding moves by about this much.
NEUTRAL_RTOL = 1e-7


def state_parts(models):
    """What the state matrices over the speeds share: ``n``, ``M^-1``, ``P b``, ``a_z T``,
    and ``a_v T`` at each speed, shape (S, E, n) (only the slip rows depend on V)."""
    m0 = models[0]
    t = m0.table
    Av = np.stack([m.table.a_v @ m.T for m in models])
    return (m0.n, np.linalg.inv(m0.M), m0.P @ t.b, t.a_z @ m0.T, Av)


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

    def index(self, state) -> int:
        """The row of a state.

        Parameters
        ----------
        state : ContactState or TableContactState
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
        >>> t = gr.stability.contact_state_table(gr.airtrans(), speeds=[5.0, 10.0])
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



@dataclass(frozen=True)
class ContactElements:
    """The contact elements of an element table and its laws (see the module notes).

    Attributes
    ----------
    wheels : tuple of str
        The guidewheels' labels (the element name without its law group: ``"1l"``).
    stops : tuple of str
        The stops' labels.
    tyres : tuple of str
        The labels of the tyres that can lag (one per set of elements with one lag state).
    wheel_index : tuple of int
        Each wheel's element.
    stop_index : tuple of int
        Each stop's element.
    tyre_index : tuple of tuple of int
        Each tyre's elements.
    tyre_sigma : tuple of float
        Each tyre's relaxation length [m].
    gates : tuple of (int, int)
        ``(element, wheel)``: an element acting only while wheel ``wheel`` (an index into
        :attr:`wheels`) is in contact.
    mirror : tuple of int, optional
        For each wheel, the index of its mirror image in :attr:`wheels`; ``None`` where
        the table has none.
    names : tuple of str
        The table's element names.
    """

    wheels: tuple
    stops: tuple
    tyres: tuple
    wheel_index: tuple
    stop_index: tuple
    tyre_index: tuple
    tyre_sigma: tuple
    gates: tuple
    mirror: tuple | None
    names: tuple

    def mirrored(self, contact) -> tuple:
        """The mirror image of a set of wheels in contact (``None``: no symmetry).

        Parameters
        ----------
        contact : sequence of str
            Wheel labels.
        """
        if self.mirror is None:
            return None
        pos = {w: i for i, w in enumerate(self.wheels)}
        image = {self.wheels[self.mirror[pos[w]]] for w in contact}
        return tuple(w for w in self.wheels if w in image)

    def to_dict(self) -> dict:
        """``wheels``, ``stops`` (label -> element), ``tyres`` (label -> elements),
        ``mirror`` (label -> label, or ``None``)."""
        n = self.names
        return {"wheels": {w: n[e] for w, e in zip(self.wheels, self.wheel_index,
                                                    strict=True)},
                "stops": {s: n[e] for s, e in zip(self.stops, self.stop_index, strict=True)},
                "tyres": {t: [n[e] for e in els]
                          for t, els in zip(self.tyres, self.tyre_index, strict=True)},
                "mirror": None if self.mirror is None else
                {w: self.wheels[j] for w, j in zip(self.wheels, self.mirror, strict=True)}}


@dataclass(frozen=True, order=True)
class TableContactState:
    """One contact state of an element table.

    Attributes
    ----------
    contact : tuple of str
        The guidewheels in contact (labels of :attr:`ContactElements.wheels`).
    stops : tuple of str
        The stops touched.
    lagged : tuple of str
        The tyres whose slip lags.
    """

    contact: tuple = ()
    stops: tuple = ()
    lagged: tuple = ()

    @property
    def label(self) -> str:
        """A short name: ``"wheels 1l,1r; stops -; lag -"``."""
        return (f"wheels {','.join(self.contact) or '-'}; stops {','.join(self.stops) or '-'}; "
                f"lag {','.join(self.lagged) or '-'}")

    def to_dict(self) -> dict:
        """``contact``, ``stops``, ``lagged`` as lists."""
        return {"contact": list(self.contact), "stops": list(self.stops),
                "lagged": list(self.lagged)}


def _labels(names, laws, idx) -> tuple:
    """Element names without their law group (``k_g_1l`` -> ``1l``), or whole where that
    would make two alike."""
    short = []
    for e in idx:
        n, law = names[e], laws[e]
        short.append(n[len(law) + 1:] if n.startswith(law + "_") and len(n) > len(law) + 1
                     else n)
    return tuple(short) if len(set(short)) == len(short) else tuple(names[e] for e in idx)


def _mirror(t, wheel_index) -> tuple | None:
    """Each wheel's partner: same law, opposite ``a_z``, ``a_v`` and ``b`` (None: a wheel
    has none)."""
    out = []
    for e in wheel_index:
        match = [j for j, f in enumerate(wheel_index) if t.laws[f] == t.laws[e]
                 and np.array_equal(t.a_z[f], -t.a_z[e]) and np.array_equal(t.a_v[f], -t.a_v[e])
                 and np.array_equal(t.b[:, f], -t.b[:, e])]
        if len(match) != 1:
            return None
        out.append(match[0])
    return tuple(out)


def contact_elements(model: NonlinearModel) -> ContactElements:
    """The contact elements of a model's table and laws (see the module notes).

    Parameters
    ----------
    model : NonlinearModel
        The model (its table and its nonlinear laws).

    Examples
    --------
    >>> from guideride.model.equations import NonlinearModel
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> el = contact_elements(NonlinearModel(generic_bogie_side()))
    >>> el.wheels, el.stops, el.tyres
    (('1l', '1r', '2l', '2r', '3l', '3r', '4l', '4r'), (), ())
    >>> el.mirrored(("1l", "2r"))
    ('1r', '2l')
    """
    t = model.table
    law = [model.laws[g] for g in t.laws]
    act = np.asarray(model.active)
    wi = tuple(e for e in range(t.E) if act[e] and isinstance(law[e], GuidewheelLaw))
    si = tuple(e for e in range(t.E) if act[e] and isinstance(law[e], DeadbandLaw))
    groups: dict = {}
    for e in range(t.E):
        if act[e] and isinstance(law[e], SaturatingLaw) and law[e].relaxation_length > 0:
            key = (t.a_z[e].tobytes(), t.a_v[e].tobytes(), float(law[e].relaxation_length))
            groups.setdefault(key, []).append(e)
    ti = tuple(tuple(v) for v in groups.values())
    gates = tuple((e, wi.index(g)) for e, g in t.gate_pairs() if g in wi)
    return ContactElements(
        _labels(t.names, t.laws, wi), _labels(t.names, t.laws, si),
        _labels(t.names, t.laws, [g[0] for g in ti]), wi, si, ti,
        tuple(float(law[g[0]].relaxation_length) for g in ti), gates,
        _mirror(t, wi) if wi else None, tuple(t.names))


def _check_state(el: ContactElements, state) -> None:
    for name, allowed in (("contact", el.wheels), ("stops", el.stops), ("lagged", el.tyres)):
        v = tuple(getattr(state, name))
        bad = [x for x in v if x not in allowed]
        if bad or len(set(v)) != len(v):
            what = ", ".join(allowed) or "none (the table has none)"
            raise ParameterError(name, f"must be distinct names of {what}; got {v!r}")


def _contact_slope(law: GuidewheelLaw) -> float:
    """A wheel's slope in contact: at ``s = 0`` where it touches there, else its spring's."""
    return float(law.slope(0.0)) if bool(law.in_contact(0.0)) else float(law.k1)


def _slopes(model: NonlinearModel, el: ContactElements, state) -> np.ndarray:
    """Each element's slope in the state, shape (E,)."""
    t = model.table
    k = model.slopes()
    for w, e in zip(el.wheels, el.wheel_index, strict=True):
        k[e] = _contact_slope(model.laws[t.laws[e]]) if w in state.contact else 0.0
    for e, w in el.gates:
        if el.wheels[w] not in state.contact:
            k[e] = 0.0
    for s, e in zip(el.stops, el.stop_index, strict=True):
        if s in state.stops:  # beyond the free band: the slope at (and past) the last break
            law = model.laws[t.laws[e]]
            k[e] = float(law.slope(law.breaks[-1] if law.breaks else 0.0))
    return k


def _subsets(names) -> list[tuple]:
    """Every subset, the empty one first, then by size (the AIRTRANS table's stop order)."""
    return [tuple(c) for r in range(len(names), -1, -1)
            for c in itertools.combinations(names, r)][::-1]


def _few(names) -> list[tuple]:
    """None, each alone, all."""
    return list(dict.fromkeys([(), *[(x,) for x in names], tuple(names)]))


@dataclass(frozen=True)
class _Enumeration:
    states: tuple
    mirrors: tuple
    folded: int
    note: str


def _enumerate(el: ContactElements, fold: bool, max_states: int) -> _Enumeration:
    wheel_sets = _subsets(el.wheels)[::-1]  # all wheels first, as the AIRTRANS table
    kept, mirrors, seen = [], [], set()
    for w in wheel_sets:
        m = el.mirrored(w) if fold else None
        if m is not None and m in seen and m != w:
            continue
        seen.add(w)
        kept.append(w)
        mirrors.append(list(m) if m is not None and m != w else None)
    stop_sets, lag_sets = _subsets(el.stops), _subsets(el.tyres)
    notes = []
    for kind, which in (("tyres' lag", "lag"), ("stops'", "stop")):
        if len(kept) * len(stop_sets) * len(lag_sets) <= max_states:
            break
        full = lag_sets if which == "lag" else stop_sets
        few = _few(el.tyres if which == "lag" else el.stops)
        notes.append(f"the {kind} sets limited to none, each alone and all ({len(few)} of "
                     f"{len(full)}: at most {max_states} states)")
        if which == "lag":
            lag_sets = few
        else:
            stop_sets = few
    total = len(kept) * len(stop_sets) * len(lag_sets)
    if total > max_states:
        raise ParameterError("states", f"{total} contact states even with the lag and stop "
                                       f"sets limited (at most {max_states}); give the states")
    states = tuple(TableContactState(w, s, lg) for lg in lag_sets for s in stop_sets
                   for w in kept)
    per = len(stop_sets) * len(lag_sets)
    return _Enumeration(states, tuple(mirrors) * per, (len(wheel_sets) - len(kept)) * per,
                        "; ".join(notes))


def _model(params, dof: int, slip: str) -> NonlinearModel:
    return NonlinearModel(params, "nonlinear", dof=dof, slip=slip)


def table_contact_states(params, *, dof: int = 6, slip: str = "complete", fold: bool = True,
                         max_states: int = MAX_STATES) -> tuple:
    """The contact states of a vehicle's table: every set of guidewheels in contact (the
    mirror images folded), x every set of stops touched, x every set of tyres lagged
    (bounded: see the module notes).

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle (a bogie layout, a model file's; the AIRTRANS one too).
    dof : {6, 4}
        The AIRTRANS model's (a table's is its own).
    slip : {"report", "complete"}
        The AIRTRANS slip angle (a table's is the complete one).
    fold : bool
        Leave out the mirror image of a state listed.
    max_states : int
        The most states.

    Returns
    -------
    tuple of TableContactState

    Examples
    --------
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> s = table_contact_states(generic_bogie_centre())
    >>> len(s), s[0].contact
    (136, ('1l', '1r', '2l', '2r', '3l', '3r', '4l', '4r'))
    """
    el = contact_elements(_model(params, dof, slip))
    return _enumerate(el, fold, max_states).states


def table_state_matrix(params, state=None, *, dof: int = 6,
                       slip: str = "complete") -> np.ndarray:
    """The state matrix of one contact state of a table at the vehicle's speed.

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle (its ``V`` [m/s] the speed).
    state : TableContactState, optional
        Default: every wheel in contact, no stop touched, no tyre lagged.
    dof : {6, 4}
        The AIRTRANS model's (a table's is its own).
    slip : {"report", "complete"}
        The AIRTRANS slip angle.

    Returns
    -------
    ndarray, shape (2 n + L, 2 n + L)
        ``A`` of ``x' = A x``, ``x = (q, q', l)`` [1/s and mixed units].

    Examples
    --------
    >>> import numpy as np, guideride as gr
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> p = generic_bogie_side()
    >>> bool(np.allclose(table_state_matrix(p), gr.linearize(p).A))
    True
    """
    model = _model(params, dof, slip)
    el = contact_elements(model)
    state = TableContactState(el.wheels) if state is None else state
    _check_state(el, state)
    return _state_matrices(state_parts([model]), model, el, state, [params.V])[0]


def _state_matrices(parts, model, el, state, V):
    lagged = [el.tyres.index(x) for x in state.lagged]
    return lag_matrices(parts, _slopes(model, el, state), [list(el.tyre_index[j])
                                                           for j in lagged], V,
                        [el.tyre_sigma[j] for j in lagged])


def table_contact_state_table(params, speeds, *, dof: int = 6, slip: str = "complete",
                              states=None, fold: bool = True,
                              max_states: int = MAX_STATES) -> ContactStateTable:
    """The eigenvalues of each contact state of a table over a speed sweep.

    Parameters
    ----------
    params : ConfigurationParameters or ModelVehicle
        The vehicle and its laws.
    speeds : ndarray, shape (S,)
        The speeds [m/s], each > 0 (checked by the caller).
    dof : {6, 4}
        The AIRTRANS model's (a table's is its own).
    slip : {"report", "complete"}
        The AIRTRANS slip angle.
    states : sequence of TableContactState, optional
        Default all of :func:`table_contact_states`.
    fold : bool
        Leave out mirror images.
    max_states : int
        The most states.

    Returns
    -------
    ContactStateTable
        With :attr:`~ContactStateTable.elements` set.

    Examples
    --------
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> t = table_contact_state_table(generic_bogie_side(), [5.0, 15.0])
    >>> len(t.states), t.folded, t.dof
    (136, 120, 7)
    """
    V = np.asarray(speeds, dtype=float)
    models = [_model(params.replace(V=float(v)), dof, slip) for v in V]
    el = contact_elements(models[0])
    if states is None:
        en = _enumerate(el, fold, max_states)
    else:
        for s in states:
            _check_state(el, s)
        en = _Enumeration(tuple(states), None, 0, "the states given")
    parts = state_parts(models)
    m0 = models[0]
    S = m0.linearize().normalization()  # Table 2's for AIRTRANS; SI (ones) for a table
    g, worst_mode, worst_speed = sweep_states(
        (_state_matrices(parts, m0, el, s, V) for s in en.states), len(en.states), V, S,
        m0.state_names)
    return ContactStateTable(en.states, V, g, worst_mode, worst_speed, m0.n, m0.slip,
                             getattr(params, "label", params.name),
                             max(el.tyre_sigma, default=0.0), el.to_dict(), en.folded,
                             en.mirrors, en.note)
