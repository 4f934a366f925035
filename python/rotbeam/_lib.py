"""Low-level binding: the shared librotbeam loaded with ctypes.

Every C function this package calls is declared here once, with its argtypes and restype;
arrays pass as numpy.ctypeslib.ndpointer(float64, C_CONTIGUOUS), so a wrong array is a
ctypes.ArgumentError, never a crash. The structures mirror include/rotbeam.h field by field
(python/tests/test_abi.py compares every size and offset with the C compiler's). Nothing here is
friendly: see the other modules for the Python interface.

The library is looked for, in this order:
  1. the path in the environment variable ROTBEAM_LIBRARY (a build tree: build/librotbeam.so);
  2. the path recorded at installation (rotbeam/_install.py, written by cmake --install or by
     pip install with ROTBEAM_LIBRARY set), relative to the package or absolute;
  3. librotbeam.so.0 beside the package's files;
  4. the system's loader (ldconfig paths, LD_LIBRARY_PATH) for librotbeam.so.0.
The error when none loads lists every place tried and why it failed.
"""
import ctypes
import os

import numpy as np
from numpy.ctypeslib import ndpointer

SONAME = "librotbeam.so.0"

c_double_p = ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
c_double_1d = ndpointer(dtype=np.float64, ndim=1, flags="C_CONTIGUOUS")


class c_double_1d_or_null:
    """c_double_1d, or None for a NULL pointer (an optional array argument)."""

    @classmethod
    def from_param(cls, obj):
        return None if obj is None else c_double_1d.from_param(obj)


class LibraryNotFound(ImportError):
    """The shared librotbeam could not be loaded; the message lists where it was looked for."""


def _candidates():
    here = os.path.dirname(os.path.abspath(__file__))
    env = os.environ.get("ROTBEAM_LIBRARY")
    if env:
        # A directory is accepted too: the build tree.
        yield "ROTBEAM_LIBRARY", os.path.join(env, SONAME) if os.path.isdir(env) else env
        return
    try:
        from . import _install  # written at installation
        path = _install.LIBRARY
        yield "recorded at installation", path if os.path.isabs(path) else os.path.normpath(
            os.path.join(here, path))
    except ImportError:
        pass
    yield "beside the package", os.path.join(here, SONAME)
    yield "the system loader", SONAME


def _load():
    tried = []
    for where, path in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            tried.append(f"  {where}: {path}: {e}")
    raise LibraryNotFound(
        "cannot load the rotbeam shared library " + SONAME + "; tried:\n" + "\n".join(tried) +
        "\nBuild it (cmake --build build) and set ROTBEAM_LIBRARY=build/librotbeam.so, or install "
        "it (cmake --install build).")


lib, library_path = _load()

# ---- structures (include/rotbeam.h) ---------------------------------------------------------


class Struct(ctypes.Structure):
    def as_dict(self):
        out = {}
        for name, _ in self._fields_:
            v = getattr(self, name)
            out[name] = v.as_dict() if isinstance(v, Struct) else v
        return out


ERROR_MESSAGE_SIZE = 512


class rb_error(Struct):
    _fields_ = [("status", ctypes.c_int), ("message", ctypes.c_char * ERROR_MESSAGE_SIZE)]


class rb_beam_params(Struct):
    _fields_ = [(n, ctypes.c_double) for n in
                ("density", "youngs_modulus", "area", "second_moment", "length")]


class rb_hub_params(Struct):
    _fields_ = [("inertia", ctypes.c_double), ("radius", ctypes.c_double)]


MAX_STATIONS = 256  # RB_MAX_STATIONS


class rb_section_table(Struct):
    _fields_ = [("n", ctypes.c_int)] + [(n, ctypes.c_double * MAX_STATIONS) for n in
                                        ("station", "mass", "ei_inplane", "ei_flapwise", "ea",
                                         "rotary_inertia")]

    def as_dict(self):
        out = {"n": self.n}
        for name, _ in self._fields_[1:]:
            out[name] = list(getattr(self, name)[:self.n])
        return out


