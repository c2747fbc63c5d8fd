"""The contact states of any element table: the bogie layouts, a roll vehicle, model files,
and ``guideride stability --contact-states`` on them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst

import guideride as gr
from guideride.analysis.stability.contact_states import (
    ContactState,
    contact_state_matrix,
    contact_state_table,
)
from guideride.analysis.stability.contact_tables import (
    MAX_STATES,
    TableContactState,
    contact_elements,
    table_contact_state_table,
    table_contact_states,
    table_state_matrix,
)
from guideride.cli import main
from guideride.errors import ParameterError
from guideride.model.equations import NonlinearModel
from guideride.model.model_export import dumps_model
from guideride.model.model_vehicle import model_vehicle
from guideride.model.table import element_table
from guideride.vehicle.configurations import (
    ROLL_KEYS,
    ConfigurationParameters,
    generic_bogie_centre,
    generic_bogie_side,
)
from guideride.vehicle.law_tables import with_law_parameters

WHEELS8 = ("1l", "1r", "2l", "2r", "3l", "3r", "4l", "4r")


def _full(p):
    """Every optional contact element: guidewheel dampers, the bump stop, lagged tyres."""
    p = p.replace(c_g=3000.0, sy_clearance=0.03, k_sy_stop=1.0e6)
    return with_law_parameters(p, tyre={"relaxation_length": "0.3 m"})


def _no_roll(p):
    values = {k: v for k, v in p.to_dict().items() if k not in ROLL_KEYS}
    return ConfigurationParameters(p.configuration, False, values, name=p.name,
                                   made_up=p.made_up, laws=p.laws)


def _vehicles():
    side, centre = generic_bogie_side(), generic_bogie_centre()
    return {"side": side, "centre": centre, "side-no-roll": _no_roll(side),
            "side-full": _full(side), "centre-full": _full(centre),
            "model-side": model_vehicle(dumps_model(_full(side)), name="side.toml"),
            "side-stops": side.replace(c_g=3000.0, sy_clearance=0.03, k_sy_stop=1.0e6),
            "centre-stops": centre.replace(c_g=3000.0, sy_clearance=0.03, k_sy_stop=1.0e6)}


VEHICLES = _vehicles()


def _same_spectrum(a, b, rtol=1e-9):
    """Each eigenvalue of ``a`` has one of ``b`` within ``rtol`` of the largest |lambda|."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    scale = max(np.abs(a).max(), np.abs(b).max())
    left = list(b)
    for x in a:
        j = int(np.argmin(np.abs(np.asarray(left) - x)))
        assert abs(left[j] - x) <= rtol * scale, (x, left[j])
        left.pop(j)


@pytest.mark.parametrize("name", sorted(VEHICLES))
@pytest.mark.parametrize("V", [0.3, 5.0, 15.0, 30.0])
def test_the_full_contact_state_is_the_layouts_linear_model(name, V):
    p = VEHICLES[name].replace(V=V)
    el = contact_elements(NonlinearModel(p))
    A = table_state_matrix(p, TableContactState(el.wheels))
    lin = gr.linearize(p)
    np.testing.assert_allclose(A, lin.A, rtol=1e-12, atol=1e-12 * np.abs(lin.A).max())
    lam = np.linalg.eigvals(A)
    _same_spectrum(lam[lam.imag >= 0], [m.eigenvalue for m in gr.modes(lin).damped])
    # and the table's row is the linear model's largest real part
    t = table_contact_state_table(p, [V], states=[TableContactState(el.wheels)])
    assert t.max_real[0, 0] == pytest.approx(np.linalg.eigvals(lin.A).real.max(), abs=1e-9)


