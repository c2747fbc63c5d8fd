"""Compiled stage inputs of a route run: wall inputs, speed terms and path terms.

A route's RK4 takes, at the start, middle and end of every step, the wall
inputs ``u`` (4) at the guidewheels' stations, the speed ratio ``V_ref / V``,
the lag rates ``V / sigma`` and (on a curved route) the path's element offsets
and forces. :func:`stage_inputs` computes them for a whole chunk of steps in one
compiled call, from

* the kinematics (pieces of constant acceleration: ``t0, p0, v0, a, t1,
  dwell``) [s, m, m/s, m/s^2];
* the exact stations at the input jumps (``snap``: times, front and rear
  stations, ``nan`` where a wheel pair does not jump);
* the two walls compiled by :func:`compile_wall` into a flat list of terms
  (``kind``, ``par``, sample ranges into one array of samples);
* the path's tables along ``s`` (element offsets (P, E) and forces (P, F), any
  ``E`` and ``F``).

The arithmetic is that of the numpy code it replaces, operation for operation
(:meth:`guideride.guideway.speed.Kinematics.state`, ``np.interp``, the wall
profiles' ``__call__``), so the results are bitwise the same. A wall with a profile
type that has no compiled form is evaluated by its ``__call__`` instead
(:func:`compile_wall` returns ``None``).

Unitless float64 kernels (numba, ``cache=True``); :func:`stage_inputs` releases the
GIL (``nogil``), so that a route computes the next chunk's inputs in a thread while the
current chunk integrates.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: Term kinds of a compiled wall.
ZERO, SAMPLED, STEP, OFFSET, RAMP, BUMP = 0, 1, 2, 3, 4, 5


@njit(cache=True, inline="always")
def locate(x, xp, lo, hi, guess):
    """The interval of ``x`` in ``xp[lo:hi]`` (increasing): ``lo - 1`` below the first
    sample, ``hi`` above the last, else ``j`` with ``xp[j] <= x < xp[j + 1]`` (``hi - 1``
    at the last sample); ``guess`` (a previous answer) is tried first."""
    if x < xp[lo]:
        return lo - 1
    if x > xp[hi - 1]:
        return hi
    if x >= xp[hi - 1]:
        return hi - 1
    if lo <= guess < hi - 1:
        if xp[guess] <= x:
            if x < xp[guess + 1]:
                return guess
            if guess + 2 < hi and x < xp[guess + 2]:
                return guess + 1
            a, b = guess + 1, hi - 1
        else:
            if guess > lo and xp[guess - 1] <= x:
                return guess - 1
            a, b = lo, guess
    else:
        a, b = lo, hi - 1
    while b - a > 1:
        m = (a + b) >> 1
        if xp[m] <= x:
            a = m
        else:
            b = m
    return a


@njit(cache=True, inline="always")
def interp_at(x, j, xp, fp, lo, hi):
    """``np.interp(x, xp[lo:hi], fp[lo:hi])`` given ``j = locate(x, xp, lo, hi, .)``,
    with numpy's arithmetic (a NaN ``x`` gives NaN)."""
    if x != x:
        return x
    if j < lo:
        return fp[lo]
    if j >= hi - 1:
        return fp[hi - 1]
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    r = slope * (x - xp[j]) + fp[j]
    if r != r:
        r = slope * (x - xp[j + 1]) + fp[j + 1]
        if r != r and fp[j] == fp[j + 1]:
            r = fp[j]
    return r


@njit(cache=True)
def interp1(x, xp, fp, lo, hi):
    """``np.interp(x, xp[lo:hi], fp[lo:hi])`` for one ``x``, with numpy's arithmetic.

    Examples
    --------
    >>> import numpy as np
    >>> interp1(0.25, np.array([0.0, 1.0]), np.array([0.0, 2.0]), 0, 2)
    0.5
    """
    if x != x:
        return x
    return interp_at(x, locate(x, xp, lo, hi, lo), xp, fp, lo, hi)


