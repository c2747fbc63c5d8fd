"""The one compiled RK4: simulate and the route runs step with the same kernel
(guideride._kernels.rk4.run_steps), and on a case both forms can run (no path,
constant speed, no tyre lag) the route's reference-speed form is the simulation's
arithmetic bit for bit."""

from pathlib import Path

import numpy as np
import pytest

import guideride as gr
from guideride._kernels import rk4
from guideride._kernels import route as route_kernel
from guideride.analysis.timedomain.ensemble import member, pack
from guideride.guideway import loads_route, run_route
from guideride.guideway.simulate import compile_model

SRC = Path(gr.__file__).parent


def test_simulate_and_routes_call_the_same_integrator(monkeypatch):
    calls = []
    real = rk4.run_steps

    def counting(x0, h, u_stage, rec_slot, n_rec, md, dr):
        calls.append(bool(md.vref_form))
        return real(x0, h, u_stage, rec_slot, n_rec, md, dr)

    monkeypatch.setattr(rk4, "run_steps", counting)
    gr.simulate(gr.nonlinear_model(gr.airtrans()), gr.profiles.step(0.005), duration=0.01,
                dt=1e-3)
    assert calls == [False]
    run_route(loads_route('''
[speed]
cruise = "25 ft/s"
v_min = "1 m/s"
[run]
jerk_cutoff = "2 Hz"
[[section]]
type = "tangent"
length = "1 m"
'''), x0=np.zeros(12))
    assert calls[0] is False and calls[1:] and all(calls[1:])


def test_no_second_rk4_loop_in_the_package():
    """The classical RK4 update ``k1 + 2 (k2 + k3) + k4`` is written once, in _kernels/rk4.py,
    and once more as the template of the unrolled kernel's generated source
    (_kernels/rk4_unrolled.py, bitwise the same loop: tests/test_rk4_unrolled.py)."""
    hits = sorted(p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")
                  if "2.0 * (k2" in p.read_text(encoding="utf-8"))
    assert hits == ["_kernels/rk4.py", "_kernels/rk4_unrolled.py"]
    assert not (SRC / "guideway" / "_kernel.py").exists()


@pytest.mark.parametrize("dof", [6, 4])
def test_reference_speed_form_is_the_simulation_form_bitwise(dof):
    """The same vehicle packed both ways (the route's compile_model and simulate's pack),
    random wall inputs and initial state, contact lost and regained: equal bit for bit."""
    nm = gr.nonlinear_model(gr.airtrans(), dof)
    rng = np.random.default_rng(7)
    K = 400
    h = np.full(K, 2e-4)
    u = rng.normal(0.0, 2e-3, (K, 3, 4))
    slot = np.arange(K + 1, dtype=np.int64)
    x0 = np.r_[rng.normal(0, 2e-3, nm.n), rng.normal(0, 2e-2, nm.n)]
    cm = compile_model(nm)
    X_route, x_route, st_route = route_kernel.rk4(
        x0, h, u, np.ones((K, 3)), np.zeros((K, 3, 1)), np.zeros((1, 3, cm.E)),
        np.zeros((1, 3, cm.n)), slot, K + 1, *cm.args)
    pk = pack([member(nm, None)])
    X_sim, st_sim, x_sim = rk4.run_steps(np.ascontiguousarray(x0[:, None]), h,
                                         np.ascontiguousarray(u[..., None]), slot, K + 1,
                                         pk.md, rk4.no_drive(pk.E))
    assert st_route == st_sim == 0
    assert np.ptp(X_sim) > 0
    assert np.array_equal(X_route, X_sim[..., 0])
    assert np.array_equal(x_route, x_sim[:, 0])
