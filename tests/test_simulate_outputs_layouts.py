"""``guideride simulate --netcdf`` and ``--plot`` for the layouts other than the AIRTRANS
(the bogie layouts, with and without roll, and a model file's vehicle): the run's
dataset (:meth:`TableRun.to_xarray`, one variable per state, input and guidewheel with
units), the NetCDF written atomically, and the figure with drawn content."""

from __future__ import annotations

import io
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402
from cli_helpers import bad, run  # noqa: E402

from guideride.analysis.timedomain import profiles as pr  # noqa: E402
from guideride.analysis.timedomain.table_run import simulate_table  # noqa: E402
from guideride.vehicle.configurations import generic_bogie_centre  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
NO_ROLL = ('configuration = "bogie-side"\nroll = false\npreset = "none"\n[vehicle]\n'
           + "".join(f"{k} = {v!r}\n" for k, v in {
               "M": 12000.0, "I": 1.5e5, "l": 4.5, "m_b": 1500.0, "I_b": 1200.0, "a": 0.8,
               "g_w": 1.0, "k_g": 1.5e6, "k_sy": 2.0e5, "c_sy": 2.0e4, "k_spsi": 1.6e5,
               "c_spsi": 1.0e4, "c_axle": 3.0e5, "c_t_axle": 1.5e4, "V": 15.0,
               "ell": 5.0}.items()))


def _not_blank(png: bytes) -> None:
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    img = plt.imread(io.BytesIO(png))
    assert float(img[..., :3].std()) > 0.02  # drawn content, not a blank page


@pytest.fixture(scope="module")
def centre_run():
    return simulate_table(generic_bogie_centre(), pr.step(0.002, walls="left"), duration=0.1)


def test_the_dataset_has_every_column_by_name_with_its_unit(centre_run):
    r = centre_run
    ds = r.to_xarray()
    np.testing.assert_array_equal(ds["time"].values, r.t)
    assert ds["time"].attrs["units"] == "s" and ds["y"].attrs["units"] == "m/s^2"
    np.testing.assert_array_equal(ds["y"].values, r.y)
    for j, name in enumerate(r.state_names):
        np.testing.assert_array_equal(ds[name].values, r.states[:, j])
    units = {n: ds[n].attrs["units"] for n in r.state_names}
    assert units["y_c"] == units["y_1"] == "m" and units["psi_c"] == units["phi_c"] == "rad"
    assert units["y_c_dot"] == "m/s" and units["psi_2_dot"] == "rad/s"
    assert ds.attrs["state_names"].split() == list(r.state_names)
    for j, name in enumerate(r.input_names):
        assert ds[name].attrs["units"] == "m"
        np.testing.assert_array_equal(ds[name].values, r.inputs[:, j])
    for j, w in enumerate(r.wheel_names):
        assert ds[f"F_{w}"].attrs["units"] == "N"
        np.testing.assert_array_equal(ds[f"F_{w}"].values, r.guidewheel_force[:, j])
        assert set(np.unique(ds[f"contact_{w}"].values)) <= {0, 1}
    assert ds.attrs["configuration"] == "bogie-centre" and ds.attrs["laws"] == "nonlinear"
    assert ds.attrs["ell_m"] == pytest.approx(generic_bogie_centre().ell)


def test_the_netcdf_reads_back_as_the_dataset(tmp_path, centre_run):
    out = centre_run.to_netcdf(tmp_path / "run.nc")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]  # no temporary left
    with xr.open_dataset(out) as ds:
        want = centre_run.to_xarray()
        assert list(ds.data_vars) == list(want.data_vars)
        for name in want.data_vars:
            np.testing.assert_array_equal(ds[name].values, want[name].values)
            assert ds[name].attrs.get("units") == want[name].attrs.get("units")


def test_the_figure_is_drawn(tmp_path, centre_run):
    out = centre_run.save_plot(tmp_path / "run.png")
    _not_blank(out.read_bytes())


@pytest.mark.parametrize("case", ["bogie-side", "bogie-centre", "no-roll", "model-file"])
def test_cli_simulate_netcdf_and_plot(capsys, tmp_path, case):
    # the bogie layouts used to be refused: "--netcdf applies only to configuration
    # 'airtrans' so far"
    if case == "no-roll":
        f = tmp_path / "v.toml"
        f.write_text(NO_ROLL, encoding="utf-8")
        vehicle = ["--params", str(f)]
    elif case == "model-file":
        vehicle = ["--params", str(ROOT / "examples" / "beam-car-vehicle.toml")]
    else:
        vehicle = ["--preset", f"generic-{case}"]
    nc, png = tmp_path / "run.nc", tmp_path / "run.png"
    rc, out, err = run(capsys, "simulate", *vehicle, "--duration", "0.05", "--netcdf",
                       str(nc), "--plot", str(png), "--json")
    assert rc == 0, err
    d = json.loads(out)
    with xr.open_dataset(nc) as ds:
        names = ds.attrs["state_variables"].split()
        assert len(names) == 2 * {"bogie-side": 7, "bogie-centre": 7, "no-roll": 6,
                                  "model-file": 2}[case]
        assert all(ds[n].attrs["units"] in ("m", "rad", "m/s", "rad/s") for n in names)
        if case == "model-file":  # its coordinate y is not the acceleration y
            assert names[0] == "state_y" and ds.attrs["state_names"].split()[0] == "y"
            assert ds["y"].attrs["units"] == "m/s^2"
        assert ds["y"].size == d["samples"]
        assert float(np.max(np.abs(ds["y"].values))) == pytest.approx(d["peak_y_m_s2"])
    _not_blank(png.read_bytes())


def test_cli_simulate_netcdf_alone_prints_nothing(capsys, tmp_path):
    nc = tmp_path / "run.nc"
    rc, out, err = run(capsys, "simulate", "--preset", "generic-bogie-centre", "--duration",
                       "0.02", "--netcdf", str(nc))
    assert rc == 0 and out == "", (out, err)
    assert nc.is_file()


@pytest.mark.parametrize(("argv", "match"), [
    (["--plot", "run.txt"], "--plot"),
    (["--netcdf", "run.nc", "--csv", "run.csv"], "--csv and --netcdf"),
    (["--netcdf", "no/such/dir/run.nc"], "no/such/dir"),
])
def test_cli_bad_outputs_of_a_bogie_layout_exit_2_in_one_line(capsys, tmp_path, monkeypatch,
                                                              argv, match):
    monkeypatch.chdir(tmp_path)
    err = bad(capsys, "simulate", "--preset", "generic-bogie-side", "--duration", "0.02",
              *argv)
    assert match in err, err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_run_writes_no_file(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = bad(capsys, "simulate", "--preset", "generic-bogie-side", "--duration", "1e9",
              "--netcdf", "run.nc", "--plot", "run.png")
    assert "--duration" in err, err
    assert list(tmp_path.iterdir()) == []