@njit(cache=True, inline="always")
def wall_at(s, left_limit, kind, par, lo, hi, scaled, scale, S, Z, guess):
    """One wall's displacement at ``s`` [m] from its compiled terms (their sum, in
    order); ``left_limit``: the left limit at a jump. ``guess`` (one per term) keeps
    the sampled terms' last intervals (the next search starts there)."""
    n = kind.shape[0]
    acc = 0.0
    for i in range(n):
        k = kind[i]
        if k == ZERO:
            v = 0.0
        elif k == SAMPLED:
            x = s
            if par[i, 0] != 0.0 and x > S[lo[i]]:  # repeat
                x = S[lo[i]] + (x - S[lo[i]]) % par[i, 1]
            if x != x:
                v = x
            else:
                j = locate(x, S, lo[i], hi[i], guess[i])
                guess[i] = j
                v = interp_at(x, j, S, Z, lo[i], hi[i])
        elif k == STEP:
            on = (s > par[i, 1]) if left_limit else (s >= par[i, 1])
            v = par[i, 0] if on else 0.0
        elif k == OFFSET:
            v = 0.0
            for q in range(lo[i], hi[i]):
                a = S[q]
                b = Z[q]
                val = par[i, q - lo[i]] if q - lo[i] < par.shape[1] else 0.0
                on = ((s > a) and (s <= b)) if left_limit else ((s >= a) and (s < b))
                v = v + (val if on else 0.0)
        elif k == RAMP:
            st, en, val = par[i, 0], par[i, 1], par[i, 2]
            on = ((s > st) and (s <= en)) if left_limit else ((s >= st) and (s < en))
            w = (en - s) / (en - st)
            v = val * w if on else 0.0
        else:  # BUMP
            amp, ln, at = par[i, 0], par[i, 1], par[i, 2]
            x = (s - at) / ln
            if x >= 0.0 and x <= 1.0:
                v = 0.5 * amp * (1.0 - math.cos(2.0 * math.pi * x))
            else:
                v = 0.0
        if scaled[i]:
            v = scale[i] * v
        acc = v if i == 0 else acc + v
    return acc


@njit(cache=True, inline="always")
def kin_state(t, t0, p0, v0, a, t1, dwell):
    """``(p, V)`` at time ``t`` as :meth:`Kinematics.state` computes them."""
    m = t0.shape[0]
    # searchsorted(t0, t, "right") - 1, clipped
    lo, hi = 0, m
    while lo < hi:
        mid = (lo + hi) >> 1
        if t0[mid] <= t:
            lo = mid + 1
        else:
            hi = mid
    k = min(max(lo - 1, 0), m - 1)
    tau = min(t - t0[k], t1[k] - t0[k])
    vk, ak = v0[k], a[k]
    p = p0[k] + vk * tau + 0.5 * ak * tau * tau
    V = max(vk + ak * tau, 0.0)
    if t > t1[k] or (t == t1[k] and dwell[k] > 0):
        V = 0.0
    return p, V


@njit(cache=True, nogil=True)
def wall_many(xs, left, kind, par, lo, hi, scaled, scale, S, Z, out):
    """:func:`wall_at` at the stations ``xs`` (M,) [m] into ``out`` (M,), term by term
    (the sum in the same order, so the same values); ``left`` (M,) bool: the left
    limit at a jump."""
    M = xs.shape[0]
    for m in range(M):
        out[m] = 0.0
    for i in range(kind.shape[0]):
        k = kind[i]
        sc = scaled[i]
        kk = scale[i]
        first = i == 0
        if k == SAMPLED:
            l0, h0 = lo[i], hi[i]
            rep = par[i, 0] != 0.0
            per = par[i, 1]
            s0 = S[l0]
            j = l0
            for m in range(M):
                x = xs[m]
                if rep and x > s0:
                    x = s0 + (x - s0) % per
                if x != x:
                    v = x
                else:
                    j = locate(x, S, l0, h0, j)
                    v = interp_at(x, j, S, Z, l0, h0)
                if sc:
                    v = kk * v
                out[m] = v if first else out[m] + v
        else:
            for m in range(M):
                v = wall_at(xs[m], left[m], kind[i:i + 1], par[i:i + 1], lo[i:i + 1],
                            hi[i:i + 1], scaled[i:i + 1], scale[i:i + 1], S, Z, lo[i:i + 1])
                out[m] = v if first else out[m] + v


