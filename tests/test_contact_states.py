"""The linearisation of each contact state (guidewheels in contact, guidebar stops
touched, tyres lagged) and ``guideride stability --contact-states``."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import guideride as gr
from guideride.analysis.stability.contact_states import (
    STOPS,
    TYRES,
    WHEELS,
    ContactState,
    all_contact_states,
    contact_state_matrix,
    contact_state_table,
)
from guideride.cli import main
from guideride.errors import ParameterError
from guideride.vehicle.law_tables import law_parameters, with_law_parameters


def _eig(A):
    lam = np.linalg.eigvals(A)
    return lam[np.lexsort((lam.imag, lam.real))]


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


@pytest.mark.parametrize("dof", [6, 4])
@pytest.mark.parametrize("slip", ["report", "complete"])
@pytest.mark.parametrize("V", [0.3, 1.2, 7.62, 25.0])
def test_the_full_contact_state_is_the_linear_model(dof, slip, V):
    p = gr.airtrans().replace(V=V)
    A = contact_state_matrix(p, ContactState(), dof=dof, slip=slip)
    lin = gr.linearize(p, dof, slip=slip)
    np.testing.assert_allclose(A, lin.A, rtol=1e-12, atol=1e-12 * np.abs(lin.A).max())
    _same_spectrum(_eig(A), _eig(lin.A))


def test_the_table_row_of_the_full_contact_state_has_the_linear_critical_band():
    t = contact_state_table(gr.airtrans())
    i = t.index(ContactState())
    track = gr.stability.track(gr.airtrans(), name="V", values=t.speeds)
    np.testing.assert_allclose(t.max_real[i], np.where(
        np.abs(track.max_real) < 1e-7 * np.abs(track.eigenvalues).max(axis=1), 0.0,
        track.max_real), rtol=1e-9, atol=1e-12)
    (lo, hi), = t.unstable_speeds(i)
    assert lo > 0.661 - 0.16 and lo < 0.661 + 0.16 and hi < 2.176 and hi > 2.176 - 0.16


def test_touched_stops_add_the_stop_stiffness():
    """Both stops touched is the linear model with k2 raised by the stop's stiffness."""
    p = gr.airtrans()
    ks = law_parameters(p).guidebar_stop.stop_stiffness
    A = contact_state_matrix(p, ContactState(stops=STOPS))
    _same_spectrum(_eig(A), _eig(gr.linearize(p.replace(k2=p.k2 + ks)).A))


def test_wheels_out_of_contact_have_no_stiffness():
    """Without a guidewheel or a stop the vehicle is free laterally: neutral eigenvalues
    (0) and no growth from them, and the lateral stiffness rows of the guidebars are 0."""
    p = gr.airtrans()
    A = contact_state_matrix(p, ContactState(contact=()))
    Full = contact_state_matrix(p, ContactState())
    n = 6
    assert not np.allclose(A[n:2 * n, :2], Full[n:2 * n, :2])
    lam = np.linalg.eigvals(A)
    assert np.min(np.abs(lam)) < 1e-6 * np.abs(lam).max()
    t = contact_state_table(p, speeds=[10.0], states=[ContactState(contact=())])
    assert t.max_real[0, 0] == 0.0  # neutral, not growing


def test_one_wheel_lost_matches_a_model_without_that_spring():
    """Losing the front-left wheel takes its spring out: the stiffness matrix of the
    contact state equals the linear one less that element's contribution."""
    p = gr.airtrans()
    A = contact_state_matrix(p, ContactState(contact=("fr", "rl", "rr")))
    lin = gr.linearize(p)
    Minv = np.linalg.inv(lin.M)
    K = lin.K.copy()
    K[0, 0] -= p.k1  # the front-left spring acts on x_f alone
    np.testing.assert_allclose(A[6:, :6], -Minv @ K, atol=1e-9 * np.abs(lin.A).max())


