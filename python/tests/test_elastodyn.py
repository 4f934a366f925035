"""polyfit_shape() and elastodyn(): the ElastoDyn mode-shape polynomials, against a constrained
least-squares solution written here (the KKT system solved with numpy), polynomials that must
come back exactly, the finite-element shapes of rotbeam.modes(shapes=True) interpolated and
fitted by this test, and the uniform beam's in-plane/flapwise identity; the file of
`rotbeam modes --polynomials` as a consistency check."""
import numpy as np
import pytest

import rotbeam

POWERS = np.arange(2, 7)


def basis(x):
    return np.asarray(x, dtype=float)[:, None] ** POWERS


def kkt_fit(x, y, w):
    """min sum w (A c - y)^2 subject to sum c = 1: [2 A'WA 1; 1' 0] [c; mu] = [2 A'Wy; 1]."""
    A = basis(x)
    K = np.zeros((6, 6))
    K[:5, :5] = 2 * A.T @ (w[:, None] * A)
    K[:5, 5] = K[5, :5] = 1
    rhs = np.append(2 * A.T @ (w * y), 1.0)
    return np.linalg.solve(K, rhs)[:5]


def test_polyfit_reproduces_a_polynomial_of_its_form():
    c = np.array([0.75, -1.5, 2.25, -0.8, 0.3])  # sums to 1
    x = np.linspace(0.05, 1, 23)
    w = np.linspace(0.5, 2, 23)
    for weights in (None, w):
        fit = rotbeam.polyfit_shape(x, basis(x) @ c, weights)
        np.testing.assert_allclose(fit.coefficients, c, atol=1e-9)
        assert fit.rms < 1e-12 and fit.max_error < 1e-12 and fit.omega is None
        assert fit.coefficients.sum() == pytest.approx(1, abs=1e-14)
    # a polynomial with sum c != 1 cannot be met: the constraint wins, p(1) = 1
    fit = rotbeam.polyfit_shape(x, 2 * basis(x) @ c)
    assert fit(1.0) == pytest.approx(1, abs=1e-13) and fit.rms > 0.1


def test_polyfit_equals_the_kkt_solution():
    rng = np.random.default_rng(7)
    x = np.sort(rng.uniform(0, 1, 40))
    y = x ** 2 * (1 + 0.3 * np.sin(5 * x)) + 0.01 * rng.standard_normal(40)
    w = rng.uniform(0.2, 3, 40)
    for weights in (w, None):
        ww = np.ones_like(x) if weights is None else weights
        ref = kkt_fit(x, y, ww)
        fit = rotbeam.polyfit_shape(x, y, weights)
        # the coefficients are ill-determined (cond 3e7); the fitted values are not
        np.testing.assert_allclose(fit.coefficients, ref, atol=1e-6 * np.abs(ref).max())
        np.testing.assert_allclose(fit(x), basis(x) @ ref, atol=1e-10)
        r = basis(x) @ ref - y
        assert fit.rms == pytest.approx(np.sqrt(np.sum(ww * r * r) / ww.sum()), rel=1e-9)
        assert fit.max_error == pytest.approx(np.abs(r).max(), rel=1e-6)
    assert rotbeam.polyfit_shape(x, y).rms == rotbeam.polyfit_shape(x, y, np.ones(40)).rms


@pytest.mark.parametrize("args, exc, words", [
    (([0.1, 0.2, 0.3, 0.4], [1, 2, 3, 4]), ValueError, "at least 5"),
    (([0.1, 0.2, 0.3, 0.4, 0.5], [1, 2, 3]), ValueError, "3 samples for 5"),
    (([0.1, 0.2, 0.3, 0.4, 0.5], [1, 2, 3, 4, 5], [1, 1, 0, 1, 1]), ValueError, "> 0"),
    (([0.1, 0.2, 0.3, 0.4, 0.5], [1, 2, 3, 4, 5], [1, 1]), ValueError, "2 weights"),
    (([0.1, 0.2, np.nan, 0.4, 0.5], [1, 2, 3, 4, 5]), ValueError, "finite"),
    (("abcde", [1, 2, 3, 4, 5]), TypeError, "string"),
    (([0.1, 0.1, 0.2, 0.2, 0.3, 0.0], [1, 1, 2, 2, 3, 0]), rotbeam.RangeError, "distinct"),
])
def test_polyfit_refuses_bad_samples(args, exc, words):
    with pytest.raises(exc, match=words):
        rotbeam.polyfit_shape(*args)


def hermite_at_gauss_points(x_nodes, v, th, n=7):
    """The cubic Hermite interpolant of nodal (v, v') at n Gauss points per element, positions
    as span fractions and weights summing to 1 (int_0^1 dx)."""
    t, wg = np.polynomial.legendre.leggauss(n)
    s = (t + 1) / 2
    L = x_nodes[-1]
    xs, ys, ws = [], [], []
    for e in range(x_nodes.size - 1):
        h = x_nodes[e + 1] - x_nodes[e]
        N = [1 - 3 * s ** 2 + 2 * s ** 3, h * (s - 2 * s ** 2 + s ** 3), 3 * s ** 2 - 2 * s ** 3,
             h * (s ** 3 - s ** 2)]
        ys.append(N[0] * v[e] + N[1] * th[e] + N[2] * v[e + 1] + N[3] * th[e + 1])
        xs.append((x_nodes[e] + s * h) / L)
        ws.append(wg / 2 * h / L)
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(ws)


