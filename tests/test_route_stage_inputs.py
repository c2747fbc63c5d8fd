"""The route's stage inputs computed in one compiled call per chunk are the numpy
code's, bit for bit: wall inputs (roughness, joints, gaps, switches with flared ends,
bumps, repeated profiles), the speed terms at station stops and the path terms on
curves; a whole run with them writes the same records."""

from pathlib import Path

import numpy as np
import pytest

from guideride._kernels import stage as KS
from guideride.analysis.timedomain import profiles as P
from guideride.guideway import loads_route, run_route
from guideride.guideway import simulate as S
from guideride.guideway.features import OffsetProfile, RampProfile, SumProfile
from guideride.guideway.route_grid import TimeGrid

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "route_airport_loop.toml"

FEATURES = '''
[vehicle]
tyre = { relaxation_length = "0.05 m" }
[speed]
table = [["0 m", "6 m/s"], ["20 m", "8 m/s"], ["50 m", "8 m/s"]]
v_min = "1 m/s"
[[speed.station]]
at = "30 m"
dwell = "0.5 s"
decel = "1 m/s^2"
accel = "1 m/s^2"
[run]
jerk_cutoff = "2 Hz"
[[section]]
type = "tangent"
length = "45 m"
roughness = { left = "airtrans-800ft", right = "airtrans-150ft" }
[[feature]]
type = "joint"
at = "5 m"
step = "0.1 in"
[[feature]]
type = "joint"
at = "9 m"
gap = "0.05 m"
depth = "0.2 in"
wall = "left"
[[feature]]
type = "switch"
at = "12 m"
length = "6 m"
open = "right"
flare = "1 m"
flare_offset = "0.5 in"
[[feature]]
type = "misalignment"
at = "22 m"
length = "2 m"
amplitude = "0.1 in"
wall = "right"
'''


def _setup(route):
    p = S.route_vehicle(route)
    prof = route.speed_profile(start=-p.d1)
    if prof.constant:
        p = p.replace(V=float(prof.v0[0]))
    mdl = S.route_model(p, route.run)
    cm = S.compile_model(mdl)
    kin = prof.kinematics(shift=p.d1)
    align = route.alignment()
    path = None if align.is_straight else S._path_arrays(p, align, prof, mdl)
    wp = route.walls()
    return cm, wp, kin, p.d1, path


def _chunks(cm, wp, kin, d1, dt=1e-4, chunk=20_000):
    T = kin.duration
    n_uni = int(np.ceil(T / dt - 1e-9))
    jumps = S._jumps(wp, kin, d1, T)
    grid = TimeGrid(n_uni, dt, T, 50, jumps)
    for g, _ in grid.chunks(chunk):
        yield g[:-1], 0.5 * (g[:-1] + g[1:]), g[1:]


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


@pytest.mark.parametrize("text", ["example", "features"])
def test_compiled_stage_inputs_are_the_numpy_ones_bitwise(text):
    route = loads_route(EXAMPLE.read_text(), base_dir=EXAMPLE.parent) if text == "example" \
        else loads_route(FEATURES)
    cm, wp, kin, d1, path = _setup(route)
    fast = S._Stager(cm, wp, kin, d1, path)
    slow = S._Stager(cm, wp, kin, d1, path)
    slow.compiled = False
    assert fast.compiled
    n = 0
    for ta, tm, tb in _chunks(cm, wp, kin, d1):
        a = fast.steps(ta, tm, tb)
        b = slow.steps(ta, tm, tb)
        for x, y in zip(a, b, strict=True):
            assert _same(x, y)
        n += ta.size
    assert n > 100_000


def test_compiled_walls_every_profile_kind():
    s = np.r_[np.linspace(-3.0, 12.0, 4001), 2.0, 5.0, 5.5, 7.0, 9.0, 9.05]
    samp = P.SampledProfile(np.linspace(0.0, 4.0, 41), np.sin(np.linspace(0.0, 9.0, 41)) * 1e-3,
                            repeat=True, period=4.5)
    walls = [P.ZeroProfile(), P.StepProfile(0.01, 2.0), P.BumpProfile(0.004, 1.5, 5.5),
             samp, P.SampledProfile([0.0, 3.0, 7.0], [0.0, 0.002, -0.001]),
             samp.scaled(-1.0), OffsetProfile(((5.0, 7.0, 0.03), (9.0, 9.05, -0.01))),
             RampProfile(7.0, 9.0, 0.02),
             SumProfile((samp, P.StepProfile(-0.002, 5.0), OffsetProfile(((5.0, 7.0, 0.03),)),
                         RampProfile(7.0, 9.0, 0.02))), SumProfile(())]
    for w in walls:
        c = KS.compile_wall(w)
        assert c is not None, w
        for side in ("right", "left"):
            ref = w(s, side)
            g = np.zeros(c[0].size, dtype=np.int64)
            got = np.array([KS.wall_at(x, side == "left", *c, g) for x in s])
            assert _same(got, ref), (w, side)


