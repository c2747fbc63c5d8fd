"""Compiled right-hand side and fixed-step RK4 for the element-table model.

Unitless float64 kernels (numba, ``cache=True``). The ensemble index ``m``
(many vehicles and/or many profiles) is the **innermost** loop and the last
axis of every array, so each operation runs over contiguous memory.

The model (see :mod:`guideride.model`) for ``N`` members, packed in one
:class:`Model` namedtuple::

    s_e   = a_e + sum az[k] q[az_c[k]] + w_k av[k] qd[av_c[k]] + au[k] u[au_c[k]]
            + o_e              (rows az_r ...; a_e the model's offset, o_e the path's)
    s_e  <- lag state l_e  where the element lags, with l_e' = g rate (s_e - l_e)
    F_e   = k0_e s_e + sum_j dk_ej relu(s_e - b_ej) - off_e + amp_e tanh(s_e / w_e)
    q''_i = aext_i + sum bd[k] F[bd_c[k]] + sum_j bp[i, j] f_j     (rows bd_r; path force f)
            (+ sum_e bp[i, F + e] o_e for a linear model)

with the sparse patterns shared by the members and the values per member
(shape (nnz, N)). States ``x = (q, q', l)``, shape (nx, N). No size is fixed: ``n``
coordinates, ``E`` elements and ``F`` path-force components are read from the
arrays (``bp`` has ``F + E`` columns), so any element table packs.

A path (curve terms, varying speed) enters through one :class:`Drive` value
per RK4 stage: the element offsets ``o`` (E,), the generalized force ``f``
(F,) on the model's F full equations (6 for the AIRTRANS: eqs. 1-6; a bogie
layout's table has its own) and the speed ratio ``g = V(t) / V0``; the velocity terms of the slip
elements (``c/V``, ``c_t/V``: ``av_slip[k]``) are scaled by ``w_k = 1/g``,
the lag rates (``V / sigma``) by ``g``. Without a path (``Drive.on`` false)
none of this is evaluated, and the arithmetic is that of the model alone.

The same loop integrates a route (:mod:`guideride._kernels.route` packs the
route's model, one vehicle, ``N = 1``). A route's model is in the
*reference-speed form* (``Model.vref_form``), whose arithmetic is the route's
own: the path's element offsets are where each ``s_e`` starts; ``Drive.ratio``
holds ``V_ref / V(t)`` itself, the factor of the slip terms; a lagged element's
slip terms are written without the ``1/V`` (``c1 = V_ref a_v``) and enter its
lag equation ``l' = rate (s_static - l) + c1 . q' / sigma`` with the stage's
``rate = V / sigma`` (``Drive.rate``); and the path's accelerations
(``Drive.acc``, ``M^-1 P f``) are added to ``aext`` before the element forces.

A route's one member in that form steps on :func:`rhs_rows`, the same sums grouped by
the row they add to (:class:`Rows`) and accumulated in locals, the stage inputs read
in place. A chunk of at least :data:`UNROLL_MIN_STEPS` steps runs on the *unrolled*
form instead (:func:`unrolled`): the loop of :func:`_steps` with :func:`rhs_rows`
written out for the model's pattern (which entries are in which row, the break points,
tanh terms, lags and gates) as literal indices, generated as a module's source, written
once per pattern into numba's cache directory and compiled (and cached) from there;
the values are read from the arrays, so one compilation serves every model of the
pattern (about 20 s for the AIRTRANS 6-DOF model). On the benchmark's captured
50,000-step chunk it takes 0.17 us/step of CPU against the row kernel's 2.5 (the same
machine and load, best of 5).

What is bitwise: every form here has the arithmetic of the code it
replaced, operation for operation, so the results are **bitwise** the same (the
route's form against the simulation's, ``tests/test_rk4_kernel.py``; the unrolled form
against the row kernel, ``tests/test_rk4_unrolled.py``; the sizes read
from the arrays, ``tests/test_rk4_any_table.py``, against a dense transcription to
1e-12 because that one sums in another order). No kernel is compiled with
``fastmath``: reassociation and fused multiply-adds would change the last bits, and
the unrolled form, bitwise, made it needless (a dense column-major right-hand side
with literal sizes was 20 % faster on the benchmark's chunk, bitwise too, and is not
in).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .rk4_unrolled import run_unrolled, unrolled, unrolled_source  # noqa: F401 (re-exported)


class Model(NamedTuple):
    """The packed ensemble model (all arrays float64 unless stated).

    ``n`` coordinates; triplets ``(rows int64, cols int64, vals (nnz, N))`` of the
    argument rows on q (``az_*``), q' (``av_*``) and u (``au_*``); the laws'
    hinge data ``k0, brk, dk, off, has_t, tamp, tw`` per element and member; the
    lags ``lag_of`` (E,) int64 (-1: none) and ``lag_rate`` (nl, N) [1/s]; the
    force distribution ``bd_*`` (M^-1 P b); the constant acceleration ``aext``
    (n, N); ``av_slip`` (nnz_av,) bool; ``bp`` (n, F + E, N): M^-1 P for the F
    path-force components (columns 0 to F - 1; F = 6 for the AIRTRANS's eqs. 1-6)
    and, for a linear model (``off_args`` false: its elements are its equations),
    M^-1 P b diag(k) for the path's E element offsets (columns F to F + E - 1;
    6-20 for the AIRTRANS);
    ``aoff`` (E, N): the model's own constant argument offsets (a curve's
    ``NonlinearModel.arg_offset``), the value each ``s_e`` starts from;
    ``vref_form``: the route's reference-speed form (module docstring), with the
    relaxation lengths ``lag_sig`` (nl, N) [m] of its lagged elements;
    the contact gate ``gate`` (E,) int64 (-1: none; empty: no element gated): a gated
    element's force is zero unless the argument of element ``gate[e]`` (its
    guidewheel) is below ``gate_s`` (E, N) (the wheel's closure at contact).
    """

    n: int
    az_r: np.ndarray
    az_c: np.ndarray
    az_v: np.ndarray
    av_r: np.ndarray
    av_c: np.ndarray
    av_v: np.ndarray
    au_r: np.ndarray
    au_c: np.ndarray
    au_v: np.ndarray
    k0: np.ndarray
    nbrk: np.ndarray
    brk: np.ndarray
    dk: np.ndarray
    off: np.ndarray
    has_t: np.ndarray
    tamp: np.ndarray
    tw: np.ndarray
    lag_of: np.ndarray
    lag_rate: np.ndarray
    bd_r: np.ndarray
    bd_c: np.ndarray
    bd_v: np.ndarray
    aext: np.ndarray
    av_slip: np.ndarray
    bp: np.ndarray
    off_args: bool
    aoff: np.ndarray
    vref_form: bool = False
    lag_sig: np.ndarray = np.ones((1, 1))
    gate: np.ndarray = np.zeros(0, np.int64)
    gate_s: np.ndarray = np.zeros((0, 1))


class Drive(NamedTuple):
    """Path terms at every RK4 stage: ``off`` (K, 3, E) element offsets,
    ``force`` (K, 3, F) generalized forces (F: ``Model.bp``'s columns less E),
    ``ratio`` (K, 3) V(t)/V0; ``on`` false: no path (the arrays are then empty). For a model in the
    reference-speed form, ``ratio`` is ``V_ref / V(t)``, ``acc`` (K, 3, n) the
    path's accelerations and ``rate`` (K, 3, nl) the lag rates ``V / sigma``
    [1/s]. A first dimension of 1 (``off``, ``force``, ``acc``) holds for every
    step."""

    on: bool
    off: np.ndarray
    force: np.ndarray
    ratio: np.ndarray
    acc: np.ndarray = np.zeros((0, 3, 1))
    rate: np.ndarray = np.zeros((0, 3, 1))


def no_drive(E: int, F: int = 6) -> Drive:
    """The :class:`Drive` of a run without a path (``E`` elements, ``F`` path-force
    components: the widths only; nothing is read)."""
    return Drive(False, np.zeros((0, 3, E)), np.zeros((0, 3, F)), np.ones((0, 3)))


@njit(cache=True, inline="always")
def rhs(x, u, md, on, ref, N, poff, pforce, ratio, pacc, prate, s, sr, F, out):
    """State derivative ``out = f(x, u)`` for all members: the one right-hand side.

    ``u`` has shape (4, Nu) with Nu = 1 (shared input) or N. ``s``, ``sr`` and
    ``F`` (shape (E, N)) are work arrays; ``s`` and ``F`` return the element
    arguments and forces (``sr``: the slip rates of lagged elements, reference-
    speed form only). ``on``: a path is applied with offsets ``poff`` (E,),
    force ``pforce`` (F,) and speed ratio ``ratio``; in the reference-speed form
    also the accelerations ``pacc`` (n,) and lag rates ``prate`` (nl,). ``ref``:
    the model is in the reference-speed form (``md.vref_form``; an argument, so
    that a literal value selects the form at compile time); ``N``: the number of
    members (``x.shape[1]``; a literal 1 compiles the member loops out).
    """
    # the fields as locals: LLVM then hoists their data pointers out of the loops
    off_args = md.off_args
    n = md.n
    az_r = md.az_r
    az_c = md.az_c
    az_v = md.az_v
    av_r = md.av_r
    av_c = md.av_c
    av_v = md.av_v
    au_r = md.au_r
    au_c = md.au_c
    au_v = md.au_v
    k0 = md.k0
    nbrk = md.nbrk
    brk = md.brk
    dk = md.dk
    off = md.off
    has_t = md.has_t
    tamp = md.tamp
    tw = md.tw
    lag_of = md.lag_of
    lag_rate = md.lag_rate
    lag_sig = md.lag_sig
    bd_r = md.bd_r
    bd_c = md.bd_c
    bd_v = md.bd_v
    aext = md.aext
    av_slip = md.av_slip
    bp = md.bp
    aoff = md.aoff
    E = s.shape[0]
    shared_u = u.shape[1] == 1
    if ref:
        for e in range(E):
            oe = poff[e] if on else 0.0
            for m in range(N):
                s[e, m] = oe
                sr[e, m] = 0.0
    else:
        for e in range(E):
            for m in range(N):
                s[e, m] = aoff[e, m]
    for k in range(az_r.shape[0]):
        e = az_r[k]
        j = az_c[k]
        for m in range(N):
            s[e, m] += az_v[k, m] * x[j, m]
    if ref:
        # V_ref / V on the slip terms; a lagged element's go to its lag equation
        w = ratio
        for k in range(av_r.shape[0]):
            e = av_r[k]
            j = n + av_c[k]
            if av_slip[k]:
                if lag_of[e] >= 0:
                    for m in range(N):
                        sr[e, m] += av_v[k, m] * x[j, m]
                else:
                    for m in range(N):
                        s[e, m] += (av_v[k, m] * w) * x[j, m]
            else:
                for m in range(N):
                    s[e, m] += av_v[k, m] * x[j, m]
    elif on:
        winv = 1.0 / ratio
        for k in range(av_r.shape[0]):
            e = av_r[k]
            j = n + av_c[k]
            w = winv if av_slip[k] else 1.0
            for m in range(N):
                s[e, m] += w * av_v[k, m] * x[j, m]
    else:
        for k in range(av_r.shape[0]):
            e = av_r[k]
            j = n + av_c[k]
            for m in range(N):
                s[e, m] += av_v[k, m] * x[j, m]
    for k in range(au_r.shape[0]):
        e = au_r[k]
        j = au_c[k]
        if shared_u:
            uj = u[j, 0]
            for m in range(N):
                s[e, m] += au_v[k, m] * uj
        else:
            for m in range(N):
                s[e, m] += au_v[k, m] * u[j, m]
    if on and off_args and not ref:
        for e in range(E):
            oe = poff[e]
            if oe != 0.0:
                for m in range(N):
                    s[e, m] += oe
    g = ratio if on else 1.0
    for e in range(E):
        li = lag_of[e]
        if li >= 0:
            jl = 2 * n + li
            if ref:
                rl = prate[li]
                for m in range(N):
                    out[jl, m] = rl * (s[e, m] - x[jl, m]) + sr[e, m] / lag_sig[li, m]
                    s[e, m] = x[jl, m]
            else:
                for m in range(N):
                    out[jl, m] = g * lag_rate[li, m] * (s[e, m] - x[jl, m])
                    s[e, m] = x[jl, m]
        for m in range(N):
            F[e, m] = k0[e, m] * s[e, m] - off[e, m]
        for b in range(nbrk[e]):
            for m in range(N):
                d = s[e, m] - brk[e, b, m]
                if d > 0.0:
                    F[e, m] += dk[e, b, m] * d
        if has_t[e]:
            for m in range(N):
                F[e, m] += tamp[e, m] * math.tanh(s[e, m] / tw[e, m])
    gate = md.gate
    if gate.shape[0] > 0:  # a guidewheel's damper acts only while its wheel is in contact
        gate_s = md.gate_s
        for e in range(E):
            gi = gate[e]
            if gi >= 0:
                for m in range(N):
                    if not s[gi, m] < gate_s[e, m]:
                        F[e, m] = 0.0
    if ref:
        for i in range(n):
            ai = pacc[i]
            for m in range(N):
                out[i, m] = x[n + i, m]
                out[n + i, m] = aext[i, m] + ai
    else:
        for i in range(n):
            for m in range(N):
                out[i, m] = x[n + i, m]
                out[n + i, m] = aext[i, m]
    for k in range(bd_r.shape[0]):
        i = n + bd_r[k]
        e = bd_c[k]
        for m in range(N):
            out[i, m] += bd_v[k, m] * F[e, m]
    if on and not ref:
        nf = pforce.shape[0]
        for j in range(nf):
            fj = pforce[j]
            if fj != 0.0:
                for i in range(n):
                    for m in range(N):
                        out[n + i, m] += bp[i, j, m] * fj
        if not off_args:
            for j in range(poff.shape[0]):
                oj = poff[j]
                if oj != 0.0:
                    for i in range(n):
                        for m in range(N):
                            out[n + i, m] += bp[i, nf + j, m] * oj


@njit(cache=True)
def deriv(x, u, md, on, poff, pforce, ratio, s, F, out):
    """:func:`rhs` of a model in the simulation's form (no reference-speed terms).

    ``u`` (4, Nu); ``s``, ``F`` (E, N) work arrays that return the element
    arguments and forces; ``on``: a path with offsets ``poff`` (E,), force
    ``pforce`` (F,) and speed ratio ``ratio``.
    """
    rhs(x, u, md, on, False, x.shape[1], poff, pforce, ratio, np.zeros(md.n), np.zeros(1), s,
        np.empty_like(s), F, out)


class Rows(NamedTuple):
    """One member's model in the reference-speed form, by rows (:func:`rows_of`).

    The triplets of :class:`Model` regrouped by the row they add to, the original
    order kept within a row: ``ez`` (E + 1,) pointers into ``zc``, ``zv`` (the
    arguments' terms on q), ``ev`` into ``vc``, ``vv``, ``vk`` (on q'; ``vk`` 0: as
    is, 1: a slip term times ``V_ref / V``, 2: a lagged element's slip term, to its
    lag equation), ``eu`` into ``uc``, ``uv`` (on u), ``ib`` (n + 1,) into ``bc``,
    ``bv`` (the force distribution); the laws' data and ``aext`` as 1-D arrays; ``sa``
    (E,) a work array of the element arguments (a model with a contact gate).
    """

    ez: np.ndarray
    zc: np.ndarray
    zv: np.ndarray
    ev: np.ndarray
    vc: np.ndarray
    vv: np.ndarray
    vk: np.ndarray
    eu: np.ndarray
    uc: np.ndarray
    uv: np.ndarray
    ib: np.ndarray
    bc: np.ndarray
    bv: np.ndarray
    k0: np.ndarray
    off: np.ndarray
    brk: np.ndarray
    dk: np.ndarray
    tamp: np.ndarray
    tw: np.ndarray
    aext: np.ndarray
    lag_sig: np.ndarray
    sa: np.ndarray = np.zeros(0)


def rows_of(md: Model) -> Rows:
    """:class:`Rows` of a one-member model in the reference-speed form (member 0).

    Parameters
    ----------
    md : Model
        The packed model.

    Examples
    --------
    >>> import numpy as np
    >>> ptr, order = _by_row(np.array([1, 0, 1], dtype=np.int64), 3)
    >>> ptr.tolist(), order.tolist()
    ([0, 1, 3, 3], [1, 0, 2])
    """
    E, n = md.k0.shape[0], md.n
    c = np.ascontiguousarray
    ez, oz = _by_row(md.az_r, E)
    ev, ov = _by_row(md.av_r, E)
    eu, ou = _by_row(md.au_r, E)
    ib, ob = _by_row(md.bd_r, n)
    slip = md.av_slip[ov]
    lagged = md.lag_of[md.av_r[ov]] >= 0
    vk = np.where(slip, np.where(lagged, 2, 1), 0).astype(np.int64)
    return Rows(ez, c(md.az_c[oz]), c(md.az_v[oz, 0]), ev, c(md.av_c[ov]), c(md.av_v[ov, 0]),
                vk, eu, c(md.au_c[ou]), c(md.au_v[ou, 0]), ib, c(md.bd_c[ob]),
                c(md.bd_v[ob, 0]), c(md.k0[:, 0]), c(md.off[:, 0]), c(md.brk[:, :, 0]),
                c(md.dk[:, :, 0]), c(md.tamp[:, 0]), c(md.tw[:, 0]), c(md.aext[:, 0]),
                c(md.lag_sig[:, 0]), np.zeros(E if md.gate.shape[0] else 0))


def _by_row(r, R):
    """``(ptr (R + 1,), order)``: the entries of rows ``r`` grouped by row, in their
    order within a row (a stable sort)."""
    order = np.argsort(r, kind="stable").astype(np.int64)
    ptr = np.zeros(R + 1, dtype=np.int64)
    np.cumsum(np.bincount(r, minlength=R), out=ptr[1:])
    return ptr, order


#: The :class:`Rows` of the forms that do not use them.
NO_ROWS = Rows(*([np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0)] * 2
                 + [np.zeros(0, np.int64)]
                 + [np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros(0)] * 2
                 + [np.zeros(0)] * 2 + [np.zeros((0, 1))] * 2 + [np.zeros(0)] * 5))


@njit(cache=True, inline="always")
def rhs_rows(x, U, k, j, md, rw, dr, ko, ka, F, out):
    """:func:`rhs` of one member in the reference-speed form, row by row.

    Each element's argument and each coordinate's acceleration is summed in a local
    variable over its own row of :class:`Rows`, instead of in memory over the
    triplets: the same terms in the same order, so the same values bit for bit
    (``tests/test_rk4_kernel.py`` checks it against the simulation's form). ``x``
    (nx, 1); the stage's inputs are read in place, ``U[k, j]`` (4, 1) and the path
    terms of :class:`Drive` at step ``k`` (``ko``, ``ka`` where they hold for every
    step), stage ``j`` (array views made in the loop cost about a fifth of the
    step); ``F`` (E, 1) returns the element forces.
    """
    n = md.n
    lag_of = md.lag_of
    nbrk = md.nbrk
    has_t = md.has_t
    ez, zc, zv = rw.ez, rw.zc, rw.zv
    ev, vc, vv, vk = rw.ev, rw.vc, rw.vv, rw.vk
    eu, uc, uv = rw.eu, rw.uc, rw.uv
    ib, bc, bv = rw.ib, rw.bc, rw.bv
    k0, off, brk, dk, tamp, tw = rw.k0, rw.off, rw.brk, rw.dk, rw.tamp, rw.tw
    aext, lag_sig = rw.aext, rw.lag_sig
    E = k0.shape[0]
    gate, sa = md.gate, rw.sa
    gated = gate.shape[0] > 0
    w = dr.ratio[k, j]
    OFF, ACC, RATE = dr.off, dr.acc, dr.rate
    for e in range(E):
        se = OFF[ko, j, e]
        sre = 0.0
        for q in range(ez[e], ez[e + 1]):
            se += zv[q] * x[zc[q], 0]
        for q in range(ev[e], ev[e + 1]):
            kind = vk[q]
            if kind == 0:
                se += vv[q] * x[n + vc[q], 0]
            elif kind == 1:
                se += (vv[q] * w) * x[n + vc[q], 0]
            else:
                sre += vv[q] * x[n + vc[q], 0]
        for q in range(eu[e], eu[e + 1]):
            se += uv[q] * U[k, j, uc[q], 0]
        li = lag_of[e]
        if li >= 0:
            jl = 2 * n + li
            xl = x[jl, 0]
            out[jl, 0] = RATE[k, j, li] * (se - xl) + sre / lag_sig[li]
            se = xl
        fe = k0[e] * se - off[e]
        for b in range(nbrk[e]):
            d = se - brk[e, b]
            if d > 0.0:
                fe += dk[e, b] * d
        if has_t[e]:
            fe += tamp[e] * math.tanh(se / tw[e])
        F[e, 0] = fe
        if gated:
            sa[e] = se
    if gated:  # a guidewheel's damper acts only while its wheel is in contact
        gate_s = md.gate_s
        for e in range(E):
            gi = gate[e]
            if gi >= 0 and not sa[gi] < gate_s[e, 0]:
                F[e, 0] = 0.0
    for i in range(n):
        out[i, 0] = x[n + i, 0]
        ai = aext[i] + ACC[ka, j, i]
        for q in range(ib[i], ib[i + 1]):
            ai += bv[q] * F[bc[q], 0]
        out[n + i, 0] = ai


@njit(cache=True, inline="always")
def _terms(k, j, dr, on, ref, poff0, pf0, pacc0, prate0):
    """The path terms of stage ``j`` (0 start, 1 middle, 2 end) of step ``k``:
    ``(poff, pforce, ratio, pacc, prate)`` (zeros where the form has none)."""
    if not on:
        return poff0, pf0, 1.0, pacc0, prate0
    ko = k if dr.off.shape[0] > 1 else 0
    if ref:
        ka = k if dr.acc.shape[0] > 1 else 0
        return dr.off[ko, j], pf0, dr.ratio[k, j], dr.acc[ka, j], dr.rate[k, j]
    kf = k if dr.force.shape[0] > 1 else 0
    return dr.off[ko, j], dr.force[kf, j], dr.ratio[k, j], pacc0, prate0


@njit(cache=True, inline="always")
def _steps(x0, h, u_stage, rec_slot, n_rec, md, dr, on, ref, N, rw, rows):
    """The RK4 loop of :func:`run_steps`, for literal ``on``, ``ref`` (and ``N`` where
    it is 1); ``rows`` (literal): one member in the reference-speed form, its
    right-hand side :func:`rhs_rows` on ``rw`` (:class:`Rows`)."""
    nx = x0.shape[0]
    E = md.k0.shape[0]
    X = np.empty((n_rec, nx, x0.shape[1]))
    x = x0.copy()
    xt = np.empty_like(x)
    k1 = np.empty_like(x)
    k2 = np.empty_like(x)
    k3 = np.empty_like(x)
    k4 = np.empty_like(x)
    s = np.empty((E, x0.shape[1]))
    sr = np.empty_like(s)
    F = np.empty_like(s)
    poff0 = np.zeros(E)
    pf0 = np.zeros(dr.force.shape[2])
    pacc0 = np.zeros(md.n)
    prate0 = np.zeros(1)
    viewed = on and not rows  # rhs_rows reads the path terms in place
    if rec_slot[0] >= 0:
        X[rec_slot[0]] = x
    K = h.shape[0]
    for k in range(K):
        hk = h[k]
        ko = k if dr.off.shape[0] > 1 else 0
        ka = k if dr.acc.shape[0] > 1 else 0
        po, pf, ra, pa, pr = _terms(k, 0, dr, viewed, ref, poff0, pf0, pacc0, prate0)
        if rows:
            rhs_rows(x, u_stage, k, 0, md, rw, dr, ko, ka, F, k1)
        else:
            rhs(x, u_stage[k, 0], md, on, ref, N, po, pf, ra, pa, pr, s, sr, F,
                k1)
        for i in range(nx):
            for m in range(N):
                xt[i, m] = x[i, m] + 0.5 * hk * k1[i, m]
        po, pf, ra, pa, pr = _terms(k, 1, dr, viewed, ref, poff0, pf0, pacc0, prate0)
        if rows:
            rhs_rows(xt, u_stage, k, 1, md, rw, dr, ko, ka, F, k2)
        else:
            rhs(xt, u_stage[k, 1], md, on, ref, N, po, pf, ra, pa, pr, s, sr, F,
                k2)
        for i in range(nx):
            for m in range(N):
                xt[i, m] = x[i, m] + 0.5 * hk * k2[i, m]
        if rows:
            rhs_rows(xt, u_stage, k, 1, md, rw, dr, ko, ka, F, k3)
        else:
            rhs(xt, u_stage[k, 1], md, on, ref, N, po, pf, ra, pa, pr, s, sr, F,
                k3)
        for i in range(nx):
            for m in range(N):
                xt[i, m] = x[i, m] + hk * k3[i, m]
        po, pf, ra, pa, pr = _terms(k, 2, dr, viewed, ref, poff0, pf0, pacc0, prate0)
        if rows:
            rhs_rows(xt, u_stage, k, 2, md, rw, dr, ko, ka, F, k4)
        else:
            rhs(xt, u_stage[k, 2], md, on, ref, N, po, pf, ra, pa, pr, s, sr, F,
                k4)
        h6 = hk / 6.0
        for i in range(nx):
            for m in range(N):
                x[i, m] += h6 * (k1[i, m] + 2.0 * (k2[i, m] + k3[i, m]) + k4[i, m])
        r = rec_slot[k + 1]
        if r >= 0:
            for i in range(nx):
                for m in range(N):
                    v = x[i, m]
                    if not math.isfinite(v):
                        return X, k + 1, x
                    X[r, i, m] = v
    return X, 0, x


@njit(cache=True)
def _run_vref(x0, h, u_stage, rec_slot, n_rec, md, dr, rw):
    return _steps(x0, h, u_stage, rec_slot, n_rec, md, dr, True, True, 1, rw, True)


@njit(cache=True)
def _run_path(x0, h, u_stage, rec_slot, n_rec, md, dr, rw):
    return _steps(x0, h, u_stage, rec_slot, n_rec, md, dr, True, False, x0.shape[1],
                  rw, False)


@njit(cache=True)
def _run_one(x0, h, u_stage, rec_slot, n_rec, md, dr, rw):
    return _steps(x0, h, u_stage, rec_slot, n_rec, md, dr, False, False, 1,
                  rw, False)


@njit(cache=True)
def _run_many(x0, h, u_stage, rec_slot, n_rec, md, dr, rw):
    return _steps(x0, h, u_stage, rec_slot, n_rec, md, dr, False, False, x0.shape[1],
                  rw, False)


# -- the unrolled form: one member in the reference-speed form, its pattern as literals --

#: A chunk of at least this many steps of a one-member model in the reference-speed
#: form runs on its unrolled kernel (:func:`unrolled`); shorter ones on :func:`_run_vref`
#: (the same values bit for bit), so that a short run does not wait for a compilation
#: (a route's chunk is 50,000 steps: a run of 5 s or more at dt = 1e-4 s unrolls).
UNROLL_MIN_STEPS = 50_000

def check_shapes(md, dr):
    """Raise ``ValueError`` where a path's terms do not fit the model: the compiled
    loops read ``Drive.off`` (E; a linear model's path offsets are those of the
    element table it was linearised from), ``Drive.force`` (F) and ``Model.bp``
    (n, F + E) without bounds checks.

    Parameters
    ----------
    md : Model
        The packed model.
    dr : Drive
        The path terms.

    Examples
    --------
    >>> import numpy as np
    >>> md = Model(2, *([np.zeros(0, np.int64)] * 2 + [np.zeros((0, 1))]) * 3,
    ...            *[np.zeros((3, 1))] * 1, np.zeros(3, np.int64), np.zeros((3, 1, 1)),
    ...            np.zeros((3, 1, 1)), *[np.zeros((3, 1))] * 1, np.zeros(3, np.bool_),
    ...            *[np.zeros((3, 1))] * 2, -np.ones(3, np.int64), np.zeros((1, 1)),
    ...            np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 1)),
    ...            np.zeros((2, 1)), np.zeros(0, np.bool_), np.zeros((2, 4 + 3, 1)), True,
    ...            np.zeros((3, 1)))
    >>> def drive(F):
    ...     return Drive(True, np.zeros((1, 3, 3)), np.zeros((1, 3, F)), np.ones((1, 3)))
    >>> check_shapes(md, drive(4))
    >>> check_shapes(md, drive(6))
    Traceback (most recent call last):
    ...
    ValueError: path terms: Model.bp has 7 columns, 6 forces + 3 offsets need 9
    """
    if not dr.on:
        return
    E = md.k0.shape[0]
    Eo = dr.off.shape[-1]
    if (md.off_args or md.vref_form) and Eo != E:
        raise ValueError(f"path terms: Drive.off has {Eo} offsets, the model {E} elements")
    if md.vref_form:
        return
    F = dr.force.shape[-1]
    if md.bp.shape[0] != md.n or md.bp.shape[1] != F + Eo:
        raise ValueError(f"path terms: Model.bp has {md.bp.shape[1]} columns, {F} forces + "
                         f"{Eo} offsets need {F + Eo}")


def run_steps(x0, h, u_stage, rec_slot, n_rec, md, dr):
    """Classical fixed-step RK4 over the steps ``h[k]``: the one integrator of
    :func:`guideride.simulate` and of the route runs.

    Parameters
    ----------
    x0 : (nx, N) initial states.
    h : (K,) step sizes [s].
    u_stage : (K, 3, 4, Nu) inputs at each step's start (right limit), middle
        and end (left limit).
    rec_slot : (K + 1,) record slot of the state after ``k`` steps, -1 = none.
    n_rec : number of record slots.
    md : Model (the reference-speed form has one member).
    dr : Drive (path terms at the same three stage times, or ``on`` false; a model
        in the reference-speed form needs ``on``).

    Returns
    -------
    X : (n_rec, nx, N) recorded states.
    status : int, 0 = ok, else 1 + the step at which a state became non-finite.
    x : (nx, N) the state after the last step.
    """
    check_shapes(md, dr)
    # one loop, compiled for each form with its flags as literals; the form is chosen
    # here, in Python, so that each compiled function holds one copy of the loop and is
    # compiled (and cached) only when a run needs it (one function inlining all four
    # took over 10 minutes and 2 GB to compile cold)
    if md.vref_form:
        if x0.shape[1] != 1:
            raise ValueError("the reference-speed form has one member")
        rw = rows_of(md)
        if h.shape[0] >= UNROLL_MIN_STEPS:
            fn = unrolled(md, rw)
            if fn is not None:
                return run_unrolled(fn, x0, h, u_stage, rec_slot, n_rec, md, dr, rw)
        return _run_vref(x0, h, u_stage, rec_slot, n_rec, md, dr, rw)
    if dr.on:
        return _run_path(x0, h, u_stage, rec_slot, n_rec, md, dr, NO_ROWS)
    if x0.shape[1] == 1:
        return _run_one(x0, h, u_stage, rec_slot, n_rec, md, dr, NO_ROWS)
    return _run_many(x0, h, u_stage, rec_slot, n_rec, md, dr, NO_ROWS)


@njit(cache=True)
def evaluate(X, U, md, on, poff, pforce, ratio, pacc, prate):
    """Derivatives, element arguments and forces at recorded states.

    ``X`` (R, nx, N), ``U`` (R, 4, Nu); with a path (``on``), its terms at the
    recorded times: ``poff`` (R, E), ``pforce`` (R, F), ``ratio`` (R,) and, in
    the reference-speed form, ``pacc`` (R, n) and ``prate`` (R, nl); a first
    dimension of 1 holds for every record. Returns ``(D (R, nx, N), S (R, E, N),
    Fe (R, E, N))``.
    """
    R, nx, N = X.shape
    E = md.k0.shape[0]
    D = np.empty((R, nx, N))
    S = np.empty((R, E, N))
    Fe = np.empty((R, E, N))
    s = np.empty((E, N))
    sr = np.empty((E, N))
    F = np.empty((E, N))
    out = np.empty((nx, N))
    for r in range(R):
        ro = r if poff.shape[0] > 1 else 0
        rf = r if pforce.shape[0] > 1 else 0
        ra = r if pacc.shape[0] > 1 else 0
        rr = r if ratio.shape[0] > 1 else 0
        rl = r if prate.shape[0] > 1 else 0
        rhs(X[r], U[r], md, on, md.vref_form, N, poff[ro], pforce[rf], ratio[rr] if on else 1.0,
            pacc[ra], prate[rl], s, sr, F, out)
        D[r] = out
        S[r] = s
        Fe[r] = F
    return D, S, Fe


@njit(cache=True)
def acceleration(X, U, ix, ell, md, on, poff, pforce, ratio):
    """Lateral acceleration ``q''[ix] + ell q''[ix + 1]`` (eq. 15) at recorded states.

    ``X`` (R, nx, N), ``U`` (R, 4, Nu), ``ell`` (N,); with a path (``on``), its
    terms at the recorded times: ``poff`` (R, E), ``pforce`` (R, F), ``ratio``
    (R,). Returns (R, N).
    """
    R, nx, N = X.shape
    E = md.k0.shape[0]
    Y = np.empty((R, N))
    s = np.empty((E, N))
    sr = np.empty((E, N))
    F = np.empty((E, N))
    out = np.empty((nx, N))
    pacc0 = np.zeros(md.n)
    prate0 = np.zeros(1)
    for r in range(R):
        if on:
            rhs(X[r], U[r], md, True, False, N, poff[r], pforce[r], ratio[r], pacc0, prate0, s,
                sr, F, out)
        else:
            rhs(X[r], U[r], md, False, False, N, poff[0], pforce[0], 1.0, pacc0, prate0, s,
                sr, F, out)
        for m in range(N):
            Y[r, m] = out[n_ix(md, ix), m] + ell[m] * out[n_ix(md, ix) + 1, m]
    return Y


@njit(cache=True)
def n_ix(md, ix):
    """Row of coordinate ``ix``'s acceleration in the state derivative."""
    return md.n + ix
