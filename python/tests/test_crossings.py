"""crossings(): where the Campbell branches meet omega = n Omega, against references computed
here: the exact crossings of models whose frequencies are known functions of the speed, a root
of the frequencies of rotbeam.modes found by this test (spline of a fine sweep, bisection on
single-speed solves), and the in-plane/flapwise identity of a uniform beam; and the CSV of
`rotbeam modes --crossings` (a consistency check)."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

import rotbeam
from conftest import assert_same, read_csv, run_cli, sets

SMALL = {"mesh.elements": 8}


def test_linear_model_crossings_are_exact():
    """Without centrifugal stiffening the flapwise frequencies do not depend on the speed, and
    the in-plane ones only through the spin softening: omega^2 = omega0^2 - Omega^2 exactly
    (the in-plane problem is the flapwise one shifted by Omega^2). So the crossings with n Omega
    are omega0 / n (flapwise) and omega0 / sqrt(n^2 + 1) (in-plane), omega0 from speed 0."""
    m = rotbeam.Model(SMALL)
    w0 = rotbeam.modes(m, [0], count=2, model_type="linear").frequency[0]
    flap = rotbeam.crossings(m, range(1, 9), speeds=np.arange(0, 30, 0.5), count=2,
                             plane="flapwise", model_type="linear")
    # every n with omega0_b / n below 29.5 rad/s: 8 for branch 1, 8 for branch 2 (26.96 / 1 ...)
    assert len(flap) == 16
    expect = w0[flap.branch - 1] / flap.harmonic
    np.testing.assert_allclose(flap.speed, expect, rtol=1e-12)
    np.testing.assert_allclose(flap.frequency, flap.harmonic * flap.speed, rtol=1e-12)
    assert np.all(np.diff(flap.speed) >= 0), "sorted by speed"
    inplane = rotbeam.crossings(m, [1, 2, 3], speeds=np.arange(0, 4.2, 0.25), count=3,
                                model_type="linear")
    assert sorted(inplane.harmonic) == [1, 2, 3] and np.all(inplane.branch == 1)
    np.testing.assert_allclose(inplane.speed, w0[0] / np.sqrt(inplane.harmonic ** 2 + 1.0),
                               rtol=1e-12)
    assert np.all(inplane.mode == 1) and not np.any(inplane.ambiguous)


def _campbell_roots(m, n, speeds, count, **kw):
    """Crossings of branch b with n Omega from rotbeam.modes on a fine grid: a cubic spline of
    omega_b - n Omega, its roots (this test's own root finding)."""
    r = rotbeam.modes(m, speeds, count=count, **kw)
    roots = []
    for b in range(1, count + 1):
        w = np.array([r.frequency[i][r.branch[i] == b][0] for i in range(len(speeds))])
        g = CubicSpline(r.speed, w - n * r.speed)
        roots += [(float(x), b) for x in g.roots(extrapolate=False)]
    return sorted(roots)


@pytest.mark.parametrize("plane", ["inplane", "flapwise"])
def test_crossings_are_roots_of_the_campbell_frequencies(plane):
    """Stiffened model (omega grows with Omega): each crossing is where this test's spline of a
    fine rotbeam.modes sweep meets n Omega, and a bisection on single-speed solves (the
    branch is the rank here: no veering) finds the same speed to 1e-10."""
    m = rotbeam.Model(SMALL)
    kw = dict(plane=plane, model_type="simplified")
    x = rotbeam.crossings(m, [1, 2, 3], speeds=np.arange(0, 12.01, 1.0), count=2, **kw)
    fine = np.linspace(0, 12, 241)
    found = []
    for n in (1, 2, 3):
        found += [(s, b, n) for s, b in _campbell_roots(m, n, fine, 2, **kw)]
    found.sort()
    assert len(x) == len(found) >= 2  # flapwise: omega_1 > Omega always (Southwell 1.19 > 1)
    for k, (s, b, n) in enumerate(found):
        assert (x.branch[k], x.harmonic[k]) == (b, n)
        assert x.speed[k] == pytest.approx(s, rel=1e-6), (b, n)

        def g(speed):
            return rotbeam.modes(m, [speed], count=2, **kw).frequency[0, b - 1] - n * speed
        root = brentq(g, x.speed[k] * 0.99, x.speed[k] * 1.01, xtol=1e-14, rtol=1e-14)
        assert x.speed[k] == pytest.approx(root, rel=1e-10), (b, n)
        assert x.frequency[k] == pytest.approx(n * root, rel=1e-10)


def test_uniform_beam_inplane_crossing_satisfies_the_flapwise_identity():
    """Uniform beam: omega_inplane^2 = omega_flap^2 - Omega^2 at every speed, so at an in-plane
    crossing with n Omega the flapwise frequency of the same branch is sqrt(n^2 + 1) Omega."""
    m = rotbeam.Model(SMALL)
    x = rotbeam.crossings(m, [1, 2], speeds=np.arange(0, 8.01, 0.5), count=1,
                          model_type="simplified")
    assert len(x) == 2
    for s, n in zip(x.speed, x.harmonic):
        wf = rotbeam.modes(m, [s], count=1, plane="flapwise", model_type="simplified")
        assert wf.frequency[0, 0] ** 2 == pytest.approx((n * n + 1) * s * s, rel=1e-9)


CLI_CASES = [
    # values, speeds (CLI list), harmonics, count, hub, model
    ({"mesh.elements": 8}, "0:0.5:12", [1, 2, 3], 5, "clamped", "simplified"),
    ({"mesh.elements": 6}, "0:1:30", [1, 2], 3, "free", "full"),
]


@pytest.mark.parametrize("case", CLI_CASES, ids=range(len(CLI_CASES)))
def test_crossings_equal_cli(case, cli, tmp_path):
    values, speeds, harmonics, count, hub, mtype = case
    out = tmp_path / "x.csv"
    run_cli(cli, "modes", *sets(values), "--speeds", speeds, "--count", count, "--hub", hub,
            "--model", mtype, "--harmonics", ",".join(map(str, harmonics)), "--crossings", out,
            "-o", tmp_path / "modes.csv")
    c = read_csv(out)
    a, b, s = (float(t) for t in speeds.split(":"))
    grid = np.arange(a, s + b / 2, b)
    m = rotbeam.Model(values)
    x = rotbeam.crossings(m, harmonics, speeds=grid, count=count, hub=hub, model_type=mtype)
    assert len(x) == c["speed_rad_s"].size > 0
    for py, col in (("speed", "speed_rad_s"), ("frequency", "frequency_rad_s"), ("mode", "mode"),
                    ("branch", "branch"), ("harmonic", "n"), ("ambiguous", "ambiguous")):
        v = getattr(x, py)
        assert_same(v.astype(float) if v.dtype == bool else v, c[col], col)
    # the same from the sweep itself
    r = rotbeam.modes(m, grid, count=count, hub=hub, model_type=mtype, harmonics=harmonics)
    assert_same(r.crossings.speed, x.speed, "modes(harmonics=...).crossings")
    assert r.crossings.harmonics == tuple(harmonics)


def test_no_crossing_is_an_empty_result():
    x = rotbeam.crossings(rotbeam.Model(SMALL), [1000], speeds=[0, 0.001], count=2)
    assert len(x) == 0 and x.speed.shape == (0,) and x.branch.dtype.kind == "i"
    assert "0 crossings" in repr(x)


@pytest.mark.parametrize("harmonics, exc, words", [
    ([0], ValueError, "harmonic = 0"), ([1001], ValueError, "harmonic = 1001"),
    ([1.5], TypeError, "harmonic"), ("1,2", TypeError, "string"), ([], ValueError, "0 given"),
    ([True], TypeError, "harmonic"), (list(range(1, 1002)), ValueError, "1001 given")])
def test_bad_harmonics(harmonics, exc, words):
    with pytest.raises(exc, match=words):
        rotbeam.crossings(rotbeam.Model(SMALL), harmonics, speeds=[0, 1])
    with pytest.raises(exc, match=words):
        rotbeam.modes(rotbeam.Model(SMALL), [0, 1], harmonics=harmonics)


def test_bad_sweep_arguments():
    m = rotbeam.Model(SMALL)
    with pytest.raises(TypeError, match="rotbeam.Model"):
        rotbeam.crossings({"mesh.elements": 8}, [1])
    with pytest.raises(ValueError, match="speeds"):
        rotbeam.crossings(m, [1], speeds=[0, -1])
    with pytest.raises(ValueError, match="hub"):
        rotbeam.crossings(m, [1], hub="loose")
    assert len(rotbeam.crossings(m, 2, speeds=[0, 3])) == 1  # one n as a plain integer
