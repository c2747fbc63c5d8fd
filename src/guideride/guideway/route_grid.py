"""What a route run of either integrator path needs beside the model: the time grid
(:class:`TimeGrid`), the alignment in :mod:`guideride.model.curving`'s form
(:func:`curving_alignment`), the filtered jerk (:func:`jerk_of`) and one chunk of
RK4 steps on the grid (:func:`step_chunk`).

:func:`guideride.guideway.simulate.run_route` (the AIRTRANS) and
:func:`guideride.guideway.table_route.run_table_route` (the bogie layouts) both use
them; they live below both so that ``run_route`` can hand a bogie layout to
``run_table_route`` without an import cycle.
"""

from __future__ import annotations

import math

import numpy as np

from .._kernels import route as _k
from ..errors import ModelError

__all__ = ["TimeGrid", "curving_alignment", "jerk_of", "step_chunk", "prefetched"]


def stage_of(g, stager):
    """The RK4 stage inputs of the steps ``g[k] -> g[k + 1]`` (``stager.steps`` at their
    starts, middles and ends), as :func:`step_chunk` computes them.

    Parameters
    ----------
    g : numpy.ndarray
        The chunk's times [s].
    stager : object
        The stage inputs, ``stager.steps(ta, tm, tb)``.

    Returns
    -------
    tuple
        What ``stager.steps`` returns.

    Examples
    --------
    >>> import numpy as np
    >>> class Times:
    ...     def steps(self, ta, tm, tb):
    ...         return tm
    >>> stage_of(np.r_[0.0, 1.0, 3.0], Times()).tolist()
    [0.5, 2.0]
    """
    ta, tb = g[:-1], g[1:]
    return stager.steps(ta, 0.5 * (ta + tb), tb)


def prefetched(chunks, stager, pool):
    """Yield ``(g, slot, inputs)`` for each chunk of ``chunks`` (:meth:`TimeGrid.chunks`),
    the next chunk's stage inputs (:func:`stage_of`) being computed on ``pool`` (a thread;
    the compiled stage inputs release the GIL) while the caller steps the current one.

    The inputs of a chunk depend on its times only, so they are the same values whichever
    thread computes them.

    Parameters
    ----------
    chunks : iterable of (numpy.ndarray, numpy.ndarray)
        The chunks' times and record slots.
    stager : object
        The stage inputs, ``stager.steps(ta, tm, tb)``.
    pool : concurrent.futures.Executor
        Where the next chunk's inputs are computed.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> import numpy as np
    >>> class Times:
    ...     def steps(self, ta, tm, tb):
    ...         return tm
    >>> with ThreadPoolExecutor(1) as pool:
    ...     out = [i.tolist() for _, _, i in prefetched([(np.r_[0.0, 1.0], None),
    ...                                                 (np.r_[1.0, 2.0], None)], Times(), pool)]
    >>> out
    [[0.5], [1.5]]
    """
    it = iter(chunks)
    cur = next(it, None)
    fut = None if cur is None else pool.submit(stage_of, cur[0], stager)
    while cur is not None:
        nxt = next(it, None)
        inputs = fut.result()
        fut = None if nxt is None else pool.submit(stage_of, nxt[0], stager)
        yield cur[0], cur[1], inputs
        cur = nxt


def step_chunk(x, g, slots, dwell, stager, args, inputs=None):
    """One chunk of the route's RK4 steps on the compiled kernel.

    Parameters
    ----------
    x : numpy.ndarray
        The state at ``g[0]``.
    g : numpy.ndarray
        The chunk's times [s], its steps ``g[k] -> g[k + 1]``.
    slots : numpy.ndarray
        Per time of ``g``: >= 0 where it is recorded (:meth:`TimeGrid.chunks`).
    dwell : list of (float, float)
        The station stops [s]: a step inside one has zero length.
    stager : object
        The stage inputs, ``stager.steps(ta, tm, tb)``.
    args : tuple
        The compiled model's arguments.
    inputs : tuple, optional
        The chunk's stage inputs (:func:`stage_of`) where they were computed already.

    Returns
    -------
    X : numpy.ndarray
        The recorded states.
    x_end : numpy.ndarray
        The state at ``g[-1]``.
    t_rec : numpy.ndarray
        The recorded times [s].
    steps : int
        The steps taken.

    Raises
    ------
    ModelError
        The solution became non-finite.

    Examples
    --------
    >>> import numpy as np
    >>> h = np.diff(np.linspace(0.0, 1.0, 5))
    >>> h.size
    4
    """
    h = np.diff(g)
    ta, tb = g[:-1], g[1:]
    tm = 0.5 * (ta + tb)
    for a, b in dwell:
        h[(ta >= a) & (tb <= b)] = 0.0
    u_st, fac_st, rate_st, off_st, acc_st = (stager.steps(ta, tm, tb) if inputs is None
                                             else inputs)
    keep = slots >= 0
    n_rec = int(np.sum(keep))
    t_rec = g[keep]
    slot = np.where(keep, np.cumsum(keep) - 1, -1).astype(np.int64)
    X, x_end, status = _k.rk4(x, h, u_st, fac_st, rate_st, off_st, acc_st, slot, n_rec, *args)
    if status:
        raise ModelError(f"the RK4 solution became non-finite at t = {g[status]:.6g} s; the "
                         "step is too large for the dynamics (try a smaller run.dt)")
    return X, x_end, t_rec, h.size


