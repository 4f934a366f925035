"""Natural frequencies against hub speed (a Campbell sweep): rotbeam modes."""
import contextlib
import ctypes

import numpy as np

from . import _lib
from ._util import Progress, choice, float_vector, integer, interruptible
from .errors import check

HUBS = ("clamped", "free")
PLANES = ("inplane", "flapwise")
# the names of rotbeam.h's rb_dyn_model, in its order: RB_MODEL_FULL = 0, SIMPLIFIED = 1, LINEAR = 2
MODAL_MODELS = ("full", "simplified", "linear")


class Modes:
    """The result of modes(): arrays of shape (speeds, modes), as the columns of the CSV of
    ``rotbeam modes`` (row k of the CSV is [k // count, k % count] here).

    speed (speeds,) [rad/s]; mode (ranks from 1); frequency [rad/s]; frequency_hz; lambda_
    (speed times the time scale; the CSV's 'lambda'); omega_bar (frequency times the time
    scale); branch (from 1, followed across speeds by the MAC); field ('transverse' or
    'axial'); axial (bool: field == 'axial'); axial_fraction; mac; ambiguous (bool);
    time_scale [s]; options (hub, plane, model, count).

    With shapes=True also the mode shape of every point, scaled to unit tip deflection (the
    CSV of ``rotbeam modes --shapes``, node rows): x (nodes,) [m] from the root; deflection
    and slope [1/m] (speeds, modes, nodes); hub_angle (speeds, modes) [rad per m of tip
    deflection], NaN for a clamped hub; scale (speeds, modes): 'tip' (v(L) = 1) or 'max'
    (a tip at rest: largest nodal deflection = 1); for the full model axial_in_phase and
    axial_quadrature (speeds, modes, nodes), the axial displacement per m of tip deflection.

    With harmonics=[n, ...] also crossings: the Crossings of this sweep (see crossings()).
    """

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<rotbeam.Modes: {self.frequency.shape[0]} speeds x {self.frequency.shape[1]} "
                f"modes, {self.options}>")


def _modal_options(model, count, hub, plane, model_type, what):
    """The checked rb_modal_options of a sweep and the name of its model type."""
    from .model import Model
    if not isinstance(model, Model):
        raise TypeError(f"{what}: model must be a rotbeam.Model")
    o = _lib.rb_modal_options()
    _lib.rb_modal_options_default(ctypes.byref(o))
    o.count = integer(count, "count", 1, 1000)
    o.hub = choice(hub, "hub", HUBS)
    o.plane = choice(plane, "plane", PLANES)
    if model_type is None:  # model.type decides, as in `rotbeam modes` without --model
        o.model = model.options["model"]
        model_type = MODAL_MODELS[o.model]
    else:
        o.model = choice(model_type, "model_type", MODAL_MODELS)
    return o, model_type


@contextlib.contextmanager
def _campbell(model, speeds, count, hub, plane, model_type, progress, shapes, what):
    """The rb_campbell handle of a sweep (rb_campbell_create, or _create_shapes), destroyed on
    leaving: yields (handle, rb_modal_options, model type name, time scale). Checks every
    argument first (TypeError/ValueError); an exception raised by progress, or Ctrl-C, stops
    the sweep and propagates."""
    o, model_type = _modal_options(model, count, hub, plane, model_type, what)
    s = float_vector(speeds, "speeds", minimum=0.0)
    if s.size > 100000:
        raise ValueError(f"speeds: {s.size} given, at most 100000")
    if not isinstance(shapes, bool):
        raise TypeError("shapes must be True or False")
    p = model._c_params()
    T = _lib.rb_params_time_scale(ctypes.byref(p))
    prog = Progress(progress)
    handle, err = ctypes.c_void_p(), _lib.rb_error()
    compute = _lib.rb_campbell_create_shapes if shapes else _lib.rb_campbell_create
    with interruptible(prog):
        st = compute(ctypes.byref(p), ctypes.byref(o), s, s.size, prog.c, None,
                     ctypes.byref(handle), ctypes.byref(err))
    try:
        prog.raise_pending()
        check(st, err)
        yield handle, o, model_type, T
    finally:
        _lib.rb_campbell_destroy(handle)


