#!/usr/bin/python3
"""Root locus of the paper's case 2 loop (PPF + MEF, simplified model, 0.3 rad/s) as the MEF
gain g3 grows: the closed-loop eigenvalues of the four lowest modes, tracked by eigenvector,
and the stability boundary, which lies where the effective hub inertia I_h + I_b - (1 + g3)
c' M^-1 c vanishes (g3 ~ I_h / I_b = 24.7, docs/equations.md). Writes a PNG.

    /usr/bin/python3 examples/python/root_locus.py [--quick] [-o root_locus.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rotbeam  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default="root_locus.png")
    ap.add_argument("--quick", action="store_true", help="a coarser mesh and fewer values (tests)")
    a = ap.parse_args()
    model = rotbeam.Model({"model.type": "simplified", "motion.speed": 0.3, "ppf.enabled": True,
                           "mef.enabled": True, "mef.g1": 90, "mef.g2": 30,
                           "mesh.elements": 6 if a.quick else 20})
    g3 = np.linspace(0, 30, 16 if a.quick else 121)
    loc = rotbeam.locus(model, "mef.g3", g3, modes=4)
    fig, ax = plt.subplots(figsize=(7, 5))
    for b in range(loc.eigenvalues.shape[1]):
        ax.plot(loc.re[:, b], loc.im[:, b], ".-", label=f"branch {b + 1}")
        ax.plot(loc.re[0, b], loc.im[0, b], "ks", markersize=4)
    ax.axvline(0, color="grey", lw=0.8)
    ax.set_xlabel("Re lambda [1/s]")
    ax.set_ylabel("Im lambda [rad/s]")
    ax.set_xscale("symlog", linthresh=0.1)
    ax.legend(fontsize=8)
    ax.set_title("Root locus against mef.g3 (squares: g3 = 0)")
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    p = model.params
    b, r = p["beam"], p["hub"]["radius"]
    I_h = p["hub"]["inertia"]
    I_b = b["density"] * b["area"] * ((r + b["length"]) ** 3 - r ** 3) / 3  # about the hub axis
    for x in loc.crossings:
        side = "above" if x.unstable_above else "below"
        who = f"branch {x.branch}" if x.branch else "an eigenvalue from infinity"
        print(f"stability boundary at g3 = {x.value:.7f} (unstable {side}; {who})")
    print(f"I_h / I_b = {I_h / I_b:.4f}; largest stable g3 by bisection "
          f"{rotbeam.largest_g3(model, 30):.7f}")
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
