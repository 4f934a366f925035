"""Time-domain simulation: rotbeam simulate."""
import ctypes
import time

import numpy as np

from . import _lib
from ._util import Progress, interruptible
from .errors import SolverError, error_for

# The CSV column names of `rotbeam simulate`, each with its SI unit (docs/columns.md), in the
# order of the rb_sample fields; the fields' own names (t, tip_deflection, ...: the names of
# earlier versions) stay as aliases for a while: r.t is r.t_s, r["hub_speed"] is r["hub_speed_rad_s"].
COLUMNS = ("t_s", "tip_deflection_m", "tip_axial_m", "hub_angle_rad", "hub_speed_rad_s",
           "hub_acceleration_rad_s2", "hub_torque_n_m", "root_shear_n", "root_moment_n_m",
           "energy_j", "angular_momentum_kg_m2_s", "ppf_moment_n_m", "filter_state_rad",
           "mef_torque_n_m", "root_torque_n_m")
ALIASES = dict(zip(_lib.SAMPLE_FIELDS, COLUMNS))
assert len(COLUMNS) == len(_lib.SAMPLE_FIELDS)
# rb_stop_reason's names, by value (RB_STOP_NONE .. RB_STOP_FAILED)
STOP_REASONS = tuple(_lib.text(_lib.rb_stop_reason_name(k)) for k in range(7))
_NCOL = len(COLUMNS)
_ROW_BYTES = ctypes.sizeof(_lib.rb_sample)
assert _ROW_BYTES == 8 * _NCOL


class SimulationResult:
    """The result of simulate(): one float64 array per column of the CSV of
    ``rotbeam simulate`` (same names, same SI units, same numbers): t_s, tip_deflection_m,
    tip_axial_m, hub_angle_rad, hub_speed_rad_s, hub_acceleration_rad_s2, hub_torque_n_m,
    root_shear_n, root_moment_n_m, energy_j, angular_momentum_kg_m2_s, ppf_moment_n_m,
    filter_state_rad, mef_torque_n_m, root_torque_n_m (the exact torque of the hub on the beam,
    docs/equations.md). The names without the unit (t, tip_deflection, ...,
    those of earlier versions) are aliases of the same arrays, kept for a while.

    Also: columns (the names in CSV order); data (rows x columns array, CSV order);
    stats (dict: steps, residual_evals, jacobian_evals, newton_iters, newton_fails,
    error_test_fails, t_reached, wall_time [s]); complete (False when the run stopped early);
    stop_reason (why the run ended, rb_stop_reason_name of the library's rb_stop_reason: one of
    STOP_REASONS, 'done' for a complete run); stop_message (None, or the library's message
    saying when and why it stopped).
    """

    columns = COLUMNS

    def __init__(self, data, stats, complete, stop_reason, stop_message=None):
        self.data = data
        self.stats = stats
        self.complete = complete
        self.stop_reason = stop_reason
        self.stop_message = stop_message
        for k, name in enumerate(COLUMNS):
            setattr(self, name, data[:, k])
        for old, name in ALIASES.items():
            setattr(self, old, getattr(self, name))

    def __len__(self):
        return self.data.shape[0]

    def __getitem__(self, name):
        if name in ALIASES:
            name = ALIASES[name]
        return getattr(self, name) if name in COLUMNS else self.data[name]

    def __repr__(self):
        end = f"t = 0 .. {self.t[-1]:g} s" if len(self) else "no rows"
        return (f"<rotbeam.SimulationResult: {len(self)} rows, {end}, "
                f"{'complete' if self.complete else 'stopped: ' + str(self.stop_message)}>")


class _Recorder:
    """The rb_sample_fn: copies each row into a growing float64 buffer."""

    def __init__(self, capacity, progress):
        # Room for the expected rows, at most 65536 to start with (a long run with a small
        # step grows the buffer by doubling instead of reserving gigabytes up front).
        self.buf = np.empty((min(max(capacity, 2), 65536), _NCOL))
        self.n = 0
        self.progress = progress  # a Progress, whose pending exception is shared
        self.c = _lib.sample_fn(self._row)

    def _row(self, user, sample):
        if self.progress.pending is not None:
            return 1
        try:
            if self.n == self.buf.shape[0]:
                self.buf = np.concatenate([self.buf, np.empty_like(self.buf)])
            ctypes.memmove(self.buf.ctypes.data + self.n * _ROW_BYTES, sample, _ROW_BYTES)
            self.n += 1
            return 0
        except BaseException as e:  # Ctrl-C arrives in this bytecode: stop the run cleanly
            self.progress.pending = e
            return 1


def simulate(model, progress=None, allow_partial=False):
    """Integrates the model's equations of motion from t = 0 to output.duration
    (rb_sim_create + rb_sim_run: the run of ``rotbeam simulate MODEL``).

    model: a rotbeam.Model (every [model], [motion], [initial], [solver], [output], [ppf],
    [mef], [control] key and the system); progress: None or a callable progress(fraction of
    the duration); allow_partial: what to do when the integrator stops early (step limit, no
    convergence, a diverging motion): False raises rotbeam.SolverError (its .result holds the
    rows computed up to there), True returns that result with complete = False and the
    library's stop_reason (and its message in stop_message).

    Ctrl-C (KeyboardInterrupt), or an exception raised by progress, stops the run at the next
    output row: the simulation is released and the exception propagates, with the rows so far
    as its .result. The GIL is released while the library integrates, so several threads may
    simulate at once (each call has its own solver).
    """
    from .model import Model
    if not isinstance(model, Model):
        raise TypeError("simulate: model must be a rotbeam.Model")
    if not isinstance(allow_partial, bool):
        raise TypeError("simulate: allow_partial must be True or False")
    p, o = model._c_params(), model._c_options()
    prog = Progress(progress, with_null=True)
    rec = _Recorder(int(o.duration / o.step + 1e-9) + 2, prog)
    sim, err = ctypes.c_void_p(), _lib.rb_error()
    start = time.perf_counter()
    st = _lib.rb_sim_create(ctypes.byref(p), ctypes.byref(o), ctypes.byref(sim),
                            ctypes.byref(err))
    if st != 0:
        raise error_for(st, err)
    try:
        with interruptible(prog):
            st = _lib.rb_sim_run(sim, rec.c, None, prog.c, None, ctypes.byref(err))
        stats = _lib.rb_sim_stats()
        _lib.rb_sim_get_stats(sim, ctypes.byref(stats))
    finally:
        _lib.rb_sim_destroy(sim)
    wall = time.perf_counter() - start
    data = rec.buf[: rec.n].copy()
    step = o.step
    t = data[:, 0]
    for k in range(t.size):
        t[k] = _lib.rb_sim_output_time(t[k], step)
    d = stats.as_dict()
    d["wall_time"] = wall
    stopped = st in (-11, -12)  # RB_ERR_SOLVER, RB_ERR_NONFINITE: rows so far are delivered
    reason = _lib.text(_lib.rb_stop_reason_name(stats.stop_reason))
    result = SimulationResult(data, d, st == 0, reason, _lib.text(err.message) if stopped else None)
    if prog.pending is not None:
        try:
            prog.pending.result = result
        except AttributeError:  # an exception type that takes no attributes
            pass
        prog.raise_pending()
    if stopped and allow_partial:
        return result
    if st != 0:
        e = error_for(st, err)
        if isinstance(e, SolverError):
            e.result = result
        raise e
    return result
