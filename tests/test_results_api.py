"""Every public result class has a one-line repr, to_xarray and plot, or says why not.

A class counts as a result when a public module defines it and it has ``to_dict``,
``to_xarray`` or ``plot``. The exceptions are listed with what they lack and why; a
class that gains the missing method fails the test until its exception goes.
"""

import importlib
import inspect
import pkgutil

import numpy as np
import pytest

import guideride as gr

API = ("__repr__", "to_xarray", "plot")

#: class -> (what it lacks, why)
EXCEPTIONS = {
    "guideride.vehicle.configurations.ConfigurationParameters": (
        {"to_xarray", "plot"}, "an input (a bogie layout's vehicle), not a result"),
    "guideride.model.model_vehicle.ModelVehicle": (
        {"to_xarray", "plot"}, "an input (a model file's vehicle), not a result"),
    "guideride.comfort.curve_transition.CurveTransitionComfort": (
        {"to_xarray", "plot"}, "a few numbers of one curve transition (to_dict), not a "
                               "history"),
    "guideride.analysis.curve_steady.SteadyState": (
        {"plot"}, "one state of a constant curve: its numbers are the result (route --steady "
                  "prints them); a route's run draws the curve"),
    "guideride.guideway.ensemble.TableMemberSummary": (
        {"to_xarray", "plot"}, "one member's summary of a RouteEnsemble (a table layout's "
                               "route), whose to_xarray and plot hold every member"),
    "guideride.guideway.summary.RouteSummary": (
        {"plot"}, "the summary of a RouteResult, whose plot draws the run"),
    "guideride.analysis.measured.MeasuredSpectrum": (
        {"to_xarray", "plot"}, "an input (a measured PSD to compare with), not a result"),
    "guideride.analysis.roughness.Roughness": (
        {"to_xarray", "plot"}, "an input (a roughness spectrum model), not a result"),
    "guideride.vehicle.parameters.VehicleParameters": (
        {"to_xarray", "plot"}, "an input (the vehicle), not a result"),
    "guideride.model.nondim.NondimensionalGroups": (
        {"to_xarray", "plot"}, "a few numbers derived from the parameters (to_dict)"),
    "guideride.analysis.modal.DampedMode": (
        {"to_xarray", "plot"}, "one mode of a Modes result, which has both"),
    "guideride.analysis.modal.UndampedMode": (
        {"to_xarray", "plot"}, "one mode of a Modes result, which has both"),
    "guideride.analysis.sidewall.Peak": (
        {"to_xarray", "plot"}, "one peak of a SidewallResponse, which has both"),
    "guideride.analysis.spectra.ThirdOctave": (
        {"to_xarray", "plot"}, "the band table of a Spectrum, which has both"),
    "guideride.analysis.stability.contact_states.ContactState": (
        {"to_xarray", "plot"}, "one state of a ContactStateTable, which has both"),
    "guideride.analysis.stability.contact_tables.TableContactState": (
        {"to_xarray", "plot"}, "one state of a ContactStateTable, which has both"),
    "guideride.analysis.stability.contact_tables.ContactElements": (
        {"to_xarray", "plot"}, "a layout's contact elements (labels -> element names), an "
                               "input of its ContactStateTable, which has both"),
    "guideride.analysis.stability.tracking.Crossing": (
        {"to_xarray", "plot"}, "one stability crossing of an EigenTrack, which has both"),
    "guideride.report.compare.Table": (
        {"to_xarray", "plot"}, "a printed table of the report (text), not a result"),
    "guideride.studies.design.DesignEvaluation": (
        {"plot"}, "a batch of designs for a study's store; the sweep summary draws them"),
    "guideride.studies.store.Store": (
        {"plot"}, "an on-disk Zarr store; `guideride sweep --summary` draws it"),
}


def _public_classes():
    found = {}
    for info in pkgutil.walk_packages(gr.__path__, "guideride."):
        name = info.name
        if any(p.startswith("_") for p in name.split(".")[1:]) or \
                name.startswith(("guideride.cli", "guideride.explorer")):
            continue
        mod = importlib.import_module(name)
        for cname, obj in vars(mod).items():
            if inspect.isclass(obj) and obj.__module__ == name and not cname.startswith("_") \
                    and any(hasattr(obj, a) for a in ("to_dict", "to_xarray", "plot")):
                found[f"{name}.{obj.__qualname__}"] = obj
    return found


CLASSES = _public_classes()


def _lacks(cls) -> set:
    out = {a for a in ("to_xarray", "plot") if not callable(getattr(cls, a, None))}
    if cls.__repr__ is object.__repr__:
        out.add("__repr__")
    return out


def test_the_scan_finds_the_results():
    for name in ("guideride.analysis.timedomain.history.TimeHistory",
                 "guideride.analysis.frequency.FrequencyResponse",
                 "guideride.analysis.modal.Modes", "guideride.guideway.result.RouteResult",
                 "guideride.analysis.curve_steady.SteadyState"):
        assert name in CLASSES


@pytest.mark.parametrize("name", sorted(CLASSES))
def test_result_class_has_repr_to_xarray_and_plot(name):
    lacks = _lacks(CLASSES[name])
    declared, why = EXCEPTIONS.get(name, (set(), ""))
    assert lacks == declared, (f"{name} lacks {sorted(lacks) or 'nothing'}; the exception "
                               f"list says {sorted(declared) or 'nothing'} ({why})")


def test_exceptions_name_existing_classes_and_say_why():
    for name, (missing, why) in EXCEPTIONS.items():
        assert name in CLASSES, name
        assert missing and len(why) > 20


def _route():
    from guideride.guideway import loads_route, run_route

    return run_route(loads_route('''
[speed]
cruise = "25 ft/s"
v_min = "1 m/s"
[run]
jerk_cutoff = "2 Hz"
[[section]]
type = "tangent"
length = "2 m"
[[section]]
type = "tangent"
length = "2 m"
'''), x0=np.zeros(12))


def test_one_line_reprs_and_datasets_of_steady_state_and_route_summary():
    import xarray as xr

    from guideride.analysis.curve_steady import steady_state

    st = steady_state(gr.airtrans(), "150 ft", "2 deg")
    res = _route()
    th = gr.simulate(gr.linearize(gr.airtrans()), gr.profiles.step(0.005), duration=0.05,
                     dt=1e-3)
    for obj in (st, res, res.summary, th, gr.modes(gr.linearize(gr.airtrans()))):
        text = repr(obj)
        assert "\n" not in text and text.startswith(type(obj).__name__)
    ds = st.to_xarray()
    assert isinstance(ds, xr.Dataset)
    d = st.to_dict()
    assert ds["contact_force"].sel(wheel="fl").item() == d["guidewheel_contact_N"]["fl"]
    assert ds["z"].sel(coordinate="theta_f").item() == d["steer_front_rad"]
    assert ds.attrs["speed_m_s"] == d["speed_m_s"]
    sm = res.summary.to_xarray()
    assert sm.sizes["section"] == 2 and sm.sizes["wheel"] == 4
    rows = res.summary.sections
    assert list(sm["s_end"].values) == [r["s_end_m"] for r in rows]
    assert sm["guidewheel_force_max"].sel(wheel="rr").values[1] == \
        rows[1]["guidewheel_force_max_N"]["rr"]
    assert sm.attrs["peak_acceleration_value_m_s2"] == \
        res.summary.peak_acceleration["value_m_s2"]


#: plot methods that still draw themselves: (file, class.method) -> why
DRAWS_INLINE = {
    ("comfort/result.py", "ComfortResult.plot"):
        "the comfort figures were being fixed (blank figures) in parallel; to move next",
    ("comfort/maps.py", "ComfortMap.plot"):
        "the comfort figures were being fixed (blank figures) in parallel; to move next",
}


def _plot_methods():
    import ast
    from pathlib import Path

    src = Path(gr.__file__).parent
    for path in sorted(src.rglob("*.py")):
        rel = path.relative_to(src).as_posix()
        if rel.startswith("plotting/"):
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for cls in [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)]:
            for fn in cls.body:
                if isinstance(fn, ast.FunctionDef) and (fn.name == "plot"
                                                        or fn.name.startswith("plot_")):
                    yield rel, f"{cls.name}.{fn.name}", fn


def test_every_plot_method_is_a_thin_wrapper_over_plotting():
    """One plotting path: a plot method calls a function of guideride.plotting and draws
    nothing itself (no calls on ax, plt or fig)."""
    import ast

    found = set()
    for rel, name, fn in _plot_methods():
        found.add((rel, name))
        from_plotting = {a.asname or a.name for n in ast.walk(fn)
                         if isinstance(n, ast.ImportFrom)
                         and "plotting" in (n.module or "").split(".")  # or plotting.<module>
                         for a in n.names}
        draws = [n for n in ast.walk(fn) if isinstance(n, ast.Call)
                 and isinstance(n.func, ast.Attribute) and isinstance(n.func.value, ast.Name)
                 and n.func.value.id in ("ax", "plt", "fig", "axes")]
        calls = {n.func.id for n in ast.walk(fn) if isinstance(n, ast.Call)
                 and isinstance(n.func, ast.Name)}
        wrapper = not draws and bool(from_plotting & calls)
        if (rel, name) in DRAWS_INLINE:
            assert not wrapper, f"{rel} {name} is a wrapper now: remove its exception"
        else:
            assert wrapper, f"{rel} {name} draws itself; move its figure into plotting/"
    assert ("analysis/modal.py", "Modes.plot") in found
    assert set(DRAWS_INLINE) <= found
