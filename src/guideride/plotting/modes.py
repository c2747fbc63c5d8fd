"""The modes' figures: the bar chart of the undamped shapes, and the vehicles in plan
view on the guideway (still, or animated through one cycle)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._io import atomic_write
from .core import axes_or_new

__all__ = ["plot_mode_shapes", "plot_plan_modes", "animate_plan_modes", "animation_writer",
           "ANIMATION_WRITERS"]

def plot_mode_shapes(modes, ax=None):
    """Bar chart of the normalised undamped shapes (:meth:`guideride.analysis.modal.Modes.plot`).

    Parameters
    ----------
    modes : Modes
        The modes.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    """
    ax = axes_or_new(ax)
    names = modes.coordinate_names
    n = len(modes.undamped)
    width = 0.8 / max(n, 1)
    x = np.arange(len(names))
    for k, m in enumerate(modes.undamped):
        label = (f"mode {m.mode}: {m.frequency_hz:.2f} Hz" if m.kind == "oscillatory"
                 else f"mode {m.mode}: real")
        ax.bar(x + k * width, [m.shape[s] for s in names], width, label=label)
    ax.set_xticks(x + 0.4 - width / 2, names)
    ax.set_ylabel("normalised amplitude [-]")
    ax.axhline(0, color="k", lw=0.5)
    ax.legend(fontsize="small")
    ax.set_title(f"Undamped mode shapes, {modes.dof}-DOF")
    return ax


def _plan_style(name: str, ghost: bool) -> dict:
    if ghost:
        return (dict(color="0.75", ls="", marker="o", mfc="none") if name == "guidewheels"
                else dict(color="0.75", lw=0.8, ls="--"))
    if name == "body":
        return dict(color="C0", lw=1.5)
    if name.startswith("frame"):  # a bogie frame (a table layout's other bodies)
        return dict(color="C4", lw=1.2)
    if name.startswith("arm"):  # a guidewheel's arm (a table layout)
        return dict(color="C1", lw=1.0)
    if name.startswith("guidebar"):
        return dict(color="C1", lw=2.0)
    if name == "guidewheels":
        return dict(color="C1", ls="", marker="o", ms=6)
    if name.startswith("link"):
        return dict(color="C2", lw=1.0)
    return dict(color="k", lw=3.0, solid_capstyle="butt")  # a tyre


def plot_plan_modes(panels, *, walls: float | None, xlim: float, ylim: float,
                    suptitle: str = "", beam: float | None = None, fig=None):
    """Vehicles in plan view on the guideway, one panel each: the undisplaced vehicle
    (grey, dashed) and the displaced one (:mod:`guideride.analysis.mode_plan`).

    Parameters
    ----------
    panels : sequence of (str, dict, dict)
        Each panel's title, the undisplaced lines and the displaced lines, each a dict
        name -> ``(x, y)`` [m] (``body``, ``guidebar_*``, ``guidewheels``, ``link_*``,
        ``tyre_*``; a table layout's ``frame_*`` and ``arm_*``).
    walls : float or None
        The walls' distance from the centre line [m]; None: no sidewalls.
    xlim, ylim : float
        Half the extent drawn along and across the guideway [m].
    suptitle : str
        The figure's title.
    beam : float, optional
        Half the width of a centre guide beam to draw on the centre line [m].
    fig : matplotlib.figure.Figure, optional
        Draw there; a new figure (not registered with pyplot) by default.

    Returns
    -------
    fig : matplotlib.figure.Figure
    artists : list of dict
        Per panel, name -> the line of the displaced vehicle (for an animation).

    Examples
    --------
    >>> import numpy as np
    >>> still = {"body": (np.array([-1.0, 1.0]), np.array([0.0, 0.0]))}
    >>> moved = {"body": (np.array([-1.0, 1.0]), np.array([0.1, 0.1]))}
    >>> fig, artists = plot_plan_modes([("a mode", still, moved)], walls=None, beam=0.1,
    ...                                xlim=2.0, ylim=1.0)
    >>> len(fig.axes), list(artists[0])
    (1, ['body'])
    """
    from matplotlib.figure import Figure

    n = len(panels)
    cols = 2 if n > 1 else 1
    rows = (n + cols - 1) // cols
    if fig is None:
        fig = Figure(figsize=(5.0 * cols, 2.6 * rows + 0.6), layout="constrained")
    artists = []
    for k, (title, still, moved) in enumerate(panels):
        ax = fig.add_subplot(rows, cols, k + 1)
        if walls is not None:
            for y in (walls, -walls):
                ax.plot([-xlim, xlim], [y, y], color="0.3", lw=2.5)  # the guideway walls
        if beam is not None:  # the centre guide beam
            ax.fill_between([-xlim, xlim], [-beam, -beam], [beam, beam], color="0.75",
                            lw=0, zorder=0)
        for name, (x, y) in still.items():
            ax.plot(x, y, **_plan_style(name, True))
        artists.append({name: ax.plot(x, y, **_plan_style(name, False))[0]
                        for name, (x, y) in moved.items()})
        ax.set_xlim(-xlim, xlim)
        ax.set_ylim(-ylim, ylim)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize="small")
        ax.set_xlabel("along the guideway [m] (forward ->)", fontsize="x-small")
        ax.set_ylabel("lateral [m]", fontsize="x-small")
        ax.tick_params(labelsize="x-small")
    if suptitle:
        fig.suptitle(suptitle, fontsize="small")
    return fig, artists


#: The animation formats and the matplotlib writer of each.
ANIMATION_WRITERS = {".gif": "pillow", ".mp4": "ffmpeg"}
_HOW_TO_GET = {"pillow": "pip install pillow",
               "ffmpeg": "install ffmpeg on the PATH (e.g. 'apt-get install ffmpeg' or "
                         "'conda install ffmpeg'), or write a .gif"}


def animation_writer(path, *, name: str = "animate") -> str:
    """The matplotlib writer for an animation file, checked before any work.

    Parameters
    ----------
    path : str or os.PathLike
        ``FILE.gif`` (matplotlib's Pillow writer) or ``FILE.mp4`` (its ffmpeg writer).
    name : str
        The option or parameter named in the error.

    Raises
    ------
    ParameterError
        Another suffix, or a writer that is not available (named, with how to get it).

    Examples
    --------
    >>> animation_writer("modes.gif")
    'pillow'
    """
    from matplotlib import animation

    from ..errors import ParameterError

    suffix = Path(path).suffix.lower()
    if suffix not in ANIMATION_WRITERS:
        raise ParameterError(name, f"cannot write an animation as {str(path)!r}: allowed "
                                   f"suffixes {', '.join(ANIMATION_WRITERS)}")
    writer = ANIMATION_WRITERS[suffix]
    if not animation.writers.is_available(writer):
        raise ParameterError(name, f"cannot write {str(path)!r}: matplotlib's {writer!r} "
                                   f"animation writer is not available ({_HOW_TO_GET[writer]})")
    return writer


def animate_plan_modes(panels, path, *, frames: int = 24, fps: int = 12, dpi: int = 80,
                       **layout) -> Path:
    """Write :func:`plot_plan_modes`'s panels as an animation, atomically: each displaced
    vehicle swings through one cycle, ``still + sin(phase) (moved - still)`` (the plan
    lines are linear in the displacement).

    Parameters
    ----------
    panels : sequence of (str, dict, dict)
        As for :func:`plot_plan_modes`.
    path : str or os.PathLike
        ``FILE.gif`` or ``FILE.mp4`` (:func:`animation_writer`).
    frames : int
        Frames per cycle.
    fps : int
        Frames per second [1/s].
    dpi : int
        Resolution [dots per inch].
    **layout
        ``walls``, ``xlim``, ``ylim``, ``suptitle`` and ``beam`` of
        :func:`plot_plan_modes`.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import tempfile

    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from .._io import check_writable

    writer_name = animation_writer(path, name="path")
    path = Path(path)
    check_writable(path)
    fig, artists = plot_plan_modes(panels, **layout)
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    fig.set_layout_engine("none")  # the layout of the first frame holds for all
    writer = animation.writers[writer_name](fps=int(fps))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp, "animation" + path.suffix.lower())
        with writer.saving(fig, str(out), dpi=dpi):
            for k in range(int(frames)):
                phase = float(np.sin(2 * np.pi * k / frames))
                for (_, still, moved), art in zip(panels, artists, strict=True):
                    for name, line in art.items():
                        (x0, y0), (x1, y1) = still[name], moved[name]
                        line.set_data(x0 + phase * (x1 - x0), y0 + phase * (y1 - y0))
                writer.grab_frame()
        data = out.read_bytes()
    return atomic_write(path, data)