class TimeGrid:
    """The time grid of :func:`guideride.simulate` and the route runs, made chunk by
    chunk (memory bounded).

    Uniform points ``k dt`` (``k = 0 .. n_uni``, the last one at ``T``); a jump within
    round-off of a uniform point moves that point onto the jump, the others are
    inserted between the uniform points, so no step straddles a jump. Recorded: the
    uniform points ``k`` with ``k % every == 0`` and the last one.
    """

    def __init__(self, n_uni, dt, T, every, jumps):
        self.n_uni, self.dt, self.T, self.every = n_uni, dt, T, every
        tol = 1e-9 * max(1.0, T)
        moved, inserted = {}, []
        for j in np.asarray(jumps, dtype=float):
            # the first uniform point at or after the jump, and the one before it
            k = int(np.clip(math.ceil(j / dt - 1e-9), 1, n_uni))
            tk1, tk = self._t(np.array([k - 1]))[0], self._t(np.array([k]))[0]
            kk = k - 1 if abs(tk1 - j) < abs(tk - j) else k
            tkk = tk1 if kk == k - 1 else tk
            if abs(tkk - j) <= tol:
                moved[kk] = j
            else:
                inserted.append(j)
        self.moved = moved
        self.inserted = np.sort(np.asarray(inserted, dtype=float))
        self.n_steps = n_uni + self.inserted.size

    def _t(self, k):
        t = np.minimum(k * self.dt, self.T)
        return np.where(k == self.n_uni, self.T, t)

    def chunks(self, chunk_steps):
        """Yield ``(g, slot)``: grid points of a chunk (its first point is the last one of
        the chunk before) and ``slot >= 0`` where a point is recorded (-1 elsewhere; the
        first point is recorded only in the first chunk)."""
        k0 = 0
        first = True
        while k0 < self.n_uni:
            k1 = min(self.n_uni, k0 + chunk_steps)
            k = np.arange(k0, k1 + 1)
            tu = self._t(k)
            for kk, j in self.moved.items():
                if k0 <= kk <= k1:
                    tu[kk - k0] = j
            rec = (k % self.every == 0) | (k == self.n_uni)
            lo, hi = tu[0], tu[-1]
            ins = self.inserted[(self.inserted > lo) & (self.inserted < hi)]
            g = np.r_[tu, ins]
            r = np.r_[rec, np.zeros(ins.size, bool)]
            order = np.argsort(g, kind="stable")
            g, r = g[order], r[order]
            if not first:
                r[0] = False
            first = False
            yield g, np.where(r, 0, -1).astype(np.int64)
            k0 = k1


def curving_alignment(curving, align):
    """The route's alignment as a :class:`guideride.model.curving.Alignment` (a jump without a
    spiral, which the route warns about, becomes a ramp over 1 mm).

    Parameters
    ----------
    curving : module
        :mod:`guideride.model.curving`.
    align : Alignment
        The route's (:meth:`guideride.guideway.route.Route.alignment`): knots ``s`` [m],
        curvature ``kappa_knots`` [1/m] and cant ``cant_knots`` [rad].

    Examples
    --------
    >>> from guideride.guideway import loads_route
    >>> from guideride.model import curving
    >>> r = loads_route('''
    ... [run]
    ... jerk_cutoff = "2 Hz"
    ... [speed]
    ... cruise = "10 m/s"
    ... [[section]]
    ... type = "tangent"
    ... length = "10 m"
    ... [[section]]
    ... type = "spiral"
    ... length = "10 m"
    ... [[section]]
    ... type = "arc"
    ... radius = "100 m"
    ... direction = "left"
    ... length = "10 m"
    ... ''')
    >>> float(curving_alignment(curving, r.alignment()).kappa[-1])
    0.01
    """
    s = np.array(align.s, dtype=float)
    for i in range(1, s.size):
        if s[i] <= s[i - 1]:
            s[i] = s[i - 1] + 1e-3
    keep = np.r_[True, np.diff(s) > 0]
    return curving.Alignment(s=s[keep], kappa=align.kappa_knots[keep], phi=align.cant_knots[keep],
                             name="route")


def jerk_of(a, rate, fc):
    """The jerk of the records ``a`` (R, ...) [m/s^2] at ``rate`` [Hz]: the derivative of
    ``a`` low-passed at ``fc`` [Hz] (2nd-order Butterworth, forward and back); a plain
    gradient for fewer than 16 records.

    Parameters
    ----------
    a : ndarray, shape (R, ...)
        Accelerations [m/s^2].
    rate : float
        The record rate [Hz].
    fc : float
        The cut-off [Hz].

    Examples
    --------
    >>> import numpy as np
    >>> jerk_of(np.arange(4.0), 10.0, 2.0).tolist()
    [10.0, 10.0, 10.0, 10.0]
    """
    from scipy.signal import butter, sosfiltfilt

    if a.shape[0] < 16:
        return np.gradient(a, 1.0 / rate, axis=0) if a.shape[0] > 1 else np.zeros_like(a)
    sos = butter(2, fc, fs=rate, output="sos")
    af = sosfiltfilt(sos, a, axis=0)
    return np.gradient(af, 1.0 / rate, axis=0)
