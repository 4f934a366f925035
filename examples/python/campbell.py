#!/usr/bin/python3
"""Campbell diagram of the Table 1 beam: natural frequencies against hub speed, in-plane
(centrifugal stiffening minus spin softening) and flapwise (stiffening only), branches
followed by the MAC, and where the in-plane branches cross the lines omega = n Omega (n = 1,
2: resonance with the 1P and 2P excitation). Writes a PNG.

    /usr/bin/python3 examples/python/campbell.py [--quick] [-o campbell.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rotbeam  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default="campbell.png")
    ap.add_argument("--quick", action="store_true", help="fewer speeds (for the tests)")
    a = ap.parse_args()
    model = rotbeam.Model()
    speeds = np.linspace(0, 30, 16 if a.quick else 121)
    fig, ax = plt.subplots(figsize=(7, 5))
    for plane, style in (("inplane", "-"), ("flapwise", "--")):
        r = rotbeam.modes(model, speeds, count=3, plane=plane, model_type="simplified",
                          harmonics=[1, 2])
        for b in range(1, 4):  # plot by branch, not by rank: crossings stay readable
            sel = r.branch == b
            w = np.nanmax(np.where(sel, r.frequency, np.nan), axis=1)  # NaN: not on branch b
            ax.plot(r.speed, w, style, label=f"{plane} branch {b}")
        # at constant speed, in-plane w^2 = flapwise w^2 - W^2, mode by mode (NOTES.md)
        if plane == "inplane":
            inplane, x = r.frequency, r.crossings
            ax.plot(x.speed, x.frequency, "o", color="black", label="in-plane crossings")
        else:
            err = np.max(np.abs(inplane ** 2 - (r.frequency ** 2 - speeds[:, None] ** 2)) /
                         r.frequency ** 2)
    ax.plot(speeds, speeds, ":", color="grey", label="1 and 2 per revolution")
    ax.plot(speeds, 2 * speeds, ":", color="grey")
    ax.set_xlabel("hub speed [rad/s]")
    ax.set_ylabel("natural frequency [rad/s]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title("Campbell diagram, Table 1 beam, clamped hub")
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    print(f"first in-plane frequency {inplane[0, 0]:.4f} rad/s at rest, "
          f"{inplane[-1, 0]:.4f} at {speeds[-1]:g} rad/s")
    print(f"in-plane w^2 = flapwise w^2 - W^2: largest relative difference {err:.2e}")
    for k in range(len(x)):
        print(f"in-plane branch {x.branch[k]} meets {x.harmonic[k]} Omega at "
              f"{x.speed[k]:.6f} rad/s ({x.frequency_hz[k]:.4f} Hz)")
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
