#!/usr/bin/python3
"""A parameter study on Python threads: tuning the PPF filter frequency to the beam at 3 rad/s.
For filter frequencies around the first in-plane frequency (from rotbeam.modes), each pluck
simulation runs on a thread of a concurrent.futures pool (the library releases the GIL, so
the runs overlap); the tip vibration left in the second half of the run is set beside the
least damping ratio of the two lowest modes of the linearised closed loop (rotbeam.stability;
the undamped high finite-element modes stay on the imaginary axis whatever the filter). The same study runs
serially too, to show it gives the same numbers.

    /usr/bin/python3 examples/python/parameter_study.py [--quick] [--threads 2]
"""
import argparse
import concurrent.futures
import time

import numpy as np

import rotbeam


def case(model, frequency):
    m = model.with_values({"ppf.frequency": frequency})
    r = rotbeam.simulate(m)
    late = r.t_s >= r.t_s[-1] / 2
    s = rotbeam.stability(m)
    return (frequency, float(np.sqrt(np.mean(r.tip_deflection_m[late] ** 2))),
            float(s.damping_ratio[~s.rigid][:2].min()), r.stats["steps"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="short runs (for the tests)")
    a = ap.parse_args()
    model = rotbeam.Model({"model.type": "simplified", "motion.speed": 3, "ppf.enabled": True,
                           "ppf.gain": 0.5, "initial.tip_deflection": 0.01,
                           "mesh.elements": 6 if a.quick else 20,
                           "output.duration": 8 if a.quick else 30, "output.step": 0.02})
    w1 = rotbeam.modes(model, [3.0], count=1).frequency[0, 0]
    freqs = w1 * np.linspace(0.6, 1.4, 5 if a.quick else 17)

    t0 = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.threads) as pool:
        threaded = list(pool.map(lambda f: case(model, f), freqs))
    t1 = time.perf_counter()
    serial = [case(model, f) for f in freqs]
    t2 = time.perf_counter()

    print(f"first in-plane frequency at 3 rad/s (clamped): {w1:.4f} rad/s; ppf.gain 0.5")
    print(f"{'ppf.frequency':>14}  {'RMS tip, 2nd half [m]':>22}  {'zeta (2 lowest)':>15}  {'steps':>6}")
    for f, rms, zeta, steps in threaded:
        print(f"{f:14.4f}  {rms:22.6g}  {zeta:15.5f}  {steps:6d}")
    best = min(threaded, key=lambda x: x[1])
    print(f"least vibration with the filter at {best[0]:.4f} rad/s ({best[0] / w1:.2f} w1)")
    same = threaded == serial
    print(f"{len(freqs)} cases: {t1 - t0:.2f} s on {a.threads} threads, {t2 - t1:.2f} s "
          f"serially (ratio {(t2 - t1) / (t1 - t0):.2f}); threaded results equal the serial "
          f"ones: {same}")
    if not same:
        raise SystemExit("threaded and serial results differ")


if __name__ == "__main__":
    main()
