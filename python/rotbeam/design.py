"""Control design on the plant: frequency response and modal reduced models
(rotbeam freqresp, rotbeam reduce)."""
import ctypes

import numpy as np

from . import _lib
from ._util import float_vector, integer
from .control import _model, _plant_from_handle
from .errors import check

LOOPS = ("open", "closed")


def _names(count, name):
    return [_lib.text(name(i)) for i in range(count())]


INPUTS = _names(_lib.rb_freqresp_input_count, _lib.rb_freqresp_input_name)
OUTPUTS = _names(_lib.rb_freqresp_output_count, _lib.rb_freqresp_output_name)


class FrequencyResponse:
    """The result of freqresp(): omega (n frequencies [rad/s]); response (complex, n x 4 x 2:
    [frequency, output, input]); magnitude, phase_deg (the same shape; phase unwrapped along
    each path, as the CSV of ``rotbeam freqresp``); inputs, outputs (names, in the order of the
    last two axes); loop ('open' or 'closed'); undetermined (DC values the free hub's limit
    cannot determine, NaN in response). ``fr['tip_deflection', 'piezo_moment']`` is one path
    (complex, n)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __getitem__(self, path):
        output, input_ = path
        return self.response[:, self.outputs.index(output), self.inputs.index(input_)]

    def __repr__(self):
        return (f"<rotbeam.FrequencyResponse: {self.loop} loop, {self.omega.size} frequencies, "
                f"{len(self.outputs)} outputs x {len(self.inputs)} inputs>")


def freqresp(model, omega, loop="open"):
    """The frequency response of the plant linearised about the steady spin at motion.speed
    (rb_freqresp_create + rb_freqresp_eval: the numbers of ``rotbeam freqresp``), at the
    frequencies omega [rad/s] (finite, >= 0, strictly increasing). loop='open': the plant alone
    (hub free); 'closed': with the model's PPF and/or MEF, ideal, or for a digital controller
    (control.sample_time > 0) the discrete loop's response G(e^{j omega T}) up to pi / T.
    Inputs hub_torque, piezo_moment [N m]; outputs tip_deflection [m], piezo_sensor [rad],
    root_torque [N m], hub_angle [rad]. See docs/control-design.md."""
    p, o = _model(model, "freqresp")
    if loop not in LOOPS:
        raise ValueError(f"loop = {loop!r}: expected 'open' or 'closed'")
    w = float_vector(omega, "omega")
    if w.size == 0:
        raise ValueError("omega: no frequencies")
    h, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_freqresp_create(ctypes.byref(p), ctypes.byref(o), LOOPS.index(loop), ctypes.byref(h),
                                  ctypes.byref(err)), err)
    ny, nu = len(OUTPUTS), len(INPUTS)
    re, im, mag, ph = (np.empty(w.size * ny * nu) for _ in range(4))
    und = ctypes.c_int()
    try:
        check(_lib.rb_freqresp_eval(h, w.size, w, re, im, mag, ph, ctypes.byref(und), ctypes.byref(err)), err)
    finally:
        _lib.rb_freqresp_destroy(h)
    shape = (w.size, ny, nu)
    return FrequencyResponse(omega=w.copy(), response=(re + 1j * im).reshape(shape),
                             magnitude=mag.reshape(shape), phase_deg=ph.reshape(shape),
                             inputs=list(INPUTS), outputs=list(OUTPUTS), loop=loop,
                             undetermined=und.value)


def reduce(model, modes, static_correction=False):
    """A modal reduced model of the open-loop plant (rb_plant_reduce: ``rotbeam reduce``): the
    free hub's rigid rotation and the `modes` lowest flexible modes at motion.speed, states
    [eta; eta'], the same inputs and outputs as linearize(); static_correction adds the
    truncated modes' quasi-static response to D. Returns a Plant."""
    p, o = _model(model, "reduce")
    k = integer(modes, "modes", 1, 100000)
    if not isinstance(static_correction, bool):
        raise TypeError("reduce: static_correction must be True or False")
    h, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_plant_reduce(ctypes.byref(p), ctypes.byref(o), k, int(static_correction), ctypes.byref(h),
                               ctypes.byref(err)), err)
    return _plant_from_handle(h, o.speed)
