"""Natural frequencies against hub speed (a Campbell sweep): rotbeam modes."""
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
    """

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return (f"<rotbeam.Modes: {self.frequency.shape[0]} speeds x {self.frequency.shape[1]} "
                f"modes, {self.options}>")


def modes(model, speeds=(0, 0.3, 1, 3, 4.5), count=5, hub="clamped", plane="inplane",
          model_type=None, progress=None, shapes=False):
    """Natural frequencies of the beam at each hub speed, tracked into branches by the MAC
    (rb_campbell_create; the numbers of ``rotbeam modes``).

    model: a rotbeam.Model (its [beam], [hub], [mesh] keys are used); speeds: hub speeds
    [rad/s], each finite and >= 0, in the order swept; count: modes per speed (1..1000);
    hub: 'clamped' (prescribed speed) or 'free' (hub inertia, linearised about the spin);
    plane: 'inplane' or 'flapwise'; model_type: None (the model's model.type, default full, as
    ``rotbeam modes`` without --model), 'simplified', 'full' (axial + transverse, Coriolis
    coupling) or 'linear' (no centrifugal stiffening), as --model; progress: None or a callable progress(fraction) called between speeds
    (an exception raised in it, or Ctrl-C, stops the sweep and propagates).

    shapes: also the mode shapes (rb_campbell_create_shapes; see Modes).

    Returns a Modes object of (speeds x modes) arrays. Raises ModelError for a bad model,
    ValueError/TypeError for bad arguments, an Error subclass when the library fails.
    """
    from .model import Model
    if not isinstance(model, Model):
        raise TypeError("modes: model must be a rotbeam.Model")
    s = float_vector(speeds, "speeds", minimum=0.0)
    if s.size > 100000:
        raise ValueError(f"speeds: {s.size} given, at most 100000")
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
    p = model._c_params()
    T = _lib.rb_params_time_scale(ctypes.byref(p))

    prog = Progress(progress)
    handle, err = ctypes.c_void_p(), _lib.rb_error()
    if not isinstance(shapes, bool):
        raise TypeError("shapes must be True or False")
    compute = _lib.rb_campbell_create_shapes if shapes else _lib.rb_campbell_create
    with interruptible(prog):
        st = compute(ctypes.byref(p), ctypes.byref(o), s, s.size, prog.c,
                                      None, ctypes.byref(handle), ctypes.byref(err))
    try:
        prog.raise_pending()
        check(st, err)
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
    finally:
        _lib.rb_campbell_destroy(handle)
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
