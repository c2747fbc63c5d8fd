"""A model file as a vehicle: every analysis from its table and its laws.

An exported configuration read back as a model file's vehicle gives the same matrices,
laws, steady curve and time history as the configuration itself; a custom layout (the
worked example of docs/vehicles.md) runs through every command that takes a vehicle;
the refusals name the file, the entry and what is allowed.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import bad, run

from guideride.analysis.curve_steady import steady_state
from guideride.analysis.timedomain import profiles as pr
from guideride.analysis.timedomain.table_run import simulate_table
from guideride.errors import ParameterError, ParameterFileError
from guideride.model.bogie import bogie_curve_terms, bogie_table
from guideride.model.equations import NonlinearModel, linearize
from guideride.model.laws import table_nonlinear_laws
from guideride.model.model_export import dumps_model
from guideride.model.model_file import loads_model, loads_model_laws
from guideride.model.model_vehicle import load_model_vehicle, model_vehicle, table_curve_terms
from guideride.model.table import element_table
from guideride.vehicle.configurations import generic_bogie_centre, generic_bogie_side
from guideride.vehicle.law_tables import with_law_parameters
from guideride.vehicle.parameters import load_parameters

DOCS = Path(__file__).resolve().parent.parent / "docs"


def _beam_car() -> str:
    text = (DOCS / "vehicles.md").read_text(encoding="utf-8")
    return re.search(r"```toml\n(# examples/beam-car\.toml.*?)```", text, re.S).group(1)


def test_the_worked_example_is_the_examples_file():
    got = (DOCS.parent / "examples" / "beam-car.toml").read_text(encoding="utf-8")
    assert got == _beam_car()


def _nonlinear_side():
    """The made-up bogie-side vehicle with every optional law on: saturating tyres with
    relaxation, guidewheel dampers and the secondary bump stop."""
    p = generic_bogie_side().replace(c_g="3 kN*s/m", sy_clearance="25 mm",
                                     k_sy_stop="2 MN/m")
    return with_law_parameters(p, tyre={"model": "saturating", "relaxation_length": "0.4 m"},
                               guidewheel={"preload": "2 kN", "stroke": "30 mm"})


@pytest.fixture(scope="module")
def side():
    p = _nonlinear_side()
    return p, model_vehicle(dumps_model(p), name="side.toml")


def test_export_reads_back_identical_matrices_and_laws(side):
    p, v = side
    a, b = linearize(p), linearize(v)
    for name in ("M", "C", "K", "G", "A", "B", "c_y"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    want = table_nonlinear_laws(p, element_table(p))
    got = loads_model_laws(dumps_model(p))
    assert set(want) == {"k_g", "c_axle", "c_t_axle", "k_sy"}
    for k, law in want.items():
        assert got[k] == law, k  # every parameter of the law, exactly
    assert table_nonlinear_laws(v, v.table) == want
    assert v.table.contact_gate == element_table(p).contact_gate


@pytest.mark.parametrize("make", [generic_bogie_side, generic_bogie_centre])
def test_table_curve_terms_are_the_bogie_geometry(make):
    for p in (make(), make().replace(c_g=2e3)):  # the wheels' dampers see no rate
        _same_curve_terms(p)


def _same_curve_terms(p):
    t = bogie_table(p)
    for R, cant in ((100.0, 0.0), (-60.0, 0.05), (float("inf"), 0.02)):
        f, off = table_curve_terms(t, p.V, R, cant)
        f2, off2 = bogie_curve_terms(p, t, R, cant)
        np.testing.assert_allclose(off, off2, rtol=0, atol=1e-15)
        np.testing.assert_allclose(f, f2, rtol=1e-15, atol=0)
        if np.isfinite(R):
            assert np.max(np.abs(off)) > 1e-3  # the test can fail


def test_steady_curve_and_time_history_are_the_configurations(side):
    p, v = side
    for model in ("linear", "nonlinear"):
        a = steady_state(p, 80.0, 0.03, model=model)
        b = steady_state(v, 80.0, 0.03, model=model)
        assert b.passenger_acceleration == pytest.approx(a.passenger_acceleration,
                                                         rel=1e-9, abs=1e-12)
        assert b.roll == pytest.approx(a.roll, rel=1e-9)
    prof = pr.bump(0.01, 3.0, walls="left")
    a = simulate_table(p, prof, duration=0.5)
    b = simulate_table(v, prof, duration=0.5)
    np.testing.assert_allclose(b.y, a.y, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.guidewheel_force, a.guidewheel_force, rtol=1e-9, atol=1e-6)
    assert b.wheel_names == a.wheel_names and len(b.wheel_names) == 8
    assert a.states.shape[0] == b.states.shape[0]


def test_the_model_vehicle_is_its_parameters(side):
    _, v = side
    w = v.replace(V="20 m/s", ell="2 m")
    assert (w.V, w.ell) == (20.0, 2.0)
    # the slip rows are written with V: the table follows the new speed
    i = w.table.names.index("c_axle_1f")
    assert w.table.a_v[i, w.table.coordinates.index("y_1")] == pytest.approx(1 / 20.0)
    with pytest.raises(ParameterError, match="not a parameter of the model file"):
        v.replace(wheelbase=3.0)
    with pytest.raises(ParameterError, match="k_g.*dimension"):
        v.replace(k_g="3 m")


def test_a_custom_layout_runs_through_the_analyses(tmp_path):
    v = model_vehicle(_beam_car(), name="beam-car.toml")
    t = v.table
    assert t.coordinates == ("y", "psi") and t.inputs == ("u1", "u2")
    assert v.spec.beam and v.reach == 3.0
    lin = linearize(v)
    assert np.all(lin.poles().real < 0)
    # on a curve the rigid car's chord sits kappa d^2 / 2 inside the arc, less the
    # guidewheels' deflection under the demand M V^2 / R and the tyres' lateral force
    # (slips kappa a - psi and -kappa a - psi: 2 c_axle psi) shared by four wheels
    st = steady_state(v, 80.0, model="linear")
    kappa, psi = 1 / 80.0, st.coordinates["psi"]
    assert st.coordinates["y"] == pytest.approx(
        0.5 * kappa * 9.0 + (2 * 2.4e5 * psi - 9000 * 100 * kappa) / 4.8e6, rel=1e-12)
    assert st.passenger_acceleration == pytest.approx(100 * kappa, rel=1e-12)
    # its laws: the guidewheels lose contact on a large bump, not on a small one
    laws = NonlinearModel(v, "nonlinear").laws
    assert type(laws["k_g"]).__name__ == "GuidewheelLaw"
    assert laws["c_axle"].relaxation_length == 0.4
    small = simulate_table(v, pr.bump(0.002, 5.0, walls="left"), duration=1.0)
    large = simulate_table(v, pr.bump(0.02, 5.0, walls="left"), duration=1.0)
    assert not small.contact_lost and large.contact_lost
    # the export of the model's vehicle reads back to the same table and laws
    again = model_vehicle(dumps_model(v.replace(V="12 m/s")))
    assert np.array_equal(again.table.a_v, v.replace(V="12 m/s").table.a_v)
    assert again.model_laws == v.model_laws


COMMANDS = [
    ("modes", "--json"),
    ("frf", "--freq", "0.5,2", "--json"),
    ("spectrum", "--roughness", "airtrans-800ft", "--band", "0.5:20:20", "--json"),
    ("comfort", "--roughness", "airtrans-800ft", "--json"),
    ("stability", "--json"),
    ("route", "--steady", "--radius", "80", "--slip", "complete", "--json"),
    ("route", "--steady", "--radius", "80", "--slip", "complete", "--model", "nonlinear",
     "--json"),
    ("simulate", "--input", "bump", "--amplitude", "2mm", "--duration", "0.5", "--json"),
]


@pytest.fixture
def files(tmp_path):
    (tmp_path / "beam-car.toml").write_text(_beam_car(), encoding="utf-8")
    (tmp_path / "beam-car-vehicle.toml").write_text('model = "beam-car.toml"\n',
                                                     encoding="utf-8")
    (tmp_path / "side.toml").write_text(dumps_model(_nonlinear_side()), encoding="utf-8")
    (tmp_path / "side-vehicle.toml").write_text('model = "side.toml"\n', encoding="utf-8")
    return tmp_path


@pytest.mark.parametrize("argv", COMMANDS, ids=lambda a: " ".join(a[:2]))
def test_every_command_takes_a_model_files_vehicle(capsys, files, argv):
    rc, out, err = run(capsys, *argv, "--params", str(files / "beam-car-vehicle.toml"))
    assert rc == 0, err
    assert json.loads(out)


def test_commands_give_the_configurations_numbers(capsys, files):
    """The exported configuration as a model file's vehicle: the same JSON numbers."""
    from guideride.vehicle.parameters import dumps_toml

    (files / "side-params.toml").write_text(dumps_toml(_nonlinear_side()), encoding="utf-8")
    for argv in (COMMANDS[0], COMMANDS[1], COMMANDS[6], COMMANDS[7]):
        got = []
        for f in ("side-params.toml", "side-vehicle.toml"):
            rc, out, err = run(capsys, *argv, "--params", str(files / f))
            assert rc == 0, err
            got.append(json.loads(out))
        a, b = (_numbers(d) for d in got)
        assert len(a) == len(b) and len(a) > 4, argv
        np.testing.assert_allclose(b, a, rtol=1e-8, atol=1e-10, err_msg=" ".join(argv))