def test_the_contact_elements_come_from_the_laws():
    el = contact_elements(NonlinearModel(VEHICLES["side-full"]))
    assert el.wheels == WHEELS8 and el.stops == ("1", "2")
    assert el.tyres == ("1f", "1r", "2f", "2r")
    d = el.to_dict()
    assert d["tyres"]["1f"] == ["c_axle_1f", "c_t_axle_1f"]  # one lag per axle
    assert d["stops"] == {"1": "k_sy_1", "2": "k_sy_2"}
    assert d["mirror"]["1l"] == "1r" and d["mirror"]["4r"] == "4l"
    assert sorted(el.names[e] for e, _ in el.gates)[:2] == ["c_g_1l", "c_g_1r"]
    # the presets have none of the optional ones
    el = contact_elements(NonlinearModel(VEHICLES["centre"]))
    assert el.wheels == WHEELS8 and el.stops == () and el.tyres == ()


def test_the_generic_enumeration_reproduces_the_airtrans_table_exactly():
    p = with_law_parameters(gr.airtrans(), tyre={"relaxation_length": "0.1 m"})
    V = np.linspace(0.3, 20.0, 12)
    name = {"front": "f", "rear": "r"}
    for dof in (6, 4):
        a = contact_state_table(p, V, dof=dof, slip="complete")
        b = table_contact_state_table(p, V, dof=dof, slip="complete", fold=False)
        assert len(a.states) == len(b.states) == 256
        rows = {(s.contact, tuple(name[x] for x in s.stops),
                 tuple(name[x] for x in s.lagged)): i for i, s in enumerate(a.states)}
        for j, s in enumerate(b.states):
            i = rows[(s.contact, s.stops, s.lagged)]
            np.testing.assert_array_equal(a.max_real[i], b.max_real[j])
            assert a.worst_mode[i] == b.worst_mode[j]


def test_mirror_images_are_folded_and_have_the_same_eigenvalues():
    p = VEHICLES["side-full"]
    V = [2.0, 12.0]
    states = table_contact_states(p)
    assert len(states) == 3264 < MAX_STATES  # 136 wheel sets x 4 stop sets x 6 lag sets
    few = [s for s in states if s.stops == ("1",) and s.lagged == ("2r",)]
    t = table_contact_state_table(p, V, states=few)
    el = contact_elements(NonlinearModel(p))
    images = [TableContactState(el.mirrored(s.contact), s.stops, s.lagged) for s in few]
    m = table_contact_state_table(p, V, states=images)
    np.testing.assert_allclose(m.max_real, t.max_real, rtol=1e-9, atol=1e-12)
    # unfolded, every state's image is there too
    un = table_contact_state_table(VEHICLES["side"], V, fold=False)
    assert len(un.states) == 256 and un.folded == 0
    row = {s.contact: i for i, s in enumerate(un.states)}
    for i, s in enumerate(un.states):
        np.testing.assert_allclose(un.max_real[row[el.mirrored(s.contact)]], un.max_real[i],
                                   rtol=1e-9, atol=1e-12)


def test_the_enumeration_is_bounded_and_says_so():
    p = VEHICLES["side-full"]
    states = table_contact_states(p)
    assert {s.lagged for s in states} == {(), ("1f",), ("1r",), ("2f",), ("2r",),
                                         ("1f", "1r", "2f", "2r")}
    with pytest.raises(ParameterError, match="states"):
        table_contact_states(p, max_states=100)
    d = table_contact_state_table(p, [10.0], max_states=MAX_STATES).to_dict()
    assert "lag sets limited" in d["enumeration"] and d["folded_mirror_images"] == 120 * 24
    assert len(table_contact_states(p, max_states=10_000)) == 136 * 4 * 16


def test_touched_bump_stops_add_their_stiffness():
    p = VEHICLES["side-full"].replace(V=8.0)
    both = TableContactState(WHEELS8, ("1", "2"))
    stiff = p.replace(k_sy=p.k_sy + 1.0e6)
    np.testing.assert_allclose(table_state_matrix(p, both), gr.linearize(stiff).A,
                               rtol=1e-12, atol=1e-12 * np.abs(gr.linearize(stiff).A).max())


@settings(max_examples=40, deadline=None)
@given(off=hst.sets(hst.sampled_from(WHEELS8)), centre=hst.booleans(),
       V=hst.floats(0.5, 30.0))
