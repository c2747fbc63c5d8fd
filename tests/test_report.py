"""`guideride reproduce`: every table and figure of the report, files and contents.

Reference values: Smith & Tsao (1976) Tables 1, 4, 5 and 8 as printed (package
data ``data/report_values.json``), with the ERRATA resolutions
(docs/errata.md). Tolerances are stated where used.
"""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import guideride as gr
from guideride.report import outdir, reproduce, tables
from guideride.report.outdir import MARKER

CLI = [sys.executable, "-c", "import sys; from guideride.cli import main; sys.exit(main())"]
FIGURES = list(range(2, 20))  # 5-19 as the report; 2-4 as assumed laws
TABLES = list(range(1, 9))


@pytest.fixture(scope="module")
def fast_report(tmp_path_factory):
    """One fast reproduction, with a synthetic measured spectrum calibrated at 1 Hz
    (the report's measured spectra are not available)."""
    base = tmp_path_factory.mktemp("rep")
    f = np.logspace(-1, 1.5, 80)
    meas = base / "meas.csv"
    meas.write_text("f_hz,psd_m2_s4_per_hz\n"
                    + "".join(f"{float(x)!r},{1e-3 / float(x)!r}\n" for x in f))
    out = base / "report"
    res = reproduce(out, fast=True, measured=meas, calibrate_at_hz=1.0, progress=False)
    return out, res


def _csv(path):
    with open(path, encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


def test_files_present(fast_report):
    out, _ = fast_report
    assert (out / "index.html").is_file() and (out / "results.json").is_file()
    for n in FIGURES:
        png = (out / "figures" / f"figure{n:02d}.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        head, data = _csv(out / "data" / f"figure{n:02d}.csv")
        assert len(head) >= 2 and data.shape[0] > 10 and np.all(np.isfinite(data))
    for n in TABLES:
        t = json.loads((out / "data" / f"table{n}.json").read_text())
        assert t["number"] == n and t["rows"]
    assert (out / "data" / "sensitivity.nc").is_file()
    assert (out / "data" / "sensitivity_omega28.nc").is_file()
    # nothing left over from the build
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".report")]
    assert (out / "data" / "figure12_measured.csv").is_file()


def test_report_is_readable_like_any_new_directory(fast_report):
    # tempfile made the build directory 0700 and the NetCDF files 0600: a report
    # copied to a web server or shared with a colleague was unreadable
    out, _ = fast_report
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o777 & ~umask
    for p in out.rglob("*"):
        want = (0o777 if p.is_dir() else 0o666) & ~umask
        assert p.stat().st_mode & 0o777 == want, p


def test_no_numbers_notes_say_each_thing_once(fast_report):
    # "Figures 5-19 are curves without tables" was printed twice
    out, _ = fast_report
    notes = json.loads((out / "results.json").read_text())["notes"]
    sentences = [x.strip() for n in notes for x in n.split(". ") if x.strip()]
    assert len(sentences) == len(set(sentences))
    assert any("Figures 2-4" in n for n in notes) and any("Healey" in n for n in notes)


def test_results_json_tables(fast_report):
    out, _ = fast_report
    r = json.loads((out / "results.json").read_text())
    assert sorted(int(k) for k in r["tables"]) == TABLES
    assert sorted(int(k) for k in r["figures"]) == FIGURES
    # every row of a compared table carries printed, ours and a relative difference
    for n in (1, 4):
        for row in r["tables"][str(n)]["rows"]:
            assert {"printed", "ours", "rel_diff"} <= set(row)
    # Table 1: c printed per tyre (600 lbf/deg); ours per assembly (1200): ERRATA
    c = next(x for x in r["tables"]["1"]["rows"] if x["quantity"] == "c")
    assert c["printed"] == 600 and c["ours"] == pytest.approx(1200)
    assert c["errata"] == "per-tyre" and c["flag"] == "explained"
    # Table 4: C_t-bar printed 8.86, ours 8.95 (ERRATA)
    ct = next(x for x in r["tables"]["4"]["rows"] if x["quantity"] == "C_t")
    assert ct["ours"] == pytest.approx(8.952, abs=1e-3) and ct["errata"]
    # numbers in the text: tau = 2 d1/V = 0.72 s (ERRATA: 2 d1, not 2 d2)
    tau = next(x for x in r["text_values"]["rows"] if x["quantity"] == "tau_s")
    assert tau["ours"] == pytest.approx(0.72, abs=1e-3) and tau["errata"] == "delay"
    assert (out / "data" / "text_values.json").is_file()