class rb_tip_params(Struct):
    _fields_ = [("mass", ctypes.c_double), ("inertia", ctypes.c_double)]


class rb_params(Struct):
    _fields_ = [("beam", rb_beam_params), ("hub", rb_hub_params), ("elements", ctypes.c_int),
                ("mesh_node", ctypes.c_double), ("damping_mass", ctypes.c_double),
                ("damping_stiffness", ctypes.c_double), ("tip", rb_tip_params),
                ("mesh_at_stations", ctypes.c_int), ("sections", rb_section_table)]


class rb_key_info(Struct):
    _fields_ = [("section", ctypes.c_char_p), ("key", ctypes.c_char_p), ("unit", ctypes.c_char_p),
                ("range", ctypes.c_char_p), ("doc", ctypes.c_char_p),
                ("default_value", ctypes.c_double), ("type", ctypes.c_char_p),
                ("choices", ctypes.c_char_p), ("default_text", ctypes.c_char_p)]


class rb_modal_options(Struct):
    _fields_ = [("hub", ctypes.c_int), ("plane", ctypes.c_int), ("model", ctypes.c_int),
                ("count", ctypes.c_int)]


class rb_mode_point(Struct):
    _fields_ = [("speed", ctypes.c_double), ("mode", ctypes.c_int), ("omega", ctypes.c_double),
                ("branch", ctypes.c_int), ("mac", ctypes.c_double), ("ambiguous", ctypes.c_int),
                ("field", ctypes.c_int), ("axial_fraction", ctypes.c_double)]


class rb_control_options(Struct):
    _fields_ = [("ppf_enabled", ctypes.c_int), ("ppf_gain", ctypes.c_double),
                ("ppf_damping", ctypes.c_double), ("ppf_frequency", ctypes.c_double),
                ("ppf_patch_length", ctypes.c_double), ("mef_enabled", ctypes.c_int),
                ("mef_g1", ctypes.c_double), ("mef_g2", ctypes.c_double),
                ("mef_g3", ctypes.c_double), ("sample_time", ctypes.c_double),
                ("delay", ctypes.c_double)]


class rb_sim_options(Struct):
    _fields_ = [("model", ctypes.c_int), ("profile", ctypes.c_int), ("speed", ctypes.c_double),
                ("spinup_time", ctypes.c_double), ("torque", ctypes.c_double),
                ("torque_t", ctypes.POINTER(ctypes.c_double)),
                ("torque_v", ctypes.POINTER(ctypes.c_double)), ("torque_n", ctypes.c_int),
                ("tip_deflection", ctypes.c_double), ("rtol", ctypes.c_double),
                ("atol", ctypes.c_double), ("duration", ctypes.c_double),
                ("step", ctypes.c_double), ("max_steps", ctypes.c_long),
                ("control", rb_control_options), ("method", ctypes.c_int)]


class rb_analysis_options(Struct):
    _fields_ = [("model", ctypes.c_int), ("speed", ctypes.c_double), ("hub", ctypes.c_int),
                ("control", rb_control_options)]


SAMPLE_FIELDS = ("t", "tip_deflection", "tip_axial", "hub_angle", "hub_speed",
                 "hub_acceleration", "hub_torque", "root_shear", "root_moment", "energy",
                 "angular_momentum", "ppf_moment", "filter_state", "mef_torque", "root_torque")


class rb_sample(Struct):
    _fields_ = [(n, ctypes.c_double) for n in SAMPLE_FIELDS]


class rb_sim_stats(Struct):
    _fields_ = [(n, ctypes.c_long) for n in ("steps", "residual_evals", "jacobian_evals",
                                             "newton_iters", "newton_fails", "error_test_fails")]
    _fields_ += [("t_reached", ctypes.c_double), ("factorizations", ctypes.c_long),
                 ("wall_ms", ctypes.c_double), ("stop_reason", ctypes.c_int),
                 ("stop_detail", ctypes.c_char * 200)]


