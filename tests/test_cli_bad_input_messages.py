"""Every command's bad input (route, sweep, sensitivity, spectrum, simulate, stability,
frf, comfort): one line naming the option or file. Each test failed before its fix."""

from __future__ import annotations

import pytest
from cli_helpers import bad, run

from guideride.errors import ParameterError
from guideride.guideway import loads_route
from guideride.studies.sensitivity import sweep

ROUTE = '''
name = "trial"
[speed]
cruise = "25 ft/s"
v_min = "2 m/s"
[run]
jerk_cutoff = "2 Hz"
dt = "{dt}"
[[section]]
type = "tangent"
length = "20 m"
{feature}
'''


def _route(tmp_path, dt="1e-4 s", feature=""):
    path = tmp_path / "line.toml"
    path.write_text(ROUTE.format(dt=dt, feature=feature), encoding="utf-8")
    return path


def test_route_runtime_error_names_the_file(tmp_path, monkeypatch, capsys):
    # run.dt is checked against the vehicle's RK4 limit while the route is set up, after
    # loading: the message said "run.dt: ..." without the file ("line.toml: run.dt: ...")
    monkeypatch.chdir(tmp_path)
    _route(tmp_path, dt="0.05 s")
    err = bad(capsys, "route", "line.toml")
    assert err.startswith("guideride: error: line.toml: run.dt: dt = 0.05 s is beyond the RK4")


@pytest.mark.parametrize("feature, key", [
    ('type = "joint"\nat = "10 m"\nstep = "10 m"', "step"),
    ('type = "joint"\nat = "10 m"\nstep = "-5 in"', "step"),
    ('type = "joint"\nat = "10 m"\ngap = "1 in"\ndepth = "0.5 m"', "depth"),
    ('type = "misalignment"\nat = "10 m"\nlength = "2 m"\namplitude = "-1 m"', "amplitude"),
])
def test_route_feature_offsets_are_bounded(tmp_path, capsys, feature, key):
    # a 10 m joint step ran and reported 3220 m/s^2 at the passenger
    text = ROUTE.format(dt="1e-4 s", feature="[[feature]]\n" + feature)
    with pytest.raises(ParameterError, match=rf"feature\[0\]\.{key}: must be within \+/-0\.1 m"):
        loads_route(text)
    path = _route(tmp_path, feature="[[feature]]\n" + feature)
    err = bad(capsys, "route", str(path), "--steady")
    assert f"line.toml: feature[0].{key}: must be within +/-0.1 m" in err


def test_route_feature_offsets_in_bounds_still_load():
    feats = ('[[feature]]\ntype = "joint"\nat = "5 m"\nstep = "3.9 in"\n'
             '[[feature]]\ntype = "misalignment"\nat = "10 m"\nlength = "2 m"\n'
             'amplitude = "-0.1 m"')
    r = loads_route(ROUTE.format(dt="1e-4 s", feature=feats))
    assert [f.value for f in r.features] == pytest.approx([3.9 * 0.0254, -0.1])


@pytest.mark.parametrize("values", [[0.06, 0.06], [0.06, "0.060"]])
def test_sweep_refuses_a_value_given_twice(values):
    with pytest.raises(ParameterError, match="r: value .* is given twice"):
        sweep({"r": values}, analysis="modes")


def test_sweep_refuses_the_same_quantity_in_two_units():
    with pytest.raises(ParameterError, match="d1: value .12 in. is given twice"):
        sweep({"d1": ["1 ft", "12 in"]}, analysis="modes")


def test_sensitivity_cli_refuses_duplicate_values(capsys):
    # --vary r=0.06,0.06 ran the case twice (and a grid with a repeated coordinate)
    for design in ("oat", "grid"):
        err = bad(capsys, "sensitivity", "--vary", "r=0.06,0.06", "--design", design,
                  "--analysis", "rms", "--quiet")
        assert "r: value" in err and "given twice" in err
    rc, out, _ = run(capsys, "sensitivity", "--vary", "r=0.06,0.07", "--analysis", "rms",
                     "--quiet")
    assert rc == 0 and "0.07" in out