def test_table5_against_printed(fast_report):
    """omega-bar within 0.5 % (three printed digits, rounded parameters; ERRATA: 0.3 %)."""
    _, res = fast_report
    t5 = next(t for t in res.tables if t.number == 5)
    for row in t5.rows:
        if row["quantity"] == "omega_bar":
            assert abs(row["rel_diff"]) < 5e-3
    # the known shape typos are flagged as explained, not silently passed
    u1 = next(r for r in t5.rows if r["mode"] == 1 and r["quantity"] == "shape x_f")
    assert u1["printed"] == 0.14 and u1["printed_errata"] == 0.41
    assert abs(u1["diff"]) < 0.02


def test_table5_modes_5_6_differences_explained_only_while_the_pair_agrees(monkeypatch):
    # ERRATA u6 explains mode 6's psi-bar; it must not excuse any other entry of
    # modes 5-6 whatever its size (it did: every notable mode 5/6 entry was "explained")
    t = tables.table5(gr.airtrans())
    flags = {(r["mode"], r["quantity"]): r["flag"] for r in t.rows}
    assert flags[(6, "shape psi")] == "explained"
    assert [k for k, v in flags.items() if v == "notable"] == []
    import copy

    rv = copy.deepcopy(tables.report_values())
    m5 = next(m for m in rv["table5"]["modes"] if m["mode"] == 5)
    m5["shape"][1] = m5["shape_errata"][1] = 0.9        # x_r: 0.07 printed -> 0.9
    monkeypatch.setattr(tables, "report_values", lambda: rv)
    t = tables.table5(gr.airtrans())
    flags = {(r["mode"], r["quantity"]): r["flag"] for r in t.rows}
    assert flags[(5, "shape x_r")] == "notable"
    assert flags[(6, "shape psi")] == "explained"  # ERRATA u6 names this entry itself
    assert "at most 3 deg" in t.notes[1]


def test_tables_6_7_printed_empty_ours_present(fast_report):
    _, res = fast_report
    for n in (6, 7):
        t = next(t for t in res.tables if t.number == n)
        assert all(r["printed"] is None for r in t.rows)
        assert all(isinstance(r["ours"], float) and math.isfinite(r["ours"]) for r in t.rows)
    t7 = next(t for t in res.tables if t.number == 7)
    m = gr.modes(gr.linearize(gr.airtrans(), dof=6))
    z1 = next(r for r in t7.rows if r["dof"] == 6 and r["mode"] == 1 and r["quantity"] == "zeta")
    assert z1["ours"] == pytest.approx(m.damped[0].damping_ratio, rel=1e-12)


def test_no_unexplained_differences(fast_report):
    _, res = fast_report
    assert res.summary["compared"] > 50
    assert res.summary["notable_unexplained"] == 0, res.summary["unexplained_cells"]


def test_index_html_contents(fast_report):
    out, res = fast_report
    page = (out / "index.html").read_text()
    for n in TABLES:
        assert f'id="table{n}"' in page
    for n in FIGURES:
        assert f'id="figure{n}"' in page
    beyond = sum(len(sec["figures"]) for sec in res.beyond)
    assert page.count("data:image/png;base64,") == len(FIGURES) + beyond
    assert 'href="#errata-per-tyre"' in page and 'id="errata-per-tyre"' in page
    assert 'href="#errata-delay"' in page
    assert "Healey" in page and "break points" in page
    # rankings are on the page with the comparison to the report
    for c in res.study.comparison().values():
        assert " &gt; ".join(c["ranking"]) in page
    assert "src=\"http" not in page  # self-contained


