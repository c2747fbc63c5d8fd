"""Speed ramps and limit cycles of the layouts other than AIRTRANS (element tables on the
compiled RK4: :mod:`guideride.analysis.stability.table_flow`).

Neither generic bogie preset is unstable anywhere in 0.1-60 m/s (``guideride stability
--preset ... --json``: no critical speed, largest real part -1.01 1/s), so the critical
speed is tested on a made-up model file: the example beam car with a destabilizing slip
term (a force ``+c_n y'/V`` on ``y``, against the viscous ``c_y y'``), linearly unstable
below ``V_c = (c_n - 2 c_axle) / c_y = 6 m/s``; its ``c_n`` law saturates (a tyre law of
0.05 deg), so with the nonlinear laws it settles into a small limit cycle (no guidewheel
leaves its beam).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import bad, run

from guideride.analysis import stability as st
from guideride.analysis.stability.bifurcation import bifurcation_diagram
from guideride.analysis.stability.limit_cycles import find_cycles
from guideride.analysis.stability.ramp import speed_ramp
from guideride.analysis.stability.table_flow import TableFlow, TablePlant
from guideride.errors import ParameterError
from guideride.model.equations import NonlinearModel
from guideride.vehicle.configurations import generic_bogie_centre, generic_bogie_side
from guideride.vehicle.parameters import resolve

ROOT = Path(__file__).resolve().parent.parent
EXTRA = '''
[[element]]            # made up: a destabilizing slip term, +c_n y'/V on y
name = "c_n"
law = "c_n"
gain = "c_n"
unit = "rad"
station = "0"
z_dot = { y = "1 / V" }
distribution = { y = "1" }

[[element]]
name = "c_y"
law = "c_y"
gain = "c_y"
unit = "m/s"
station = "0"
z_dot = { y = "1" }
distribution = { y = "-1" }

[output]'''
SATURATION = '''
[law.c_n]
type = "tyre"
model = "saturating"
saturation_angle = "0.05 deg"
'''


def _unstable_car(tmp_path, gain="c_n"):
    text = (ROOT / "examples" / "beam-car.toml").read_text(encoding="utf-8")
    text = text.replace('V = "10 m/s"', 'V = "10 m/s"\nc_n = "6e5 N/rad"\n'
                        'c_y = "2e4 N*s/m"\nv_ref = "10 m/s"')
    text = text.replace("[output]", EXTRA.replace('gain = "c_n"', f'gain = "{gain}"'))
    (tmp_path / "car.toml").write_text(text + SATURATION, encoding="utf-8")
    (tmp_path / "vehicle.toml").write_text('model = "car.toml"\n', encoding="utf-8")
    return tmp_path / "vehicle.toml"


@pytest.fixture
def car(tmp_path):
    return _unstable_car(tmp_path)


def test_the_table_jacobian_is_the_linear_model(car):
    # the modes come from the compiled right-hand side: its Jacobian is the table's
    # linearization (the laws' slopes at 0), lag states added where the tyres lag
    for p in (generic_bogie_side(), resolve(params_file=str(car))):
        A = NonlinearModel(p, "linear").linearize().A
        J = TablePlant(p, "linear").jacobian(float(p.V))
        assert np.allclose(J, A, rtol=1e-6, atol=1e-7 * np.abs(A).max())
    pl = TablePlant(resolve(params_file=str(car)), "nonlinear")
    assert pl.nl == 2 and pl.names[-2:] == ("lag_c_axle_f", "lag_c_axle_r")
    assert pl.jacobian(10.0).shape == (6, 6)


def test_a_linear_ramp_finds_the_layouts_critical_speed_within_the_derived_tolerance(car):
    p = resolve(params_file=str(car))
    tr = st.track(p, name="V", values=np.linspace(3.0, 9.0, 61))
    (vc,) = [c.value for c in tr.crossings]
    assert vc == pytest.approx(6.0, abs=1e-6)
    for v0, v1, rate in (("8 m/s", "4 m/s", "5 km/h/s"), ("4 m/s", "8 m/s", "5 km/h/s"),
                         ("7 m/s", "5 m/s", "1 km/h/s")):
        r = speed_ramp(p, v0, v1, rate, model="linear")
        assert r.tolerance_m_s == pytest.approx(
            r.rate * (r.window / 2 + float(np.median(np.diff(r.t)))))
        (c,) = r.critical_speeds
        assert abs(c - vc) <= r.tolerance_m_s, (v0, v1, rate, c, r.tolerance_m_s)
        assert len(r.growth_bands) == 1 and r.growth_bands[0][1] == pytest.approx(c)


def test_a_stable_layout_ramp_has_no_growth_band():
    p = generic_bogie_centre()
    assert np.max(st.track(p, name="V", values=np.linspace(14.0, 20.0, 13)).max_real) < 0
    r = speed_ramp(p, "20 m/s", "14 m/s", "20 km/h/s", model="linear")
    assert r.growth_bands == [] and r.critical_speeds == []
    assert np.all(np.nanmax(r.growth, axis=0)[r.frequency_hz < 5.0] < 0)


def test_a_nonlinear_ramp_on_bogie_side_has_the_airtrans_json_keys(capsys):
    rc, out, err = run(capsys, "stability", "--preset", "generic-bogie-side", "--ramp",
                       "20 m/s:14 m/s", "--rate", "20 km/h/s", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert set(d) == {"model", "vehicle", "dof", "v_start_m_s", "v_end_m_s", "rate_m_s2",
                      "window_s", "tolerance_m_s", "growth_bands_m_s", "critical_speeds_m_s",
                      "segments", "envelope", "modes"}
    assert set(d["envelope"]) == {"t_s", "speed_m_s", "amplitude"}
    assert d["model"] == "nonlinear" and d["dof"] == 7
    assert d["envelope"]["speed_m_s"][0] == pytest.approx(20.0)
    assert d["envelope"]["speed_m_s"][-1] == pytest.approx(14.0)
    assert all(a is None or a > 0 for a in d["envelope"]["amplitude"])


def test_a_limit_cycle_on_a_layout_has_multipliers_and_the_tables_names(car):
    p = resolve(params_file=str(car)).replace(V=5.0)
    fl = TableFlow(p)
    shape, c = TableFlow(p, "linear").mode_shape()
    (o,) = find_cycles(fl, fl.starts(5e-4 * shape[:, None]), section=c, block=2.0,
                       max_time=30.0, ceiling=1.0)
    assert o.kind == "cycle"
    cy = o.cycle
    assert cy.multipliers.size == fl.nx == 6  # y, psi, their rates, two tyre lags
    assert abs(cy.multipliers[0] - 1.0) < 1e-5  # the trivial one
    assert cy.stable and 0.5 < abs(cy.largest_multiplier) < 1.0
    d = cy.to_dict(list(fl.names))
    assert set(d["amplitude"]) == {"y", "psi"} and d["amplitude"]["y"] > 1e-4
    assert d["guidewheel_names"] == ["k_g_1l", "k_g_1r", "k_g_2l", "k_g_2r"]
    assert min(d["guidewheel_force_min_n"]) > 0  # no guidewheel leaves the beam
    assert d["passenger_m_s2"] > 0
    # with the tyres' relaxation lag (the nonlinear laws' 0.4 m) the linearization is
    # unstable up to about 14 m/s (Jacobian with the lag states): no cycle at 16 m/s
    pl = TablePlant(p.replace(V=16.0))
    assert np.max(np.linalg.eigvals(pl.jacobian(16.0)).real) < 0
    bd = bifurcation_diagram(resolve(params_file=str(car)), [5.0, 16.0], n_starts=1,
                             amplitude=5e-4, block=2.0, max_time=30.0)
    j = bd.to_dict()
    assert j["section"] == "y" and j["dof"] == 2
    assert j["sweep_up"][0]["kind"] == "cycle" and j["sweep_up"][1]["kind"] == "equilibrium"
    assert set(j["sweep_up"][0]["cycle"]["amplitude"]) == {"y", "psi"}


def test_a_table_whose_gain_depends_on_the_speed_cannot_ramp(tmp_path):
    f = _unstable_car(tmp_path, gain="c_n * V / v_ref")
    with pytest.raises(ParameterError, match="other than through 1/V"):
        speed_ramp(resolve(params_file=str(f)), 8.0, 4.0, 1.0)


@pytest.mark.parametrize(("argv", "words"), [
    (["--ramp", "20:14", "--dof", "4"], "4-DOF"),
    (["--ramp", "20:14", "--rate", "0"], "--rate"),
    (["--ramp", "20:20"], "differ"),
    (["--limit-cycles"], "--speeds"),
    (["--limit-cycles", "--speeds", "5:10:3", "--model", "cubic"], "--model"),
])
def test_bad_ramp_and_cycle_input_on_a_layout_exits_2_in_one_line(capsys, argv, words):
    err = bad(capsys, "stability", "--preset", "generic-bogie-side", *argv)
    assert words in err, err
