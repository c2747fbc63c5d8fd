"""The undamped modes (eq. 36) drawn in plan view: the body, the guidebars with their
guidewheels and the wheel assemblies displaced by each mode shape, on the guideway.

The stations along the vehicle are the vehicle's (guidebars at ``+/-d1``, wheel
assemblies at ``+/-d2`` from the CG, :func:`guideride.model.table.coordinate_stations`);
the lateral sizes (channel, body and track widths) are *schematic*, since the model
has none. The shapes are those of :func:`guideride.modes` (Tables 5/6), taken back from
their normalised variables to metres and radians and scaled so that the largest lateral
displacement drawn is ``amplitude``: the displacements are exaggerated, the relative
motion of the parts is the mode's. The 4-DOF model's guidebars follow the wheel
assemblies through the rigid links (``z = T q``).

:func:`mode_panels` gives the lines of each mode; :func:`plot_mode_plan` draws them and
:func:`animate_mode_plan` writes them as an animation (``.gif`` with matplotlib's Pillow
writer, ``.mp4`` with its ffmpeg writer), both through :mod:`guideride.plotting`
(:func:`~guideride.plotting.plot_plan_modes`, :func:`~guideride.plotting.animate_plan_modes`),
which draws and writes the file atomically.

Any other layout (``bogie-side``, ``bogie-centre``, with or without roll, and a model
file's vehicle) is drawn from its element table alone (:func:`table_plan`), as
:mod:`guideride.vehicle.sketch` draws it at rest: each body is a lateral coordinate
and the heading coordinate at the same station (``coordinate_stations``), drawn as a
box over the stations of the elements that act on it; the guidewheels are the elements
with a guidance input, at their stations, each displaced by ``-(a_z . z) / a_u`` (the
wheel's own lateral displacement, read off its argument row); the tyres are the elements
whose argument has a displacement and a rate part and no input (a slip), turned to
their heading, the slip's displacement part ``a_z . z`` with the sign that makes the
slip ``heading - lateral rate / V`` (read off its rate part). A roll coordinate cannot
be seen from above: its
normalised shape is written in the panel's title (``roll phi_c +0.19``, positive left
side down).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..model.linear import LinearModel
from .modal import modes as compute_modes

__all__ = ["PlanGeometry", "TablePlanGeometry", "TablePlan", "mode_shapes_6", "plan_lines",
           "table_plan", "table_plan_lines", "mode_panels", "plot_mode_plan", "animate_mode_plan"]


@dataclass(frozen=True)
class PlanGeometry:
    """The schematic lateral sizes of the plan view [m] (the model has none).

    Attributes
    ----------
    channel_half_width : float
        From the vehicle's centre line to each guideway wall, where the guidewheels run
        [m].
    body_half_width : float
        Half the body's width [m].
    body_overhang : float
        Body length beyond the guidebar stations [m].
    track_half_width : float
        From the centre line to each tyre of a wheel assembly [m].
    tyre_half_length : float
        Half a tyre's length in plan [m].
    """

    channel_half_width: float = 1.0
    body_half_width: float = 0.85
    body_overhang: float = 0.6
    track_half_width: float = 0.55
    tyre_half_length: float = 0.35


def mode_shapes_6(model: LinearModel):
    """The undamped modes of a model and their shapes in the 6 coordinates.

    Parameters
    ----------
    model : LinearModel
        From :func:`guideride.linearize` (6- or 4-DOF).

    Returns
    -------
    modes : guideride.analysis.modal.Modes
        :func:`guideride.modes` of the model.
    shapes : ndarray, shape (n_modes, 6)
        Each mode's shape in ``(x_f, x_r, theta_f, theta_r, x_m, psi)`` [m, rad], the
        normalised shape of the modes table taken back to SI (unscaled). For another
        layout, in its table's coordinates (``model.table.coordinates``) [m, rad].

    Examples
    --------
    >>> import guideride as gr
    >>> m, z = mode_shapes_6(gr.linearize(gr.airtrans(), 4))
    >>> z.shape
    (4, 6)
    """
    m = compute_modes(model)
    S = model.normalization()
    q = np.array([[u.shape[n] for n in m.coordinate_names] for u in m.undamped]) / S
    return m, q @ np.asarray(model.T).T


def plan_lines(params, z, *, geometry: PlanGeometry | None = None) -> dict:
    """The plan-view lines of the vehicle displaced by ``z``.

    Parameters
    ----------
    params : VehicleParameters
        The vehicle (its stations ``d1``, ``d2`` [m]).
    z : array_like, shape (6,)
        ``(x_f, x_r, theta_f, theta_r, x_m, psi)`` [m, rad], already scaled.
    geometry : PlanGeometry, optional
        The schematic sizes.

    Returns
    -------
    dict
        Name -> ``(x, y)`` arrays [m] (x along the guideway, forward; y lateral, left):
        ``body``, ``guidebar_f``, ``guidebar_r``, ``guidewheels`` (the four wheel
        centres, fl fr rl rr), ``tyre_fl`` ... ``tyre_rr``, ``link_f``, ``link_r``.

    Examples
    --------
    >>> import guideride as gr
    >>> lines = plan_lines(gr.airtrans(), [0.1, 0, 0, 0, 0, 0])
    >>> [round(float(v), 3) for v in lines["guidewheels"][1][:2]]
    [1.1, -0.9]
    """
    g = PlanGeometry() if geometry is None else geometry
    xf, xr, thf, thr, xm, psi = np.asarray(z, dtype=float).reshape(6)
    d1, d2 = params.d1, params.d2
    L, W = d1 + g.body_overhang, g.body_half_width

    def body_point(xi, eta):  # a point of the rigid body, small angles
        return xi - eta * psi, eta + xm + xi * psi

    corners = [(L, W), (L, -W), (-L, -W), (-L, W), (L, W)]
    bx, by = np.array([body_point(*c) for c in corners]).T
    b = g.channel_half_width
    out = {"body": (bx, by),
           "guidebar_f": (np.array([d1, d1]), np.array([xf + b, xf - b])),
           "guidebar_r": (np.array([-d1, -d1]), np.array([xr + b, xr - b])),
           "guidewheels": (np.array([d1, d1, -d1, -d1]),
                           np.array([xf + b, xf - b, xr + b, xr - b]))}
    for axle, xi, th in (("f", d2, thf), ("r", -d2, thr)):
        cx, cy = body_point(xi, 0.0)
        out[f"link_{axle}"] = (np.array([cx, d1 if axle == "f" else -d1]),
                               np.array([cy, xf if axle == "f" else xr]))
        heading = psi + th  # the wheel assembly steers relative to the body
        for side, eta in (("l", g.track_half_width), ("r", -g.track_half_width)):
            px, py = body_point(xi, eta)
            dx, dy = g.tyre_half_length, g.tyre_half_length * heading  # small angles
            out[f"tyre_{axle}{side}"] = (np.array([px - dx, px + dx]),
                                         np.array([py - dy, py + dy]))
    return out


@dataclass(frozen=True)
class TablePlanGeometry:
    """The nominal lateral sizes of a table layout's plan view [m] (not model
    parameters: those of :mod:`guideride.vehicle.sketch`).

    Attributes
    ----------
    wall_half_width : float
        From the centre line to each sidewall's face [m].
    beam_half_width : float
        Half the centre beam's width [m].
    wheel_radius : float
        A guidewheel's radius in plan [m] (its centre sits this far off the wall's
        or the beam's face).
    body_half_width : float
        Half the main body's (carbody's) width [m].
    frame_half_width : float
        Half the width of every other body (a bogie frame) [m].
    body_overhang : float
        The main body's length beyond the outermost element station [m].
    frame_overhang : float
        Another body's length beyond its outermost element station [m].
    track_half_width : float
        From a body's centre line to each tyre of an axle [m].
    tyre_half_length : float
        Half a tyre's length in plan [m].
    """

    wall_half_width: float = 1.35
    beam_half_width: float = 0.12
    wheel_radius: float = 0.16
    body_half_width: float = 1.15
    frame_half_width: float = 0.506
    body_overhang: float = 0.8
    frame_overhang: float = 0.15
    track_half_width: float = 0.828
    tyre_half_length: float = 0.28


@dataclass(frozen=True)
class TablePlan:
    """What of an element table the plan view draws (:func:`table_plan`).

    Attributes
    ----------
    bodies : tuple of (str, int, int, float, float, float)
        Each body's name, its lateral and heading coordinate's index (-1 where it has
        none), its station [m], its half length and its half width [m].
    wheels : tuple of (str, int, int, float, float, float)
        Each guidewheel element's name, its index, its body, its station [m], its lateral
        position at rest [m] and ``1 / a_u`` of its input [-].
    tyres : tuple of (str, int, int, float, float)
        Each tyre's element name, its index, its body, its station [m] and the sign of
        its slip (the slip is ``sign (heading - lateral rate / V)``: -1 for the bogie
        layouts' ``(y' + x psi')/V - psi``, +1 for the report's ``theta - x_m'/V``).
    roll : tuple of str
        The roll coordinates (shown in the titles).
    main : int
        The main body (the carbody: the passenger's lateral row), drawn as ``body``.
    beam : bool
        Whether the guidance is a centre beam (else sidewalls).
    geometry : TablePlanGeometry
        The nominal sizes.
    """

    bodies: tuple
    wheels: tuple
    tyres: tuple
    roll: tuple
    main: int
    beam: bool
    geometry: TablePlanGeometry


def _body_of(table, column, bodies, default: int = 0) -> int:
    """The body (index into ``bodies``) whose coordinates an element acts on most
    (``default`` where it acts on none of them: a wheel assembly's steer alone)."""
    best, owner = 0.0, default
    for k, (_, iy, ip, *_) in enumerate(bodies):
        w = sum(abs(float(column[i])) for i in (iy, ip) if i >= 0)
        if w > best:
            best, owner = w, k
    return owner


def table_plan(table, *, geometry: TablePlanGeometry | None = None) -> TablePlan:
    """The bodies, guidewheels and tyres of an element table, for the plan view.

    Parameters
    ----------
    table : ElementTable
        A layout's table (:func:`guideride.model.table.element_table`), with its
        coordinate, element and input stations.
    geometry : TablePlanGeometry, optional
        The nominal sizes.

    Returns
    -------
    TablePlan

    Examples
    --------
    >>> from guideride.model.table import element_table
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> plan = table_plan(element_table(generic_bogie_side()))
    >>> [b[0] for b in plan.bodies], len(plan.wheels), len(plan.tyres)
    (['y_c', 'y_1', 'y_2'], 8, 4)
    """
    g = TablePlanGeometry() if geometry is None else geometry
    kinds, names = table.kinds, table.coordinates
    zst = (np.zeros(table.n) if table.coordinate_stations is None
           else np.asarray(table.coordinate_stations, dtype=float))
    est = (np.zeros(table.E) if table.element_stations is None
           else np.asarray(table.element_stations, dtype=float))
    heading = [i for i, k in enumerate(kinds) if k == "heading"]
    raw, used = [], set()
    for i, k in enumerate(kinds):
        if k != "lateral":
            continue
        ip = next((j for j in heading if j not in used and np.isclose(zst[j], zst[i])), -1)
        used.add(ip)
        raw.append((names[i], i, ip, float(zst[i])))
    raw += [(names[j], -1, j, float(zst[j])) for j in heading if j not in used]
    if not raw:
        raise ParameterError("vehicle", "has no lateral or heading coordinate to draw in "
                                        "plan view")
    main = table.lateral_row if table.lateral_row is not None else table.passenger[2]
    main_body = _body_of(table, main, [(*b, 0, 0) for b in raw])
    b = np.asarray(table.b)
    bodies = []
    for k, (name, iy, ip, x0) in enumerate(raw):
        if k == main_body:
            reach = float(np.max(np.abs(est - x0), initial=0.0)) + g.body_overhang
            bodies.append((name, iy, ip, x0, reach, g.body_half_width))
            continue
        acts = [e for e in range(table.E)
                if any(i >= 0 and b[i, e] != 0.0 for i in (iy, ip))]
        reach = float(np.max(np.abs(est[acts] - x0), initial=0.0)) + g.frame_overhang
        bodies.append((name, iy, ip, x0, reach, g.frame_half_width))
    a_z, a_v, a_u = (np.asarray(table.a_z), np.asarray(table.a_v), np.asarray(table.a_u))
    sides = tuple(table.input_sides)
    beam = bool(sides) and all(s == "beam" for s in sides)
    wheels, tyres, seen = [], [], set()
    for e, name in enumerate(table.names):
        owner = _body_of(table, b[:, e], bodies, main_body)
        inputs = np.flatnonzero(a_u[e])
        if inputs.size == 1 and np.any(a_z[e]):
            j, gain = int(inputs[0]), float(a_u[e, inputs[0]])
            side = sides[j] if j < len(sides) else "beam"
            if side == "beam":
                y0 = np.sign(gain) * (g.beam_half_width + g.wheel_radius)
            else:
                y0 = (1.0 if side == "left" else -1.0) * (g.wall_half_width - g.wheel_radius)
            wheels.append((name, e, owner, float(est[e]), float(y0), 1.0 / gain))
        elif inputs.size == 0 and np.any(a_z[e]) and np.any(a_v[e]):
            key = (owner, round(float(est[e]), 9))  # one tyre per axle (force and moment)
            if key not in seen:
                seen.add(key)
                # the slip is sign (heading - lateral rate / V): the sign from the rate part
                lat = [i for i, k in enumerate(kinds) if k == "lateral"]
                rate = a_v[e, lat] if lat else a_v[e]
                sign = -1.0 if rate[int(np.argmax(np.abs(rate)))] > 0 else 1.0
                tyres.append((name, e, owner, float(est[e]), sign))
    roll = tuple(names[i] for i, k in enumerate(kinds) if k == "roll")
    return TablePlan(tuple(bodies), tuple(wheels), tuple(tyres), roll, main_body, beam, g)


def table_plan_lines(table, plan: TablePlan, z) -> dict:
    """The plan-view lines of a table layout displaced by ``z``.

    Parameters
    ----------
    table : ElementTable
        The layout's table.
    plan : TablePlan
        From :func:`table_plan`.
    z : array_like, shape (n,)
        The table's coordinates [m, rad], already scaled.

    Returns
    -------
    dict
        Name -> ``(x, y)`` arrays [m]: ``body`` (the carbody), ``frame_<name>`` (every
        other body), ``guidewheels`` (every wheel centre), ``arm_<element>`` (from the
        body's centre line to the wheel) and ``tyre_<element>``.

    Examples
    --------
    >>> import numpy as np
    >>> from guideride.model.table import element_table
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> t = element_table(generic_bogie_centre())
    >>> z = np.zeros(t.n)
    >>> z[t.coordinates.index("y_1")] = 0.1
    >>> x, y = table_plan_lines(t, table_plan(t), z)["guidewheels"]
    >>> [round(float(v), 3) for v in y[:2]]
    [0.38, -0.18]
    """
    z = np.asarray(z, dtype=float).reshape(table.n)
    a_z = np.asarray(table.a_z)
    g = plan.geometry

    def pose(k):
        _, iy, ip, x0, _, _ = plan.bodies[k]
        return x0, (z[iy] if iy >= 0 else 0.0), (z[ip] if ip >= 0 else 0.0)

    def point(k, x, eta):  # a point of body k at station x, eta left of its centre line
        x0, y, psi = pose(k)
        return x - eta * psi, eta + y + (x - x0) * psi

    out = {}
    for k, (name, _, _, x0, L, W) in enumerate(plan.bodies):
        corners = [(x0 + L, W), (x0 + L, -W), (x0 - L, -W), (x0 - L, W), (x0 + L, W)]
        xs, ys = zip(*(point(k, *c) for c in corners), strict=True)
        out["body" if k == plan.main else f"frame_{name}"] = (np.array(xs), np.array(ys))
    wx, wy = [], []
    for name, e, k, x, y0, inv in plan.wheels:
        y = y0 - inv * float(a_z[e] @ z)
        wx.append(x)
        wy.append(y)
        px, py = point(k, x, 0.0)
        out[f"arm_{name}"] = (np.array([px, x]), np.array([py, y]))
    out["guidewheels"] = (np.array(wx), np.array(wy))
    for name, e, k, x, sign in plan.tyres:
        heading = sign * float(a_z[e] @ z)
        for side, eta in (("l", g.track_half_width), ("r", -g.track_half_width)):
            px, py = point(k, x, eta)
            dx, dy = g.tyre_half_length, g.tyre_half_length * heading  # small angles
            out[f"tyre_{name}{side}"] = (np.array([px - dx, px + dx]),
                                         np.array([py - dy, py + dy]))
    return out


def _scale(params, z, amplitude, geometry) -> float:
    """The factor that makes the AIRTRANS's largest lateral displacement drawn
    ``amplitude``."""
    return _scale_lines(lambda q: plan_lines(params, q, geometry=geometry), z, amplitude)


def _scale_lines(lines, z, amplitude) -> float:
    """The factor that makes the largest lateral displacement that ``lines`` draws
    ``amplitude``."""
    still, moved = lines(np.zeros_like(z)), lines(z)
    big = max(float(np.max(np.abs(moved[k][1] - still[k][1]), initial=0.0)) for k in still)
    return amplitude / big if big > 0 else 0.0


def _check_amplitude(amplitude):
    a = float(amplitude)
    if not (np.isfinite(a) and a > 0):
        raise ParameterError("amplitude", f"must be a finite length > 0 m, got {amplitude!r}")
    return a


def _title(u, roll=()) -> str:
    f = f"{u.frequency_hz:.3g} Hz" if u.kind == "oscillatory" else \
        f"real, rate {u.rate_1_s:.3g} 1/s"
    turn = "".join(f"; roll {r} {round(u.shape[r], 2) + 0.0:+.2f}" for r in roll)
    return f"mode {u.mode}: {f}{turn}"


def mode_panels(model: LinearModel, *, amplitude: float = 0.3, geometry=None):
    """The plan-view panels of the undamped modes, for :mod:`guideride.plotting`.

    Parameters
    ----------
    model : LinearModel
        From :func:`guideride.linearize`, of any layout.
    amplitude : float
        The largest lateral displacement drawn in each mode [m].
    geometry : PlanGeometry or TablePlanGeometry, optional
        The schematic lateral sizes (:class:`PlanGeometry` for the AIRTRANS,
        :class:`TablePlanGeometry` for another layout).

    Returns
    -------
    panels : list of (str, dict, dict)
        Each mode's title, the undisplaced and the displaced lines (:func:`plan_lines`,
        or :func:`table_plan_lines` for another layout, whose titles add each roll
        coordinate's normalised shape, positive left side down).
    layout : dict
        ``walls``, ``beam``, ``xlim``, ``ylim`` [m] and ``suptitle`` of
        :func:`guideride.plotting.plot_plan_modes`.

    Examples
    --------
    >>> import guideride as gr
    >>> panels, layout = mode_panels(gr.linearize(gr.airtrans()))
    >>> len(panels), panels[0][0]
    (6, 'mode 1: 1.63 Hz')
    >>> from guideride.vehicle.configurations import generic_bogie_side
    >>> panels, layout = mode_panels(gr.linearize(generic_bogie_side()))
    >>> panels[0][0]
    'mode 1: 0.822 Hz; roll phi_c +0.19'
    """
    amplitude = _check_amplitude(amplitude)
    if model.table is not None:
        return _table_panels(model, amplitude, geometry)
    g = PlanGeometry() if geometry is None else geometry
    if not isinstance(g, PlanGeometry):
        raise ParameterError("geometry", "must be a PlanGeometry for configuration "
                                         f"'airtrans', got {type(g).__name__}")
    p = model.params
    m, shapes = mode_shapes_6(model)

    def lines(z):
        return plan_lines(p, z, geometry=g)

    still = lines(np.zeros(6))
    panels = [(_title(u), still, lines(z * _scale_lines(lines, z, amplitude)))
              for u, z in zip(m.undamped, shapes, strict=True)]
    layout = {"walls": g.channel_half_width, "xlim": p.d1 + g.body_overhang + 0.5,
              "ylim": g.channel_half_width + amplitude + 0.3,
              "suptitle": f"{p.name}: undamped modes in plan view ({model.dof}-DOF, V = "
                          f"{p.V:.3g} m/s); displacements exaggerated to {amplitude:g} m, "
                          "lateral sizes schematic"}
    return panels, layout


def _table_panels(model: LinearModel, amplitude: float, geometry):
    """:func:`mode_panels` for a layout drawn from its element table."""
    g = TablePlanGeometry() if geometry is None else geometry
    if not isinstance(g, TablePlanGeometry):
        raise ParameterError("geometry", "must be a TablePlanGeometry for configuration "
                                         f"{model.configuration!r}, got {type(g).__name__}")
    table = model.table
    plan = table_plan(table, geometry=g)
    m, shapes = mode_shapes_6(model)

    def lines(z):
        return table_plan_lines(table, plan, z)

    still = lines(np.zeros(table.n))
    panels = [(_title(u, plan.roll), still, lines(z * _scale_lines(lines, z, amplitude)))
              for u, z in zip(m.undamped, shapes, strict=True)]
    reach = max(abs(x0) + L for _, _, _, x0, L, _ in plan.bodies)
    side = g.body_half_width if plan.beam else g.wall_half_width
    p = model.params
    label = getattr(p, "label", p.name)
    roll = f"; roll {', '.join(plan.roll)} in the titles (+ left side down)" \
        if plan.roll else ""
    layout = {"walls": None if plan.beam else g.wall_half_width,
              "beam": g.beam_half_width if plan.beam else None,
              "xlim": reach + 0.5, "ylim": side + amplitude + 0.3,
              "suptitle": f"{label} ({model.configuration}): undamped modes in plan view "
                          f"(V = {p.V:.3g} m/s)\ndisplacements exaggerated to "
                          f"{amplitude:g} m{roll}, lateral sizes schematic"}
    return panels, layout


def plot_mode_plan(model: LinearModel, path=None, *, amplitude: float = 0.3,
                   geometry=None):
    """Draw each undamped mode in plan view (see the module notes), through
    :func:`guideride.plotting.plot_plan_modes`.

    Parameters
    ----------
    model : LinearModel
        From :func:`guideride.linearize`.
    path : str or os.PathLike, optional
        Write the figure there (``.png``, ``.pdf``, ``.svg``, atomically); otherwise
        only return it.
    amplitude : float
        The largest lateral displacement drawn in each mode [m].
    geometry : PlanGeometry or TablePlanGeometry, optional
        The schematic lateral sizes (:func:`mode_panels`).

    Returns
    -------
    matplotlib.figure.Figure
        Not registered with pyplot.

    Examples
    --------
    >>> import guideride as gr
    >>> fig = plot_mode_plan(gr.linearize(gr.airtrans()))
    >>> len(fig.axes)
    6
    """
    from ..plotting import figure_format, plot_plan_modes, save_figure

    if path is not None:
        figure_format(path, name="plot")
    panels, layout = mode_panels(model, amplitude=amplitude, geometry=geometry)
    fig, _ = plot_plan_modes(panels, **layout)
    if path is not None:
        save_figure(fig, path)
    return fig


def animate_mode_plan(model: LinearModel, path, *, amplitude: float = 0.3,
                      frames: int = 24, fps: int = 12, geometry=None):
    """Write the undamped modes in plan view as an animation, one cycle of each mode
    (:func:`guideride.plotting.animate_plan_modes`).

    Every mode is shown at the same pace (one cycle in ``frames / fps`` seconds), not at
    its frequency (1.6 to 18 Hz for the preset), which the titles give.

    Parameters
    ----------
    model : LinearModel
        From :func:`guideride.linearize`.
    path : str or os.PathLike
        ``FILE.gif`` (matplotlib's Pillow writer) or ``FILE.mp4`` (its ffmpeg writer),
        written atomically.
    amplitude : float
        The largest lateral displacement drawn [m].
    frames : int
        Frames per cycle (4 to 360).
    fps : int
        Frames per second (1 to 60) [1/s].
    geometry : PlanGeometry or TablePlanGeometry, optional
        The schematic lateral sizes (:func:`mode_panels`).

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import guideride as gr, tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     f = animate_mode_plan(gr.linearize(gr.airtrans(), 4), pathlib.Path(d, "m.gif"),
    ...                           frames=4)
    ...     f.stat().st_size > 0
    True
    """
    from ..plotting import animate_plan_modes, animation_writer

    for label, v, lo, hi in (("frames", frames, 4, 360), ("fps", fps, 1, 60)):
        if not (isinstance(v, (int, np.integer)) and lo <= v <= hi):
            raise ParameterError(label, f"must be a whole number from {lo} to {hi}, got {v!r}")
    animation_writer(path, name="path")
    panels, layout = mode_panels(model, amplitude=amplitude, geometry=geometry)
    return animate_plan_modes(panels, path, frames=int(frames), fps=int(fps), **layout)