def _lagging(sigma, model="linear"):
    return with_law_parameters(gr.airtrans(), tyre={"relaxation_length": sigma,
                                                    "model": model})


def test_a_short_relaxation_length_gives_the_quasi_static_tyre():
    """sigma -> 0: the lagged state's slow eigenvalues tend to the quasi-static ones, plus
    one fast lag eigenvalue -V/sigma per tyre."""
    V, sigma = 7.62, 1e-5
    p = _lagging(sigma).replace(V=V)
    lam = _eig(contact_state_matrix(p, ContactState(lagged=TYRES)))
    fast = lam[np.abs(lam) > 0.5 * V / sigma]
    np.testing.assert_allclose(np.sort(fast.real), [-V / sigma] * 2, rtol=1e-2)
    slow = lam[np.abs(lam) <= 0.5 * V / sigma]
    _same_spectrum(slow, _eig(gr.linearize(p).A), rtol=1e-3)


def test_the_lag_changes_the_eigenvalues_at_a_real_relaxation_length():
    p = _lagging(0.5).replace(V=7.62)
    a = _eig(contact_state_matrix(p, ContactState(lagged=TYRES)))
    b = _eig(contact_state_matrix(p, ContactState()))
    assert a.size == b.size + 2
    assert np.max(a.real) != pytest.approx(np.max(b.real), rel=1e-3)


def test_the_lagged_stop_state_grows_in_the_time_domain_at_its_eigenvalue():
    """The state on both stops with both tyres lagged, integrated by the time domain's
    kernel (its own lag states) as a model with those slopes (k2 raised by the stop's
    stiffness, linear lagged tyres), grows at the state's largest real part."""
    import math

    from guideride.analysis.timedomain import simulate
    from guideride.analysis.timedomain.profiles import WallProfiles, ZeroProfile
    from guideride.model.equations import NonlinearModel
    from guideride.model.laws import SaturatingLaw

    sigma = 0.1
    p = _lagging(sigma).replace(V=7.62)
    A = contact_state_matrix(p, ContactState(stops=STOPS, lagged=TYRES))
    lam, vec = np.linalg.eig(A)
    i = int(np.argmax(lam.real))
    assert lam[i].real > 0.1  # a growing 11 Hz mode
    ks = law_parameters(p).guidebar_stop.stop_stiffness
    p2 = p.replace(k2=p.k2 + ks)
    model = NonlinearModel(p2, {"c": SaturatingLaw(p2.c, "linear", relaxation_length=sigma),
                                "c_t": SaturatingLaw(p2.c_t, "linear",
                                                     relaxation_length=sigma)})
    x0 = 1e-4 * np.real(vec[:12, i]) / np.abs(vec[:6, i]).max()
    th = simulate(model, WallProfiles(ZeroProfile(), ZeroProfile()), duration=4.0, x0=x0,
                  outputs=("states",), dt=1e-4)
    y = np.abs(th.states[:, :6]).max(axis=1)
    k = y.size // 10
    measured = math.log(y[-k:].max() / y[:k].max()) / (0.9 * 4.0)
    assert measured == pytest.approx(lam[i].real, rel=0.03)


def test_lagged_states_exist_only_with_a_relaxation_length():
    assert len(all_contact_states(gr.airtrans())) == 16 * 4
    states = all_contact_states(_lagging(0.1))
    assert len(states) == 16 * 4 * 4 and len(set(states)) == len(states)
    assert states[0] == ContactState()
    with pytest.raises(ParameterError, match="relaxation length"):
        contact_state_matrix(gr.airtrans(), ContactState(lagged=("front",)))


def test_a_state_names_only_known_wheels_stops_and_tyres():
    with pytest.raises(ParameterError, match="contact"):
        ContactState(contact=("fl", "xx"))
    with pytest.raises(ParameterError, match="stops"):
        ContactState(stops=("front", "front"))
    assert ContactState(contact=("rr", "fl")).contact == ("fl", "rr")


