"""The time-domain figures: a run's history, and a whole route against distance; a
table layout's run (a bogie layout's, a model file vehicle's) as one figure."""

from __future__ import annotations

import numpy as np

from .core import axes_or_new, save_figure

__all__ = ["plot_time_history", "plot_route", "save_table_run_figure"]

def plot_time_history(th, columns, ax=None, *, states=(), label=None):
    """``y`` (and some states) against time (:meth:`TimeHistory.plot`).

    Parameters
    ----------
    th : TimeHistory
        The run.
    columns : sequence of str
        The names of ``th.states``' columns.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure by default.
    states : sequence of str
        Columns to add.
    label : str, optional
        Legend label of ``y``.
    """
    ax = axes_or_new(ax, figsize=(7, 3.5))
    ax.plot(th.t, th.y, lw=1.0, label=label or th.meta.get("model"))
    for sname in states:
        j = list(columns).index(sname)
        ax.plot(th.t, th.states[:, j], lw=0.8, label=sname)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"y at ell = {th.meta.get('ell', 0):.3g} m [m/s^2]")
    ax.grid(True, alpha=0.3)
    if label or states:
        ax.legend()
    return ax


def plot_route(result, path=None):
    """One multi-panel figure of a route run against distance: curvature and cant,
    speed, lateral acceleration, jerk, guidewheel forces, CC, with the route's
    stations, switches, joints and limits marked (:meth:`RouteResult.plot`).

    Parameters
    ----------
    result : RouteResult
        The run.
    path : str or Path, optional
        Where to save it (PNG, atomically).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    ds = result.to_xarray()
    s = ds["s"].values
    fig, ax = plt.subplots(6, 1, figsize=(9, 13), sharex=True)
    ax[0].plot(s, ds["kappa"].values * 1e3, lw=1, label="kappa [1/km]")
    ax[0].plot(s, np.degrees(ds["cant"].values), lw=1, label="cant [deg]")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[0].set_ylabel("alignment")
    ax[1].plot(s, ds["V"].values, lw=1)
    ax[1].set_ylabel("V [m/s]")
    pas = ds["passenger"].values
    for j, ell in enumerate(pas):
        ax[2].plot(s, ds["a_lat"].values[:, j], lw=0.7, label=f"ell = {ell:g} m")
        ax[3].plot(s, ds["jerk"].values[:, j], lw=0.7)
    ax[2].legend(loc="upper right", fontsize=8)
    ax[2].set_ylabel("a_lat [m/s^2]")
    ax[3].set_ylabel(f"jerk [m/s^3]\n({ds.attrs.get('jerk_cutoff_hz', 0):g} Hz)")
    F = ds["F_wheel"].values
    for j, w in enumerate(str(w) for w in ds["wheel"].values):
        ax[4].plot(s, F[:, j] / 1e3, lw=0.7, label=w)
    ax[4].legend(loc="upper right", fontsize=8, ncol=4)
    ax[4].set_ylabel("guidewheel F [kN]")
    if ds.sizes.get("cc_time", 0):
        s_cc = np.interp(ds["cc_time"].values, ds["time"].values, s)
        for j, ell in enumerate(pas):
            ax[5].plot(s_cc, ds["cc"].values[:, j], lw=1, label=f"ell = {ell:g} m")
    ax[5].set_ylabel("CC_y [m/s^2]")
    ax[5].set_xlabel("s [m]")
    for a_ in ax:
        a_.grid(True, alpha=0.3)
    _mark_route(ax, result.route)
    fig.suptitle(f"route {result.route.name!r}, slip {result.meta.get('slip', 'report')}")
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path, dpi=100)  # the format of its suffix (a PNG was named .pdf)
    return fig


def _mark_route(ax, route) -> None:
    """Mark the stations (dashed lines), switches (shaded), joints and misalignments
    (dotted lines) on every panel, and the limits (+/- each, red) on the acceleration
    and jerk panels; the legend of the top panel names them."""
    seen = set()

    def lab(name):
        if name in seen:
            return None
        seen.add(name)
        return name

    for st in route.speed.get("stations", ()):
        for j, a_ in enumerate(ax):
            a_.axvline(st.at, color="k", ls="--", lw=0.8,
                       label=lab(f"station ({st.name})") if j == 0 else None)
    for f in route.features:
        for j, a_ in enumerate(ax):
            if f.kind == "switch":
                a_.axvspan(f.at, f.at + f.length + f.flare[0], color="tab:orange", alpha=0.15,
                           label=lab("switch") if j == 0 else None)
            else:
                a_.axvline(f.at, color="tab:purple", ls=":", lw=0.8,
                           label=lab(f.kind) if j == 0 else None)
    for k, key in ((2, "acceleration"), (3, "jerk")):
        lim = route.limits.get(key)
        if lim is not None:
            unit = "m/s^2" if key == "acceleration" else "m/s^3"
            for sgn in (1.0, -1.0):
                ax[k].axhline(sgn * lim, color="tab:red", ls="--", lw=0.8,
                              label=f"limit {lim:g} {unit}" if sgn > 0 else None)
            ax[k].legend(loc="upper right", fontsize=8)
    ax[0].legend(loc="upper right", fontsize=8)


def save_table_run_figure(run, path, *, title: str | None = None):
    """A table layout's run as one figure, written atomically: the lateral acceleration
    at the seat [m/s^2] and each guidewheel's contact force [kN] against time, on two
    panels sharing the time axis (:func:`guideride.plotting.plot_table_run` on each).

    Parameters
    ----------
    run : TableRun
        From :func:`guideride.analysis.timedomain.table_run.simulate_table`.
    path : str or os.PathLike
        The file (``.png``, ``.pdf``, ``.svg``, ...; the format from the suffix).
    title : str, optional
        The figure's title (default: the configuration and the laws).

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from guideride.analysis.timedomain import profiles as pr
    >>> from guideride.analysis.timedomain.table_run import simulate_table
    >>> from guideride.vehicle.configurations import generic_bogie_centre
    >>> run = simulate_table(generic_bogie_centre(), pr.step(0.002, walls="left"),
    ...                      duration=0.05)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_table_run_figure(run, pathlib.Path(d, "run.png")).read_bytes()[:4]
    b'\x89PNG'
    """
    from matplotlib.figure import Figure

    from .core import figure_format
    from .layouts import plot_table_run

    figure_format(path, name="path")
    fig = Figure(figsize=(7.5, 6.0), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    plot_table_run(run, top, what="y")
    plot_table_run(run, bottom, what="guidewheel_force")
    top.set_xlabel("")
    bottom.set_title("")
    ell = run.meta.get("ell_m")
    if ell is not None:
        top.set_ylabel(f"y at the seat, ell = {ell:.3g} m [m/s^2]")
    fig.suptitle(title or f"{run.meta.get('vehicle', run.configuration)}: "
                          f"{run.meta.get('input', '')}", fontsize="medium")
    return save_figure(fig, path, dpi=120)
