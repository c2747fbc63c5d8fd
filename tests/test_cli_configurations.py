"""Every command that applies runs on each vehicle configuration; the others refuse it.

The bogie layouts are read from vehicle files (``configuration`` and ``roll`` at the top
level), with and without roll.
"""

from __future__ import annotations

import json
import math

import pytest
from cli_helpers import bad, run

FILES = {
    "bogie-side": 'configuration = "bogie-side"\nroll = true\npreset = "generic-bogie-side"\n',
    "bogie-centre": 'preset = "generic-bogie-centre"\n',
    "bogie-side-no-roll": ('configuration = "bogie-side"\nroll = false\npreset = "none"\n'
                           "[vehicle]\n" + "".join(
                               f"{k} = {v!r}\n" for k, v in {
                                   "M": 12000.0, "I": 1.5e5, "l": 4.5, "m_b": 1500.0,
                                   "I_b": 1200.0, "a": 0.8, "g_w": 1.0, "k_g": 1.5e6,
                                   "k_sy": 2.0e5, "c_sy": 2.0e4, "k_spsi": 1.6e5,
                                   "c_spsi": 1.0e4, "c_axle": 3.0e5, "c_t_axle": 1.5e4,
                                   "V": 15.0, "ell": 5.0}.items())),
}
N_COORDS = {"bogie-side": 7, "bogie-centre": 7, "bogie-side-no-roll": 6}
N_INPUTS = {"bogie-side": 8, "bogie-centre": 4, "bogie-side-no-roll": 8}


@pytest.fixture(params=sorted(FILES))
def vehicle(request, tmp_path):
    f = tmp_path / f"{request.param}.toml"
    f.write_text(FILES[request.param], encoding="utf-8")
    return request.param, str(f)


