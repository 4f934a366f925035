#!/usr/bin/python3
"""ElastoDyn blade mode shapes of the Table 1 beam at a hub speed: the first two flapwise modes
and the first in-plane (edge) mode, fitted by phi(x) = sum c_k x^k, k = 2..6, sum c_k = 1,
written as the BLADE MODE SHAPES section of an ElastoDyn blade file, and drawn against the
finite-element shapes they fit. Writes the section and a PNG.

    /usr/bin/python3 examples/python/elastodyn.py [--quick] [--speed W] [-o shapes.dat]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rotbeam  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default="shapes.dat",
                    help="the section (and STEM.png); a name ending in .png: the figure (and STEM.dat)")
    ap.add_argument("--speed", type=float, default=4.5, help="hub speed [rad/s]")
    ap.add_argument("--quick", action="store_true", help="a coarser mesh (for the tests)")
    a = ap.parse_args()
    stem = os.path.splitext(a.output)[0]
    section, png = (stem + ".dat", a.output) if a.output.endswith(".png") else (a.output, stem + ".png")
    model = rotbeam.Model({"mesh.elements": 8 if a.quick else 40})
    e = rotbeam.elastodyn(model, a.speed)
    with open(section, "w") as f:
        f.write(e.section())
    kw = dict(hub="clamped", model_type="simplified", shapes=True)
    flap = rotbeam.modes(model, [a.speed], count=2, plane="flapwise", **kw)
    edge = rotbeam.modes(model, [a.speed], count=1, plane="inplane", **kw)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    x = np.linspace(0, 1, 101)
    # (a uniform beam's edge shape is its flap 1 shape: dashed over it)
    for (name, fit), (r, k), style in zip((("flap 1", e.flap1), ("flap 2", e.flap2),
                                           ("edge 1", e.edge1)),
                                          ((flap, 0), (flap, 1), (edge, 0)), ("-", "-", "--")):
        line, = ax.plot(x, fit(x), style,
                        label=f"{name}: {fit.frequency_hz:.4f} Hz, rms {fit.rms:.1e}")
        ax.plot(r.x / r.x[-1], r.deflection[0, k], "o", color=line.get_color(), markersize=3)
        print(f"{name}: {fit.frequency_hz:.6f} Hz, coefficients "
              f"{' '.join('%.6f' % c for c in fit.coefficients)}, rms {fit.rms:.3e}, "
              f"max {fit.max_error:.3e}")
    ax.set_xlabel("span fraction x")
    ax.set_ylabel("deflection (tip = 1)")
    ax.legend(fontsize=8)
    ax.set_title(f"ElastoDyn polynomials (lines) and FE nodes (dots) at {a.speed:g} rad/s")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    print(f"wrote {section} and {png}")


if __name__ == "__main__":
    main()
