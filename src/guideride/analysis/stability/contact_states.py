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
from .contact_tables import (
    NEUTRAL_RTOL,
    ContactStateTable,
    lag_matrices,
    state_parts,
    sweep_states,
    table_contact_state_table,
    table_contact_states,
    table_state_matrix,
)

__all__ = ["ContactState", "ContactStateTable", "all_contact_states", "contact_state_matrix",
           "contact_state_table", "WHEELS", "STOPS", "TYRES", "NEUTRAL_RTOL"]

#: The guidewheels, by their K1 elements (``k1_fl`` ...): front/rear, left/right.
WHEELS = ("fl", "fr", "rl", "rr")
#: The guidebar stops (``k2_f``, ``k2_r``).
STOPS = ("front", "rear")
#: The tyres (axles) whose slip can lag (``c_f``/``c_t_f``, ``c_r``/``c_t_r``).
TYRES = ("front", "rear")
_AXLE = {"front": "f", "rear": "r"}
#: The mirror image (left <-> right) of each guidewheel.
MIRROR = {"fl": "fr", "fr": "fl", "rl": "rr", "rr": "rl"}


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
        return table_state_matrix(params, state, dof=dof, slip=slip)
    state = ContactState() if state is None else state
    _check(params, dof, slip)
    model = NonlinearModel(params, nonlinear_laws(params), dof=dof, slip=slip)
    return _matrices(state_parts([model]), _slopes(model, state), state, [params.V],
                     _relaxation_length(params))[0]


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


def _normalization(params, dof) -> np.ndarray:
    p, xs = params, x_star(params)
    full = {"x_f": 1 / xs, "x_r": 1 / xs, "theta_f": p.r1 / (p.n_f * xs),
            "theta_r": p.r1 / (p.n_r * xs), "x_m": 1 / xs, "psi": p.d2 / xs}
    names = STATE_NAMES_6 if dof == 6 else STATE_NAMES_4
    return np.array([full[s] for s in names])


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