def test_figure7_kinematic_zeros(fast_report):
    """At ell = 0, |G| (Figure 7) has near-zeros at (k + 1/2)/tau (ERRATA: G3 = +G1)."""
    out, _ = fast_report
    _, d = _csv(out / "data" / "figure07.csv")
    f, G = d[:, 0], d[:, 1]
    tau = gr.airtrans().tau
    f0 = 0.5 / tau
    near = np.abs(f - f0) < 0.02 * f0
    peak = (f > 1) & (f < 3)
    assert G[near].min() < 0.2 * G[peak].max()
    # the check above also passes with the misprinted delay 2 d2/V; this one does
    # not: at ell = 0, G = G1 (1 + exp(-j w tau)), so |G| / |G1| = 2 |cos(pi f tau)|
    # at every frequency, with tau = 2 d1 / V (Figure 6 has |G1| on the same grid)
    head6, d6 = _csv(out / "data" / "figure06.csv")
    np.testing.assert_array_equal(d6[:, 0], f)
    g1 = d6[:, head6.index("abs_G1_l0in_1_s2")]
    np.testing.assert_allclose(G, g1 * 2 * np.abs(np.cos(np.pi * f * tau)), rtol=1e-9,
                               atol=1e-9 * G.max())


def test_figure6_g3_equals_g1_at_centre(fast_report):
    out, _ = fast_report
    head, d = _csv(out / "data" / "figure06.csv")
    g1 = d[:, head.index("abs_G1_l0in_1_s2")]
    g3 = d[:, head.index("abs_G3_l0in_1_s2")]
    np.testing.assert_allclose(g3, g1, rtol=1e-8)


def test_sensitivity_in_results(fast_report):
    out, _ = fast_report
    r = json.loads((out / "results.json").read_text())
    s = r["sensitivity"]
    assert sorted(r["sensitivity_omega28"]["rankings"]["rms_ratio"]) == sorted(
        s["rankings"]["rms_ratio"])
    assert set(s["rankings"]) >= {"rms_ratio", "db_change", "rms_ratio_normalized"}
    for metric in ("rms_ratio", "db_change"):
        assert sorted(s["rankings"][metric]) == sorted(["K4", "r", "n", "B_w", "C", "C_t",
                                                        "V"])
        assert s["comparison"][metric]["statement"]


def test_measured_overlay_calibrated(fast_report):
    out, res = fast_report
    head, d = _csv(out / "data" / "figure11_measured.csv")
    assert head == ["f_hz", "psd_normalized"]
    f11 = next(fg for fg in res.figures if fg.number == 11)
    assert any("calibrated" in n for n in f11.notes)
    # calibrated: equal to the prediction at 1 Hz (log-log interpolation, 1e-6)
    _, pred = _csv(out / "data" / "figure11.csv")
    at = np.exp(np.interp(0.0, np.log(pred[:, 0]), np.log(pred[:, 1])))
    got = np.exp(np.interp(0.0, np.log(d[:, 0]), np.log(d[:, 1])))
    assert got == pytest.approx(at, rel=1e-6)


