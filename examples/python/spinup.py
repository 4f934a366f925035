#!/usr/bin/python3
"""Spin-up of the Kane, Ryan & Banerjee beam (examples/kane_spinup.ini: 10 m beam, hub spun
up to 6 rad/s in 15 s): the tip lags behind the hub and the full model stays bounded (the
linear model without the geometric stiffness would not). Writes a PNG.

    /usr/bin/python3 examples/python/spinup.py [--quick] [-o spinup.png]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import rotbeam  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default="spinup.png")
    ap.add_argument("--quick", action="store_true", help="8 elements, 16 s (for the tests)")
    a = ap.parse_args()
    values = {"mesh.elements": 8, "output.duration": 16, "output.step": 0.05} if a.quick else {}
    model = rotbeam.Model.from_file(os.path.join(HERE, "..", "kane_spinup.ini"), values)
    runs = {}
    for mtype in ("full", "linear"):
        runs[mtype] = rotbeam.simulate(model.with_values({"model.type": mtype}),
                                       allow_partial=True)

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for mtype, r in runs.items():
        ax1.plot(r.t_s, r.tip_deflection_m * 1e3, label=f"{mtype} model" +
                 ("" if r.complete else " (stopped)"))
    ax1.set_ylabel("tip deflection v(L) [mm]")
    ax1.legend()
    r = runs["full"]
    ax2.plot(r.t_s, r.hub_speed_rad_s)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("hub speed [rad/s]")
    ax1.set_title(f"spin-up to {model.options['speed']:g} rad/s in "
                  f"{model.options['spinup_time']:g} s, {model.params['elements']} elements")
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    full = runs["full"]
    print(f"full model: {len(full)} rows, tip deflection min {full.tip_deflection_m.min():.4g} m, "
          f"at the end {full.tip_deflection_m[-1]:.4g} m; {full.stats['steps']} steps in "
          f"{full.stats['wall_time']:.2f} s")
    lin = runs["linear"]
    print(f"linear model: {'complete' if lin.complete else 'stopped: ' + lin.stop_message}, "
          f"max |tip deflection| {abs(lin.tip_deflection_m).max():.4g} m")
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
