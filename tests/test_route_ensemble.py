"""Route ensembles: every member is the run that run_route makes on its own, in a pool
of workers or in this process; the bad-input contract of the ensemble's options."""

import os

import numpy as np
import pytest

import guideride as gr
from guideride.guideway import ensemble as E
from guideride.guideway import loads_route, run_ensemble, run_route

_MEMBER = E._member

ROUTE = '''
[speed]
cruise = "10 m/s"
[run]
jerk_cutoff = "2 Hz"
[[section]]
type = "tangent"
length = "6 m"
roughness = { left = "airtrans-800ft", right = "airtrans-800ft" }
'''


def _plain(summary):
    """The summary as data, without the run's own wall-clock time."""
    d = summary.to_dict()
    d["meta"] = {k: v for k, v in d["meta"].items() if k != "seconds"}
    return d


def test_members_are_the_single_runs_in_a_pool_and_in_process(tmp_path):
    r = loads_route(ROUTE)
    soft = gr.airtrans().replace(k1=0.8 * gr.airtrans().k1)
    ens = run_ensemble(r, seeds=[3, 4], vehicles=[gr.airtrans(), soft], workers=2,
                       netcdf_dir=tmp_path)
    assert ens.workers == 2 and len(ens.members) == 4
    assert [(m["vehicle"], m["seed"]) for m in ens.members] == [(0, 3), (0, 4), (1, 3), (1, 4)]
    for m in ens.members:
        veh = gr.airtrans() if m["vehicle"] == 0 else soft
        one = run_route(r, veh, seed=m["seed"], netcdf=tmp_path / "one.nc")
        assert _plain(m["summary"]) == _plain(one.summary)
        assert m["meta"]["rk4_steps"] == one.meta["rk4_steps"]
        a = one.to_xarray()["a_lat"].values
        import xarray as xr

        with xr.open_dataset(m["netcdf"]) as ds:
            assert np.array_equal(ds["a_lat"].values, a)
    # seeds give different walls
    assert _plain(ens.summaries[0]) != _plain(ens.summaries[1])
    ser = run_ensemble(r, seeds=[3, 4], workers=1)
    assert [_plain(s) for s in ser.summaries] == [_plain(s) for s in ens.summaries[:2]]


@pytest.mark.parametrize(("kw", "match"), [
    ({"seeds": []}, "seeds.*at least one"),
    ({"seeds": [1.5]}, "seeds.*integers.*1.5"),
    ({"seeds": [1], "workers": 0}, "workers.*>= 1.*0"),
    ({"seeds": [1], "vehicles": []}, "vehicles.*at least one"),
])
def test_bad_options_name_the_parameter(kw, match):
    with pytest.raises(gr.ParameterError, match=match):
        run_ensemble(loads_route(ROUTE), **kw)


def test_an_existing_output_file_is_not_overwritten(tmp_path):
    f = tmp_path / "seed-1-vehicle-0.nc"
    f.write_text("mine")
    with pytest.raises(gr.ParameterError, match="netcdf_dir.*exists already"):
        run_ensemble(loads_route(ROUTE), seeds=[1], netcdf_dir=tmp_path)
    assert f.read_text() == "mine"


def _member_with_pid(job):
    m = _MEMBER(job)
    m["pid"] = os.getpid()
    return m


def test_the_first_member_runs_here_and_the_workers_fork_after_it(monkeypatch):
    """The kernels are compiled (or loaded) once, in this process: the first member runs
    here before the pool starts, the others in the workers forked after it."""
    monkeypatch.setattr(E, "_member", _member_with_pid)
    ens = run_ensemble(loads_route(ROUTE), seeds=[1, 2, 3], workers=2)
    pids = [m["pid"] for m in ens.members]
    assert pids[0] == os.getpid()
    if E._context().get_start_method() == "fork":
        assert os.getpid() not in pids[1:]
    assert [m["seed"] for m in ens.members] == [1, 2, 3]