def modes(model, speeds=(0, 0.3, 1, 3, 4.5), count=5, hub="clamped", plane="inplane",
          model_type=None, progress=None, shapes=False, harmonics=None):
    """Natural frequencies of the beam at each hub speed, tracked into branches by the MAC
    (rb_campbell_create; the numbers of ``rotbeam modes``).

    model: a rotbeam.Model (its [beam], [hub], [mesh] keys are used); speeds: hub speeds
    [rad/s], each finite and >= 0, in the order swept; count: modes per speed (1..1000);
    hub: 'clamped' (prescribed speed) or 'free' (hub inertia, linearised about the spin);
    plane: 'inplane' or 'flapwise'; model_type: None (the model's model.type, default full, as
    ``rotbeam modes`` without --model), 'simplified', 'full' (axial + transverse, Coriolis
    coupling) or 'linear' (no centrifugal stiffening), as --model; progress: None or a callable
    progress(fraction) called between speeds (an exception raised in it, or Ctrl-C, stops the
    sweep and propagates).

    shapes: also the mode shapes (rb_campbell_create_shapes; see Modes).
    harmonics: None, or the n (1..1000) of the lines omega = n Omega: the result's
    ``crossings`` is then the Crossings of the same sweep (``rotbeam modes --harmonics LIST
    --crossings FILE``; see crossings()).

    Returns a Modes object of (speeds x modes) arrays. Raises ModelError for a bad model,
    ValueError/TypeError for bad arguments, an Error subclass when the library fails.
    """
    h = None if harmonics is None else _harmonics(harmonics)
    with _campbell(model, speeds, count, hub, plane, model_type, progress, shapes,
                   "modes") as (handle, o, model_type, T):
        ns = _lib.rb_campbell_speed_count(handle)
        nm = _lib.rb_campbell_mode_count(handle)
        f = {k: np.empty((ns, nm)) for k in ("speed", "frequency", "mac", "axial_fraction")}
        i = {k: np.empty((ns, nm), dtype=np.int64) for k in ("mode", "branch", "ambiguous",
                                                               "field")}
        pt = _lib.rb_mode_point()
        for a in range(ns):
            for b in range(nm):
                check(_lib.rb_campbell_get(handle, a, b, ctypes.byref(pt)), None)
                f["speed"][a, b], f["frequency"][a, b] = pt.speed, pt.omega
                f["mac"][a, b], f["axial_fraction"][a, b] = pt.mac, pt.axial_fraction
                i["mode"][a, b], i["branch"][a, b] = pt.mode, pt.branch
                i["ambiguous"][a, b], i["field"][a, b] = pt.ambiguous, pt.field
        extra = _shapes(handle, ns, nm, o.model == 0) if shapes else {}  # 0: RB_MODEL_FULL
        if h is not None:
            extra["crossings"] = _crossings(handle, h)
    axial = i["field"] == 1
    return Modes(speed=f["speed"][:, 0].copy(), mode=i["mode"], frequency=f["frequency"],
                 frequency_hz=f["frequency"] / (2 * np.pi), lambda_=f["speed"] * T,
                 omega_bar=f["frequency"] * T, branch=i["branch"],
                 field=np.where(axial, "axial", "transverse"), axial=axial,
                 axial_fraction=f["axial_fraction"], mac=f["mac"],
                 ambiguous=i["ambiguous"] != 0, time_scale=T,
                 options=dict(hub=hub, plane=plane, model_type=model_type, count=o.count),
                 **extra)


def _shapes(handle, ns, nm, full):
    nn = _lib.rb_campbell_node_count(handle)
    out = {"x": np.array([_lib.rb_campbell_node_position(handle, k) for k in range(nn)]),
           "deflection": np.empty((ns, nm, nn)), "slope": np.empty((ns, nm, nn)),
           "hub_angle": np.empty((ns, nm)), "scale": np.empty((ns, nm), dtype="<U3")}
    if full:
        out["axial_in_phase"] = np.empty((ns, nm, nn))
        out["axial_quadrature"] = np.empty((ns, nm, nn))
    v, th = np.empty(nn), np.empty(nn)
    alpha, scale = ctypes.c_double(), ctypes.c_int()
    for a in range(ns):
        for b in range(nm):
            check(_lib.rb_campbell_shape(handle, a, b, v, th, ctypes.byref(alpha),
                                         ctypes.byref(scale)), None)
            out["deflection"][a, b], out["slope"][a, b] = v, th
            out["hub_angle"][a, b] = alpha.value
            out["scale"][a, b] = ("tip", "max")[scale.value]
            if full:
                check(_lib.rb_campbell_shape_axial(handle, a, b, v, th), None)
                out["axial_in_phase"][a, b], out["axial_quadrature"][a, b] = v, th
    return out


