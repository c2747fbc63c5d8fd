"""What the command line reads: numbers in ASCII only, file errors that name the file
and quote no more of it than a cut field, one roughness vocabulary with bounded
constants, parameter files written with their keys explained, and outputs that never
replace an input."""

import json
import os

import numpy as np
import pytest
from cli_helpers import bad, run

import guideride as gr
from guideride._io import csv_float, excerpt
from guideride.analysis.roughness import preset_names
from guideride.errors import UnitError
from guideride.units import to_si


def _record(path, bad_cell=None, row=5, n=400):
    lines = ["t_s,a_m_s2"]
    for i in range(n):
        lines.append(f"{i * 0.01!r},{bad_cell if bad_cell is not None and i == row - 2 else 0.1}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# -- ASCII digits only ------------------------------------------------------------------
@pytest.mark.parametrize("text", ["２５ m", "١٠ m", "２５", "1_0 m"])
def test_quantities_take_ascii_digits_only(text):
    with pytest.raises(UnitError, match=r"^free_travel: cannot parse"):
        to_si("free_travel", text, "length")
    assert to_si("free_travel", "25 m", "length") == 25.0


@pytest.mark.parametrize("speed", ["١٠", "２５", "1_0"])
def test_a_bare_cli_number_in_other_digits_is_refused(capsys, speed):
    err = bad(capsys, "modes", "--speed", speed)
    assert "--speed:" in err and "cannot parse" in err


def test_speeds_in_other_digits_are_refused(capsys):
    err = bad(capsys, "comfort", "--roughness", "airtrans-fig11", "--map",
              "--speeds", "١:10:5")
    assert "--speeds" in err


def test_a_parameter_file_quantity_in_fullwidth_digits_is_refused(capsys, tmp_path):
    f = tmp_path / "q.toml"
    f.write_text('[vehicle]\nd1 = "２.７ m"\n', encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert "q.toml: d1:" in err and "ASCII digits" in err


@pytest.mark.parametrize("cell", ["1_0", "١", "0x10", "1e5_0"])
def test_csv_cells_are_plain_decimal_numbers(cell):
    with pytest.raises(ValueError, match="not a decimal number"):
        csv_float(cell)
    assert csv_float(" -1.5e-3 ") == -1.5e-3 and csv_float("nan") != csv_float("nan")


@pytest.mark.parametrize("cell", ["1_0", "١"])
def test_a_record_cell_in_other_digits_is_refused(capsys, tmp_path, cell):
    err = bad(capsys, "comfort", "--record", str(_record(tmp_path / "r.csv", cell)))
    assert "row 5: a_m_s2" in err and "is not a number" in err


def test_a_roughness_table_cell_1_0_is_refused(capsys, tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("n_cycles_per_m,psd_m3\n0.01,1_0\n0.1,1e-6\n1,1e-8\n", encoding="utf-8")
    err = bad(capsys, "spectrum", "--roughness", str(f))
    assert "line 2: not a number" in err


# -- file contents are not echoed -------------------------------------------------------
def test_excerpt_cuts_a_long_field():
    field = "root:$6$" + "x" * 80 + ":19000:0:99999:7:::"
    text = excerpt(field)
    assert len(text) < 40 and field not in text and "chars" in text


def test_a_record_that_is_another_file_is_not_echoed(capsys, tmp_path):
    secret = "root:$6$Qw3rTyUi0pAsDfGhJkLzXcVbNm1234567890abcdefghij:19000:0:99999:7:::"
    f = tmp_path / "shadow"
    f.write_text(secret + "\ndaemon:*:19000:0:99999:7:::\n", encoding="utf-8")
    err = bad(capsys, "comfort", "--record", str(f))
    assert "first column must be t_s" in err
    assert secret not in err and "Qw3rTyUi0pAsDfGhJkLzXcVbNm" not in err
    assert "daemon" not in err


def test_a_long_bad_row_is_cut(capsys, tmp_path):
    f = _record(tmp_path / "r.csv")
    lines = f.read_text().splitlines()
    lines[3] = "0.02,0.1," + "y" * 200
    f.write_text("\n".join(lines) + "\n")
    err = bad(capsys, "comfort", "--record", str(f))
    assert "row 4" in err and "y" * 40 not in err


def test_the_acceleration_limit_message_keeps_every_digit(capsys, tmp_path):
    f = _record(tmp_path / "r.csv", "1000000.0000001")
    err = bad(capsys, "comfort", "--record", str(f))
    assert "|a| = 1000000.0000001 m/s^2 is above 1e+06 m/s^2" in err


# -- roughness: one vocabulary, bounded constants ---------------------------------------
def test_every_roughness_preset_is_accepted(capsys):
    assert "iso8608-C" in preset_names()
    rc, out, err = run(capsys, "spectrum", "--roughness", "iso8608-C", "--json")
    assert rc == 0, err
    assert "iso8608-C" in json.dumps(json.loads(out)["roughness"])
    a_w = {}
    for cls in "BC":  # each class is 4 times the PSD of the one before: twice the r.m.s.
        rc, out, err = run(capsys, "comfort", "--roughness", f"iso8608-{cls}", "--json")
        assert rc == 0, err
        a_w[cls] = json.loads(out)["a_w_m_s2"]
    assert a_w["C"] == pytest.approx(2 * a_w["B"], rel=1e-9)


@pytest.mark.parametrize("cmd", ["spectrum", "comfort"])
def test_the_roughness_help_lists_every_preset(capsys, cmd):
    rc, out, _ = run(capsys, cmd, "--help")
    text = "".join(out.split())  # click wraps a line at a hyphen: "airtrans-" / "fig11"
    assert rc == 0 and all(n in text for n in preset_names())


@pytest.mark.parametrize(("cmd", "kind", "value"), [
    ("spectrum", "omega2", "1e308"), ("comfort", "omega2", "1e200"),
    ("spectrum", "omega2.8", "1e9 in^2/ft^1.8"), ("comfort", "omega2", "-1"),
    ("spectrum", "omega2", "nan")])
def test_a_roughness_constant_out_of_range_names_the_option(capsys, cmd, kind, value):
    err = bad(capsys, cmd, "--roughness", kind, "--roughness-constant", value, "--json")
    assert "--roughness-constant:" in err and "must be > 0 and <= 1" in err
    assert "n_mv" not in err and "internal error" not in err


# -- parameter files --------------------------------------------------------------------
def test_parameter_file_errors_name_the_file(capsys, tmp_path):
    f = tmp_path / "q.toml"
    f.write_text("[vehicle]\nradius_m = 3\n", encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert f"{f}: radius_m: unknown vehicle parameter" in err


def test_a_pound_of_mass_for_a_force_gets_a_hint(capsys, tmp_path):
    f = tmp_path / "q.toml"
    f.write_text('[vehicle]\nk1 = "600 lbs/in"\n', encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert "did you mean lbf" in err
    err = bad(capsys, "modes", "--speed", "3 lb")  # no force there: no hint
    assert "did you mean" not in err


def test_params_explains_each_key_and_labels_a_file_by_its_name(capsys, tmp_path):
    rc, out, _ = run(capsys, "params")
    assert rc == 0
    line = next(ln for ln in out.splitlines() if ln.startswith("d1 = "))
    assert line.endswith("# half distance between guidebars [m]")
    f = tmp_path / "q.toml"
    f.write_text('[vehicle]\nk1 = "600 lbf/in"\n', encoding="utf-8")
    assert gr.load_parameters(f).name == "q.toml"
    rc, out, _ = run(capsys, "modes", "--params", str(f))
    assert rc == 0 and out.startswith("# q.toml,")
    assert gr.loads_parameters('[vehicle]\nk1 = "600 lbf/in"\n').name == "custom"


def test_params_has_no_dof_option(capsys):
    err = bad(capsys, "params", "--dof", "4")
    assert "--dof" in err


# -- outputs onto existing files --------------------------------------------------------
def test_params_out_onto_its_params_file_is_refused(capsys, tmp_path):
    f = tmp_path / "q.toml"
    text = '[vehicle]\nk1 = "600 lbf/in"\n'
    f.write_text(text, encoding="utf-8")
    link = tmp_path / "link.toml"
    os.symlink(f, link)
    for params, out in ((f, f), (link, f), (f, link), (f, tmp_path / "." / "q.toml")):
        err = bad(capsys, "params", "--params", str(params), "--out", str(out))
        assert "would overwrite the input" in err
    assert f.read_text() == text


def test_file_outputs_onto_other_existing_files_are_replaced(capsys, tmp_path):
    out = tmp_path / "old.toml"
    out.write_text("old", encoding="utf-8")
    rc, _, _ = run(capsys, "params", "--out", str(out))
    assert rc == 0 and out.read_text().startswith("# guideride parameter file")
    csv = tmp_path / "old.csv"
    csv.write_text("old", encoding="utf-8")
    rc, _, _ = run(capsys, "frf", "--freq", "1,2", "--csv", str(csv))
    assert rc == 0 and csv.read_text().startswith("frequency_hz,")


def test_params_out_into_a_missing_directory_is_refused(capsys, tmp_path):
    err = bad(capsys, "params", "--out", str(tmp_path / "no" / "q.toml"))
    assert err.startswith("guideride: error: --out:")


# -- one syntax per option name ---------------------------------------------------------
def test_stability_speeds_take_a_list(capsys):
    rc, out, err = run(capsys, "stability", "--speeds", "20 ft/s,5 ft/s,10 ft/s", "--json")
    assert rc == 0, err
    assert json.loads(out)["speeds_m_s"] == pytest.approx([1.524, 3.048, 6.096])


def test_stability_vary_takes_a_list(capsys):
    rc, out, err = run(capsys, "stability", "--vary", "k4=100 lbf/in,1200 lbf/in,600 lbf/in",
                       "--json")
    assert rc == 0, err
    values = json.loads(out)["vary"]["values_si"]
    assert values == pytest.approx([v * 175.126835 for v in (100, 600, 1200)], rel=1e-6)


def test_comfort_speeds_take_lo_hi_without_n(capsys):
    rc, out, err = run(capsys, "comfort", "--roughness", "airtrans-fig11", "--map",
                       "--speeds", "5:10", "--ells", "0,1", "--json")
    assert rc == 0, err
    assert json.loads(out)["speed_m_s"] == pytest.approx(list(np.linspace(5, 10, 7)))


def test_sensitivity_vary_takes_a_range(capsys):
    rc, out, err = run(capsys, "sensitivity", "--vary", "r=0.04:0.15:3", "--analysis", "rms_wd",
                       "--json")
    assert rc == 0, err
    text = json.dumps(json.loads(out))
    assert "0.095" in text and "0.15" in text


@pytest.mark.parametrize("argv", [
    ("stability", "--speeds", "١:10:5"), ("stability", "--speeds", "1:10:١"),
    ("stability", "--vary", "r=1:0.5"), ("stability", "--speeds", "5"),
    ("sensitivity", "--vary", "r=0.1:x")])
def test_bad_value_lists_name_the_option(capsys, argv):
    err = bad(capsys, *argv)
    assert argv[1] in err