def test_a_profile_without_a_compiled_form_falls_back():
    class Odd(P.Profile):
        def __call__(self, s, side="right"):
            return 1e-3 * np.asarray(s, dtype=float)

    assert KS.compile_wall(Odd()) is None
    assert KS.compile_wall(SumProfile((Odd(), P.ZeroProfile()))) is None


def test_interp1_is_numpys():
    rng = np.random.default_rng(3)
    xp = np.cumsum(rng.uniform(0.01, 1.0, 200))
    fp = rng.normal(size=200)
    x = np.r_[rng.uniform(xp[0] - 5, xp[-1] + 5, 3000), xp, np.nan]
    got = np.array([KS.interp1(v, xp, fp, 0, xp.size) for v in x])
    # with a guess: the previous answer, as the runs search
    j, guessed = 0, []
    for v in x:
        j = KS.locate(v, xp, 0, xp.size, j) if v == v else j
        guessed.append(KS.interp_at(v, j, xp, fp, 0, xp.size))
    ref = np.interp(x, xp, fp)
    assert _same(np.array(guessed)[:-1], ref[:-1])
    assert np.array_equal(np.isnan(got), np.isnan(ref))
    ok = ~np.isnan(ref)
    assert _same(got[ok], ref[ok])


def test_a_run_with_compiled_stage_inputs_writes_the_same_records(tmp_path, monkeypatch):
    route = loads_route(FEATURES.replace('"45 m"', '"25 m"').replace('at = "30 m"', 'at = "15 m"'))
    a = run_route(route, netcdf=tmp_path / "a.nc").to_xarray()
    monkeypatch.setattr(KS, "compile_wall", lambda profile: None)
    b = run_route(route, netcdf=tmp_path / "b.nc").to_xarray()
    assert a.sizes["time"] > 100
    for v in ("a_lat", "F_wheel", "x_m", "psi", "theta_f", "slip_f", "u", "V", "s"):
        assert _same(a[v].values, b[v].values), v


ROUGH_CURVE = FEATURES.split("[[feature]]")[0].replace('"45 m"', '"15 m"') + '''
[[section]]
type = "spiral"
length = "10 m"
[[section]]
type = "arc"
radius = "60 m"
direction = "left"
length = "20 m"
roughness = { left = "airtrans-800ft", right = "airtrans-800ft" }
'''


@pytest.mark.parametrize("text", ["rough", "rough_curve"])
def test_shared_step_ends_are_the_three_stage_inputs_bitwise(text):
    """Walls of roughness only: each step's end inputs are the next step's start ones,
    computed once; the stage inputs are those of three points per step, bit for bit
    (varying speed, a station stop, lagged tyres, and on the curve the path's terms)."""
    route = loads_route(FEATURES.split("[[feature]]")[0] if text == "rough" else ROUGH_CURVE)
    cm, wp, kin, d1, path = _setup(route)
    assert (path is None) == (text == "rough")
    st = S._Stager(cm, wp, kin, d1, path)
    assert st.shared_ends
    calls = []
    real = st._shared
    st._shared = lambda *a: calls.append(1) or real(*a)
    for ta, tm, tb in _chunks(cm, wp, kin, d1):
        got = st.steps(ta, tm, tb)
        st.shared_ends = False
        ref = st.steps(ta, tm, tb)
        st.shared_ends = True
        for a, b in zip(got, ref, strict=True):
            assert _same(a, b)
    assert len(calls) > 1


def test_walls_with_steps_evaluate_each_stage():
    cm, wp, kin, d1, path = _setup(loads_route(FEATURES))
    assert not S._Stager(cm, wp, kin, d1, path).shared_ends
