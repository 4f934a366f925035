"""Models: an INI file and/or 'section.key' values on top of the built-in Table 1 system."""
import collections
import ctypes
import math
import numbers
import os

import numpy as np

from . import _lib
from .errors import check

KeyInfo = collections.namedtuple(
    "KeyInfo", "key section name type unit range default default_text choices doc")
KeyInfo.__doc__ = """One model key, as listed by ``rotbeam keys``.

key: "section.name"; type: "real", "integer", "boolean", "choice" or "path"; unit and range
as text ("kg/m^3", "> 0"; None when the key has none); default: the Table 1 value as a Python
value (float, int, bool, the word of a choice; None for a path or a value derived from other
keys); default_text: the default as the CLI prints it ("2700", "full", "-"); choices: the words
of a choice key (a tuple), else None; doc: one line."""


def _default_text(info):
    if info.default_text:
        return _lib.text(info.default_text)
    if math.isnan(info.default_value):
        return "-"
    return "%.6g" % info.default_value


def keys():
    """Every model key, in the order of ``rotbeam keys``: a list of KeyInfo."""
    out = []
    for i in range(_lib.rb_model_key_count()):
        info = _lib.rb_key_info()
        check(_lib.rb_model_key_info(i, ctypes.byref(info)), None)
        kind = _lib.text(info.type)
        choices = tuple(_lib.text(info.choices).split("|")) if info.choices else None
        v = info.default_value
        if math.isnan(v):
            default = None
        elif kind == "boolean":
            default = bool(v)
        elif kind == "choice":
            default = choices[int(v)]
        elif kind == "integer":
            default = int(v)
        else:
            default = v
        section, name = _lib.text(info.section), _lib.text(info.key)
        out.append(KeyInfo(f"{section}.{name}", section, name, kind, _lib.text(info.unit),
                           _lib.text(info.range), default, _default_text(info), choices,
                           _lib.text(info.doc)))
    return out


def value_text(value):
    """A Python value as the text a model file would hold: booleans as true/false, floats at
    full precision (repr: the shortest text that reads back as the same double)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"model value {value!r}: expected a number, a bool or a string, "
                    f"not {type(value).__name__}")


def _split_key(key):
    if not isinstance(key, str):
        raise TypeError(f"model key {key!r}: expected a 'section.key' string")
    section, dot, name = key.partition(".")
    if not dot or not section or not name:
        raise KeyError(f"model key '{key}': expected 'section.key' (see rotbeam.keys())")
    return section, name


class Model:
    """A rotbeam model: the built-in defaults (the paper's Table 1 system), then optionally an
    INI file, then 'section.key' values in order. A Model is immutable (and so may be shared
    by threads); ``with_values`` gives a changed copy.

        m = rotbeam.Model({'motion.speed': 3, 'mesh.elements': 10})
        m = rotbeam.Model.from_file('examples/kane.ini', **{'motion.speed': 3})
        m2 = m.with_values({'ppf.enabled': True})

    Values may be numbers, booleans or strings (the text of a model file). Every error the
    library finds raises rotbeam.ModelError with its message: the file and line or the
    override, the key, the value and the accepted range.
    """

    def __init__(self, values=None, **overrides):
        self._path = None
        self._values = []
        self._handle = ctypes.c_void_p()
        self._params = None
        self._options = None
        err = _lib.rb_error()
        check(_lib.rb_model_create(ctypes.byref(self._handle), ctypes.byref(err)), err, True)
        self._apply(values, overrides)

    @classmethod
    def from_file(cls, path, values=None, **overrides):
        """The model of an INI file (read on top of the defaults), then the values."""
        m = cls()
        m._read(path)
        m._apply(values, overrides)
        return m

    def with_values(self, values=None, **overrides):
        """A new Model: this one's file and values, then these."""
        m = Model()
        if self._path is not None:
            m._read(self._path)
        for k, t in self._values:
            m._set(k, t)
        m._apply(values, overrides)
        return m

    def _read(self, path):
        path = os.fspath(path)
        if not isinstance(path, str):
            raise TypeError(f"model path {path!r}: expected a str or os.PathLike")
        err = _lib.rb_error()
        check(_lib.rb_model_read_ini(self._handle, path.encode(), ctypes.byref(err)), err, True)
        self._path = path

    def _apply(self, values, overrides):
        items = []
        if values is not None:
            if not hasattr(values, "items"):
                raise TypeError("model values: expected a dict of 'section.key': value")
            items += list(values.items())
        items += list(overrides.items())
        for key, value in items:
            self._set(key, value_text(value))

    def _set(self, key, text):
        section, name = _split_key(key)
        err = _lib.rb_error()
        origin = f"override '{key}={text}'"
        st = _lib.rb_model_set_key(self._handle, section.encode(), name.encode(), text.encode(),
                                   origin.encode(), 0, ctypes.byref(err))
        check(st, err, True)
        self._values.append((key, text))
        self._params = self._options = None

    # ---- what the library resolves -----------------------------------------------------------

    def _c_params(self):
        """The rb_params of the model (checked like rotbeam's commands do)."""
        if self._params is None:
            p, err = _lib.rb_params(), _lib.rb_error()
            check(_lib.rb_model_params(self._handle, ctypes.byref(p), ctypes.byref(err)), err, True)
            self._params = p
        return self._params

    def _c_options(self):
        """The rb_sim_options of the model (its torque table points into this model)."""
        if self._options is None:
            self._c_params()
            o, err = _lib.rb_sim_options(), _lib.rb_error()
            st = _lib.rb_model_sim_options(self._handle, ctypes.byref(o), ctypes.byref(err))
            check(st, err, True)
            self._options = o
        return self._options

    def _c_analysis(self):
        """The rb_analysis_options of the model: the operating point and controllers that the
        analyses take (rb_sim_options_analysis of _c_options)."""
        a = _lib.rb_analysis_options()
        _lib.rb_sim_options_analysis(ctypes.byref(self._c_options()), ctypes.byref(a))
        return a

    @property
    def params(self):
        """The physical system as a dict (beam, hub, elements, mesh_node, damping_mass,
        damping_stiffness, tip, mesh_at_stations, sections: the property table's columns, n rows),
        in SI units."""
        return self._c_params().as_dict()

    @property
    def options(self):
        """The simulation options as a dict (model, profile, speed, ..., control)."""
        d = self._c_options().as_dict()
        for k in ("torque_t", "torque_v"):
            d.pop(k)
        return d

    @property
    def analysis(self):
        """What the analyses (stability, linearize, freqresp, reduce, tune) take, as a dict:
        model, speed [rad/s], hub (0: prescribed, 1: free, as with motion.profile = torque) and
        control (rb_model_analysis_options: no run setting enters an analysis)."""
        return self._c_analysis().as_dict()

    @property
    def time_scale(self):
        """sqrt(rho A L^4 / (E I)) [s] (rb_params_time_scale)."""
        return _lib.rb_params_time_scale(ctypes.byref(self._c_params()))

    @property
    def path(self):
        """The INI file the model was read from (None: none)."""
        return self._path

    @property
    def values(self):
        """The 'section.key' values applied after the file, in order, as text."""
        return dict(self._values)

    keys = staticmethod(keys)

    def __repr__(self):
        parts = [repr(self._path)] if self._path else []
        if self._values:
            parts.append(repr(dict(self._values)))
        return f"rotbeam.Model({', '.join(parts)})" if not self._path else \
            f"rotbeam.Model.from_file({', '.join(parts)})"

    def __del__(self):
        h = getattr(self, "_handle", None)
        if h:
            _lib.rb_model_destroy(h)
            self._handle = None