@njit(cache=True, nogil=True)
def stage_inputs(T, left_limit, d1, v_ref, sig, nl, t0, p0, v0, a, t1, dwell,
                 snap_t, snap_f, snap_r, wl, wr, path_on, ps, poff, pforce,
                 u, fac, rate, s_cg, off, force):
    """Fill the stage inputs at the times ``T`` (K, J) (J stages per step).

    ``left_limit`` (J,) bool: the walls' left limit at that stage (a step's end).
    ``wl``, ``wr``: the compiled walls (tuples of :func:`wall_at`'s arrays); ``nl``
    lagged elements with relaxation lengths ``sig`` [m]. Outputs: ``u`` (K, J, 4)
    [m], ``fac`` (K, J), ``rate`` (K, J, max(nl, 1)) [1/s], ``s_cg`` (K, J) [m] and,
    with ``path_on``, ``off`` (J, K, E) and ``force`` (J, K, F) interpolated in the
    path's tables ``poff`` (P, E), ``pforce`` (P, F) along ``ps`` (P,) [m].
    """
    K, J = T.shape
    M = K * J
    ns = snap_t.shape[0]
    P = ps.shape[0]
    pfa = np.empty(M)
    pra = np.empty(M)
    lla = np.empty(M, dtype=np.bool_)
    w = np.empty(M)
    gp = 0
    for k in range(K):
        for j in range(J):
            t = T[k, j]
            pf, V = kin_state(t, t0, p0, v0, a, t1, dwell)
            pr = pf - 2.0 * d1
            if ns:
                # searchsorted(snap_t, t) (left), clipped
                lo, hi = 0, ns
                while lo < hi:
                    mid = (lo + hi) >> 1
                    if snap_t[mid] < t:
                        lo = mid + 1
                    else:
                        hi = mid
                i = min(max(lo, 0), ns - 1)
                if snap_t[i] == t:
                    if math.isfinite(snap_f[i]):
                        pf = snap_f[i]
                    if math.isfinite(snap_r[i]):
                        pr = snap_r[i]
            q = k * J + j
            pfa[q] = pf
            pra[q] = pr
            lla[q] = left_limit[j]
            fac[k, j] = v_ref / V if V > 0 else 0.0
            if nl:
                for r in range(nl):
                    rate[k, j, r] = V / sig[r]
            else:
                rate[k, j, 0] = 0.0
            sc = pf - d1
            s_cg[k, j] = sc
            if path_on:
                if sc != sc:
                    jp = 0
                else:
                    jp = locate(sc, ps, 0, P, gp)
                    gp = jp
                for e in range(poff.shape[1]):
                    off[j, k, e] = interp_at(sc, jp, ps, poff[:, e], 0, P)
                for e in range(pforce.shape[1]):
                    force[j, k, e] = interp_at(sc, jp, ps, pforce[:, e], 0, P)
    for c in range(4):
        xs = pfa if c < 2 else pra
        if c % 2 == 0:
            wall_many(xs, lla, wl[0], wl[1], wl[2], wl[3], wl[4], wl[5], wl[6], wl[7], w)
        else:
            wall_many(xs, lla, wr[0], wr[1], wr[2], wr[3], wr[4], wr[5], wr[6], wr[7], w)
        for k in range(K):
            for j in range(J):
                u[k, j, c] = w[k * J + j]


