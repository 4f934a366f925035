#!/usr/bin/python3
"""Campbell diagram of the Table 1 beam: natural frequencies against hub speed, in-plane
(centrifugal stiffening minus spin softening) and flapwise (stiffening only), branches
followed by the MAC. Writes a PNG.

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
        r = rotbeam.modes(model, speeds, count=3, plane=plane, model_type="simplified")
        for b in range(1, 4):  # plot by branch, not by rank: crossings stay readable
            sel = r.branch == b
            w = np.where(sel, r.frequency, np.nan).max(axis=1)
            ax.plot(r.speed, w, style, label=f"{plane} branch {b}")
        # at constant speed, in-plane w^2 = flapwise w^2 - W^2, mode by mode (NOTES.md)
        if plane == "inplane":
            inplane = r.frequency
        else:
            err = np.max(np.abs(inplane ** 2 - (r.frequency ** 2 - speeds[:, None] ** 2)) /
                         r.frequency ** 2)
    ax.plot(speeds, speeds, ":", color="grey", label="1 per revolution")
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
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
