"""The unrolled RK4 of a route's one-member model (guideride._kernels.rk4.unrolled): the
row kernel's values bit for bit, for every kind of pattern (break points, tanh terms,
lagged tyres, contact gates, a path's terms per step), chosen for long chunks only, and
the row kernel where no generated kernel can be had."""

import numpy as np
import pytest

import guideride as gr
from guideride._kernels import rk4, rk4_unrolled
from guideride._kernels import route as route_kernel
from guideride.guideway.simulate import compile_model

LAGGED = {"relaxation_length": "0.3 m", "model": "saturating"}


def _case(kind, K=300, seed=3):
    """A packed model in the reference-speed form and its stage inputs: ``plain`` (the
    6-DOF nonlinear model), ``lagged`` (saturating lagged tyres: tanh terms and lag
    states, a varying speed and a path's terms at every step), ``gated`` (the plain
    model with a damper gated by a guidewheel's contact), ``dof4``."""
    p = gr.airtrans()
    if kind == "lagged":
        p = gr.with_law_parameters(p, tyre=LAGGED)
    nm = gr.nonlinear_model(p, 4 if kind == "dof4" else 6)
    cm = compile_model(nm)
    args = cm.args
    E, n, nl = cm.E, cm.n, cm.nl
    if kind == "gated":  # the last element acts only while element 0's argument is < 1 mm
        gate = -np.ones(E, np.int64)
        gate[E - 1] = 0
        args = (*args, gate, np.full(E, 1e-3))
    rng = np.random.default_rng(seed)
    h = np.full(K, 2e-4)
    u = rng.normal(0.0, 2e-3, (K, 3, 4))
    if kind == "lagged":
        fac = 1.0 + 0.2 * rng.random((K, 3))
        rate = 30.0 + rng.random((K, 3, nl))
        off = rng.normal(0.0, 1e-4, (K, 3, E))
        acc = rng.normal(0.0, 1e-2, (K, 3, n))
    else:
        fac, rate = np.ones((K, 3)), np.zeros((K, 3, 1))
        off, acc = np.zeros((1, 3, E)), np.zeros((1, 3, n))
    x0 = np.r_[rng.normal(0, 2e-3, n), rng.normal(0, 2e-2, n), np.zeros(nl)]
    slot = np.where(np.arange(K + 1) % 7 == 0, np.arange(K + 1) // 7, -1).astype(np.int64)
    return (x0, h, u, fac, rate, off, acc, slot, int(slot.max()) + 1, *args)


def _run(case, monkeypatch, unrolled):
    monkeypatch.setattr(rk4, "UNROLL_MIN_STEPS", 0 if unrolled else 10 ** 12)
    return route_kernel.rk4(*case)


@pytest.mark.parametrize("kind", ["plain", "lagged", "gated", "dof4"])
def test_the_unrolled_kernel_is_the_row_kernel_bitwise(kind, monkeypatch):
    case = _case(kind)
    calls = []
    real = rk4.run_unrolled
    monkeypatch.setattr(rk4, "run_unrolled", lambda *a: calls.append(1) or real(*a))
    X1, x1, st1 = _run(case, monkeypatch, unrolled=True)
    assert calls, "the unrolled kernel was not used"
    X0, x0, st0 = _run(case, monkeypatch, unrolled=False)
    assert st0 == st1 == 0
    assert np.ptp(X0) > 0
    assert np.array_equal(X0, X1) and np.array_equal(x0, x1)


def test_the_pattern_is_written_out_with_its_laws():
    """Each element's break points and tanh term and each lag equation appear in the
    generated source once per stage (four stages)."""
    md = route_kernel.model_of(_case("lagged")[9:])
    src = rk4.unrolled_source(md, rk4.rows_of(md))
    assert src.count("math.tanh") == 4 * int(md.has_t.sum()) > 0
    assert src.count("d = se - brk[") == 4 * int(md.nbrk.sum())
    assert src.count("sre / lag_sig[") == 4 * int((md.lag_of >= 0).sum()) > 0
    md0 = route_kernel.model_of(_case("plain")[9:])
    assert rk4.unrolled_source(md0, rk4.rows_of(md0)) != src


def test_a_non_finite_state_stops_the_unrolled_kernel_where_the_row_kernel_stops(monkeypatch):
    case = list(_case("plain", K=200))
    case[1] = np.full(200, 0.05)  # far beyond the step limit: the solution blows up
    X1, _, st1 = _run(case, monkeypatch, unrolled=True)
    X0, _, st0 = _run(case, monkeypatch, unrolled=False)
    assert st0 > 0 and st1 == st0
    assert np.array_equal(X0[: st0 // 7], X1[: st0 // 7])


def test_without_a_writable_directory_the_row_kernel_runs(monkeypatch):
    rk4_unrolled.UNROLLED.clear()
    monkeypatch.setattr(rk4_unrolled, "_generated_dir", lambda: None)
    case = _case("plain", K=50)
    assert rk4.unrolled(route_kernel.model_of(case[9:]),
                        rk4.rows_of(route_kernel.model_of(case[9:]))) is None
    X1, _, _ = _run(case, monkeypatch, unrolled=True)
    X0, _, _ = _run(case, monkeypatch, unrolled=False)
    assert np.array_equal(X0, X1)


def test_short_chunks_keep_the_row_kernel(monkeypatch):
    monkeypatch.setattr(rk4, "run_unrolled", lambda *a: pytest.fail("unrolled for 300 steps"))
    route_kernel.rk4(*_case("plain"))


def test_a_source_that_cannot_be_written_leaves_nothing_and_the_row_kernel_runs(
        tmp_path, monkeypatch):
    rk4_unrolled.UNROLLED.clear()
    monkeypatch.setattr(rk4_unrolled, "_generated_dir", lambda: str(tmp_path))

    def full(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(rk4_unrolled.os, "replace", full)
    md = route_kernel.model_of(_case("plain", K=50)[9:])
    assert rk4.unrolled(md, rk4.rows_of(md)) is None
    assert list(tmp_path.iterdir()) == []