@pytest.mark.parametrize("values, speed", [({"mesh.elements": 8}, 5.0),
                                           ({"mesh.elements": 12, "beam.length": 1.4}, 0.0)])
def test_elastodyn_fits_the_shapes_of_modes(values, speed):
    """Each fitted mode against this test's own fit of the shape of rotbeam.modes(shapes=True)
    (clamped, simplified; flapwise modes 1-2, in-plane mode 1) at the Gauss samples: the same
    frequency, the same polynomial values, the library's rms and max_error equal to those of
    its polynomial against the samples, and the same (optimal) rms as this test's fit."""
    m = rotbeam.Model(values)
    e = rotbeam.elastodyn(m, speed)
    kw = dict(hub="clamped", model_type="simplified", shapes=True)
    flap = rotbeam.modes(m, [speed], count=2, plane="flapwise", **kw)
    edge = rotbeam.modes(m, [speed], count=1, plane="inplane", **kw)
    for fit, r, k in ((e.flap1, flap, 0), (e.flap2, flap, 1), (e.edge1, edge, 0)):
        assert fit.omega == pytest.approx(r.frequency[0, k], rel=1e-12)
        assert fit.frequency_hz == pytest.approx(fit.omega / (2 * np.pi), rel=1e-15)
        assert fit.coefficients.sum() == pytest.approx(1, abs=1e-12)
        x, phi, w = hermite_at_gauss_points(r.x, r.deflection[0, k], r.slope[0, k])
        mine = kkt_fit(x, phi, w)
        np.testing.assert_allclose(fit(x), basis(x) @ mine, atol=1e-8)
        rms_lib = np.sqrt(np.sum(w * (fit(x) - phi) ** 2))
        rms_mine = np.sqrt(np.sum(w * (basis(x) @ mine - phi) ** 2))
        assert fit.rms == pytest.approx(rms_lib, rel=1e-6)
        assert fit.rms == pytest.approx(rms_mine, rel=1e-6)
        assert fit.max_error == pytest.approx(np.abs(fit(x) - phi).max(), rel=1e-6)
        assert fit(0.0) == 0 and fit(1.0) == pytest.approx(1, abs=1e-12)
    # the mode shapes of a uniform beam: 1e-6 .. 1e-3 of the tip from a quintic-sextic
    assert e.flap1.rms < 1e-4 and e.flap1.rms < e.flap2.rms < 1e-2
    # uniform beam: the in-plane problem is the flapwise one shifted by Omega^2, same shapes
    np.testing.assert_allclose(e.edge1.coefficients, e.flap1.coefficients, atol=1e-6)
    assert e.edge1.omega ** 2 == pytest.approx(e.flap1.omega ** 2 - speed ** 2, rel=1e-10)
    assert e.speed == speed and e.elements == values["mesh.elements"]


def test_elastodyn_of_the_analytic_cantilever():
    """At rest the first flapwise mode of a uniform cantilever is cosh - cos - s (sinh - sin),
    beta L = 1.8751: its fit (by this test) and the library's agree in shape to 1e-5 and in
    frequency to the mesh's accuracy."""
    m = rotbeam.Model({"mesh.elements": 20})
    e = rotbeam.elastodyn(m, 0.0)
    bl = 1.8751040687119611
    s = (np.cosh(bl) + np.cos(bl)) / (np.sinh(bl) + np.sin(bl))

    def phi(x):
        return np.cosh(bl * x) - np.cos(bl * x) - s * (np.sinh(bl * x) - np.sin(bl * x))
    x, w = np.polynomial.legendre.leggauss(40)
    x, w = (x + 1) / 2, w / 2
    ref = kkt_fit(x, phi(x) / phi(1.0), w)
    assert np.max(np.abs(e.flap1(x) - basis(x) @ ref)) < 1e-5
    assert e.flap1.omega * m.time_scale == pytest.approx(bl ** 2, rel=1e-6)


def test_elastodyn_section_equals_cli(cli, tmp_path):
    from conftest import run_cli, sets
    values = {"mesh.elements": 8}
    out = tmp_path / "ed.dat"
    run_cli(cli, "modes", *sets(values), "--speeds", "0:1:5", "--polynomials", out,
            "--poly-speed", "3.5", "-o", tmp_path / "m.csv")
    text = out.read_text()
    e = rotbeam.elastodyn(rotbeam.Model(values), 3.5)
    assert e.section() in text and text.endswith(e.section())
    assert len(e.section().splitlines()) == 16
    for fit, name in zip(e, ("flap 1", "flap 2", "edge 1")):
        line = next(ln for ln in text.splitlines() if ln.startswith(f"!   {name}"))
        hz, rms, mx = (float(t) for t in line.split()[3:])
        assert hz == pytest.approx(fit.frequency_hz, rel=1e-7)
        assert (rms, mx) == (float("%.4e" % fit.rms), float("%.4e" % fit.max_error))


@pytest.mark.parametrize("speed, exc", [(-1, ValueError), (float("nan"), ValueError),
                                        ("3", TypeError), (None, TypeError)])
def test_elastodyn_refuses_bad_speeds(speed, exc):
    with pytest.raises(exc, match="speed"):
        rotbeam.elastodyn(rotbeam.Model({"mesh.elements": 4}), speed)


def test_elastodyn_needs_a_model():
    with pytest.raises(TypeError, match="rotbeam.Model"):
        rotbeam.elastodyn({"mesh.elements": 4}, 1.0)