def test_progress_table_dataset_and_figure_are_the_members(tmp_path):
    import io

    import xarray as xr

    buf = io.StringIO()
    ens = run_ensemble(loads_route(ROUTE), seeds=[3, 4], workers=1, progress=buf)
    lines = buf.getvalue().splitlines()
    assert len(lines) == 2 and "member 2/2" in lines[1] and "seed 4" in lines[1]
    assert "\n" not in repr(ens) and "2 seeds x 1 vehicles" in repr(ens)
    ds = ens.to_xarray()
    assert isinstance(ds, xr.Dataset) and dict(ds.sizes)["seed"] == 2
    for j, s in enumerate(ens.summaries):
        assert ds["peak_acceleration_m_s2"].values[0, j] == abs(
            s.peak_acceleration["value_m_s2"])
        assert ds["peak_jerk_m_s3"].values[0, j] == abs(s.peak_jerk["value_m_s3"])
        assert ds["section_max_abs_acceleration_m_s2"].values[0, j, 0] == \
            s.sections[0]["max_abs_acceleration_m_s2"]
        assert ds["rk4_steps"].values[0, j] == ens.meta[j]["rk4_steps"]
    assert list(ds["seed"].values) == [3, 4]
    assert ds["peak_acceleration_m_s2"].attrs["units"] == "m/s^2"
    fig = ens.plot(tmp_path / "ens.png")
    assert (tmp_path / "ens.png").stat().st_size > 1000
    lines2d = fig.axes[0].get_lines()
    assert sorted(lines2d[0].get_xdata()[:2]) == sorted(ds["peak_acceleration_m_s2"].values[0])


def _cli(capsys, *argv):
    from guideride.cli import main

    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_ensemble_streams_members_to_a_directory(capsys, tmp_path):
    import json

    import xarray as xr

    f = tmp_path / "line.toml"
    f.write_text(ROUTE + "\n", encoding="utf-8")
    out = tmp_path / "ens"
    rc, o, err = _cli(capsys, "route", str(f), "--seeds", "2:3", "--workers", "1", "--out",
                      str(out), "--json")
    assert rc == 0, err
    doc = json.loads(o)
    assert doc["mode"] == "ensemble" and doc["seeds"] == [2, 3]
    assert [m["seed"] for m in doc["members"]] == [2, 3]
    assert "member 1/2" in err and "member 2/2" in err
    names = sorted(p.name for p in out.iterdir())
    assert names == ["ensemble.json", "ensemble.nc", "seed-2-vehicle-0.nc",
                     "seed-3-vehicle-0.nc"]
    one = run_route(loads_route(ROUTE), seed=3)
    assert doc["members"][1]["peak_acceleration_m_s2"] == \
        abs(one.summary.peak_acceleration["value_m_s2"])
    with xr.open_dataset(out / "seed-3-vehicle-0.nc") as ds:
        assert np.array_equal(ds["a_lat"].values, one.to_xarray()["a_lat"].values)
    with xr.open_dataset(out / "ensemble.nc") as ds:
        assert list(ds["seed"].values) == [2, 3]
    # N seeds start at the file's [run] seed (default 1)
    rc, o, err = _cli(capsys, "route", str(f), "--seeds", "2", "--workers", "1")
    assert rc == 0 and "seed" in o
    assert [ln.split()[0] for ln in o.splitlines()[2:4]] == ["1", "2"]
    # nothing in the directory is overwritten
    before = (out / "ensemble.json").read_bytes()
    rc, o, err = _cli(capsys, "route", str(f), "--seeds", "2", "--out", str(out))
    assert rc == 2 and err.count("\n") == 1 and "exists already" in err
    assert (out / "ensemble.json").read_bytes() == before


@pytest.mark.parametrize(("args", "match"), [
    (["--seeds", "0"], "--seeds: must be a number of seeds N >= 1.*'0'"),
    (["--seeds", "two"], "--seeds: must be.*'two'"),
    (["--seeds", "5:2"], "--seeds: must be.*A <= B.*'5:2'"),
    (["--seeds", "1.5"], "--seeds: must be.*'1.5'"),
    (["--seeds", "2", "--workers", "0"], "--workers: must be an integer >= 1.*'0'"),
    (["--seeds", "2", "--workers", "x"], "--workers: must be an integer >= 1.*'x'"),
    (["--workers", "2"], "--workers: only with --seeds"),
    (["--out", "d"], "--out: only with --seeds"),
    (["--seeds", "2", "--netcdf", "a.nc"], "--netcdf: not with --seeds"),
    (["--seeds", "2", "--out", "no/such/dir"], "--out no/such/dir: its parent directory"),
])
def test_cli_ensemble_bad_values_exit_2_with_one_line(capsys, tmp_path, monkeypatch, args,
                                                      match):
    import re

    monkeypatch.chdir(tmp_path)
    f = tmp_path / "line.toml"
    f.write_text(ROUTE + "\n", encoding="utf-8")
    rc, o, err = _cli(capsys, "route", str(f), *args)
    assert rc == 2 and o == "" and err.count("\n") == 1 and "Traceback" not in err, err
    assert re.search(match, err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["line.toml"]
