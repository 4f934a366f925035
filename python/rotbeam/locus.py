"""The root locus of the closed loop against one model key: rotbeam locus."""
import collections
import ctypes

import numpy as np

from . import _lib
from ._util import float_vector, integer, interruptible
from .control import VERDICTS
from .errors import Error, check

CANCELLED = -10  # RB_ERR_CANCELLED

LocusCrossing = collections.namedtuple("LocusCrossing",
                                       "value unstable_above branch eigenvalue sample_time angle")
LocusCrossing.__doc__ = """A change of stability on a locus: value (the last value of the key on
the stable side, bisected to a relative 1e-7); unstable_above (True: the loop is unstable above
value, False: below it); branch (the tracked branch, from 1, that crosses Re = 0 there, or None
when none crosses continuously: an eigenvalue from infinity, as at the ideal MEF loop's g3
bound); eigenvalue (complex [1/s]: the rightmost eigenvalue just past the boundary; ln(z)/T for
a digital loop); sample_time (T of the digital loop at value, 0 for an ideal loop) and angle
(of z on the unit circle, eigenvalue.imag * T [rad]; None for an ideal loop): what ``rotbeam
locus`` prints."""


class Locus:
    """The result of locus(): key; value (n,) the key's values; arrays (n values x K branches):
    eigenvalues (complex [1/s], NaN where a value has fewer modes), re, im, frequency (|lambda|
    [rad/s]), frequency_hz, damping_ratio (-re / |lambda|), mac (the branch's MAC with the value
    before: NaN at the first value and where it was matched by eigenvalue); unstable (n,) bool
    and verdict (n,) ('stable', 'marginal' or 'unstable') of each value; crossings (a list of
    LocusCrossing, in increasing value). Row [i, k] is row i * K + k of the CSV of
    ``rotbeam locus -o`` (branch k + 1)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<rotbeam.Locus: {self.key} at {self.value.size} values x "
                f"{self.eigenvalues.shape[1]} branches, {len(self.crossings)} crossings>")


class _Setup:
    """The rb_locus_setup_fn: the model with 'key=value' applied last (the value as the CLI's
    '%.17g' text). An exception raised there (a ModelError for a value the key refuses,
    KeyboardInterrupt) stops the locus and is re-raised by the caller (self.pending)."""

    def __init__(self, model, key):
        self.model, self.key, self.pending = model, key, None
        self.c = _lib.locus_setup_fn(self._call)

    def _call(self, user, value, p, a, err):
        if self.pending is not None:
            return CANCELLED
        try:
            m = self.model.with_values({self.key: "%.17g" % value})
            cp, ca = m._c_params(), m._c_analysis()
            ctypes.memmove(p, ctypes.byref(cp), ctypes.sizeof(cp))
            ctypes.memmove(a, ctypes.byref(ca), ctypes.sizeof(ca))
            return 0
        except BaseException as e:  # noqa: B902 (KeyboardInterrupt must stop the locus too)
            self.pending = e
            status = e.status if isinstance(e, Error) and e.status else CANCELLED
            if err:
                err[0].status = status
                err[0].message = str(e).encode("utf-8", "replace")[:_lib.ERROR_MESSAGE_SIZE - 1]
            return status


def _points(h):
    n, K = _lib.rb_locus_point_count(h), _lib.rb_locus_mode_count(h)
    value, ev, mac = np.empty(n), np.empty((n, K), dtype=complex), np.empty((n, K))
    verdict = np.empty(n, dtype=np.int64)
    v, re, im, vd = ctypes.c_double(), ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
    for i in range(n):
        for k in range(K):
            check(_lib.rb_locus_get(h, i, k, ctypes.byref(v), ctypes.byref(re), ctypes.byref(im),
                                    ctypes.byref(vd)), None)
            ev[i, k] = complex(re.value, im.value)
            mac[i, k] = _lib.rb_locus_mac(h, i, k)
        value[i], verdict[i] = v.value, vd.value
    return value, ev, mac, verdict


def _sample_time(setup, value):
    """T of the loop at value, as the CLI decides it: > 0 with a controller enabled, else 0."""
    c = setup.model.with_values({setup.key: "%.17g" % value}).analysis["control"]
    digital = c["sample_time"] > 0 and (c["ppf_enabled"] or c["mef_enabled"])
    return c["sample_time"] if digital else 0.0


def _crossings(h, setup):
    out = []
    x, above, branch = ctypes.c_double(), ctypes.c_int(), ctypes.c_int()
    re, im = ctypes.c_double(), ctypes.c_double()
    for i in range(_lib.rb_locus_crossing_count(h)):
        check(_lib.rb_locus_crossing(h, i, ctypes.byref(x), ctypes.byref(above)), None)
        check(_lib.rb_locus_crossing_mode(h, i, ctypes.byref(branch), ctypes.byref(re),
                                          ctypes.byref(im)), None)
        T = _sample_time(setup, x.value)
        out.append(LocusCrossing(x.value, bool(above.value),
                                 branch.value + 1 if branch.value >= 0 else None,
                                 complex(re.value, im.value), T, im.value * T if T else None))
    return out


def locus(model, key, values, modes=4):
    """The closed-loop eigenvalues (as stability()) of the `modes` (1..64) lowest-frequency
    non-rigid modes as the model key `key` ('section.key', e.g. 'mef.g3', 'motion.speed',
    'ppf.gain', 'control.sample_time') takes each of `values` (at least 2, finite, strictly
    increasing; at most 100000), tracked from value to value by eigenvector continuity, and
    every change between 'not unstable' and 'unstable' located by bisection on the key to a
    relative 1e-7 (rb_locus_create: the numbers of ``rotbeam locus MODEL --vary KEY=LIST
    --modes K``). Each value is applied after the model's own file and values, as the text
    '%.17g' (what the CLI applies after its --set list).

    Returns a Locus. Raises ModelError (or its status subclass) for a value the key refuses,
    rotbeam.InvalidArgumentError when the key does not change the loop (the same eigenvalues
    and verdicts at every value), ValueError/TypeError/KeyError for bad arguments. Ctrl-C in
    the main thread stops it at the next value (KeyboardInterrupt)."""
    from .model import Model, _split_key
    if not isinstance(model, Model):
        raise TypeError("locus: model must be a rotbeam.Model")
    _split_key(key)
    v = float_vector(values, "values")
    if v.size < 2:
        raise ValueError(f"values: {v.size} given, a locus needs at least 2")
    if v.size > 100000:
        raise ValueError(f"values: {v.size} given, at most 100000")
    if np.any(np.diff(v) <= 0):
        raise ValueError("values: they must increase strictly")
    K = integer(modes, "modes", 1, 64)
    setup = _Setup(model, key)
    h, err = ctypes.c_void_p(), _lib.rb_error()
    with interruptible(setup):
        st = _lib.rb_locus_create(setup.c, None, v, v.size, K, ctypes.byref(h), ctypes.byref(err))
    try:
        if setup.pending is not None:
            e, setup.pending = setup.pending, None
            raise e
        check(st, err)
        value, ev, mac, verdict = _points(h)
        crossings = _crossings(h, setup)
    finally:
        _lib.rb_locus_destroy(h)
    f = np.hypot(ev.real, ev.imag)  # as the CLI's hypot(re, im)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = np.where(f > 0, -ev.real / f, np.nan)
    return Locus(key=key, value=value, eigenvalues=ev, re=ev.real.copy(), im=ev.imag.copy(),
                 frequency=f, frequency_hz=f / (2 * np.pi), damping_ratio=zeta, mac=mac,
                 unstable=verdict == VERDICTS.index("unstable"),
                 verdict=np.array([VERDICTS[k] for k in verdict]), crossings=crossings)