def test_modes(capsys, vehicle):
    name, f = vehicle
    rc, out, err = run(capsys, "modes", "--params", f, "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert len(d["undamped"]) == N_COORDS[name]
    if name != "bogie-side-no-roll":
        assert "made-up values, not a real vehicle" in d["vehicle"]


def test_frf(capsys, vehicle):
    name, f = vehicle
    rc, out, err = run(capsys, "frf", "--params", f, "--freq", "0.5,2,8", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert len(d["inputs"]) == N_INPUTS[name] and d["dof"] == N_COORDS[name]
    assert all(len(d[f"G_{u}"]["re"]) == 3 for u in d["inputs"])


def test_spectrum_and_comfort(capsys, vehicle):
    name, f = vehicle
    rc, out, err = run(capsys, "spectrum", "--params", f, "--roughness", "airtrans-800ft",
                       "--band", "0.5:20:50", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["walls"] == ("beam" if name == "bogie-centre" else "left")
    assert d["rms_wd_m_s2"]["0.5-80"] > 0
    rc, out, err = run(capsys, "comfort", "--params", f, "--roughness", "airtrans-800ft",
                       "--json")
    assert rc == 0, err
    assert json.loads(out)["a_w_m_s2"] == pytest.approx(d["rms_wd_m_s2"]["0.5-80"],
                                                       rel=2e-2)


def test_stability(capsys, vehicle):
    _, f = vehicle
    rc, out, err = run(capsys, "stability", "--params", f, "--json")
    assert rc == 0, err
    assert "speeds_m_s" in json.loads(out)


def test_what_cannot_apply_is_refused_naming_the_configuration(capsys, vehicle):
    name, f = vehicle
    config = "bogie-centre" if name == "bogie-centre" else "bogie-side"
    assert f"'{config}'" in bad(capsys, "modes", "--params", f, "--dof", "4")
    assert f"'{config}'" in bad(capsys, "frf", "--params", f, "--radius", "100 m")
    if config == "bogie-centre":
        assert "for configuration 'bogie-centre'" in bad(
            capsys, "spectrum", "--params", f, "--roughness", "airtrans-800ft", "--walls", "two")




def test_a_toppling_vehicle_is_refused(capsys, tmp_path):
    f = tmp_path / "top.toml"
    f.write_text('preset = "generic-bogie-side"\n[vehicle]\nk_phi = "5e4 N*m/rad"\n')
    for cmd in (("modes",), ("frf",), ("stability",)):
        assert "k_phi" in bad(capsys, *cmd, "--params", str(f))


def test_route_steady(capsys, vehicle):
    name, f = vehicle
    rc, out, err = run(capsys, "route", "--steady", "--radius", "100 m", "--cant", "0.02",
                       "--params", f, "--json")
    assert rc == 0, err
    d = json.loads(out)["sections"][0]
    assert d["demand_m_s2"] == pytest.approx(15.0 ** 2 / 100 - 9.80665 * 0.02)
    if name == "bogie-side-no-roll":
        assert d["roll_rad"] is None
        assert d["passenger_acceleration_m_s2"] == pytest.approx(d["demand_m_s2"])
    else:
        k_phi, mgh = 2.0e6, 12000.0 * 9.80665 * 0.9
        assert d["roll_rad"] < 0
        assert d["passenger_acceleration_m_s2"] == pytest.approx(
            d["demand_m_s2"] * k_phi / (k_phi - mgh), rel=1e-9)
    assert "'airtrans'" in bad(capsys, "route", "--steady", "--radius", "100 m", "--slip",
                               "report", "--params", f)


def test_simulate(capsys, vehicle, tmp_path):
    name, f = vehicle
    rc, out, err = run(capsys, "simulate", "--params", f, "--duration", "0.3", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["configuration"] in name and d["samples"] == 301 and d["peak_y_m_s2"] > 0
    assert d["walls"] == ("beam" if name == "bogie-centre" else "both")
    csv = tmp_path / "run.csv"
    rc, out, err = run(capsys, "simulate", "--params", f, "--duration", "0.05", "--dt",
                       "0.001", "--input", "sine", "--csv", str(csv))
    assert rc == 0, err
    head = csv.read_text().splitlines()[0].split(",")
    assert head[:4] == ["t_s", "y_m_s2", "y_c_m", "psi_c_rad"], head  # units, as AIRTRANS's
    assert {"y_c_dot_m_s", "psi_c_dot_rad_s"} <= set(head)
    assert len(csv.read_text().splitlines()) == 52
    assert "'airtrans'" in bad(capsys, "simulate", "--params", f, "--duration", "0.1",
                               "--method", "adaptive")
    if name == "bogie-centre":
        assert "for configuration 'bogie-centre'" in bad(
            capsys, "simulate", "--params", f, "--duration", "0.1", "--walls", "narrow")


def test_the_report_s_groups_are_refused_naming_the_configuration(capsys, vehicle):
    name, f = vehicle
    config = "bogie-centre" if name == "bogie-centre" else "bogie-side"
    err = bad(capsys, "nondim", "--params", f)
    assert "non-dimensional groups" in err and f"'{config}'" in err
    rc, out, err = run(capsys, "params", "--params", f)   # the file round trip
    assert rc == 0 and f'configuration = "{config}"' in out


# optimize takes the layouts now: tests/test_studies_configurations.py


ROUTE = """name = "short line"
[run]
dt = "5e-4 s"
output_rate = "100 Hz"
passengers = ["0 m", "4 m"]
jerk_cutoff = "2 Hz"
[speed]
cruise = "10 m/s"
[[section]]
type = "tangent"
length = "20 m"
{rough}
[[section]]
type = "spiral"
length = "25 m"
[[section]]
type = "arc"
radius = "100 m"
direction = "left"
cant = "3 deg"
length = "30 m"
[[feature]]
{feature}
"""
SWITCH = 'type = "switch"\nat = "55 m"\nlength = "8 m"\nopen = "right"'
BEAM_STEP = 'type = "joint"\nat = "10 m"\nwall = "beam"\nstep = "2 mm"'


def test_route_file_runs_the_nonlinear_model(capsys, vehicle, tmp_path):
    name, f = vehicle
    beam = name == "bogie-centre"
    route = tmp_path / "line.toml"
    route.write_text(ROUTE.format(
        rough='roughness = { beam = "airtrans-800ft" }' if beam else
        'roughness = { left = "airtrans-800ft", right = "airtrans-800ft" }',
        feature=BEAM_STEP if beam else SWITCH))
    nc = tmp_path / "line.nc"
    rc, out, err = run(capsys, "route", str(route), "--params", f, "--json", "--netcdf", str(nc))
    assert rc == 0, err
    d = json.loads(out)
    n = N_COORDS[name]
    assert d["configuration"] in name and len(d["state_names"]) == 2 * n
    assert len(d["input_names"]) == N_INPUTS[name]
    # P_CT on the spiral, for each passenger, standing and seated
    assert [e["section_index"] for e in d["spirals"]] == [1, 1]
    for e in d["spirals"]:
        assert e["pct_standing_percent"] > e["pct_seated_percent"] >= 0.0
        assert e["acceleration_max_m_s2"] > 0.3   # V^2/R - g cant = 0.49 m/s^2 on the arc
    if beam:
        assert not d["contact_lost"]
    else:   # the switch frees the right wall: its guidewheels lose contact there
        assert {"k_g_1r", "k_g_2r", "k_g_3r", "k_g_4r"} <= set(d["wheels_off_wall"])
        on_arc = d["sections"][2]
        assert "k_g_1r" in on_arc["wheels_off_wall"]
        assert d["sections"][0]["wheels_off_wall"] == []
    import xarray as xr

    with xr.open_dataset(nc) as ds:
        assert list(ds.state.values) == d["state_names"]
        assert ds.F_wheel.shape[1] == 8 and ds.a_lat.shape[1] == 2
    # the text summary names the configuration and P_CT; --csv writes the histories
    csv, png = tmp_path / "line.csv", tmp_path / "line.png"
    rc, out, err = run(capsys, "route", str(route), "--params", f, "--csv", str(csv),
                       "--plot", str(png))
    assert rc == 0, err
    assert f"configuration {d['configuration']}" in out and "P_CT" in out
    head = csv.read_text().splitlines()[0].split(",")
    assert head[:2] == ["t_s", "s_m"] and "F_wheel_k_g_1l_N" in head
    assert [h for h in head if h.startswith("states_")][0].startswith("states_y_c")
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_route_file_steady_arcs(capsys, vehicle, tmp_path):
    name, f = vehicle
    route = tmp_path / "line.toml"
    route.write_text(ROUTE.format(rough="", feature=SWITCH if name != "bogie-centre" else
                                  BEAM_STEP))
    csv = tmp_path / "arcs.csv"
    rc, out, err = run(capsys, "route", str(route), "--params", f, "--steady", "--json")
    assert rc == 0, err
    d = json.loads(out)
    (arc,) = d["sections"]
    assert arc["section_index"] == 2 and arc["speed_m_s"] == 10.0
    demand = 10.0 ** 2 / 100.0 - 9.80665 * math.radians(3.0)
    assert arc["demand_m_s2"] == pytest.approx(demand, rel=1e-12)
    if name == "bogie-side-no-roll":
        assert arc["roll_rad"] is None
    else:   # the seat feels a k_phi / (k_phi - M g h)
        k_phi, mgh = 2.0e6, 12000.0 * 9.80665 * 0.9
        assert arc["passenger_acceleration_m_s2"] == pytest.approx(
            demand * k_phi / (k_phi - mgh), rel=1e-9)
    rc, out, err = run(capsys, "route", str(route), "--params", f, "--steady", "--csv",
                       str(csv))
    assert rc == 0, err
    assert csv.read_text().splitlines()[0].startswith("section,s_start_m,s_end_m")
    assert "'airtrans'" in bad(capsys, "route", str(route), "--params", f, "--steady",
                               "--slip", "report")


def test_route_file_refuses_the_other_guidance_vocabulary(capsys, vehicle, tmp_path):
    name, f = vehicle
    route = tmp_path / "line.toml"
    if name == "bogie-centre":
        route.write_text(ROUTE.format(rough="", feature=SWITCH))
        assert "feature[0].type" in bad(capsys, "route", str(route), "--params", f)
        route.write_text(ROUTE.format(rough='roughness = { left = "airtrans-800ft" }',
                                      feature=BEAM_STEP))
        assert "section[0].roughness.left" in bad(capsys, "route", str(route), "--params", f)
    else:
        route.write_text(ROUTE.format(rough="", feature=BEAM_STEP))
        assert "feature[0].wall" in bad(capsys, "route", str(route), "--params", f)


def test_route_file_names_the_configuration(capsys, tmp_path):
    route = tmp_path / "line.toml"
    route.write_text(ROUTE.format(rough="", feature=SWITCH)
                     + '[vehicle]\nconfiguration = "bogie-centre"\npreset = "generic-bogie-side"\n')
    assert "vehicle.configuration" in bad(capsys, "route", str(route))
    route.write_text(ROUTE.format(rough="", feature=SWITCH)
                     + '[vehicle]\nconfiguration = "bogie-side"\nroll = false\n')
    rc, out, err = run(capsys, "route", str(route), "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["configuration"] == "bogie-side" and d["roll"] is False
    assert "phi_c" not in d["state_names"]


def test_the_example_route_of_the_generic_bogie_side_vehicle(capsys):
    from pathlib import Path

    example = Path(__file__).resolve().parent.parent / "examples" / \
        "route_generic_bogie_side.toml"
    rc, out, err = run(capsys, "route", str(example), "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["configuration"] == "bogie-side" and d["roll"] is True
    assert "made-up values, not a real vehicle" in d["vehicle"]
    assert sorted({e["section_index"] for e in d["spirals"]}) == [1, 3]
    # the spirals ramp the cant by 4 deg over 40 m: the bogie stations (2 l = 9 m apart)
    # differ by 9 m x 4 deg / 40 m (to the route alignment's 1 mm knot separation)
    assert d["sections"][1]["cant_twist_max_rad"] == pytest.approx(
        9.0 * math.radians(4.0) / 40.0, rel=1e-4)
    assert d["sections"][1]["twist_moment_max_N_m"] == pytest.approx(
        2.0e6 * d["sections"][1]["cant_twist_max_rad"] / 4, rel=1e-12)
    # the switch on the last tangent frees the right wall, and all eight guidewheels, left
    # ones too, lose contact there, over the limits: the example's comment says so
    assert sorted(d["sections"][4]["wheels_off_wall"]) == sorted(d["wheel_names"])
    assert len(d["wheel_names"]) == 8
    assert all(not sec["wheels_off_wall"] for sec in d["sections"][:4])
    assert all(v["exceeded"] for v in d["limits"].values())
    comment = " ".join(ln.lstrip("# ") for ln in example.read_text(encoding="utf-8")
                       .splitlines() if ln.startswith("#"))
    assert "all eight" in comment and "EXCEEDED" in comment, comment
    assert "so that the right guidewheels lose contact" not in comment, comment


@pytest.mark.parametrize("command", ["modes", "stability", "route", "simulate", "vehicle"])
def test_the_preset_help_names_every_preset(capsys, command):
    rc, out, err = run(capsys, command, "--help")
    assert rc == 0
    text = "".join(out.split())   # click wraps the help, also at a name's hyphen
    for name in ("airtrans", "generic-bogie-side", "generic-bogie-centre"):
        assert name in text.split("--presetTEXT", 1)[1].split("--", 1)[0], (name, text)


@pytest.mark.parametrize(("option", "argv"), [
    ("--dof", ["simulate", "--duration", "0.01", "--dof", "4"]),
    ("--method", ["simulate", "--duration", "0.01", "--method", "adaptive"]),
])
def test_each_refusal_of_a_bogie_layout_is_documented(capsys, tmp_path, monkeypatch, option,
                                                      argv):
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    monkeypatch.chdir(tmp_path)
    argv = [str(root / "examples" / "route_generic_bogie_side.toml") if a == "ROUTE" else a
            for a in argv]
    if argv[0] != "route":
        argv += ["--preset", "generic-bogie-side"]
    err = bad(capsys, *argv)
    assert option in err and "'bogie-side'" in err, err
    assert list(tmp_path.iterdir()) == []
    # docs/vehicles.md lists the refusal (command and option) with its reason
    text = (root / "docs" / "vehicles.md").read_text(encoding="utf-8")
    section = text.split("## What takes the bogie layouts", 1)[1].split("\n## ", 1)[0]
    refused = section.split("Refused for both bogie layouts", 1)[1]
    item = [ln for ln in refused.split("\n* ") if f"`{argv[0]}" in ln and option in ln]
    assert item and ": " in item[0], (option, argv[0], refused)


def test_a_file_from_a_made_up_preset_is_labelled_as_the_users_file(capsys, tmp_path):
    f = tmp_path / "mine.toml"
    f.write_text('preset = "generic-bogie-side"\n[vehicle]\nM = "13 t"\n', encoding="utf-8")
    rc, out, err = run(capsys, "modes", "--params", str(f), "--json")
    assert rc == 0, err
    label = json.loads(out)["vehicle"]
    assert label == "mine.toml (from generic-bogie-side: made-up values, not a real vehicle)"
    # the roll vehicle's cant limit is the models' small angles, not 'no roll'
    err = bad(capsys, "route", "--steady", "--radius", "150", "--params", str(f), "--cant",
              "30 deg")
    assert "--cant" in err and "'30 deg'" in err and "no roll" not in err, err
