"""The command line contract: params / modes / nondim, exit codes 0/2/1,
one line on stderr for bad input, no traceback, JSON on stdout."""

import json
import shutil
import subprocess
import sys

import pytest
from test_modal import check_schema
from test_nondim import TABLE4

import guideride as gr
from guideride.cli import main
from guideride.vehicle.parameters import VEHICLE_KEYS

# A valid vehicle with a divergent undamped mode and real eigenvalues of A.
DIVERGENT = """[vehicle]
M = 52748.2
I = 4816.2
m_f = 2002.2
m_r = 2002.2
I_w = 25.47
d2 = 0.1286
r1 = 0.1111
r2 = 0.1111
k2 = 41442.1
k3 = 17251895.6
c = "5632888.2 N/rad"
c_t = "5777.78 N*m/rad"
b_w = "44.357 N*m*s/rad"
V = "2.669 m/s"
"""


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_modes_json_6dof(capsys):
    rc, out, err = run(capsys, "modes", "--json")
    assert rc == 0
    d = json.loads(out)
    check_schema(d, 6)
    assert d["speed_m_s"] == 7.62 and d["vehicle"] == "airtrans"  # the V used is stated
    assert len(d["undamped"]) == 6 and len(d["damped"]) == 6
    assert d["undamped"][0]["omega_bar"] == pytest.approx(0.585, rel=5e-3)
    assert "modes 5 and 6" in err  # the near pair is said, on stderr


def test_modes_json_4dof_has_no_guidebar_coordinates(capsys):
    rc, out, _ = run(capsys, "modes", "--dof", "4", "--json")
    assert rc == 0
    d = json.loads(out)
    check_schema(d, 4)
    assert all(set(e["shape"]) == {"theta_f", "theta_r", "x_m", "psi"} for e in d["undamped"])


def test_modes_json_real_entries(capsys, tmp_path):
    f = tmp_path / "v.toml"
    f.write_text(DIVERGENT, encoding="utf-8")
    for dof in ("6", "4"):
        rc, out, _ = run(capsys, "modes", "--params", str(f), "--dof", dof, "--json")
        assert rc == 0
        d = json.loads(out)
        check_schema(d, int(dof))
        real_u = [e for e in d["undamped"] if e["kind"] == "real"]
        real_d = [e for e in d["damped"] if e["kind"] == "real"]
        assert real_u and real_d
        assert set(real_u[0]) == {"mode", "kind", "rate_1_s", "shape"}
        assert set(real_d[0]) == {"mode", "kind", "rate_1_s", "dominant", "description"}


def test_modes_text_prints_tables_5_6_7(capsys):
    rc, out, _ = run(capsys, "modes")
    assert rc == 0 and "Table 5" in out and "Table 7" in out and "0.5868" in out
    rc, out, _ = run(capsys, "modes", "--dof", "4")
    assert rc == 0 and "Table 6" in out and "Table 7" in out and "x_f" not in out


def test_modes_csv(capsys, tmp_path):
    f = tmp_path / "m.csv"
    rc, out, _ = run(capsys, "modes", "--csv", str(f))
    assert rc == 0 and out == ""
    lines = f.read_text().splitlines()
    assert lines[0].startswith("table,mode,kind,frequency_hz,omega_bar,damping_ratio,rate_1_s")
    assert sum(x.startswith("undamped,") for x in lines) == 6
    assert sum(x.startswith("damped,") for x in lines) == 6


def test_nondim_json(capsys):
    rc, out, _ = run(capsys, "nondim", "--json")
    assert rc == 0
    d = json.loads(out)
    assert set(d) == {"K3", "K4", "d1", "r", "n", "I_w", "I", "B_w", "M", "C", "C_t", "V",
                      "x_star_m", "w_star_rad_s", "speed_m_s"}
    for key, (printed, decimals) in TABLE4.items():
        assert abs(d[key] - printed) <= 0.5 * 10.0 ** (-decimals) * (1 + 1e-9)
    rc, out, _ = run(capsys, "nondim")
    assert rc == 0 and "C_t" in out