@settings(max_examples=30, deadline=None)
@given(contact=st.sets(st.sampled_from(WHEELS)), stops=st.sets(st.sampled_from(STOPS)),
       lagged=st.sets(st.sampled_from(TYRES)),
       V=st.floats(min_value=0.2, max_value=40.0), slip=st.sampled_from(["report",
                                                                          "complete"]))
def test_mirrored_states_have_equal_eigenvalues(contact, stops, lagged, V, slip):
    """The preset is left-right symmetric: a state and its mirror image (left and right
    guidewheels swapped, e.g. the left wheel lost against the right wheel lost) have
    the same eigenvalues."""
    p = _lagging(0.1).replace(V=V)
    s = ContactState(tuple(contact), tuple(stops), tuple(lagged))
    a = contact_state_matrix(p, s, slip=slip)
    b = contact_state_matrix(p, s.mirrored(), slip=slip)
    _same_spectrum(_eig(a), _eig(b), rtol=1e-8)


def test_the_mirror_of_a_left_wheel_is_the_right_wheel():
    assert ContactState(contact=("fr", "rl", "rr")).mirrored() == ContactState(
        contact=("fl", "rl", "rr"))


def test_bad_speeds_are_refused():
    with pytest.raises(ParameterError, match="speeds"):
        contact_state_table(gr.airtrans(), speeds=[1.0, float("nan")])
    with pytest.raises(ParameterError, match="speeds"):
        contact_state_table(gr.airtrans(), speeds=[0.0, 1.0])


# -- the command line -------------------------------------------------------
def _run(capsys, args):
    rc = main(["stability", "--contact-states", *args])
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_json_lists_the_states(capsys):
    rc, out, err = _run(capsys, ["--speeds", "0.5:10:20", "--json"])
    assert rc == 0, err
    d = json.loads(out)
    assert "not an equilibrium" in d["note"]
    assert len(d["states"]) == 64
    first = d["states"][0]
    assert {"contact", "stops", "lagged", "max_real_1_s", "unstable_speeds_m_s"} <= set(first)
    assert first["contact"] == ["fl", "fr", "rl", "rr"] and first["stops"] == []
    assert first["lagged"] == [] and first["max_real_1_s"] > 0
    (lo, hi), = first["unstable_speeds_m_s"]
    assert 0.5 <= lo < 0.661 + 0.5 and 2.176 - 0.5 < hi <= 2.176


def test_cli_text_table_says_what_it_is(tmp_path, capsys):
    f = tmp_path / "lag.toml"
    f.write_text('preset = "airtrans"\n[tyre]\nrelaxation_length = "0.1 m"\n')
    rc, out, err = _run(capsys, ["--speeds", "5:10:3", "--params", str(f)])
    assert rc == 0, err
    assert "not an equilibrium" in out and "not a proof" in out
    assert out.count("\n") == 3 + 256
    rc, out, _ = _run(capsys, ["--speeds", "5:10:3"])
    assert rc == 0 and "no lagged states" in out


def test_cli_csv_has_one_row_per_state(tmp_path, capsys):
    f = tmp_path / "states.csv"
    rc, out, err = _run(capsys, ["--speeds", "0.5:10:20", "--dof", "4", "--csv", str(f)])
    assert rc == 0, err
    rows = f.read_text().splitlines()
    assert rows[0].split(",")[:4] == ["contact", "stops", "lagged", "max_real_1_s"]
    assert len(rows) == 1 + 64 and rows[1].startswith("fl fr rl rr,,,")
    assert "4-DOF" in out


@pytest.mark.parametrize("extra, word", [(["--vary", "b_w=1:2"], "--vary"),
                                          (["--plot", "x.txt"], "--plot"),
                                          (["--speeds", "0:3"], "--speeds")])
def test_cli_bad_input_exits_2_with_one_line(extra, word, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    rc, out, err = _run(capsys, extra)
    assert rc == 2 and out == ""
    assert word in err and len(err.strip().splitlines()) == 1