def compile_wall(profile):
    """A wall :class:`~guideride.analysis.timedomain.profiles.Profile` as the flat terms
    :func:`wall_at` evaluates, or ``None`` when a part has no compiled form.

    A :class:`~guideride.guideway.features.SumProfile` of leaves (sampled, step,
    bump, zero, the features' offsets and ramps, each possibly scaled) or one such
    leaf compiles.

    Parameters
    ----------
    profile : Profile
        One wall.

    Examples
    --------
    >>> from guideride.analysis.timedomain.profiles import StepProfile
    >>> w = compile_wall(StepProfile(0.01, 2.0))
    >>> g = np.zeros(1, dtype=np.int64)
    >>> float(wall_at(2.0, False, *w, g)), float(wall_at(2.0, True, *w, g))
    (0.01, 0.0)
    """
    # the profile classes by name: this layer imports none of the package above it
    def kind_of(p):
        return type(p).__name__

    parts = getattr(profile, "parts", None)
    if kind_of(profile) == "SumProfile" and parts is not None:
        leaves = list(parts)
        if not leaves:
            leaves = [None]  # an empty sum is zero
    else:
        leaves = [profile]
    kinds, pars, los, his, scl, scv = [], [], [], [], [], []
    S_all, Z_all = [], []
    n0 = 0
    for leaf in leaves:
        k = 1.0
        scaled = False
        if kind_of(leaf) == "ScaledProfile":
            k, leaf, scaled = leaf.k, leaf.base, True
            if kind_of(leaf) == "ScaledProfile":
                return None
        name = "ZeroProfile" if leaf is None else kind_of(leaf)
        par = [0.0, 0.0, 0.0]
        lo = hi = n0
        if name == "ZeroProfile":
            kind = ZERO
        elif name == "SampledProfile":
            kind = SAMPLED
            s, z = leaf.s, leaf.z
            if leaf.repeat and leaf.period > leaf.s[-1] - leaf.s[0]:
                s = np.append(s, s[0] + leaf.period)
                z = np.append(z, z[0])
            par = [1.0 if leaf.repeat else 0.0, float(leaf.period), 0.0]
            S_all.append(np.asarray(s, dtype=float))
            Z_all.append(np.asarray(z, dtype=float))
            hi = n0 + s.size
        elif name == "StepProfile":
            kind = STEP
            par = [float(leaf.amplitude), float(leaf.at), 0.0]
        elif name == "BumpProfile":
            kind = BUMP
            par = [float(leaf.amplitude), float(leaf.length), float(leaf.at)]
        elif name == "OffsetProfile":
            kind = OFFSET
            iv = list(leaf.intervals)
            S_all.append(np.array([float(x[0]) for x in iv]))
            Z_all.append(np.array([float(x[1]) for x in iv]))
            par = [float(x[2]) for x in iv]
            hi = n0 + len(iv)
        elif name == "RampProfile":
            kind = RAMP
            par = [float(leaf.start), float(leaf.end), float(leaf.value)]
        else:
            return None
        kinds.append(kind)
        pars.append(par)
        los.append(lo)
        his.append(hi)
        scl.append(scaled)
        scv.append(float(k))
        n0 = hi
    width = max(3, max(len(p_) for p_ in pars))
    par = np.zeros((len(pars), width))
    for i, p_ in enumerate(pars):
        par[i, :len(p_)] = p_
    S = np.concatenate(S_all) if S_all else np.zeros(1)
    Z = np.concatenate(Z_all) if Z_all else np.zeros(1)
    return (np.asarray(kinds, dtype=np.int64), par, np.asarray(los, dtype=np.int64),
            np.asarray(his, dtype=np.int64), np.asarray(scl, dtype=np.bool_),
            np.asarray(scv, dtype=float), np.ascontiguousarray(S), np.ascontiguousarray(Z))