def test_params_round_trip(capsys, tmp_path):
    rc, out, _ = run(capsys, "params")
    assert rc == 0
    f = tmp_path / "p.toml"
    f.write_text(out, encoding="utf-8")
    assert gr.load_parameters(f) == gr.airtrans()
    rc, out2, _ = run(capsys, "params", "--params", str(f))
    assert rc == 0 and out2 == out
    rc, _, _ = run(capsys, "params", "--preset", "airtrans", "--out", str(tmp_path / "q.toml"))
    assert rc == 0 and (tmp_path / "q.toml").read_text() == out
    # overrides land in the file, in SI
    rc, out, _ = run(capsys, "params", "--speed", "12.5 ft/s", "--ell", "0")
    back = gr.loads_parameters(out)
    assert back.V == pytest.approx(3.81) and back.ell == 0.0
    assert all(k in out for k in VEHICLE_KEYS)


def test_defaults_come_from_the_parameter_set(capsys):
    rc, out, _ = run(capsys, "params")
    assert 'ell = "1.2191999999999998 m"' in out  # 48 in
    _, slow, _ = run(capsys, "modes", "--json", "--speed", "3.81")
    _, fast, _ = run(capsys, "modes", "--json")
    assert json.loads(slow)["damped"] != json.loads(fast)["damped"]
    assert json.loads(slow)["undamped"] == json.loads(fast)["undamped"]  # V: damping only