# ---- crossings with the harmonics of the hub speed -----------------------------------------

MAX_HARMONICS = 1000  # lines per call (the CLI's --harmonics takes 16)
MAX_HARMONIC = 1000  # the largest n (rb_campbell_crossings)


class Crossings:
    """The result of crossings() (and Modes.crossings with modes(harmonics=...)): every crossing
    of a branch with a line omega = n Omega, sorted by speed, as the CSV of ``rotbeam modes
    --crossings``: arrays speed [rad/s] (Omega*, refined on the modal problem to ~1e-10
    relative), frequency [rad/s] (the branch's omega at Omega*, = n Omega*), frequency_hz, mode
    (the branch's rank at Omega*, from 1), branch (as in the Campbell diagram), harmonic (n),
    ambiguous (bool: the branch match at a bracketing speed was not clear-cut); harmonics (the
    n asked for)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __len__(self):
        return self.speed.size

    def __repr__(self):
        return f"<rotbeam.Crossings: {len(self)} crossings with n = {list(self.harmonics)}>"


def _harmonics(harmonics):
    """harmonics as a C int array (1..1000 each, 1..1000 of them)."""
    if isinstance(harmonics, (str, bytes)):
        raise TypeError("harmonics: expected integers n >= 1, not a string")
    try:
        h = list(harmonics)
    except TypeError:
        h = [harmonics]
    if not 1 <= len(h) <= MAX_HARMONICS:
        raise ValueError(f"harmonics: {len(h)} given, accepted 1 .. {MAX_HARMONICS}")
    return (ctypes.c_int * len(h))(*(integer(n, "harmonic", 1, MAX_HARMONIC) for n in h))


def _crossings(handle, h):
    x, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_campbell_crossings(handle, h, len(h), ctypes.byref(x), ctypes.byref(err)), err)
    try:
        n = _lib.rb_crossings_count(x)
        f = np.empty((2, n))
        i = np.empty((4, n), dtype=np.int64)
        q = _lib.rb_crossing()
        for k in range(n):
            check(_lib.rb_crossings_get(x, k, ctypes.byref(q)), None)
            f[:, k] = q.speed, q.omega
            i[:, k] = q.mode, q.branch, q.harmonic, q.ambiguous
    finally:
        _lib.rb_crossings_destroy(x)
    return Crossings(speed=f[0], frequency=f[1], frequency_hz=f[1] / (2 * np.pi), mode=i[0],
                     branch=i[1], harmonic=i[2], ambiguous=i[3] != 0, harmonics=tuple(h))


def crossings(model, harmonics=(1, 2), speeds=(0, 0.3, 1, 3, 4.5), count=5, hub="clamped",
              plane="inplane", model_type=None, progress=None):
    """Where the branches of the Campbell diagram meet the lines omega = n Omega
    (rb_campbell_crossings: the CSV of ``rotbeam modes --harmonics LIST --crossings FILE``).

    harmonics: the n (integers 1..1000, at most 1000 of them; default 1, 2 as the CLI's);
    speeds, count, hub, plane, model_type, progress: the sweep, as for modes(). A sign change
    of omega_b(Omega) - n Omega between consecutive speeds of a branch b is refined by solving
    the modal problem at trial speeds (regula falsi), the branch followed by its MAC: a branch
    that meets a line twice between two speeds of the sweep shows no sign change, so use a
    speed step small against the branch's curvature. Returns a Crossings (sorted by speed;
    possibly empty). The same checks and errors as modes().
    """
    h = _harmonics(harmonics)
    with _campbell(model, speeds, count, hub, plane, model_type, progress, False,
                   "crossings") as (handle, _o, _t, _T):
        return _crossings(handle, h)
