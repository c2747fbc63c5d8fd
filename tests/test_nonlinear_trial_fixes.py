"""The nonlinear tools (``stability --ramp``, ``--limit-cycles``, ``--contact-states``)
as a first-time user meets them: every bad input refused in one line that names the
option, and progress on stderr while a run goes on."""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import bad, run

import guideride as gr
from guideride.analysis.stability import bifurcation_diagram, speed_ramp
from guideride.errors import ParameterError

RAMP = ["--ramp", "3 m/s:2.5 m/s"]
CYCLES = ["--limit-cycles", "--speeds", "2.8:3.0:2"]


@pytest.mark.parametrize("argv", [RAMP, CYCLES], ids=["ramp", "limit-cycles"])
def test_dof_4_is_refused_in_one_line(capsys, argv):
    # the 4-DOF model's 8 states met the simulated 12: a ValueError, exit 1
    err = bad(capsys, "stability", *argv, "--dof", "4")
    assert "--dof" in err and "6-DOF" in err and "4" in err


@pytest.mark.parametrize("argv", [RAMP, CYCLES], ids=["ramp", "limit-cycles"])
@pytest.mark.parametrize("amp", ["1e300", "1 m", "2 m"])
def test_an_amplitude_of_a_metre_or_more_is_refused(capsys, argv, amp):
    # 1e300 m ran (exit 0) and reported growth bands where the vehicle is stable
    err = bad(capsys, "stability", *argv, "--amplitude", amp)
    assert "--amplitude" in err and "< 1 m" in err


@pytest.mark.parametrize(("call", "kw"), [
    (speed_ramp, dict(v_start=3.0, v_end=2.0, rate=1.0)),
    (bifurcation_diagram, dict(speeds=[3.0])),
])
def test_the_library_refuses_the_same(call, kw):
    with pytest.raises(ParameterError, match="amplitude"):
        call(gr.airtrans(), amplitude=2.0, **kw)
    with pytest.raises(ParameterError, match="dof"):
        call(gr.airtrans(), dof=4, **kw)


@pytest.mark.parametrize("argv", [RAMP, CYCLES], ids=["ramp", "limit-cycles"])
def test_contact_states_with_a_nonlinear_run_is_refused(capsys, argv):
    # it was silently ignored (the ramp's or the cycles' output, exit 0)
    err = bad(capsys, "stability", *argv, "--contact-states")
    assert "--contact-states" in err


@pytest.mark.parametrize(("argv", "start"), [
    (["--ramp", "3 m/s:2.9 m/s"], "--ramp: the ramp 3 -> 2.9 m/s"),
    (["--ramp", "3:2", "--rate", "1e300"], "--ramp: the ramp 3 -> 2 m/s at 1e+300"),
    (["--ramp", "0:1"], "--ramp: the speeds must be"),
    (["--ramp", "3:2", "--rate", "1e-300"], "--rate: the ramp"),
])
def test_ramp_errors_name_the_option_once(capsys, argv, start):
    # a short ramp was '--ramp: window: must be ... at most half the ramp' (no such
    # option), and the library's name was repeated ('--ramp: ramp: ...')
    err = bad(capsys, "stability", *argv)
    assert err.startswith(f"guideride: error: {start}"), err
    assert "window:" not in err and "ramp: ramp:" not in err and "--ramp: rate:" not in err


def test_a_short_ramp_says_how_long_it_lasts(capsys):
    err = bad(capsys, "stability", "--ramp", "3 m/s:2.9 m/s")
    assert "lasts 0.072 s" in err and "0.1 s" in err


@pytest.mark.parametrize("argv", [
    RAMP + ["--plot"], CYCLES + ["--plot"], ["--speeds", "1:2:3", "--plot"],
    ["--speeds", "1:2:3", "--root-locus"], ["--contact-states", "--speeds", "1:2:3", "--plot"],
])
def test_a_figure_in_a_missing_directory_is_refused_naming_the_option(capsys, tmp_path,
                                                                       argv):
    # the message named the file but not the option
    path = tmp_path / "missing" / "fig.png"
    err = bad(capsys, "stability", *argv, str(path))
    assert err.startswith(f"guideride: error: {argv[-1]}: "), err
    assert not path.parent.exists()


def test_rate_alone_says_it_belongs_to_the_ramp(capsys):
    err = bad(capsys, "stability", "--rate", "1")
    assert "--rate: applies to --ramp only" in err


def test_a_ramp_shows_progress_on_stderr_and_json_on_stdout(capsys):
    # nothing was written while a ramp ran (2-3 min silent on a cold cache)
    rc, out, err = run(capsys, "stability", *RAMP, "--model", "linear", "--json")
    assert rc == 0, err
    assert "speed ramp: 3 -> 2.5 m/s" in err and "compiles" in err
    assert "segment 1 of 1" in err
    assert json.loads(out)["growth_bands_m_s"] == []