@pytest.mark.parametrize("cmd", [["spectrum", "--roughness", "airtrans-800ft"],
                                 ["comfort", "--roughness", "airtrans-800ft"],
                                 ["simulate", "--model", "linear", "--input", "roughness",
                                  "--duration", "1 s"]])
@pytest.mark.parametrize("value", ["nan", "2", "-inf"])
def test_coherence_named_with_its_value(capsys, cmd, value):
    # spectrum --coherence nan said "coherence: must be finite" (no option, no value)
    err = bad(capsys, *cmd, "--walls", "two", "--coherence", value)
    assert "--coherence: must be a finite real coherence in [-1, 1], got" in err
    assert value.lstrip("-") in err


@pytest.mark.parametrize("radius, words", [("0", "must be nonzero"),
                                           ("1 mm", "|radius| must be at least")])
def test_spectrum_radius_named_as_the_option(capsys, radius, words):
    # spectrum --radius 0 said "radius: ..." while --radius nan said "--radius: ..."
    err = bad(capsys, "spectrum", "--roughness", "airtrans-800ft", "--radius", radius)
    assert f"guideride: error: --radius: {words}" in err


def test_spectrum_cant_named_as_the_option(capsys):
    err = bad(capsys, "spectrum", "--roughness", "airtrans-800ft", "--radius", "150 ft",
              "--cant", "40 deg")
    assert "guideride: error: --cant:" in err


def test_output_over_the_route_file_says_route_file(tmp_path, capsys):
    # said "'line.toml' is the FILE file"
    path = _route(tmp_path)
    err = bad(capsys, "route", str(path), "--steady", "--csv", str(path))
    assert "is the route file; writing it would overwrite the input" in err
    assert path.read_text(encoding="utf-8") == ROUTE.format(dt="1e-4 s", feature="")


@pytest.mark.parametrize("cmd, opt, allowed", [
    (["stability"], "--speeds", "from 2 to 5000"),
    (["comfort", "--roughness", "airtrans-800ft", "--map"], "--speeds", "from 1 to 10000"),
])
def test_point_count_not_whole_says_what_is_allowed(capsys, cmd, opt, allowed):
    # said "N must be an integer, got '1e9'" without the allowed range
    err = bad(capsys, *cmd, opt, "1 ft/s:50 ft/s:1e9")
    assert f"{opt}: N must be a whole number {allowed}, got '1e9'" in err


@pytest.mark.parametrize("args, start", [
    (["--input", "step", "--duration", "nan"], "--duration: must be finite"),
    (["--input", "step", "--duration", "1 s", "--dt", "nan"], "--dt: must be finite"),
    (["--input", "step", "--duration", "1 s", "--save-dt", "1 kg"], "--save-dt: must be"),
    (["--input", "step", "--duration", "1 s", "--amplitude", "nan"], "--amplitude: must be"),
    (["--input", "sine", "--duration", "1 s", "--wavelength", "2 lbf"], "--wavelength: must"),
    (["--input", "step", "--duration", "1e9 s"], "--duration, --dt: duration / dt ="),
    (["--input", "roughness", "--duration", "1 s", "--seed", "-1"], "Invalid value for '--seed'"),
])
def test_simulate_errors_name_the_options(capsys, args, start):
    # said "duration: ...", "amplitude: ...", "dt: duration / dt ...", "seed: ..."
    err = bad(capsys, "simulate", "--model", "linear", *args)
    assert err.startswith(f"guideride: error: {start}"), err


@pytest.mark.parametrize("spec, words", [
    ('{ psd = "missing.csv" }', "cannot read roughness file"),
    ('{ profile = "missing.csv" }', "cannot read profile file"),
    ('{ psd = "adir" }', "it is a directory"),
])
def test_route_roughness_file_errors_name_the_section(tmp_path, capsys, spec, words):
    # said only "cannot read roughness file '.../missing.csv': no such file"
    (tmp_path / "adir").mkdir()
    text = ROUTE.format(dt="1e-4 s", feature="").replace(
        'length = "20 m"', f'length = "20 m"\nroughness = {{ left = {spec} }}')
    path = tmp_path / "line.toml"
    path.write_text(text, encoding="utf-8")
    err = bad(capsys, "route", str(path), "--json")
    assert "guideride: error: line.toml: section[0].roughness.left: " in err and words in err