def _numbers(d) -> list[float]:
    """The JSON's numbers (labels, names and configurations left out, and the
    normalized frequencies: a model file's w* is its own, not the bogie's)."""
    if isinstance(d, dict):
        return [x for k in sorted(d) if k not in ("vehicle", "configuration")
                and not k.endswith("_bar") for x in _numbers(d[k])]
    if isinstance(d, list):
        return [x for v in d for x in _numbers(v)]
    return [float(d)] if isinstance(d, int | float) and not isinstance(d, bool) else []


def test_vehicle_file_with_a_model_changes_its_parameters(files):
    f = files / "v.toml"
    f.write_text('model = "beam-car.toml"\n[vehicle]\nV = "12 m/s"\nk_g = "2 MN/m"\n',
                 encoding="utf-8")
    v = load_parameters(f)
    assert v.V == 12.0 and v.table.law_gains()["k_g"] == 2e6
    assert load_model_vehicle(files / "beam-car.toml").V == 10.0


@pytest.mark.parametrize(("change", "match"), [
    (('type = "guidewheel"', 'type = "spring"'),
     r"beam-car\.toml: \[law\.k_g\], key 'type': 'spring' is not a law type; allowed: "
     "linear, guidewheel, tyre"),
    (("[law.c_axle]", "[law.c_tyre]"),
     r"\[law\.c_tyre\]: 'c_tyre' is not a law group of the elements \(the groups: k_g, "
     "c_axle\\)"),
    (('stroke = "15 mm"', 'stroke = "15 kg"'),
     r"\[law\.k_g\], key 'stroke': '15 kg' has dimension \[mass\]; allowed: \[length\]"),
    (('stroke = "15 mm"\n', ""), r"\[law\.k_g\]: key 'stroke' missing; a guidewheel law "
                                  "needs"),
    (('V = "10 m/s"\n', ""), r"beam-car\.toml: element 'c_axle_f' \(entry 5\), key "
                             r"'z_dot\.y': names 'V', which is not a parameter"),
    (('V = "10 m/s"\n', 'V = "-10 m/s"\n'), r"beam-car\.toml: \[parameters\]: V must be a "
                                         "speed > 0 m/s"),
    (("[output]", "[outputs]"), r"top level key 'outputs'.*allowed: model, parameters"),
    (('relaxation_length = "0.4 m"', 'relaxation_length = "-0.4 m"'),
     r"\[law\.c_axle\]: relaxation_length: must be finite and >= 0"),
])
def test_refusals_name_the_file_the_entry_and_what_is_allowed(capsys, files, change, match):
    f = files / "beam-car.toml"
    text = f.read_text(encoding="utf-8")
    assert change[0] in text
    f.write_text(text.replace(change[0], change[1], 1), encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(files / "beam-car-vehicle.toml"))
    assert re.search(match, err), err
    with pytest.raises(ParameterFileError):
        load_model_vehicle(f)


