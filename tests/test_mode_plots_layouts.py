"""The modes in plan view for every layout other than the AIRTRANS (the bogie layouts,
with and without roll, and a model file's vehicle): the bodies, guidewheels and tyres
read off the element table, displaced by each mode's shape, and ``guideride modes
--plot`` / ``--animate`` writing a figure with drawn content."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from cli_helpers import bad, run  # noqa: E402
from PIL import Image  # noqa: E402

import guideride as gr  # noqa: E402
from guideride.analysis.mode_plan import (  # noqa: E402
    PlanGeometry,
    TablePlanGeometry,
    animate_mode_plan,
    mode_panels,
    plot_mode_plan,
    table_plan,
    table_plan_lines,
)
from guideride.errors import ParameterError  # noqa: E402
from guideride.model.table import element_table  # noqa: E402
from guideride.vehicle.configurations import (  # noqa: E402
    ConfigurationParameters,
    generic_bogie_centre,
    generic_bogie_side,
)

ROOT = Path(__file__).resolve().parent.parent
G = TablePlanGeometry()
SIDE, CENTRE = generic_bogie_side(), generic_bogie_centre()
NO_ROLL = ConfigurationParameters("bogie-side", False, {
    k: v for k, v in SIDE.to_dict().items() if k not in ("I_roll", "h", "k_phi", "c_phi",
                                                         "z_s")})


def _z(table, **kw):
    z = np.zeros(table.n)
    for name, v in kw.items():
        z[table.coordinates.index(name)] = v
    return z


def _not_blank(png: bytes) -> None:
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    img = plt.imread(io.BytesIO(png))
    assert float(img[..., :3].std()) > 0.02  # drawn content, not a blank page


def test_the_bodies_wheels_and_tyres_are_read_off_the_table():
    t = element_table(SIDE)
    plan = table_plan(t)
    assert [(b[0], b[3]) for b in plan.bodies] == [("y_c", 0.0), ("y_1", SIDE.l),
                                                   ("y_2", -SIDE.l)]
    assert plan.bodies[plan.main][0] == "y_c" and plan.roll == ("phi_c",)
    assert not plan.beam
    # the guidewheels at the table's input stations, one on each wall per station
    wheels = sorted((round(x, 9), round(y0, 9)) for _, _, _, x, y0, _ in plan.wheels)
    stations = sorted(round(float(s), 9) for s in t.input_stations)
    assert [x for x, _ in wheels] == stations
    y_wheel = G.wall_half_width - G.wheel_radius
    assert sorted({y for _, y in wheels}) == pytest.approx([-y_wheel, y_wheel])
    # one tyre per axle, at the bogie centres +- a
    assert sorted(round(x, 9) for *_, x, _ in plan.tyres) == pytest.approx(
        sorted(s * SIDE.l + d * SIDE.a for s in (1, -1) for d in (1, -1)))
    # the carbody spans every element station; a bogie frame its own elements'
    _, _, _, _, reach, _ = plan.bodies[0]
    assert reach == pytest.approx(SIDE.l + SIDE.g_w + G.body_overhang)
    assert plan.bodies[1][4] == pytest.approx(SIDE.g_w + G.frame_overhang)


def test_on_the_centre_beam_both_wheels_of_a_station_clamp_the_beam():
    plan = table_plan(element_table(CENTRE))
    assert plan.beam
    y = sorted({round(y0, 9) for *_, y0, _ in plan.wheels})
    assert y == pytest.approx([-(G.beam_half_width + G.wheel_radius),
                               G.beam_half_width + G.wheel_radius])


def test_a_bogie_displacement_moves_that_bogie_its_wheels_and_tyres_only():
    t = element_table(SIDE)
    plan = table_plan(t)
    still, moved = table_plan_lines(t, plan, _z(t)), table_plan_lines(t, plan, _z(t, y_1=0.1))
    np.testing.assert_allclose(moved["frame_y_1"][1] - still["frame_y_1"][1], 0.1)
    np.testing.assert_array_equal(moved["frame_y_2"][1], still["frame_y_2"][1])
    np.testing.assert_array_equal(moved["body"][1], still["body"][1])
    dy = moved["guidewheels"][1] - still["guidewheels"][1]
    front = still["guidewheels"][0] > 0
    np.testing.assert_allclose(dy[front], 0.1)
    np.testing.assert_allclose(dy[~front], 0.0)
    for name, _, owner, _, _ in plan.tyres:
        d = moved[f"tyre_{name}l"][1] - still[f"tyre_{name}l"][1]
        np.testing.assert_allclose(d, 0.1 if plan.bodies[owner][0] == "y_1" else 0.0)


def test_a_bogie_yaw_turns_its_wheels_about_its_centre_and_heads_its_tyres():
    t = element_table(CENTRE)
    plan = table_plan(t)
    psi = 0.01
    still, moved = table_plan_lines(t, plan, _z(t)), table_plan_lines(t, plan, _z(t, psi_2=psi))
    x = still["guidewheels"][0]
    dy = moved["guidewheels"][1] - still["guidewheels"][1]
    rear = x < 0
    np.testing.assert_allclose(dy[rear], (x[rear] + CENTRE.l) * psi, atol=1e-15)
    np.testing.assert_allclose(dy[~rear], 0.0)
    for name, _, owner, _, _ in plan.tyres:
        tx, ty = moved[f"tyre_{name}r"]
        slope = (ty[1] - ty[0]) / (tx[1] - tx[0])
        assert slope == pytest.approx(psi if plan.bodies[owner][0] == "y_2" else 0.0)


@pytest.mark.parametrize("params", [SIDE, CENTRE, NO_ROLL], ids=["side", "centre", "no-roll"])
def test_each_mode_is_drawn_at_the_amplitude_and_roll_is_in_the_title(params):
    lin = gr.linearize(params)
    m = gr.modes(lin)
    panels, layout = mode_panels(lin, amplitude=0.25)
    assert len(panels) == len(m.undamped) == lin.n
    for (title, still, moved), u in zip(panels, m.undamped, strict=True):
        big = max(float(np.max(np.abs(moved[k][1] - still[k][1]), initial=0.0))
                  for k in still)
        assert big == pytest.approx(0.25)
        assert title.startswith(f"mode {u.mode}: ")
        assert ("roll phi_c" in title) == params.roll
    if params.roll:  # mode 3 of the preset is the carbody's roll
        roll_mode = max(m.undamped, key=lambda u: abs(u.shape["phi_c"]))
        title = panels[roll_mode.mode - 1][0]
        assert f"roll phi_c {roll_mode.shape['phi_c']:+.2f}" in title
    assert (layout["beam"] is not None) == (params is CENTRE)
    assert (layout["walls"] is None) == (params is CENTRE)


def test_the_wrong_geometry_for_the_layout_is_refused():
    with pytest.raises(ParameterError, match="geometry: must be a TablePlanGeometry"):
        mode_panels(gr.linearize(SIDE), geometry=PlanGeometry())
    with pytest.raises(ParameterError, match="geometry: must be a PlanGeometry"):
        mode_panels(gr.linearize(gr.airtrans()), geometry=G)
    with pytest.raises(ParameterError, match="amplitude"):
        mode_panels(gr.linearize(SIDE), amplitude=float("nan"))


def test_the_figure_of_a_bogie_layout_is_drawn(tmp_path):
    out = tmp_path / "modes.png"
    fig = plot_mode_plan(gr.linearize(CENTRE), out)
    assert len(fig.axes) == 7
    _not_blank(out.read_bytes())


def test_the_animation_of_a_bogie_layout_has_its_frames(tmp_path):
    out = animate_mode_plan(gr.linearize(NO_ROLL), tmp_path / "m.gif", frames=4)
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 4
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("L"), dtype=float))
    assert all(f.std() > 5 for f in frames)  # drawn
    assert np.abs(frames[1] - frames[0]).max() > 0  # the vehicles move


@pytest.mark.parametrize("preset", ["generic-bogie-side", "generic-bogie-centre"])
def test_cli_modes_plot_of_a_bogie_layout(capsys, tmp_path, preset):
    # the bogie layouts used to be refused: "--plot applies only to configuration
    # 'airtrans' so far"
    out = tmp_path / "modes.png"
    rc, text, err = run(capsys, "modes", "--preset", preset, "--plot", str(out))
    assert rc == 0, err
    _not_blank(out.read_bytes())


def test_cli_modes_of_a_model_file_vehicle_plot_and_animate(capsys, tmp_path):
    png, gif = tmp_path / "m.png", tmp_path / "m.gif"
    rc, text, err = run(capsys, "modes", "--params", str(ROOT / "examples" /
                                                         "beam-car-vehicle.toml"),
                        "--plot", str(png), "--animate", str(gif))
    assert rc == 0, err
    _not_blank(png.read_bytes())
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames == 24


@pytest.mark.parametrize(("option", "name", "match"), [
    ("--plot", "m.txt", "--plot"),
    ("--animate", "m.avi", "--animate"),
])
def test_cli_a_bad_figure_file_of_a_bogie_layout_exits_2_in_one_line(capsys, tmp_path,
                                                                     monkeypatch, option,
                                                                     name, match):
    monkeypatch.chdir(tmp_path)
    err = bad(capsys, "modes", "--preset", "generic-bogie-side", option, name)
    assert match in err and name in err, err
    assert list(tmp_path.iterdir()) == []


def test_a_model_file_of_the_airtrans_steers_its_tyres_by_theta(tmp_path):
    # the report's slip theta - x_m'/V has the opposite sign to the bogies' slip: the
    # tyres turn by +theta, and the steer's torque element (which acts on theta alone)
    # is the same axle's tyre, not a second one
    from guideride.model.model_export import dumps_model
    from guideride.model.model_vehicle import model_vehicle

    mv = model_vehicle(dumps_model(gr.airtrans()))
    t = mv.table
    plan = table_plan(t)
    assert len(plan.tyres) == 2
    assert [plan.bodies[k][0] for _, _, k, _, _ in plan.tyres] == ["x_m", "x_m"]
    moved = table_plan_lines(t, plan, _z(t, theta_f=0.1))
    front = [n for n, _, _, x, _ in plan.tyres if x > 0][0]
    tx, ty = moved[f"tyre_{front}l"]
    assert (ty[1] - ty[0]) / (tx[1] - tx[0]) == pytest.approx(0.1)
