"""The stability figures: damping and root loci of a sweep, the two-parameter map, the
contact states, the speed ramp, the bifurcation diagram and the Floquet multipliers."""

from __future__ import annotations

import numpy as np

from .core import axes_or_new, save_figure

__all__ = ["plot_damping", "plot_root_locus", "plot_stability_map", "plot_contact_states",
           "plot_speed_ramp", "plot_bifurcation", "plot_floquet"]

def plot_damping(track, x, xlabel: str, labels, crossings, legend_title=None, ax=None):
    """Damping ratio of each tracked mode against the swept value, the critical values
    marked (:meth:`guideride.analysis.stability.EigenTrack.plot`).

    Parameters
    ----------
    track : EigenTrack
        The sweep (``damping_ratio``, ``mode_branches``, ``name``, ``vehicle``, ``dof``).
    x : ndarray
        The swept values as drawn.
    xlabel : str
        Their axis label.
    labels : list of str
        One legend label per branch of ``track.mode_branches``.
    crossings : sequence of float
        The critical values, in the units of ``x``.
    legend_title : str, optional
        The legend's title.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    """
    ax = axes_or_new(ax)
    z = track.damping_ratio
    for j, label in zip(track.mode_branches, labels, strict=True):
        ax.plot(x, z[:, j], label=label)
    ax.axhline(0.0, color="k", lw=0.8)
    for c in crossings:
        ax.axvline(c, color="r", ls="--", lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("damping ratio zeta [-] (linear within +/-0.01, log beyond)")
    ax.set_yscale("symlog", linthresh=0.01)
    ax.set_ylim(min(-0.01, 1.2 * float(np.nanmin(z))), 1.2)
    ax.set_title(f"{track.vehicle} {track.dof}-DOF: damping against {track.name}")
    ax.legend(fontsize="x-small", ncol=2, title=legend_title, title_fontsize="x-small")
    return ax


def plot_root_locus(track, labels, legend_title=None, ax=None):
    """The tracked eigenvalues in the complex plane (upper half), one line per mode
    (:meth:`guideride.analysis.stability.EigenTrack.plot_root_locus`).

    Parameters
    ----------
    track : EigenTrack
        The sweep (``eigenvalues``, ``mode_branches``, ``values``, ``name``).
    labels : list of str
        One legend label per branch.
    legend_title : str, optional
        The legend's title.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    """
    ax = axes_or_new(ax)
    lam = track.eigenvalues
    for j, label in zip(track.mode_branches, labels, strict=True):
        line, = ax.plot(lam[:, j].real, np.abs(lam[:, j].imag) / (2 * np.pi), label=label)
        ax.plot(lam[0, j].real, abs(lam[0, j].imag) / (2 * np.pi), "o",
                color=line.get_color(), ms=3)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("Re lambda [1/s] (symlog)")
    ax.set_ylabel("|Im lambda| / 2 pi [Hz]")
    v = track.values
    ax.set_title(f"{track.vehicle} {track.dof}-DOF root locus, {track.name} "
                 f"{v[0]:.3g}-{v[-1]:.3g} (dot: start)")
    ax.legend(fontsize="x-small", ncol=2, title=legend_title, title_fontsize="x-small")
    return ax


def plot_stability_map(smap, ax=None):
    """Filled contours of ``max Re lambda`` with the stability boundary (0) drawn
    (:meth:`guideride.analysis.stability.StabilityMap.plot`).

    Parameters
    ----------
    smap : StabilityMap
        The map.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    """
    ax = axes_or_new(ax)
    g = smap.max_real
    lim = float(np.nanmax(np.abs(g))) or 1.0
    cs = ax.pcolormesh(smap.x, smap.y, g, cmap="RdBu_r", vmin=-lim, vmax=lim,
                       shading="nearest")
    if np.nanmin(g) < 0 < np.nanmax(g):
        ax.contour(smap.x, smap.y, g, levels=[0.0], colors="k")
    ax.figure.colorbar(cs, ax=ax, label="max Re lambda [1/s]")
    ax.set_xlabel(f"{smap.x_name} [SI]")
    ax.set_ylabel(f"{smap.y_name} [SI]")
    ax.set_title(f"{smap.vehicle} {smap.dof}-DOF stability map (black: boundary)")
    return ax


def plot_contact_states(table, ax=None, *, only_growing: bool = True):
    """The largest real part of each contact state against speed, one row per state
    (:meth:`guideride.analysis.stability.ContactStateTable.plot`).

    Parameters
    ----------
    table : ContactStateTable
        The table (``speeds``, ``max_real``, ``states`` with ``label``, ``unstable``).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    only_growing : bool
        Draw only the states that grow somewhere in the sweep (all of them if none does).
    """
    rows = np.flatnonzero(table.unstable) if only_growing else np.arange(len(table.states))
    if rows.size == 0:
        rows = np.arange(len(table.states))
    ax = axes_or_new(ax, figsize=(8.0, max(3.0, 0.13 * rows.size + 1.5)))
    g = table.max_real[rows]
    lim = float(np.max(np.abs(g))) or 1.0
    cs = ax.pcolormesh(table.speeds, np.arange(rows.size), g, cmap="RdBu_r", vmin=-lim,
                       vmax=lim, shading="nearest")
    ax.figure.colorbar(cs, ax=ax, label="max Re lambda [1/s] (red: grows)")
    ax.set_yticks(np.arange(rows.size), [table.states[i].label for i in rows],
                  fontsize=max(3.0, min(8.0, 400.0 / max(rows.size, 1))))
    ax.invert_yaxis()
    ax.set_xlabel("speed V [m/s]")
    ax.set_title(f"{table.vehicle} {table.dof}-DOF contact states\n(not equilibria: an "
                 "explanation, not a proof)", fontsize="small")
    return ax


def plot_speed_ramp(ramp, path=None):
    """A speed ramp's modal envelopes (log) and measured growth rates against speed, the
    growth bands shaded (:meth:`guideride.analysis.stability.RampResult.plot`).

    Parameters
    ----------
    ramp : RampResult
        The ramp.
    path : str or Path, optional
        Also write the figure there (.png, .pdf, .svg; atomically).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt  # a pyplot figure, as every plot() makes

    fig = plt.figure(figsize=(7.5, 6.0), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    for k, f in enumerate(ramp.frequency_hz):
        ax1.semilogy(ramp.speed, ramp.modal[:, k], lw=0.9, label=f"{f:.3g} Hz")
        ax2.plot(ramp.speed, ramp.growth[:, k], lw=0.9)
    for lo, hi in ramp.growth_bands:
        for a in (ax1, ax2):
            a.axvspan(lo, hi, color="tab:red", alpha=0.12, lw=0)
    ax2.axhline(0.0, color="k", lw=0.6)
    ax1.set_ylabel("modal envelope [m or rad]")
    ax2.set_ylabel("growth rate [1/s]")
    ax2.set_xlabel("speed [m/s]")
    ax1.legend(fontsize=7, ncol=2)
    m = ramp.meta
    ax1.set_title(f"speed ramp {m.get('v_start', 0):.3g} -> {m.get('v_end', 0):.3g} m/s at "
                  f"{ramp.rate:.3g} m/s^2 ({m.get('model')} laws)")
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_bifurcation(diagram, path=None):
    """Limit-cycle amplitude of the section coordinate against speed: the cycles found
    by brute force (stable black, unstable red) and the two sweeps
    (:meth:`guideride.analysis.stability.BifurcationDiagram.plot`).

    Parameters
    ----------
    diagram : BifurcationDiagram
        The diagram.
    path : str or Path, optional
        Also write the figure there (.png, .pdf, .svg; atomically).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt  # a pyplot figure, as every plot() makes

    sec = diagram.meta["section"]
    c = diagram.names.index(sec)
    fig = plt.figure(figsize=(7.0, 4.5), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    for V, row in zip(diagram.speeds, diagram.found, strict=True):
        for o in row:
            if o.kind == "cycle":
                ax.plot(V, o.amplitude[c], "o", ms=4, mfc="none",
                        color="k" if o.cycle.stable else "tab:red")
    # a cycle at its amplitude, an equilibrium at 0; an unbounded or unsettled motion has
    # no steady amplitude: a gap in the line, and a mark (x unbounded at the top, a
    # hollow square at its last amplitude if unsettled), never a 0 that reads as "at rest"
    marked = set()
    for lst, mk, lab in ((diagram.up, "^-", "sweep up"), (diagram.down, "v--", "sweep down")):
        ax.plot(diagram.speeds, [o.amplitude[c] if o.kind == "cycle" else
                                 0.0 if o.kind == "equilibrium" else np.nan for o in lst],
                mk, ms=4, lw=0.9, label=lab)
        for V, o in zip(diagram.speeds, lst, strict=True):
            if o.kind == "unbounded":
                ax.plot(V, 0.98, "x", color="tab:red", transform=ax.get_xaxis_transform(),
                        label=None if "u" in marked else "unbounded (beyond 1 m or 1 rad)")
                marked.add("u")
            elif o.kind == "unsettled":
                ax.plot(V, o.amplitude[c], "s", ms=5, mfc="none", color="tab:gray",
                        label=None if "s" in marked else "unsettled (last amplitude)")
                marked.add("s")
    unit = "rad" if sec.startswith(("psi", "theta", "phi")) else "m"
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel(f"limit-cycle amplitude of {sec} [{unit}]")
    ax.set_title(f"{diagram.meta.get('vehicle')}: limit cycles ({diagram.meta.get('model')} "
                 "laws)")
    ax.legend(fontsize=8)
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_floquet(cycle, ax=None):
    """A cycle's Floquet multipliers in the complex plane, with the unit circle
    (:meth:`guideride.analysis.stability.limit_cycles.Cycle.plot`).

    Parameters
    ----------
    cycle : Cycle
        The cycle.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = axes_or_new(ax, figsize=(5.0, 5.0))
    th = np.linspace(0.0, 2 * np.pi, 361)
    ax.plot(np.cos(th), np.sin(th), color="0.6", lw=0.8)
    m = np.asarray(cycle.multipliers)
    ax.plot(m.real, m.imag, "x", color="k")
    ax.set_aspect("equal")
    ax.set_xlabel("Re mu")
    ax.set_ylabel("Im mu")
    ax.set_title(f"Floquet multipliers, period {cycle.period:.4g} s")
    return ax