def test_vehicle_file_refusals(capsys, files):
    f = files / "v.toml"
    f.write_text('model = "beam-car.toml"\n[tyre]\nmodel = "saturating"\n', encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert "v.toml: 'tyre' does not apply with model = 'beam-car.toml'" in err
    assert "allowed beside model: [vehicle]" in err
    f.write_text('model = "none.toml"\n', encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert "none.toml: cannot read the model file" in err
    f.write_text('model = "beam-car.toml"\n[vehicle]\nwheelbase = 3\n', encoding="utf-8")
    err = bad(capsys, "modes", "--params", str(f))
    assert "wheelbase: not a parameter of the model file" in err
    err = bad(capsys, "vehicle", "--params", str(files / "beam-car-vehicle.toml"),
              "--sketch", str(files / "s.png"))
    assert "--sketch: a model file's vehicle has no geometry" in err


def test_gated_damper_in_a_model_file():
    text = dumps_model(generic_bogie_side().replace(c_g=2e3))
    assert 'contact = "k_g_1l"' in text
    t = loads_model(text)
    assert t.gate_pairs()[0] == (t.names.index("c_g_1l"), t.names.index("k_g_1l"))
    bad_text = text.replace('contact = "k_g_1l"', 'contact = "c_g_1r"', 1)
    with pytest.raises(ParameterFileError, match="key 'contact'"):
        loads_model(bad_text)
    no_law = text.split("[law.k_g]")[0]  # no guidewheel law: nothing has a contact
    with pytest.raises(ParameterFileError, match="no \\[law.k_g\\] of type guidewheel"):
        loads_model(no_law)


def test_params_writes_a_vehicle_file_that_reads_back(capsys, files):
    rc, out, err = run(capsys, "params", "--params", str(files / "beam-car-vehicle.toml"),
                       "--speed", "12 m/s")
    assert rc == 0, err
    f = files / "resolved.toml"
    f.write_text(out, encoding="utf-8")
    v = load_parameters(f)
    assert v.V == 12.0 and v.table.names == load_model_vehicle(files / "beam-car.toml").table.names


@pytest.mark.parametrize("argv", [
    ("route", "examples/route_airport_loop.toml"), ("nondim",),
    ("comfort", "--roughness", "airtrans-800ft", "--map"), ("modes", "--dof", "4")])
def test_what_cannot_apply_names_the_model_configuration(capsys, files, argv):
    root = Path(__file__).resolve().parent.parent
    argv = tuple(str(root / a) if a.endswith(".toml") else a for a in argv)
    err = bad(capsys, *argv, "--params", str(files / "beam-car-vehicle.toml"))
    assert "'model'" in err


def test_vehicle_export_writes_the_laws_of_the_law_tables(capsys, tmp_path):
    """guideride vehicle --export: the [guidewheel] and [tyre] tables and the bump stop
    become [law.<group>] tables that read back to the identical laws."""
    from guideride.vehicle.parameters import dumps_toml

    p = _nonlinear_side()
    f = tmp_path / "v.toml"
    f.write_text(dumps_toml(p), encoding="utf-8")
    rc, out, err = run(capsys, "vehicle", "--params", str(f), "--export",
                       str(tmp_path / "m.toml"))
    assert rc == 0, err
    text = (tmp_path / "m.toml").read_text(encoding="utf-8")
    assert 'type = "bump_stop"' in text and 'model = "saturating"' in text
    got = loads_model_laws(text)
    want = table_nonlinear_laws(load_parameters(f), element_table(load_parameters(f)))
    assert {k: got[k] for k in want} == want
    assert got["k_sy"].free_travel == 0.025 and got["c_axle"].relaxation_length == 0.4


def test_the_steady_roll_is_the_roll_coordinate_of_any_name():
    text = re.sub(r"\bphi_c\b", "body_roll", dumps_model(generic_bogie_side()))
    v = model_vehicle(text)
    assert "body_roll" in v.table.coordinates and v.roll
    a, b = steady_state(generic_bogie_side(), 100.0), steady_state(v, 100.0)
    assert b.roll == pytest.approx(a.roll, rel=1e-9) and b.roll < 0


def test_a_model_file_given_as_a_vehicle_file_says_how_to_use_it(capsys):
    # it said "unknown table or key 'parameters'", listing the vehicle file's keys
    from pathlib import Path

    from cli_helpers import bad

    model = Path(__file__).resolve().parent.parent / "examples" / "beam-car.toml"
    err = bad(capsys, "stability", "--params", str(model))
    assert "this is a model file" in err and 'model = "beam-car.toml"' in err, err
    assert "unknown table or key" not in err
