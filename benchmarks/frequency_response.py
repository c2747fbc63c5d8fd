"""Benchmark: the airtrans 6-DOF transfer functions G1..G4 (acceleration at ell).

* Ours: ``guideride.frequency_response(model, f)`` end to end (method "auto":
  eigen-decomposition, the check against the second-order solve, the compiled
  modal kernel) and the modal kernel alone.
* python-control ``frequency_response`` on ``model.to_control()`` (slycot, if
  installed, is what it uses for state-space evaluation).
* scipy ``ss2tf`` (one call per input) + ``freqs``: the polynomial route.

N = 1e3, 1e4, 1e5 log-spaced frequencies over 0.01-100 Hz. Single thread
(BLAS and numba thread counts 1), best of 5, all in this one run. Error, per
input-output channel: max_f |H - H_ref| / max_f |H_ref| against the direct
second-order solve ``(K - w^2 M + jwC) z = G u``; the worst channel is printed.
The ratios are wall-clock; the CPU-time ratios are printed beside them (on a
machine shared with other jobs they are the steadier figure). The last line
printed is one JSON object.
"""

import os

for _v in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
           "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_v] = "1"

import json  # noqa: E402

import numpy as np  # noqa: E402
from _timing import CPU_TIMES, best_of  # noqa: E402
from scipy import signal  # noqa: E402

import guideride as gr  # noqa: E402
from guideride.frequency import _modal_coefficients, _prepare, _run_modal  # noqa: E402

NS = [1000, 10000, 100000]
REPEAT = 5




def rel_error(H, Href):
    """Worst channel of max|H - Href| / max|Href| (frequency on axis 0)."""
    return float((np.abs(H - Href).max(axis=0) / np.abs(Href).max(axis=0)).max())


def main():
    import control

    try:
        import slycot  # noqa: F401
        have_slycot = True
    except ImportError:  # pragma: no cover
        have_slycot = False
    model = gr.linearize(gr.airtrans(), 6)
    sys_ct = model.to_control()
    c, d = model.output("acceleration")
    tfs = [signal.ss2tf(model.A, model.B, c[None], d[None], input=i) for i in range(4)]

    def ours(f):
        return gr.frequency_response(model, f).H[:, 0, :]

    bt = _prepare(model, ("acceleration",))
    _modal_coefficients(bt)

    def kernel(w):
        return _run_modal(bt, w)[0, :, 0, :]

    def pyctrl(w):
        return np.asarray(control.frequency_response(sys_ct, w).complex).reshape(4, -1).T

    def scipy_tf(w):
        return np.column_stack([signal.freqs(num[0], den, worN=w)[1] for num, den in tfs])

    ours(np.array([1.0]))  # compile / load the numba cache
    print(f"guideride {gr.__version__}, python-control {control.__version__} "
          f"(slycot {'yes' if have_slycot else 'no'}), numpy {np.__version__}; single thread, "
          f"best of {REPEAT}")
    res = {"n_freq": [], "ratio_vs_python_control": [], "max_rel_error": [],
           "ratio_vs_scipy_tf": [], "scipy_tf_max_rel_error": []}
    for n in NS:
        f = np.geomspace(0.01, 100.0, n)
        w = 2 * np.pi * f
        ref = gr.frequency_response(model, f, method="direct").H[:, 0, :]
        CPU_TIMES.clear()
        t_ours, H = best_of(lambda f=f: ours(f))
        t_kern, Hk = best_of(lambda w=w: kernel(w))
        t_pc, Hpc = best_of(lambda w=w: pyctrl(w))
        t_tf, Htf = best_of(lambda w=w: scipy_tf(w))
        c_ours, _, c_pc, c_tf = CPU_TIMES
        e_ours, e_kern = rel_error(H, ref), rel_error(Hk, ref)
        e_pc, e_tf = rel_error(Hpc, ref), rel_error(Htf, ref)
        print(f"N = {n:>6}: ours {t_ours * 1e3:9.3f} ms ({t_ours / n * 1e9:7.1f} ns/freq; "
              f"kernel alone {t_kern / n * 1e9:6.1f} ns/freq), error {e_ours:.2e} "
              f"(kernel {e_kern:.2e})")
        print(f"           python-control {t_pc * 1e3:9.1f} ms ({t_pc / n * 1e6:6.2f} us/freq), "
              f"ratio {t_pc / t_ours:8.1f}x, error {e_pc:.2e}")
        print(f"           scipy ss2tf+freqs {t_tf * 1e3:9.1f} ms, ratio {t_tf / t_ours:8.1f}x, "
              f"error {e_tf:.2e}")
        print(f"           (CPU-time ratios: python-control {c_pc / c_ours:.1f}x, scipy tf "
              f"{c_tf / c_ours:.1f}x)")
        res["n_freq"].append(n)
        res["ratio_vs_python_control"].append(round(t_pc / t_ours, 2))
        res["max_rel_error"].append(e_ours)
        res["ratio_vs_scipy_tf"].append(round(t_tf / t_ours, 2))
        res["scipy_tf_max_rel_error"].append(e_tf)
    print(json.dumps(res))


if __name__ == "__main__":
    main()