class rb_eigenvalue(Struct):
    _fields_ = [("re", ctypes.c_double), ("im", ctypes.c_double), ("frequency", ctypes.c_double),
                ("damping_ratio", ctypes.c_double), ("rigid", ctypes.c_int)]


TUNE_MAX_GAINS = 4


class rb_tune_speed_eval(Struct):
    _fields_ = [("speed", ctypes.c_double), ("damping", ctypes.c_double),
                ("decay", ctypes.c_double), ("frequency", ctypes.c_double),
                ("modes", ctypes.c_int), ("max_ratio", ctypes.c_double), ("verdict", ctypes.c_int)]


class rb_tune_eval(Struct):
    _fields_ = [("objective", ctypes.c_double), ("constraint", ctypes.c_double),
                ("verdict", ctypes.c_int)]


class rb_tune_result(Struct):
    _fields_ = [("gains", ctypes.c_double * TUNE_MAX_GAINS), ("objective", ctypes.c_double),
                ("verdict", ctypes.c_int), ("feasible", ctypes.c_int), ("start", ctypes.c_int),
                ("evaluations", ctypes.c_int), ("nlopt_result", ctypes.c_int),
                ("nlopt_result_name", ctypes.c_char_p)]


class rb_crossing(Struct):
    _fields_ = [("speed", ctypes.c_double), ("omega", ctypes.c_double), ("mode", ctypes.c_int),
                ("branch", ctypes.c_int), ("harmonic", ctypes.c_int), ("ambiguous", ctypes.c_int)]


POLY_TERMS = 5  # RB_POLY_TERMS: coefficients of x^2 .. x^6


class rb_mode_poly(Struct):
    _fields_ = [("coeff", ctypes.c_double * POLY_TERMS), ("omega", ctypes.c_double),
                ("rms", ctypes.c_double), ("max_error", ctypes.c_double)]


class rb_elastodyn_shapes(Struct):
    _fields_ = [("flap1", rb_mode_poly), ("flap2", rb_mode_poly), ("edge1", rb_mode_poly)]


# ---- functions ------------------------------------------------------------------------------

P = ctypes.POINTER
vp = ctypes.c_void_p  # opaque handles
i32 = ctypes.c_int
f64 = ctypes.c_double
err_p = P(rb_error)
progress_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double)
sample_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, P(rb_sample))
locus_setup_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double, P(rb_params),
                                  P(rb_analysis_options), err_p)