BAD = [
    (["modes", "--speed", "0"], r"^guideride: error: --speed: must be > 0, got 0 m/s$"),
    (["modes", "--speed", "3 lbf"], r"^guideride: error: --speed: must be a speed \[length/time\]"),
    (["modes", "--ell", "3 kg"], r"^guideride: error: --ell: must be a length"),
    (["modes", "--preset", "airtrns"], r"^guideride: error: --preset: unknown preset 'airtrns'; "
                                       r"did you mean 'airtrans'\?"),
    (["modes", "--dof", "5"], r"^guideride: error: Invalid value for '--dof'"),
    (["modes", "--params", "/nonexistent/v.toml"], r"cannot read parameter file"),
    (["modes", "--params", "{bad}", "--preset", "airtrans"], r"--params and --preset"),
    (["modes", "--bogus"], r"No such option"),
    (["nosuch"], r"No such command 'nosuch'"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, message):
    import re

    argv = [a.replace("{bad}", str(tmp_path / "x.toml")) for a in argv]
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and re.search(message, err.strip()), err
    assert "Traceback" not in err


@pytest.mark.parametrize(("text", "message"), [
    ('[vehicle]\nc = "600 lbf"', r"c: must be a cornering coefficient \[force/angle\] with an "
                                 r"explicit angle unit"),
    ('[vehicle]\nk1 = "400 lbf"', r"k1: must be a stiffness \[force/length\], got 'lbf'"),
    ("[vehicle]\nk_3 = 1", r"k_3: unknown vehicle parameter; did you mean 'k3'\?"),
    ('preset = "none"\n[vehicle]\nM = 1', r"I: missing"),
    ("[vehicle\n", r"not valid TOML"),
    ("[vehicel]\n", r"unknown table or key 'vehicel'; did you mean 'vehicle'\?"),
])
def test_bad_parameter_file_exits_2(capsys, tmp_path, text, message):
    import re

    f = tmp_path / "v.toml"
    f.write_text(text, encoding="utf-8")
    for cmd in ("params", "modes", "nondim"):
        rc, out, err = run(capsys, cmd, "--params", str(f))
        assert rc == 2 and out == "" and err.count("\n") == 1
        assert re.search(message, err), err


def test_nondim_of_an_asymmetric_vehicle_exits_2(capsys, tmp_path):
    f = tmp_path / "v.toml"
    f.write_text("[vehicle]\nn_r = 0.5\n", encoding="utf-8")
    rc, out, err = run(capsys, "nondim", "--params", str(f), "--json")
    assert rc == 2 and out == "" and err.count("\n") == 1 and "n_r" in err
    rc, out, _ = run(capsys, "modes", "--params", str(f), "--json")
    assert rc == 0  # the dimensional model takes any vehicle


def test_other_failures_exit_1(capsys, monkeypatch):
    import guideride.cli.core as core

    def boom(*a, **k):
        raise RuntimeError("the solver\nbroke")

    monkeypatch.setattr(core, "compute_modes", boom)
    rc, out, err = run(capsys, "modes", "--json")
    assert rc == 1 and out == ""
    assert err == "guideride: failed: RuntimeError: the solver broke\n"


def test_help_and_version(capsys):
    rc, out, _ = run(capsys, "--help")
    assert rc == 0 and "modes" in out and "nondim" in out and "params" in out
    rc, out, _ = run(capsys)
    assert rc == 0 and "Usage" in out
    rc, out, _ = run(capsys, "modes", "--help")
    assert rc == 0 and "--params" in out and "--dof" in out and "--json" in out
    rc, out, _ = run(capsys, "--version")
    assert rc == 0 and gr.__version__ in out


def test_console_script_contract():
    """The installed `guideride` command itself: exit 2, one line, no traceback; JSON out."""
    script = shutil.which("guideride")
    exe = [script] if script else [sys.executable, "-c",
                                   "import sys; from guideride.cli import main; sys.exit(main())"]
    r = subprocess.run([*exe, "modes", "--speed", "-1"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == "guideride: error: --speed: must be > 0, got -1 m/s\n"
    r = subprocess.run([*exe, "modes", "--json", "--dof", "4"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0
    check_schema(json.loads(r.stdout), 4)


def test_shared_plumbing(tmp_path):
    import math

    from guideride.cli._common import atomic_write, dumps_json, quantity, write_csv

    assert quantity("speed", "25 ft/s", "speed") == pytest.approx(7.62)
    assert quantity("speed", "3", "speed") == 3.0  # bare: SI
    p = atomic_write(tmp_path / "a.txt", "hello")
    assert p.read_text() == "hello" and not list(p.parent.glob(".a.txt.*"))
    # a missing output directory is refused, naming it, never created
    from guideride.errors import ParameterFileError

    with pytest.raises(ParameterFileError, match="sub does not exist"):
        atomic_write(tmp_path / "sub" / "a.txt", "hello")
    assert not (tmp_path / "sub").exists()
    write_csv(tmp_path / "t.csv", ["a", "b"], [[1, 0.1], ["x", 2.5]])
    assert (tmp_path / "t.csv").read_text() == "a,b\n1,0.1\nx,2.5\n"
    import numpy as np

    assert json.loads(dumps_json({"a": np.float64(1.5), "b": np.arange(2), "c": (np.int64(3),)}))\
        == {"a": 1.5, "b": [0, 1], "c": [3]}
    with pytest.raises(RuntimeError, match="non-finite"):
        dumps_json({"a": math.nan})


def test_library_warnings_become_one_line_of_our_own(capsys):
    """Numpy/matplotlib warnings printed several lines on stderr."""
    import click
    import numpy as np

    from guideride.cli._common import run_main

    @click.command()
    def noisy():
        with np.errstate(all="warn"):
            np.log(np.zeros(3))
            np.float64(1e308) * 10
        click.echo("done")

    assert run_main(noisy, []) == 0
    out, err = capsys.readouterr()
    assert out == "done\n"
    assert err.count("\n") == 1 and err.startswith("warning: a computation reported RuntimeWarning")
    assert "(and 1 more)" in err


@pytest.mark.parametrize("cmd", [["modes"], ["nondim"], ["stability"],
                                 ["comfort", "--roughness", "airtrans-fig11"]])
def test_no_command_overwrites_its_parameter_file(capsys, tmp_path, cmd):
    """R3's review: `modes --params p.toml --csv p.toml` replaced p.toml with the CSV."""
    p = tmp_path / "p.toml"
    p.write_text('preset = "airtrans"\n')
    rc, out, err = run(capsys, *cmd, "--params", str(p), "--csv", str(p))
    assert rc == 2 and "overwrite" in err and err.count("\n") == 1
    assert p.read_text() == 'preset = "airtrans"\n'
