"""ElastoDyn blade mode-shape polynomials: rotbeam modes --polynomials (docs/mode-shapes.md)."""
import ctypes

import numpy as np

from . import _lib
from ._util import float_vector, real
from .errors import check

POWERS = tuple(range(2, 2 + _lib.POLY_TERMS))  # x^2 .. x^6


class ModePolynomial:
    """One fitted shape p(x) = sum_k coefficients[k] x^(k+2), k = 0..4 (x^2 .. x^6), with
    sum(coefficients) = p(1) = 1: coefficients (5,); rms; max_error; for a mode of elastodyn()
    also omega [rad/s] and frequency_hz (None for a polyfit_shape() fit). ``p(x)`` evaluates the
    polynomial (NumPy arrays too).

    elastodyn(): rms = sqrt(int_0^1 (p - phi)^2 dx) and max_error = max |p - phi| at the
    samples, phi the finite-element shape scaled to phi(1) = 1 (the file's rms_residual and
    max_residual). polyfit_shape(): rms = sqrt(sum w (p - y)^2 / sum w), max_error =
    max |p(x) - y| over the samples.

    The values of p are well determined, single coefficients are not (x^2 .. x^6 are nearly
    dependent on [0, 1]): compare shapes, not coefficients (docs/mode-shapes.md)."""

    def __init__(self, coefficients, rms, max_error, omega=None):
        self.coefficients = np.array(coefficients, dtype=np.float64)
        self.rms, self.max_error, self.omega = rms, max_error, omega
        self.frequency_hz = None if omega is None else omega / (2 * np.pi)

    def __call__(self, x):
        x = np.asarray(x, dtype=np.float64)
        return sum(c * x ** k for c, k in zip(self.coefficients, POWERS))

    def __repr__(self):
        f = "" if self.omega is None else f", omega {self.omega:.6g} rad/s"
        c = np.round(self.coefficients, 6).tolist()
        return f"<rotbeam.ModePolynomial: {c}, rms {self.rms:.3g}{f}>"


class ElastoDynShapes:
    """The result of elastodyn(): flap1, flap2 (the first two flapwise modes: BldFl1Sh,
    BldFl2Sh), edge1 (the first in-plane mode: BldEdgSh), each a ModePolynomial; speed [rad/s];
    elements (of the mesh). ``section()`` is the BLADE MODE SHAPES section of an ElastoDyn blade
    file, as ``rotbeam modes --polynomials`` writes it after its comment lines."""

    NAMES = (("flap1", "BldFl1Sh", "Flap mode 1"), ("flap2", "BldFl2Sh", "Flap mode 2"),
             ("edge1", "BldEdgSh", "Edge mode 1"))

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __iter__(self):
        return iter((self.flap1, self.flap2, self.edge1))

    def section(self):
        """The section's text (a header line, then 15 lines 'value   name(k) - title, coeff of
        x^k'), ending in a newline."""
        lines = ["---------------------- BLADE MODE SHAPES ---------------------------------------"]
        for attr, name, title in self.NAMES:
            for k, (c, power) in enumerate(zip(getattr(self, attr).coefficients, POWERS)):
                lines.append("%14.6f   %s(%d) - %-11s, coeff of x^%d"
                             % (c, name, power, title if k == 0 else "", power))
        return "\n".join(lines) + "\n"

    def __repr__(self):
        return (f"<rotbeam.ElastoDynShapes at {self.speed:g} rad/s: flap1 {self.flap1.omega:.6g}, "
                f"flap2 {self.flap2.omega:.6g}, edge1 {self.edge1.omega:.6g} rad/s>")


def polyfit_shape(x, y, w=None):
    """The ElastoDyn-form fit of samples y(x) (rb_polyfit_shape): the coefficients c of
    p(x) = sum_k c[k] x^(k+2) (x^2 .. x^6) that minimise sum_i w[i] (p(x[i]) - y[i])^2 subject
    to sum_k c[k] = 1 (p(1) = 1), by LAPACK's equality-constrained least squares (dgglse).

    x, y: at least 5 finite samples, at least 5 distinct non-zero positions; w: None (all 1) or
    positive finite weights, one per sample. Returns a ModePolynomial (omega None). ValueError /
    TypeError for bad arrays; rotbeam.RangeError when the library refuses the samples (too few
    distinct positions)."""
    xs = float_vector(x, "x")
    ys = float_vector(y, "y")
    if ys.size != xs.size:
        raise ValueError(f"y: {ys.size} samples for {xs.size} positions x")
    if xs.size < _lib.POLY_TERMS:
        raise ValueError(f"x: {xs.size} samples: a fit of {_lib.POLY_TERMS} coefficients "
                         f"needs at least {_lib.POLY_TERMS}")
    if xs.size > 2**31 - 1:
        raise ValueError(f"x: {xs.size} samples, at most 2^31 - 1")
    ws = None
    if w is not None:
        ws = float_vector(w, "w")
        if ws.size != xs.size:
            raise ValueError(f"w: {ws.size} weights for {xs.size} samples")
        if np.any(ws <= 0):
            raise ValueError(f"w: every weight must be > 0 (got {ws[ws <= 0][0]})")
    c, rms, err = np.empty(_lib.POLY_TERMS), ctypes.c_double(), _lib.rb_error()
    check(_lib.rb_polyfit_shape(xs.size, xs, ys, ws, c, ctypes.byref(rms), ctypes.byref(err)), err)
    fit = ModePolynomial(c, rms.value, 0.0)
    fit.max_error = float(np.max(np.abs(fit(xs) - ys)))
    return fit


def elastodyn(model, speed):
    """The three blade mode shapes of an ElastoDyn blade file at hub speed `speed` [rad/s]
    (rb_elastodyn_fit: ``rotbeam modes --polynomials FILE --poly-speed W``): the clamped blade,
    simplified model, flapwise modes 1 and 2 and in-plane mode 1, each scaled to unit tip
    deflection and fitted with polyfit_shape in the span fraction x = s / L at 7 Gauss points
    per element with the Gauss weights (the fit minimises int_0^1 (p - phi)^2 dx exactly).
    The model's hub, plane and model type settings do not enter (docs/mode-shapes.md).
    Returns an ElastoDynShapes. ModelError for a bad model, ValueError/TypeError for a bad
    speed, an Error subclass when the library fails."""
    from .model import Model
    if not isinstance(model, Model):
        raise TypeError("elastodyn: model must be a rotbeam.Model")
    w = real(speed, "speed")
    if w < 0:
        raise ValueError(f"speed = {w}: expected >= 0")
    p = model._c_params()
    out, err = _lib.rb_elastodyn_shapes(), _lib.rb_error()
    check(_lib.rb_elastodyn_fit(ctypes.byref(p), w, ctypes.byref(out), ctypes.byref(err)), err)
    fits = {attr: ModePolynomial(list(m.coeff), m.rms, m.max_error, m.omega)
            for attr, m in (("flap1", out.flap1), ("flap2", out.flap2), ("edge1", out.edge1))}
    return ElastoDynShapes(speed=w, elements=p.elements, **fits)
