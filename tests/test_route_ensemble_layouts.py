"""Route ensembles of the bogie layouts (``guideride route FILE --seeds``,
:func:`guideride.guideway.run_ensemble`): each member is the table route that
``run_table_route`` makes on its own with that seed, its NetCDF by the table's state
names with their units, ``ensemble.nc`` and ``ensemble.json`` as for the AIRTRANS; and the
units of a bogie route's CSV columns."""

from __future__ import annotations

import io
import json
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from cli_helpers import bad, run  # noqa: E402

from guideride.analysis.timedomain.table_run import state_units  # noqa: E402
from guideride.guideway import ensemble as E  # noqa: E402
from guideride.guideway import loads_route, run_ensemble  # noqa: E402
from guideride.guideway.table_route import run_table_route  # noqa: E402
from guideride.guideway.vehicle_model import route_vehicle  # noqa: E402
from guideride.model.table import element_table  # noqa: E402

BEAM_ROUTE = '''name = "rough beam"
[vehicle]
preset = "generic-bogie-centre"
[run]
dt = "1e-3 s"
output_rate = "50 Hz"
passengers = ["0 m", "3 m"]
jerk_cutoff = "2 Hz"
seed = 3
[limits]
acceleration = "1.0 m/s^2"
[speed]
cruise = "10 m/s"
[[section]]
type = "tangent"
length = "12 m"
roughness = { beam = "airtrans-800ft" }
'''
SIDE_ROUTE = BEAM_ROUTE.replace("generic-bogie-centre", "generic-bogie-side").replace(
    'roughness = { beam = "airtrans-800ft" }',
    'roughness = { left = "airtrans-800ft", right = "airtrans-800ft" }')
STATES = ["y_c", "psi_c", "y_1", "psi_1", "y_2", "psi_2", "phi_c"]


@pytest.fixture(scope="module")
def beam():
    r = loads_route(BEAM_ROUTE)
    return r, route_vehicle(r)


def test_the_state_units_follow_the_coordinates_kinds(beam):
    _, p = beam
    units = state_units(element_table(p))
    assert units == ["m", "rad", "m", "rad", "m", "rad", "rad",
                     "m/s", "rad/s", "m/s", "rad/s", "m/s", "rad/s", "rad/s"]


def test_members_are_the_single_table_runs_with_their_seeds(beam, tmp_path):
    r, p = beam
    ens = run_ensemble(r, seeds=[3, 4], workers=1, netcdf_dir=tmp_path)
    assert sorted(f.name for f in tmp_path.iterdir()) == ["seed-3-vehicle-0.nc",
                                                          "seed-4-vehicle-0.nc"]
    own = run_table_route(r, p)  # the file's own seed, 3: the first member
    other = run_table_route(r, p, seed=4)
    for seed, single in ((3, own), (4, other)):
        with xr.open_dataset(tmp_path / f"seed-{seed}-vehicle-0.nc") as ds:
            np.testing.assert_array_equal(ds["states"].values,
                                          single.dataset["states"].values)
            assert list(ds["state"].values) == single.summary["state_names"]
            assert list(ds["state_units"].values) == state_units(element_table(p))
    assert not np.array_equal(own.dataset["states"].values, other.dataset["states"].values)
    tab = ens.table()
    np.testing.assert_array_equal(tab["peak_acceleration_m_s2"][0],
                                  [own.summary["peak_acceleration_m_s2"],
                                   other.summary["peak_acceleration_m_s2"]])
    assert np.all(np.isnan(tab["stop_contacts"]))  # no guidebar stops on a bogie
    assert tab["contact_losses"].tolist() == [[0, 0]]
    assert ens.layouts() == {0: ("bogie-centre", own.summary["state_names"])}
    d = ens.to_dict()
    assert d["members"][0]["summary"]["state_names"] == own.summary["state_names"]
    assert d["members"][0]["summary"]["contact_losses"] == 0
    ds = ens.to_xarray()
    assert ds.attrs["configuration"] == "bogie-centre"
    assert ds.attrs["state_names_vehicle_0"].split()[:7] == STATES
    assert ds["section_max_abs_acceleration_m_s2"].shape == (1, 2, 1)


def test_a_pool_of_workers_gives_the_members_of_this_process(beam):
    r, _ = beam
    one = run_ensemble(r, seeds=[5, 6, 7], workers=1)
    two = run_ensemble(r, seeds=[5, 6, 7], workers=2)
    assert two.workers == 2
    for key in ("peak_acceleration_m_s2", "peak_jerk_m_s3", "rk4_steps"):
        np.testing.assert_array_equal(one.table()[key], two.table()[key])


def test_contact_losses_are_counted_from_the_contact_records():
    ds = xr.Dataset({"contact": (("time", "wheel"),
                                 np.array([[1, 0], [0, 0], [1, 1], [0, 1], [1, 1]], bool))},
                    coords={"wheel": ["a", "b"]})
    assert E._contact_losses(ds) == {"a": 2, "b": 1}  # b starts off its wall: one loss