def test_sweep_study_file_not_utf8(tmp_path, capsys):
    # exit 1, "failed: UnicodeDecodeError: 'utf-8' codec can't decode byte 0xff ..."
    path = tmp_path / "study.toml"
    path.write_bytes(b"[study]\nname = '\xff'\n")
    err = bad(capsys, "sweep", str(path), "--out", str(tmp_path / "s.zarr"))
    assert "study file" in err and "is not UTF-8 text" in err
    assert not (tmp_path / "s.zarr").exists()


def test_simulate_plot_suffix_checked_first(tmp_path, capsys):
    # --plot out.txt ran and wrote a PNG named out.txt
    out = tmp_path / "out.txt"
    err = bad(capsys, "simulate", "--model", "linear", "--input", "step", "--duration", "1 s",
              "--plot", str(out))
    assert "--plot: cannot write a figure as" in err and not out.exists()


def test_simulate_dt_zero_names_the_option(capsys):
    err = bad(capsys, "simulate", "--model", "linear", "--input", "step", "--duration", "1 s",
              "--dt", "0")
    assert err.startswith("guideride: error: --dt: must be > 0 s")


def test_route_plot_suffix_checked_before_the_run(tmp_path, capsys):
    # the run went through and the figure failed (or was a PNG under another suffix)
    path = _route(tmp_path)
    err = bad(capsys, "route", str(path), "--plot", str(tmp_path / "line.txt"))
    assert "--plot: cannot write a figure as" in err and "progress" not in err


def test_stability_negative_speeds_named(capsys):
    err = bad(capsys, "stability", "--speeds", "-1 ft/s:100 ft/s:10")
    assert err.startswith("guideride: error: --speeds: the speeds must be > 0 m/s")


def test_route_run_too_long_refused_at_load(tmp_path, capsys):
    # a station dwell of 1e12 s started 1e16 RK4 steps (progress at 0 % for ever)
    station = ('[[speed.station]]\nat = "10 m"\ndwell = "1e12 s"\ndecel = "1 m/s^2"\n'
               'accel = "1 m/s^2"\n')
    text = ROUTE.format(dt="1e-4 s", feature="").replace("[run]", station + "[run]")
    with pytest.raises(ParameterError, match=r"speed\.station\[0\]\.dwell: the route takes "
                                             r"1e\+12 s of travel"):
        loads_route(text)
    long = ROUTE.format(dt="1e-4 s", feature="").replace('length = "20 m"', 'length = "8e5 m"')
    with pytest.raises(ParameterError, match=r"run\.dt: the route takes .* more than 1e\+08"):
        loads_route(long)
    path = tmp_path / "line.toml"
    path.write_text(text, encoding="utf-8")
    err = bad(capsys, "route", str(path), "--json")
    assert "line.toml: speed.station[0].dwell:" in err


def test_simulate_progress_says_it_started(tmp_path, capsys):
    # a first run after an install printed nothing for about 140 s (the kernels compiling)
    import guideride as gr

    model = gr.linearize(gr.airtrans())
    gr.simulate_to_file(model, gr.profiles.step(0.001), tmp_path / "run.csv", duration=2.0,
                        chunk_steps=500, progress=True)
    err = capsys.readouterr().err
    first = err.split("\r")[1]
    assert first.startswith("simulate: 2 s in ") and "compiles the kernels" in first
    assert "100.0 % of 2 s simulated" in err and err.count("\n") == 1  # one line



def test_frf_of_an_unstable_model_warns(capsys):
    # frf --speed '4 ft/s' (inside the unstable band) printed G without a word
    rc, out, err = run(capsys, "frf", "--speed", "4 ft/s", "--band", "1:30:50", "--json")
    assert rc == 0 and err.count("\n") == 1
    assert err.startswith("warning: the 6-DOF model at V = 1.219 m/s is unstable (mode 4")
    rc, out, err = run(capsys, "frf", "--band", "1:30:50", "--json")
    assert rc == 0 and err == ""