def test_a_wheel_off_its_wall_takes_away_its_spring_and_its_damper(off, centre, V):
    """Independently of the state code: the state's stiffness and damping blocks, times M,
    differ from the full contact's by sum over the wheels off of k_g b a_z (c_g b a_v for
    their dampers), a symmetric matrix, and the mirror image's matrix is the same."""
    p = VEHICLES["centre-full" if centre else "side-full"].replace(V=V)
    on = tuple(w for w in WHEELS8 if w not in off)
    A = table_state_matrix(p, TableContactState(on))
    A0 = table_state_matrix(p)
    t = element_table(p)
    n = t.n
    dK = np.zeros((n, n))
    dC = np.zeros((n, n))
    for w in off:
        e, d = t.names.index(f"k_g_{w}"), t.names.index(f"c_g_{w}")
        dK += p.k_g * np.outer(t.b[:, e], t.a_z[e])
        dC += p.c_g * np.outer(t.b[:, d], t.a_v[d])
    M = np.asarray(t.mass)
    scale = np.abs(M @ A0[n:, :]).max()
    np.testing.assert_allclose(M @ (A0 - A)[n:, :n], dK, atol=1e-10 * scale)
    np.testing.assert_allclose(M @ (A0 - A)[n:, n:], dC, atol=1e-10 * scale)
    np.testing.assert_allclose(dK, dK.T, atol=1e-10 * scale)
    el = contact_elements(NonlinearModel(p))
    np.testing.assert_allclose(table_state_matrix(p, TableContactState(el.mirrored(on))), A,
                               rtol=1e-12, atol=1e-12 * scale)


@settings(max_examples=25, deadline=None)
@given(off=hst.sets(hst.sampled_from(WHEELS8)), stops=hst.sets(hst.sampled_from(("1", "2"))),
       centre=hst.booleans(), V=hst.floats(0.5, 30.0))
def test_the_state_matrix_is_the_nonlinear_models_jacobian_inside_the_state(off, stops,
                                                                             centre, V):
    """The nonlinear right-hand side (guidewheel laws with contact loss, gated dampers,
    the bump stop's dead band), moved into the state by offsets of the element arguments
    (a wheel's beyond its contact, a stop's beyond its clearance), is affine there: its
    Jacobian by central differences is the state's matrix."""
    p = VEHICLES["centre-stops" if centre else "side-stops"].replace(V=V)
    t = element_table(p)
    offset = np.zeros(t.E)
    for w in off:
        offset[t.names.index(f"k_g_{w}")] = 0.1     # 10 cm beyond the wheel's contact
    for i in stops:
        offset[t.names.index(f"k_sy_{i}")] = 0.05   # beyond the 3 cm clearance
    model = NonlinearModel(p, "nonlinear", arg_offset=offset)
    n, h = t.n, 1e-6
    u = np.zeros(t.m)
    J = np.empty((2 * n, 2 * n))
    for j in range(2 * n):
        dx = np.zeros(2 * n)
        dx[j] = h
        J[:, j] = (model.rhs(0.0, dx, u) - model.rhs(0.0, -dx, u)) / (2 * h)
    state = TableContactState(tuple(w for w in WHEELS8 if w not in off), tuple(sorted(stops)))
    A = table_state_matrix(p, state)
    np.testing.assert_allclose(J, A, rtol=0, atol=1e-6 * np.abs(A).max())


def test_a_table_without_contact_elements_has_one_state():
    text = dumps_model(generic_bogie_side())
    linear = model_vehicle(text[:text.index("[law.")], name="linear.toml")
    t = table_contact_state_table(linear, [5.0, 15.0])
    assert len(t.states) == 1 and t.states[0] == TableContactState()
    assert "the one all-linear state" in t.table()
    np.testing.assert_allclose(t.max_real[0], [np.linalg.eigvals(
        gr.linearize(linear.replace(V=v)).A).real.max() for v in (5.0, 15.0)], atol=1e-9)


