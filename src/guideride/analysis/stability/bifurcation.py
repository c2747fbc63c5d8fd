"""The bifurcation diagram of a vehicle against speed: its limit cycles at each speed,
found by brute force from a set of initial amplitudes (:func:`.limit_cycles.find_cycles`)
and followed by continuation, the speed swept up and then down.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import ParameterError
from ...vehicle.configurations import configuration_of
from ...vehicle.parameters import VehicleParameters
from .limit_cycles import Outcome, VehicleFlow, find_cycles

#: The amplitude [m or rad] beyond which a motion counts as unbounded; the initial
#: amplitude must be below it.
CEILING = 1.0
#: The coordinates whose names start so are angles [rad]; the others lengths [m].
ANGLE_PREFIX = ("psi", "theta", "phi")

__all__ = ["BifurcationDiagram", "bifurcation_diagram"]


@dataclass
class BifurcationDiagram:
    """The steady motions of a vehicle against speed.

    Attributes
    ----------
    speeds : ndarray
        [m/s].
    found : list of list of Outcome
        At each speed, where each start went (brute force from the set of initial
        amplitudes).
    up, down : list of Outcome
        The continuation: at each speed, where the last state of the previous speed
        went, sweeping up and down (after an unbounded motion, the largest initial
        amplitude's outcome instead).
    names : tuple of str
        The coordinates.
    meta : dict
        ``vehicle``, ``model``, ``dof``, ``section`` (its coordinate), ``amplitudes``.
    """

    speeds: np.ndarray
    found: list
    up: list
    down: list
    names: tuple
    meta: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        nc = sum(o.kind == "cycle" for row in self.found for o in row)
        return (f"BifurcationDiagram: {self.meta.get('vehicle')} ({self.meta.get('model')} "
                f"laws), {self.speeds.size} speeds {self.speeds[0]:.4g}-{self.speeds[-1]:.4g} "
                f"m/s, {nc} cycles found")

    def _one(self, o: Outcome, V: float) -> dict:
        d = {"speed_m_s": float(V), "kind": o.kind, "start": o.start, "time_s": o.time,
             "amplitude": dict(zip(self.names, o.amplitude.tolist(), strict=True))}
        if o.cycle is not None:
            d["cycle"] = o.cycle.to_dict(list(self.names))
        return d

    def to_dict(self) -> dict:
        """The JSON form: ``speeds_m_s``, ``found`` (per speed, each start's outcome),
        ``sweep_up`` and ``sweep_down`` (the continuation), ``meta``."""
        return {"vehicle": self.meta.get("vehicle"), "model": self.meta.get("model"),
                "dof": self.meta.get("dof"), "section": self.meta.get("section"),
                "initial_amplitudes": self.meta.get("amplitudes"),
                "speeds_m_s": self.speeds.tolist(),
                "found": [[self._one(o, V) for o in row]
                          for V, row in zip(self.speeds, self.found, strict=True)],
                "sweep_up": [self._one(o, V) for V, o in zip(self.speeds, self.up,
                                                             strict=True)],
                "sweep_down": [self._one(o, V) for V, o in zip(self.speeds, self.down,
                                                               strict=True)]}

    def to_xarray(self):
        """The continued branches' section-coordinate amplitude against speed."""
        import xarray as xr

        c = self.names.index(self.meta["section"])
        return xr.Dataset({"up": ("speed", [o.amplitude[c] for o in self.up]),
                           "down": ("speed", [o.amplitude[c] for o in self.down])},
                          coords={"speed": ("speed", self.speeds, {"units": "m/s"})})

    def rows(self) -> list[dict]:
        """One row per outcome (the CSV)."""
        rows = []
        for which, lists in (("found", self.found), ("up", [[o] for o in self.up]),
                             ("down", [[o] for o in self.down])):
            for V, row in zip(self.speeds, lists, strict=True):
                for o in row:
                    r = {"set": which, "speed_m_s": float(V), "kind": o.kind,
                         "start": o.start}
                    for nm, a in zip(self.names, o.amplitude, strict=True):
                        r[f"{nm}_amplitude"] = float(a)
                    cy = o.cycle
                    r["period_s"] = cy.period if cy else float("nan")
                    r["largest_multiplier_abs"] = (abs(cy.largest_multiplier) if cy
                                                   else float("nan"))
                    r["passenger_m_s2"] = (cy.extras.get("passenger_m_s2", float("nan"))
                                           if cy else float("nan"))
                    rows.append(r)
        return rows

    def summary_lines(self) -> list[str]:
        c = self.names.index(self.meta["section"])
        unit = "rad" if self.meta["section"].startswith(ANGLE_PREFIX) else "m"
        out = []
        for V, u, d in zip(self.speeds, self.up, self.down, strict=True):
            def one(o):
                if o.cycle is None:
                    return f"{o.kind}"
                cy = o.cycle
                return (f"cycle {o.amplitude[c]:.3g} {unit} ({self.meta['section']}), "
                        f"{1 / cy.period:.4g} Hz, |mu| {abs(cy.largest_multiplier):.4f}, "
                        f"passenger {cy.extras.get('passenger_m_s2', float('nan')):.3g} "
                        "m/s^2")
            out.append(f"{V:.4g} m/s: up {one(u)}; down {one(d)}")
        return out

    def plot(self, path=None):
        """Amplitude of the section coordinate against speed: the cycles found (stable
        black, unstable red) and the two sweeps.

        Parameters
        ----------
        path : str or Path, optional
            Also write the figure there (.png, .pdf, .svg; atomically).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...plotting import plot_bifurcation

        return plot_bifurcation(self, path)


def bifurcation_diagram(params: VehicleParameters, speeds, *, model: str = "nonlinear",
                        dof: int = 6, amplitude: float = 5e-3, n_starts: int = 3,
                        block: float = 5.0, max_time: float = 120.0,
                        rtol: float = 1e-4, progress=None) -> BifurcationDiagram:
    """Limit cycles of a vehicle at each speed, by brute force and by continuation.

    Parameters
    ----------
    params : VehicleParameters or ConfigurationParameters or ModelVehicle
        The vehicle: the AIRTRANS (its nonlinear model, :class:`VehicleFlow`) or any
        other element table (:class:`~.table_flow.TableFlow`: the table's laws on the
        compiled RK4).
    speeds : array_like
        [m/s], > 0, increasing.
    model : {"nonlinear", "linear"}
        The element laws.
    dof : {6}
        Degrees of freedom: the AIRTRANS runs its 6-DOF model (4 is refused); a table
        has its own.
    amplitude : float
        The largest initial amplitude [m or rad], > 0 and below the bound of an
        unbounded motion, 1 m (of the section coordinate, in the
        shape of the least-damped mode of the linear laws); the set is ``n_starts`` values spaced
        geometrically down to ``amplitude / 100``.
    n_starts : int
        Number of initial amplitudes.
    block, max_time, rtol :
        As for :func:`find_cycles`.
    progress : callable, optional
        Called with one line of text before each speed of each sweep.

    Returns
    -------
    BifurcationDiagram

    Examples
    --------
    >>> import guideride as gr
    >>> bd = bifurcation_diagram(gr.airtrans(), [3.0], n_starts=1, block=2.0)
    >>> bd.up[0].kind
    'equilibrium'
    """
    V = np.atleast_1d(np.asarray(speeds, dtype=float))
    if V.size < 1 or not np.all(np.isfinite(V)) or np.any(V <= 0):
        raise ParameterError("speeds", f"must be finite and > 0 m/s, got {V.tolist()}")
    if V.size > 1 and not np.all(np.diff(V) > 0):
        raise ParameterError("speeds", "must increase")
    if not (np.isfinite(amplitude) and 0 < amplitude < CEILING):
        raise ParameterError("amplitude", f"must be finite, > 0 and < {CEILING:g} m (the "
                                          f"bound of an unbounded motion), got {amplitude!r}")
    table = configuration_of(params) != "airtrans"
    if not table and int(dof) != 6:
        raise ParameterError("dof", f"the limit cycles run the 6-DOF model only, got {dof!r}")
    amps = amplitude * np.geomspace(1.0, 0.01, int(n_starts)) if n_starts > 1 else \
        np.array([float(amplitude)])
    kw = dict(block=block, max_time=max_time, rtol=rtol, floor=1e-12, ceiling=CEILING)
    found, up, down = [], [None] * V.size, [None] * V.size

    def say(sweep: str, i: int) -> None:
        if progress is not None:
            k = V.size - i if sweep == "down" else i + 1
            progress(f"limit cycles: sweep {sweep}, speed {k} of {V.size} ({V[i]:.4g} m/s)")
    flows = [_flow(params.replace(V=float(v)), model, dof) for v in V]
    sec_name = None
    last = {"up": None, "down": None}
    for i, fl in enumerate(flows):
        say("up", i)
        # the starts' shape and the section from the linear laws (the mode at a finite
        # amplitude: a regularized friction law is a stiff viscous damper at rest)
        shape, c = _flow(fl.params, "linear", dof).mode_shape()
        if sec_name is None:
            sec_name, sec = fl.names[c], c
        starts = np.stack([a * shape for a in amps], axis=1)
        if table:  # about the equilibrium, each lag state at its static argument
            starts = fl.starts(starts)
        labels = [f"amplitude {a:.3g}" for a in amps]
        if last["up"] is not None:
            starts = np.column_stack([starts, last["up"]])
            labels.append("continued up")
        res = find_cycles(fl, starts, section=sec, labels=labels, **kw)
        if last["up"] is None:
            res.append(res[0])
        found.append(res[: amps.size])
        up[i] = res[-1]
        last["up"] = _carried(up[i])
    for i in range(V.size - 1, -1, -1):
        if i == V.size - 1 or last["down"] is None:
            down[i] = _best(found[i])
        else:
            say("down", i)
            down[i] = find_cycles(flows[i], last["down"][:, None], section=sec,
                                  labels=["continued down"], **kw)[0]
        last["down"] = _carried(down[i])
    if table:
        dof = flows[0].n
    meta = {"vehicle": params.name, "model": model, "dof": dof, "section": sec_name,
            "amplitudes": amps.tolist()}
    return BifurcationDiagram(V, found, up, down, tuple(flows[0].names), meta)


def _flow(params, model: str, dof: int):
    """The flow of a vehicle at its speed: :class:`VehicleFlow` (the AIRTRANS) or
    :class:`~.table_flow.TableFlow` (any other element table)."""
    if configuration_of(params) == "airtrans":
        return VehicleFlow(params, model, dof)
    from .table_flow import TableFlow

    return TableFlow(params, model, dof)


def _carried(o: Outcome):
    """The state a sweep carries to the next speed: a cycle's or an unsettled motion's;
    none after an equilibrium or an unbounded motion (the next speed's outcome is then
    that of its largest initial amplitude)."""
    return o.state if o.kind in ("cycle", "unsettled") else None


def _best(outcomes):
    """The start of largest amplitude (its outcome starts a sweep)."""
    return outcomes[0]