def test_limit_cycles_show_progress_per_speed(capsys):
    rc, out, err = run(capsys, "stability", *CYCLES)
    assert rc == 0, err
    assert "limit cycles: sweep up, speed 1 of 2 (2.8 m/s)" in err
    assert "limit cycles: sweep up, speed 2 of 2 (3 m/s)" in err
    # (the sweep down at an equilibrium reuses the starts' outcome: nothing to run)
    assert "2.8 m/s: up equilibrium" in out


@pytest.mark.parametrize(("section", "unit"), [("theta_r", "rad"), ("psi_1", "rad"),
                                                ("phi_c", "rad"), ("y", "m"), ("x_f", "m")])
def test_the_cycles_text_gives_the_amplitude_its_unit(section, unit):
    # '--limit-cycles' printed 'cycle 0.0246 (theta_r)': a number without its unit
    from guideride.analysis.stability.bifurcation import BifurcationDiagram
    from guideride.analysis.stability.limit_cycles import find_cycles, rayleigh

    o = find_cycles(rayleigh(0.1), np.array([[0.5], [0.0]]), block=30.0)[0]
    assert o.kind == "cycle"
    bd = BifurcationDiagram(np.array([1.0]), [[o]], [o], [o], (section, section + "'"),
                            {"section": section})
    line = bd.summary_lines()[0]
    assert f"up cycle {o.amplitude[0]:.3g} {unit} ({section})" in line, line


@pytest.mark.parametrize(("text", "si"), [("20 mrad", 0.02), ("5 mm", 0.005),
                                          ("0.5 deg", 0.5 * np.pi / 180), ("0.003", 0.003)])
def test_the_amplitude_takes_an_angle_as_well_as_a_length(capsys, monkeypatch, text, si):
    # the preset's displaced coordinate is the guidebar yaw, an angle: '20 mrad' was
    # refused as "must be a length"
    from guideride.analysis import stability as st

    seen = {}

    def fake(params, speeds, **kw):
        seen.update(kw)
        raise ParameterError("amplitude", "stop here")

    monkeypatch.setattr(st, "bifurcation_diagram", fake)
    bad(capsys, "stability", *CYCLES, "--amplitude", text)
    assert seen["amplitude"] == pytest.approx(si)


def test_an_amplitude_neither_length_nor_angle_names_both(capsys):
    err = bad(capsys, "stability", *CYCLES, "--amplitude", "1 kg")
    assert "--amplitude" in err and "length or an angle" in err


def test_the_bifurcation_diagram_does_not_draw_an_unbounded_motion_at_rest():
    # the sweeps were drawn at 0 for every speed without a cycle: the preset's linear
    # tyres, unbounded across the band, looked like a vehicle at rest
    from guideride.analysis.stability.bifurcation import BifurcationDiagram
    from guideride.analysis.stability.limit_cycles import Outcome, find_cycles, rayleigh
    from guideride.plotting import plot_bifurcation

    cyc = find_cycles(rayleigh(0.1), np.array([[0.5], [0.0]]), block=30.0)[0]
    far = Outcome("unbounded", np.array([2.0, 2.0]), 5.0, "amplitude 0.1", np.zeros(2))
    rest = Outcome("equilibrium", np.array([1e-9, 1e-9]), 5.0, "amplitude 0.1", np.zeros(2))
    row = [far, cyc, rest]
    bd = BifurcationDiagram(np.array([1.0, 2.0, 3.0]), [[o] for o in row], row, row,
                            ("theta_r", "theta_r'"), {"section": "theta_r", "vehicle": "v",
                                                      "model": "nonlinear"})
    fig = plot_bifurcation(bd)
    ax = fig.axes[0]
    up = next(ln for ln in ax.get_lines() if ln.get_label() == "sweep up")
    y = np.asarray(up.get_ydata(), dtype=float)
    assert np.isnan(y[0]) and y[1] == pytest.approx(cyc.amplitude[0]) and y[2] == 0.0
    assert any(ln.get_label().startswith("unbounded") for ln in ax.get_lines())
    assert ax.get_ylabel().endswith("[rad]")
    import matplotlib.pyplot as plt

    plt.close(fig)


@pytest.mark.parametrize("argv", [
    ["--contact-states", "--speeds", "1e-300:1:3"],
    ["--contact-states", "--speeds", "1:1e300:3"],
    ["--speeds", "1e-12,1"],
    ["--limit-cycles", "--speeds", "1e300:1e301:3"],
])
def test_speeds_the_model_cannot_compute_are_named_as_speeds(capsys, argv):
    # the message named the library's 'V' (or '--limit-cycles: V'), not the option
    err = bad(capsys, "stability", *argv)
    assert err.startswith("guideride: error: --speeds: "), err
    assert "outside what the model can compute with" in err