def test_no_guidance_is_neutral_not_growing():
    t = table_contact_state_table(VEHICLES["side"], [3.0, 20.0],
                                  states=[TableContactState()])
    assert t.peak[0] == 0.0 and "neutral" in t.table()


def test_the_face_hands_a_layout_over():
    p = VEHICLES["centre"]
    assert len(gr.stability.all_contact_states(p)) == 136
    t = contact_state_table(p, speeds=[5.0])
    assert t.elements is not None and t.dof == 7 and len(t.states) == 136
    np.testing.assert_array_equal(contact_state_matrix(p), table_state_matrix(p))
    with pytest.raises(ParameterError, match="contact"):
        table_state_matrix(p, TableContactState(("fl",)))
    with pytest.raises(ParameterError, match="dof"):
        contact_state_table(p, speeds=[5.0], dof=4)
    with pytest.raises(ParameterError):
        contact_state_matrix(p, ContactState())  # an AIRTRANS state names no wheel here


# -- the command line -------------------------------------------------------
def _run(capsys, args):
    rc = main(["stability", "--contact-states", *args])
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("preset", ["generic-bogie-side", "generic-bogie-centre"])
def test_cli_json_keys_for_the_bogie_presets(capsys, preset):
    rc, out, err = _run(capsys, ["--preset", preset, "--speeds", "1:30:4", "--json"])
    assert rc == 0, err
    d = json.loads(out)
    assert "not an equilibrium" in d["note"] and "made-up" in d["vehicle"]
    assert len(d["states"]) == 136 and d["folded_mirror_images"] == 120
    assert d["contact_elements"]["wheels"]["1l"] == "k_g_1l"
    first = d["states"][0]
    assert {"contact", "stops", "lagged", "max_real_1_s", "unstable_speeds_m_s", "mode",
            "mirror"} <= set(first)
    assert first["contact"] == list(WHEELS8) and first["max_real_1_s"] < 0
    grows = [s for s in d["states"] if s["unstable_speeds_m_s"]]
    assert grows and all(s["max_real_1_s"] > 0 for s in grows)


def test_cli_text_csv_and_plot_for_a_roll_file_and_a_model_file(tmp_path, capsys):
    f = tmp_path / "roll.toml"
    f.write_text('configuration = "bogie-side"\nroll = true\npreset = "generic-bogie-side"\n'
                 '[vehicle]\nsy_clearance = "3 cm"\nk_sy_stop = "1 MN/m"\n')
    png, csv = tmp_path / "s.png", tmp_path / "s.csv"
    rc, out, err = _run(capsys, ["--params", str(f), "--speeds", "2:20:3", "--plot", str(png),
                                 "--csv", str(csv)])
    assert rc == 0, err
    assert "not a proof" in out and "stops: 1 = k_sy_1, 2 = k_sy_2" in out
    assert png.stat().st_size > 0 and len(csv.read_text().splitlines()) == 1 + 136 * 4
    beam = Path(__file__).resolve().parent.parent / "examples" / "beam-car-vehicle.toml"
    rc, out, err = _run(capsys, ["--params", str(beam), "--speeds",
                                 "2:20:3", "--json"])
    assert rc == 0, err
    d = json.loads(out)
    assert d["dof"] == 2 and set(d["contact_elements"]["tyres"]) == {"f", "r"}


@pytest.mark.parametrize("extra, word", [
    (["--preset", "generic-bogie-side", "--dof", "4"], "dof"),
    (["--preset", "generic-bogie-centre", "--speeds", "0:3"], "--speeds"),
    (["--preset", "generic-bogie-side", "--speeds", "1:x"], "--speeds"),
    (["--preset", "generic-bogie-side", "--plot", "x.txt"], "--plot"),
    (["--preset", "generic-bogie-side", "--vary", "k_g=1:2"], "--vary")])
def test_cli_bad_input_exits_2_with_one_line(extra, word, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rc, out, err = _run(capsys, extra)
    assert rc == 2 and out == ""
    assert word in err and len(err.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []
