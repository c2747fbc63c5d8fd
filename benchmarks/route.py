"""Benchmark: a 3 km route at 10 m/s with roughness, nonlinear, dt = 1e-4 s, 200 Hz.

* Ours: :func:`guideride.guideway.run_route` on a 3 km tangent with the
  ``airtrans-800ft`` roughness on both walls (independent realisations), the
  nonlinear laws, dt = 1e-4 s (3e6 RK4 steps), outputs streamed to NetCDF at
  200 Hz. End to end: the wall profiles' synthesis, the speed profile, the
  integration and the output (``run_route`` from the loaded route to the closed
  file), not compilation (a warm-up run loads the cached kernels first).
* Baseline in the same run: the same measurement on the code of an earlier
  commit (``--baseline``, default :data:`BASELINE`, today's main before the
  compiled stage inputs), checked out with ``git worktree add --detach`` under
  ``/tmp`` and imported through ``PYTHONPATH`` in a subprocess. Ours runs in a
  subprocess too, so both are measured the same way; the runs alternate (ours,
  baseline, ours, ...), median of ``--runs`` (3) each.
* ``flops_per_step``: the floating-point operations of one RK4 step counted from
  the model's sizes (:func:`flops_per_step`: the non-zeros of the element table's
  argument rows and force distribution, the laws' break points, tanh terms and lags,
  four right-hand sides and the RK4 updates), and the fraction of a scalar peak of
  2 flops per cycle (one FMA) at the CPU's clock that the measured time reaches.
* Ensemble: ``--ensemble`` (100) roughness seeds of the same route (length
  ``--ensemble-length``, default the route's) in one
  :func:`guideride.guideway.run_ensemble` call on all cores, when this tree has it.

The machine these numbers come from is often shared: the load average at the start
and the end is printed with them, and the process CPU times (``cpu_us_per_step``)
beside the wall-clock ones.

Measured on the shared 2-core machine (defaults: 3 km, 3 runs each, alternating; the
unrolled kernel, shared step ends and the prefetching thread, 90f3599, against 796e5a0),
load 3.4 at the start and 7.2 at the end: median 2.97 s wall = **0.99 us/step** (runs
2.69, 3.04, 2.97 s) against 5.84, CPU 0.80 us/step against 4.05; 1168 flops/step, so
1.18 GFLOP/s of wall clock, 24 % of a 2.45 GHz core's scalar FMA peak; peak 300 MB.
Rerun at load 1.9 (fc7f288, ``--ensemble 0``): median 1.70 s = 0.56 us/step wall (runs
1.70, 1.78, 1.05 s), CPU 0.55, against 2.94 / 2.86: 42 % of the scalar peak.
The records are the baseline's bit for bit (a 600 m run's NetCDF compared).
100 seeds x 300 m on 2 workers: 69 s (2.29 us per member-step of wall clock at load
7); 100 seeds x 3 km on 2 workers: 331 s at load 6.4-6.7 (1.10 us per member-step).
Earlier (f157fe4, load 5-7): 5.05 us/step wall, 2.41 CPU; 100 seeds x 3 km 1755 s.
``kernel_us_per_step`` is the compiled RK4's own time (``simulate._k.rk4``, every
version has it), ``outside_kernel_us_per_step`` the rest of the run. Since the next
chunk's stage inputs are computed in a thread during the RK4, the process CPU time
of the kernel's calls (``kernel_cpu_us_per_step``) holds that thread's time too, and
a loaded machine stretches the kernel's wall clock with it.
The last line printed is one JSON object with
``seconds``, ``simulated_s``, ``steps``, ``us_per_step``, ``flops_per_step``,
``peak_mb``, ``baseline_us_per_step`` and the ensemble's ``ensemble_seconds``.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The commit whose code is the baseline: main before the compiled stage inputs.
BASELINE = "796e5a0bac2e5c2a151eb6216026143b0cd5d903"

ROOT = Path(__file__).resolve().parents[1]

ROUTE = '''
name = "benchmark {L}"
[speed]
cruise = "10 m/s"
v_min = "1 m/s"
[run]
dt = "1e-4 s"
output_rate = "200 Hz"
jerk_cutoff = "2 Hz"
passengers = ["48 in"]
seed = 1
[[section]]
type = "tangent"
length = "{L}"
roughness = {{ left = "airtrans-800ft", right = "airtrans-800ft" }}
'''

# One measurement, run in a subprocess with the tree under test on PYTHONPATH; it uses
# only what every version of the package has (loads_route, run_route).
_ONE = r'''
import json, os, resource, sys, tempfile, time
from pathlib import Path
from guideride.guideway import loads_route, run_route
route_text, length = sys.argv[1], sys.argv[2]
tmp = Path(tempfile.mkdtemp(prefix="guideride-bench-"))
# loads the kernels: a full chunk of steps (60 m), so the unrolled one too
run_route(loads_route(route_text.format(L="60 m")), netcdf=tmp / "w.nc")
route = loads_route(route_text.format(L=length))
# the compiled RK4's own time: every version's run_route calls simulate._k.rk4 per chunk
import guideride.guideway.simulate as _S
_kern = [0.0, 0.0]
_rk4 = _S._k.rk4
def _timed(*a):
    w0, p0 = time.perf_counter(), time.process_time()
    try:
        return _rk4(*a)
    finally:
        _kern[0] += time.perf_counter() - w0
        _kern[1] += time.process_time() - p0
_S._k.rk4 = _timed
t0 = time.perf_counter()
c0 = time.process_time()
res = run_route(route, netcdf=tmp / "route.nc")
secs = time.perf_counter() - t0
cpu = time.process_time() - c0
_S._k.rk4 = _rk4
size = (tmp / "route.nc").stat().st_size
for f in tmp.iterdir():
    f.unlink()
tmp.rmdir()
print(json.dumps({"seconds": secs, "cpu_seconds": cpu, "kernel_seconds": _kern[0],
                  "kernel_cpu_seconds": _kern[1], "steps": int(res.meta["rk4_steps"]),
                  "simulated_s": float(res.meta["duration_s"]), "records": int(res.t.size),
                  "netcdf_mb": size / 1e6,
                  "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
                  "package": __import__("guideride").__file__}))
'''


def _env(src: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(src)
    for v in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
              "MKL_NUM_THREADS"):
        env[v] = "1"
    return env


def measure(src: Path, length: str) -> dict:
    """One end-to-end run of the route of ``length`` with the package under ``src``, in a
    fresh process (its last stdout line is the JSON of ``_ONE``)."""
    with tempfile.TemporaryDirectory(prefix="guideride-bench-") as cwd:  # nothing on sys.path
        out = subprocess.run([sys.executable, "-c", _ONE, ROUTE, length], env=_env(src),
                             capture_output=True, text=True, cwd=cwd)
    if out.returncode != 0:
        raise SystemExit(f"benchmark run with {src} failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def baseline_tree(sha: str) -> Path:
    """``src`` of a detached worktree of ``sha`` under /tmp (made on first use)."""
    full = subprocess.run(["git", "-C", str(ROOT), "rev-parse", sha], capture_output=True,
                          text=True, check=True).stdout.strip()
    where = Path(tempfile.gettempdir()) / f"guideride-base-{full[:12]}"
    if not (where / "src" / "guideride").is_dir():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(where),
                        full], check=True, capture_output=True)
    return where / "src"


def flops_per_step(cm) -> dict:
    """Floating-point operations of one RK4 step of the compiled model ``cm``
    (:func:`guideride.guideway.compile_model`), counted from its sizes.

    Per right-hand side: 2 (a multiply and an add) per non-zero of the argument rows
    on ``q``, ``q'`` and the wall inputs, plus 1 per ``q'`` entry scaled by the speed
    ratio; per element 2 (``k0 s - off``) and 3 per break point (a subtract, a
    multiply, an add; counted as if every hinge were active); per tanh term 2 (a
    divide, an add) and the tanh itself, counted as one operation; per lagged element
    4; 2 per non-zero of the force distribution ``M^-1 P b``; 1 per coordinate
    (the constant acceleration). Per step: four right-hand sides, the three stage
    states (3 per state each: ``x + 0.5 h k``) and the update (5 per state).
    """
    (n, azr, _azc, _azv, avr, _avc, _avv, inv_v, aur, _auc, _auv, _k0, nbrk, _brk, _dk,
     _koff, has_t, _tamp, _tw, lag_of, _sig, bdr, _bdc, _bdv, _aext) = cm.args
    nl = int((lag_of >= 0).sum())
    nx = 2 * n + nl
    rhs = (2 * azr.size + 2 * avr.size + int(inv_v.sum()) + 2 * aur.size
           + 2 * lag_of.size + 3 * int(nbrk.sum()) + 3 * int(has_t.sum()) + 4 * nl
           + 2 * bdr.size + 2 * n)
    step = 4 * rhs + 3 * 3 * nx + 5 * nx
    return {"flops_per_step": int(step), "flops_per_rhs": int(rhs),
            "tanh_per_step": 4 * int(has_t.sum()), "states": int(nx), "elements":
            int(lag_of.size), "nnz_args": int(azr.size + avr.size + aur.size),
            "nnz_forces": int(bdr.size)}


def _clock_ghz() -> float | None:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("cpu MHz"):
                return float(line.split(":")[1]) / 1000.0
    except OSError:
        pass
    return None


def _load() -> float:
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length", default="3000 m", help="route length (default 3000 m)")
    ap.add_argument("--runs", type=int, default=3, help="timed runs of each tree (median)")
    ap.add_argument("--baseline", default=BASELINE,
                    help="commit of the baseline code, or 'none' to skip it")
    ap.add_argument("--ensemble", type=int, default=100, help="seeds of the ensemble (0: none)")
    ap.add_argument("--ensemble-length", default=None,
                    help="route length of the ensemble (default --length)")
    ap.add_argument("--workers", type=int, default=None,
                    help="ensemble workers (default all cores)")
    a = ap.parse_args(argv)
    if os.environ.get("GUIDERIDE_BENCH_QUICK", "") not in ("", "0"):
        # compare_revisions.py's reduced size: one 100 m run of the tree on PYTHONPATH
        # (its own baseline and ensemble left out: the comparison runs both trees)
        src = Path(os.environ.get("PYTHONPATH", str(ROOT / "src")).split(os.pathsep)[0])
        print(json.dumps({**measure(src, "100 m"), "length": "100 m"}))
        return
    load0 = _load()
    ours_src = ROOT / "src"
    base_src = None if a.baseline == "none" else baseline_tree(a.baseline)
    ours, base = [], []
    for _ in range(a.runs):
        ours.append(measure(ours_src, a.length))
        print("ours    ", json.dumps(ours[-1]), file=sys.stderr, flush=True)
        if base_src is not None:
            base.append(measure(base_src, a.length))
            print("baseline", json.dumps(base[-1]), file=sys.stderr, flush=True)

    def med(rs, key):
        return statistics.median(r[key] for r in rs)

    sys.path.insert(0, str(ours_src))
    import guideride as gr
    from guideride.guideway import loads_route
    from guideride.guideway.simulate import compile_model, route_model, route_vehicle

    route = loads_route(ROUTE.format(L=a.length))
    cm = compile_model(route_model(route_vehicle(route).replace(V=10.0), route.run))
    fl = flops_per_step(cm)
    steps = ours[0]["steps"]
    secs = med(ours, "seconds")
    us = 1e6 * secs / steps
    ghz = _clock_ghz()
    out = {"seconds": round(secs, 3), "simulated_s": round(ours[0]["simulated_s"], 3),
           "steps": steps, "us_per_step": round(us, 3),
           "cpu_us_per_step": round(1e6 * med(ours, "cpu_seconds") / steps, 3),
           "kernel_us_per_step": round(1e6 * med(ours, "kernel_seconds") / steps, 3),
           "kernel_cpu_us_per_step": round(1e6 * med(ours, "kernel_cpu_seconds") / steps, 3),
           "outside_kernel_us_per_step": round(
               1e6 * med(ours, "seconds") / steps - 1e6 * med(ours, "kernel_seconds") / steps,
               3),
           "flops_per_step": fl["flops_per_step"], "flops": fl,
           "gflop_per_s": round(fl["flops_per_step"] / us / 1e3, 3),
           "fraction_of_scalar_peak": (None if ghz is None else
                                       round(fl["flops_per_step"] / (us * 1e3 * 2.0 * ghz), 4)),
           "clock_ghz": ghz,
           "peak_mb": round(max(r["peak_mb"] for r in ours), 1),
           "records": ours[0]["records"], "netcdf_mb": round(ours[0]["netcdf_mb"], 2),
           "runs": [round(r["seconds"], 3) for r in ours],
           "baseline": a.baseline if base_src is not None else None,
           "baseline_seconds": round(med(base, "seconds"), 3) if base else None,
           "baseline_us_per_step": (round(1e6 * med(base, "seconds") / base[0]["steps"], 3)
                                    if base else None),
           "baseline_cpu_us_per_step": (round(1e6 * med(base, "cpu_seconds") / base[0]["steps"],
                                              3) if base else None),
           "baseline_kernel_us_per_step": (round(1e6 * med(base, "kernel_seconds")
                                                 / base[0]["steps"], 3) if base else None),
           "baseline_runs": [round(r["seconds"], 3) for r in base],
           "baseline_peak_mb": round(max(r["peak_mb"] for r in base), 1) if base else None,
           "length": a.length, "package": gr.__file__}
    # the ensemble: seeds x one vehicle in one call
    ens = None
    if a.ensemble > 0:
        from guideride import guideway as GW

        if hasattr(GW, "run_ensemble"):
            er = loads_route(ROUTE.format(L=a.ensemble_length or a.length))
            GW.run_ensemble(loads_route(ROUTE.format(L="5 m")), seeds=[1, 2])  # warm
            t0 = time.perf_counter()
            ens_res = GW.run_ensemble(er, seeds=list(range(1, a.ensemble + 1)),
                                      workers=a.workers)
            es = time.perf_counter() - t0
            esteps = int(sum(r["rk4_steps"] for r in ens_res.meta))
            ens = {"ensemble_seeds": a.ensemble, "ensemble_length": a.ensemble_length or a.length,
                   "ensemble_seconds": round(es, 3), "ensemble_steps": esteps,
                   "ensemble_us_per_step": round(1e6 * es / esteps, 3),
                   "ensemble_workers": ens_res.workers}
        else:
            ens = {"ensemble_seconds": None, "ensemble_note": "this tree has no run_ensemble"}
        out.update(ens)
    out["load_average"] = [round(load0, 2), round(_load(), 2)]
    out["cores"] = os.cpu_count()
    print(f"{a.length} at 10 m/s: {out['simulated_s']} s simulated, {steps} RK4 steps, "
          f"median {secs:.2f} s = {us:.2f} us/step (target <= 1.0), baseline "
          f"{out['baseline_us_per_step']} us/step; {fl['flops_per_step']} flops/step = "
          f"{out['gflop_per_s']} GFLOP/s; peak {out['peak_mb']} MB; load average "
          f"{out['load_average']} on {out['cores']} cores")
    print(json.dumps(out))


if __name__ == "__main__":
    main()