def test_the_member_summary_reads_the_table_summary():
    s = E.TableMemberSummary.of({
        "peak_acceleration_m_s2": 1.5, "peak_jerk_m_s3": 0.7,
        "limits": {"jerk": {"limit": 0.6, "peak": 0.7, "exceeded": True}},
        "sections": [{"section": "tangent 0", "peak_acceleration_m_s2": 1.5,
                      "peak_jerk_m_s3": 0.7}, {"section": "arc 1"}]}, {"k_g_1r": 2})
    assert s.peak_acceleration == {"value_m_s2": 1.5}
    assert s.peak_jerk == {"value_m_s3": 0.7, "limit_m_s3": 0.6}
    assert [e["where"] for e in s.events] == ["k_g_1r", "k_g_1r"]
    assert s.sections[0]["max_abs_jerk_m_s3"] == 0.7
    assert math.isnan(s.sections[1]["max_abs_acceleration_m_s2"])


def test_cli_ensemble_of_a_bogie_layout(capsys, tmp_path):
    # a bogie layout used to be refused: "--seeds: ensembles apply to configuration
    # 'airtrans' so far"
    f, out = tmp_path / "line.toml", tmp_path / "ens"
    f.write_text(SIDE_ROUTE, encoding="utf-8")
    png = tmp_path / "ens.png"
    rc, o, err = run(capsys, "route", str(f), "--seeds", "2", "--workers", "1", "--out",
                     str(out), "--json", "--plot", str(png))
    assert rc == 0, err
    img = plt.imread(io.BytesIO(png.read_bytes()))
    assert float(img[..., :3].std()) > 0.02  # the peaks' distributions drawn
    doc = json.loads(o)
    assert doc["seeds"] == [3, 4] and doc["configuration"] == "bogie-side"
    assert doc["state_names"][:7] == STATES
    assert json.loads((out / "ensemble.json").read_text()) == doc
    assert sorted(p.name for p in out.iterdir()) == ["ensemble.json", "ensemble.nc",
                                                     "seed-3-vehicle-0.nc",
                                                     "seed-4-vehicle-0.nc"]
    for m in doc["members"]:
        assert m["peak_acceleration_m_s2"] > 0 and m["stop_contacts"] is None
        with xr.open_dataset(m["netcdf"]) as ds:
            assert list(ds["state"].values) == doc["state_names"]
            assert ds["F_wheel"].shape[1] == 8
    assert doc["statistics"]["stop_contacts"]["mean"] is None
    with xr.open_dataset(out / "ensemble.nc") as ds:
        assert ds["peak_acceleration_m_s2"].shape == (1, 2)
        assert ds.attrs["configuration"] == "bogie-side"
    # the text table: the same members
    rc, o, err = run(capsys, "route", str(f), "--seeds", "3:3", "--workers", "1")
    assert rc == 0, err
    assert o.splitlines()[2].split()[0] == "3"


def test_cli_route_csv_of_a_bogie_layout_has_state_units(capsys, tmp_path):
    f, csv = tmp_path / "line.toml", tmp_path / "line.csv"
    f.write_text(BEAM_ROUTE, encoding="utf-8")
    rc, o, err = run(capsys, "route", str(f), "--csv", str(csv))
    assert rc == 0, err
    head = csv.read_text().splitlines()[0].split(",")
    states = [h for h in head if h.startswith("states_")]
    assert states[:3] == ["states_y_c_m", "states_psi_c_rad", "states_y_1_m"]
    assert "states_y_c_dot_m_s" in states and "states_phi_c_dot_rad_s" in states
    assert len(states) == 14 and not any(h.endswith("_1") for h in states)


@pytest.mark.parametrize(("args", "match"), [
    (["--seeds", "0"], "--seeds: must be a number of seeds N >= 1"),
    (["--seeds", "2", "--workers", "0"], "--workers: must be an integer >= 1"),
    (["--seeds", "2", "--netcdf", "a.nc"], "--netcdf: not with --seeds"),
    (["--seeds", "2", "--out", "no/such/dir"], "--out no/such/dir: its parent directory"),
])
def test_cli_bad_ensemble_options_of_a_bogie_layout(capsys, tmp_path, monkeypatch, args,
                                                    match):
    monkeypatch.chdir(tmp_path)
    f = tmp_path / "line.toml"
    f.write_text(BEAM_ROUTE, encoding="utf-8")
    err = bad(capsys, "route", str(f), *args)
    assert match in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["line.toml"]


@pytest.mark.parametrize(("args", "text", "match"), [
    (["--dof", "4"], BEAM_ROUTE, "run.dof: the 4-DOF model"),
    (["--slip", "report"], BEAM_ROUTE, "run.slip"),
    ([], BEAM_ROUTE.replace('dt = "1e-3 s"', 'dt = "0.05 s"').replace('"50 Hz"', '"20 Hz"'),
     "run.dt: dt = 0.05 s is beyond the RK4 stability limit"),
    ([], BEAM_ROUTE.replace('"50 Hz"', '"300 Hz"'), "run.output_rate"),
])
def test_cli_a_bad_bogie_route_is_refused_before_any_output(capsys, tmp_path, monkeypatch,
                                                            args, text, match):
    # checked before the progress line and --out DIR (not by the first member)
    monkeypatch.chdir(tmp_path)
    f = tmp_path / "line.toml"
    f.write_text(text, encoding="utf-8")
    err = bad(capsys, "route", str(f), "--seeds", "2", "--out", "ens", *args)
    assert match in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["line.toml"]