def test_cli_bad_measured_file_exit_2(tmp_path):
    bad = tmp_path / "m.csv"
    bad.write_text("a,b\n1,2\n")
    r = subprocess.run([*CLI, "reproduce", "--out",
                        str(tmp_path / "o"), "--fast", "--measured", str(bad)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "unknown header" in r.stderr
    assert not (tmp_path / "o").exists()


def test_sigint_leaves_no_partial_report_and_rerun_completes(tmp_path):
    out = tmp_path / "rep"
    cmd = [*CLI, "reproduce", "--out", str(out), "--fast"]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    deadline = time.monotonic() + 120
    seen = ""
    try:
        while time.monotonic() < deadline:  # wait until it is midway (past the tables)
            line = proc.stderr.readline()
            if not line:
                break
            seen += line
            if "Figure 6" in line:
                proc.send_signal(signal.SIGINT)
                break
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
    assert "Figure 6" in seen, seen
    assert rc != 0
    assert not (out / "index.html").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".rep")]
    # the rerun, with a measured curve that is all zero: it was silently invisible;
    # now one warning line of our own per figure, nothing from the libraries
    meas = tmp_path / "zero.csv"
    meas.write_text("f_hz,psd_m2_s4_per_hz\n" + "".join(
        f"{x!r},0\n" for x in np.logspace(-1, 1.5, 40).tolist()))
    r = subprocess.run(cmd + ["--quiet", "--measured", str(meas)], capture_output=True,
                       text=True, timeout=120, env={**os.environ})
    assert r.returncode == 0, r.stderr
    assert (out / "index.html").is_file()
    assert "index.html" in r.stdout
    lines = r.stderr.splitlines()
    assert len(lines) == 2, lines  # Figures 11 and 12
    assert all(x.startswith("reproduce: warning: Figure 1") and "zero.csv is not visible: "
               "its PSD is zero everywhere" in x for x in lines)
    assert "is not visible" in (out / "index.html").read_text()


def test_a_report_can_be_rerun_into_its_own_directory(fast_report):
    out, _ = fast_report
    assert (out / MARKER).is_file() and outdir.foreign_entry(out) is None
    listed = (out / MARKER).read_text().splitlines()[1:]
    on_disk = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert listed == on_disk  # the manifest is the exact list of the report's files


def test_cli_calibrate_outside_the_predicted_band_is_bad_input(tmp_path):
    # the measured file covers 70 Hz, the prediction stops at 50 Hz: this failed
    # (exit 1) only after the tables and the sensitivity study had been computed
    meas = tmp_path / "m.csv"
    f = np.logspace(-1, 2, 40)
    meas.write_text("f_hz,psd_m2_s4_per_hz\n" + "".join(f"{x!r},1e-3\n" for x in f.tolist()))
    r = subprocess.run([*CLI, "reproduce", "--out", str(tmp_path / "o"), "--fast", "--measured",
                        str(meas), "--calibrate-at", "70"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "--calibrate-at: 70 Hz lies outside the predicted spectra" in r.stderr
    assert "Table 1" not in r.stderr and not (tmp_path / "o").exists()


def test_no_report_function_is_named_figure5():
    # gr.figure5 computes the step histories; the report's drawing is figure5_panel
    from guideride.report import figures

    assert not hasattr(figures, "figure5") and callable(figures.figure5_panel)
    assert gr.figure5.__module__.startswith("guideride.analysis.timedomain")


def test_one_line_reprs(fast_report):
    out, res = fast_report
    r = repr(res)
    assert "\n" not in r and r.startswith(f"Reproduction {str(out)!r}: 18 figures, 8 tables")
    assert repr(res.tables[0]).startswith("Table 1 ") and "rows" in repr(res.tables[0])
    assert repr(res.figures[0]) == "Figure 2 'Guidewheel spring K1 (assumed law)': figure02.csv"


def test_beyond_the_report_sections_of_this_installation(fast_report):
    # the comfort and stability engineers' sections, when present
    out, res = fast_report
    r = json.loads((out / "results.json").read_text())
    page = (out / "index.html").read_text()
    assert 'id="beyond"' in page
    for sec in res.beyond:
        assert sec["id"] in r["beyond"]
        if not sec["skipped"]:
            assert (out / sec["data_file"]).is_file()
            for fg in sec["figures"]:
                assert (out / fg["file"]).read_bytes()[:4] == b"\x89PNG"
            assert f'id="beyond-{sec["id"]}"' in page