def test_sweep_out_naming_the_study_file(tmp_path, capsys):
    # said "study.toml: exists; resume it with --resume"
    path = tmp_path / "study.toml"
    path.write_text("[study]\nkind = 'grid'\n", encoding="utf-8")
    for extra in ((), ("--resume",)):
        err = bad(capsys, "sweep", str(path), "--out", str(path), *extra)
        assert "--out: " in err and "is the study file" in err
    assert path.read_text(encoding="utf-8") == "[study]\nkind = 'grid'\n"


def test_comfort_map_size_bounded(capsys):
    # 10000 speeds x 10000 positions started without a bound
    err = bad(capsys, "comfort", "--roughness", "airtrans-800ft", "--map", "--speeds",
              "10 ft/s:50 ft/s:10000", "--ells", "-9 ft:9 ft:10000")
    assert "--speeds, --ells: a map of at most 250000 points, got 10000 x 10000" in err


def test_load_study_names_a_non_utf8_file(tmp_path):
    # the Python API read it with Path.read_text: UnicodeDecodeError, no file name
    from guideride.errors import ParameterFileError
    from guideride.studies.study import load_study

    path = tmp_path / "study.toml"
    path.write_bytes(b"[study]\nname = '\xff'\n")
    with pytest.raises(ParameterFileError, match=r"study file .*study\.toml.* not UTF-8"):
        load_study(path)


@pytest.mark.parametrize("num", [36_000_000, 0, 1.5])
def test_a_grid_variable_with_too_many_levels_is_refused_before_it_is_built(num):
    # num = 36e6 took about a minute and a gigabyte before MAX_CASES refused the grid
    from guideride.studies.study import MAX_LEVELS, loads_study

    text = ('[study]\nkind = "grid"\n[variables.k1]\nstart = "300 lbf/in"\n'
            f'stop = "500 lbf/in"\nnum = {num}\n')
    with pytest.raises(ParameterError, match=rf"variables\.k1\.num: must be an integer from "
                                             rf"1 to {MAX_LEVELS}"):
        loads_study(text)


def test_sweep_summary_of_a_file_says_a_store_is_a_directory(tmp_path, capsys):
    # said "not a guideride study store (FileExistsError: [Errno 17] File exists: ...)"
    path = tmp_path / "v.toml"
    path.write_text("[study]\nkind = 'grid'\n", encoding="utf-8")
    err = bad(capsys, "sweep", "--summary", str(path))
    assert "v.toml: not a guideride study store: a store is the directory" in err
    assert "Errno" not in err and "FileExistsError" not in err


def test_sweep_summary_of_an_empty_directory_says_what_a_store_is(tmp_path, capsys):
    # showed zarr's raw "GroupNotFoundError: ..." text
    (tmp_path / "empty").mkdir()
    err = bad(capsys, "sweep", "--summary", str(tmp_path / "empty"))
    assert "empty: not a guideride study store: no Zarr group here" in err
    assert "GroupNotFoundError" not in err


@pytest.mark.parametrize("command", ["comfort", "spectrum"])
@pytest.mark.parametrize("walls", [["--walls", "left"], ["--walls=two"]])
def test_a_wall_word_on_the_beam_vehicle_names_the_option(capsys, command, walls):
    # the library's check names its parameter, "walls: 'left' is not one of beam"; the
    # command line has no "walls", so the line now names the option that was typed
    err = bad(capsys, command, "--preset", "generic-bogie-centre", *walls,
              "--roughness", "airtrans-800ft")
    assert err.startswith("guideride: error: --walls: '"), err
    assert "is not one of beam for configuration 'bogie-centre'" in err


def test_the_comfort_walls_help_lists_the_beam(capsys):
    rc, out, _ = run(capsys, "comfort", "--help")
    assert rc == 0
    assert "left|right|two|beam" in out and "beamforbogie-centre" in "".join(out.split())