_SIGNATURES = {
    # name: (restype, argtypes)
    "rb_version": (ctypes.c_char_p, []),
    "rb_status_name": (ctypes.c_char_p, [i32]),
    "rb_status_text": (ctypes.c_char_p, [i32]),
    "rb_params_default": (None, [P(rb_params)]),
    "rb_params_check": (i32, [P(rb_params), err_p]),
    "rb_params_time_scale": (f64, [P(rb_params)]),
    "rb_params_beam_inertia": (f64, [P(rb_params)]),
    "rb_model_create": (i32, [P(vp), err_p]),
    "rb_model_destroy": (None, [vp]),
    "rb_model_read_ini": (i32, [vp, ctypes.c_char_p, err_p]),
    "rb_model_set": (i32, [vp, ctypes.c_char_p, err_p]),
    "rb_model_set_key": (i32, [vp, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p,
                               ctypes.c_char_p, i32, err_p]),
    "rb_model_params": (i32, [vp, P(rb_params), err_p]),
    "rb_model_sim_options": (i32, [vp, P(rb_sim_options), err_p]),
    "rb_model_key_count": (i32, []),
    "rb_model_key_info": (i32, [i32, P(rb_key_info)]),
    "rb_modal_options_default": (None, [P(rb_modal_options)]),
    "rb_modal_create": (i32, [P(rb_params), P(rb_modal_options), P(vp), err_p]),
    "rb_modal_destroy": (None, [vp]),
    "rb_modal_shape_size": (i32, [vp]),
    "rb_modal_solve": (i32, [vp, f64, c_double_p, P(f64), P(f64), err_p]),
    "rb_control_options_default": (None, [P(rb_control_options), f64]),
    "rb_campbell_create": (i32, [P(rb_params), P(rb_modal_options), c_double_1d, i32,
                                  progress_fn, vp, P(vp), err_p]),
    "rb_campbell_destroy": (None, [vp]),
    "rb_campbell_create_shapes": (i32, [P(rb_params), P(rb_modal_options), c_double_1d, i32,
                                         progress_fn, vp, P(vp), err_p]),
    "rb_campbell_has_shapes": (i32, [vp]),
    "rb_campbell_node_count": (i32, [vp]),
    "rb_campbell_node_position": (f64, [vp, i32]),
    "rb_campbell_shape": (i32, [vp, i32, i32, c_double_1d, c_double_1d, P(f64), P(i32)]),
    "rb_campbell_shape_axial": (i32, [vp, i32, i32, c_double_1d, c_double_1d]),
    "rb_campbell_speed_count": (i32, [vp]),
    "rb_campbell_mode_count": (i32, [vp]),
    "rb_campbell_get": (i32, [vp, i32, i32, P(rb_mode_point)]),
    "rb_campbell_crossings": (i32, [vp, P(i32), i32, P(vp), err_p]),
    "rb_crossings_destroy": (None, [vp]),
    "rb_crossings_count": (i32, [vp]),
    "rb_crossings_get": (i32, [vp, i32, P(rb_crossing)]),
    "rb_polyfit_shape": (i32, [i32, c_double_1d, c_double_1d, c_double_1d_or_null, c_double_1d,
                               P(f64), err_p]),
    "rb_elastodyn_fit": (i32, [P(rb_params), f64, P(rb_elastodyn_shapes), err_p]),
    "rb_sim_options_default": (None, [P(rb_sim_options)]),
    "rb_sim_options_check": (i32, [P(rb_sim_options), err_p]),
    "rb_sim_create": (i32, [P(rb_params), P(rb_sim_options), P(vp), err_p]),
    "rb_sim_destroy": (None, [vp]),
    "rb_sim_run": (i32, [vp, sample_fn, vp, progress_fn, vp, err_p]),
    "rb_sim_get_stats": (None, [vp, P(rb_sim_stats)]),
    "rb_sim_output_time": (f64, [f64, f64]),
    "rb_verdict_name": (ctypes.c_char_p, [i32]),
    "rb_analysis_options_default": (None, [P(rb_analysis_options)]),
    "rb_analysis_options_check": (i32, [P(rb_analysis_options), err_p]),
    "rb_sim_options_analysis": (None, [P(rb_sim_options), P(rb_analysis_options)]),
    "rb_model_analysis_options": (i32, [vp, P(rb_analysis_options), err_p]),
    "rb_stability_create": (i32, [P(rb_params), P(rb_analysis_options), P(vp), err_p]),
    "rb_stability_destroy": (None, [vp]),
    "rb_stability_count": (i32, [vp]),
    "rb_stability_get": (i32, [vp, i32, P(rb_eigenvalue)]),
    "rb_stability_verdict": (i32, [vp]),
    "rb_stability_least_damped": (i32, [vp]),
    "rb_stability_effective_inertia": (f64, [vp]),
    "rb_stability_sample_time": (f64, [vp]),
    "rb_stability_largest_g3": (i32, [P(rb_params), P(rb_analysis_options), f64, P(f64), err_p]),
    "rb_plant_create": (i32, [P(rb_params), P(rb_analysis_options), P(vp), err_p]),
    "rb_plant_destroy": (None, [vp]),
    "rb_plant_size": (None, [vp, P(i32), P(i32), P(i32)]),
    "rb_plant_matrix": (P(f64), [vp, ctypes.c_char]),
    "rb_plant_state_name": (ctypes.c_char_p, [vp, i32]),
    "rb_plant_input_name": (ctypes.c_char_p, [i32]),
    "rb_plant_output_name": (ctypes.c_char_p, [i32]),
    "rb_stop_reason_name": (ctypes.c_char_p, [i32]),
    "rb_plant_reduce": (i32, [P(rb_params), P(rb_analysis_options), i32, i32, P(vp), err_p]),
    "rb_loop_name": (ctypes.c_char_p, [i32]),
    "rb_freqresp_create": (i32, [P(rb_params), P(rb_analysis_options), i32, P(vp), err_p]),
    "rb_freqresp_destroy": (None, [vp]),
    "rb_freqresp_state_count": (i32, [vp]),
    "rb_freqresp_input_count": (i32, []),
    "rb_freqresp_output_count": (i32, []),
    "rb_freqresp_input_name": (ctypes.c_char_p, [i32]),
    "rb_freqresp_output_name": (ctypes.c_char_p, [i32]),
    "rb_freqresp_eval": (i32, [vp, i32, c_double_1d, c_double_1d, c_double_1d, c_double_1d, c_double_1d,
                               P(i32), err_p]),
    "rb_locus_create": (i32, [locus_setup_fn, vp, c_double_1d, i32, i32, P(vp), err_p]),
    "rb_locus_destroy": (None, [vp]),
    "rb_locus_point_count": (i32, [vp]),
    "rb_locus_mode_count": (i32, [vp]),
    "rb_locus_get": (i32, [vp, i32, i32, P(f64), P(f64), P(f64), P(i32)]),
    "rb_locus_crossing_count": (i32, [vp]),
    "rb_locus_crossing": (i32, [vp, i32, P(f64), P(i32)]),
    "rb_locus_crossing_mode": (i32, [vp, i32, P(i32), P(f64), P(f64)]),
    "rb_locus_mac": (f64, [vp, i32, i32]),
    "rb_tune_gain_name": (ctypes.c_char_p, [i32]),
    "rb_tune_gain_from_name": (i32, [ctypes.c_char_p]),
    "rb_tune_objective_name": (ctypes.c_char_p, [i32]),
    "rb_tune_algorithm_name": (ctypes.c_char_p, [i32]),
    "rb_tune_create": (i32, [P(rb_params), P(rb_analysis_options), P(vp), err_p]),
    "rb_tune_destroy": (None, [vp]),
    "rb_tune_add_gain": (i32, [vp, i32, err_p]),
    "rb_tune_set_bounds": (i32, [vp, i32, f64, f64, err_p]),
    "rb_tune_set_speeds": (i32, [vp, c_double_1d, i32, err_p]),
    "rb_tune_set_objective": (i32, [vp, i32, i32, err_p]),
    "rb_tune_set_algorithm": (i32, [vp, i32, err_p]),
    "rb_tune_set_starts": (i32, [vp, i32, ctypes.c_ulonglong, err_p]),
    "rb_tune_set_stopping": (i32, [vp, f64, i32, err_p]),
    "rb_tune_prepare": (i32, [vp, err_p]),
    "rb_tune_gain_count": (i32, [vp]),
    "rb_tune_get_gain": (i32, [vp, i32, P(i32), P(f64), P(f64)]),
    "rb_tune_speed_count": (i32, [vp]),
    "rb_tune_start_count": (i32, [vp]),
    "rb_tune_start_point": (i32, [vp, i32, c_double_1d]),
    "rb_tune_evaluate": (i32, [vp, c_double_1d, P(rb_tune_eval), P(rb_tune_speed_eval), err_p]),
    "rb_tune_run_start": (i32, [vp, i32, P(rb_tune_result), err_p]),
    "rb_tune_pick": (i32, [vp, P(rb_tune_result), i32, P(rb_tune_result), err_p]),
}


def _declare():
    for name, (restype, argtypes) in _SIGNATURES.items():
        f = getattr(lib, name)
        f.restype = restype
        f.argtypes = argtypes
        globals()[name] = f


_declare()

# Status codes (include/rotbeam.h RB_STATUS_LIST), read from the library itself.
STATUS_CODES = tuple(range(0, -64, -1))


def status_name(code):
    return rb_status_name(code).decode()


def status_text(code):
    return rb_status_text(code).decode()


def text(b):
    """A C string (bytes or None) as str (None stays None)."""
    return None if b is None else b.decode("utf-8", "replace")
