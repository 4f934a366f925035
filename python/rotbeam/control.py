"""Closed-loop stability, the largest stable MEF gain, the linear plant and gain tuning:
rotbeam stability, linearize and tune."""
import concurrent.futures
import ctypes
import math
import threading

import numpy as np

from . import _lib
from ._util import Progress, choice, float_vector, integer, real
from .errors import RangeError, check, error_for

VERDICTS = ("stable", "marginal", "unstable")


def _model(model, what):
    from .model import Model
    if not isinstance(model, Model):
        raise TypeError(f"{what}: model must be a rotbeam.Model")
    return model._c_params(), model._c_analysis()


class Stability:
    """The result of stability(): the closed-loop eigenvalues with Im >= 0 (one per conjugate
    pair) sorted by |lambda|, as the CSV of ``rotbeam stability -o``: arrays eigenvalues
    (complex), re, im [1/s], frequency [rad/s], frequency_hz, damping_ratio, rigid (bool);
    verdict ('stable', 'marginal' or 'unstable'); least_damped (0-based index of the least
    damped non-rigid eigenvalue, None when there is none); effective_inertia [kg m^2] (NaN
    when the hub is not a degree of freedom); sample_time (T of a sampled-data analysis, whose
    eigenvalues are ln(z)/T; 0 for an ideal loop)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    @property
    def stable(self):
        """True unless the verdict is 'unstable'."""
        return self.verdict != "unstable"

    def __len__(self):
        return self.re.size

    def __repr__(self):
        return f"<rotbeam.Stability: {len(self)} eigenvalues, {self.verdict}>"


def stability(model):
    """Linearises plant + controllers about the steady spin at motion.speed and computes the
    closed-loop eigenvalues (rb_stability_create: the numbers of ``rotbeam stability``). A
    digital controller (control.sample_time > 0) gets the sampled-data analysis."""
    p, o = _model(model, "stability")
    h, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_stability_create(ctypes.byref(p), ctypes.byref(o), ctypes.byref(h),
                                    ctypes.byref(err)), err)
    try:
        n = _lib.rb_stability_count(h)
        f = np.empty((4, n))
        rigid = np.empty(n, dtype=bool)
        e = _lib.rb_eigenvalue()
        for k in range(n):
            check(_lib.rb_stability_get(h, k, ctypes.byref(e)), None)
            f[:, k] = e.re, e.im, e.frequency, e.damping_ratio
            rigid[k] = bool(e.rigid)
        least = _lib.rb_stability_least_damped(h)
        return Stability(eigenvalues=f[0] + 1j * f[1], re=f[0], im=f[1], frequency=f[2],
                         frequency_hz=f[2] / (2 * np.pi), damping_ratio=f[3], rigid=rigid,
                         verdict=VERDICTS[_lib.rb_stability_verdict(h)],
                         least_damped=least if least >= 0 else None,
                         effective_inertia=_lib.rb_stability_effective_inertia(h),
                         sample_time=_lib.rb_stability_sample_time(h))
    finally:
        _lib.rb_stability_destroy(h)


def largest_g3(model, g3_max=None):
    """The largest MEF gain g3 in [0, g3_max] for which the closed loop (the other gains as
    the model has them) is not unstable, by bisection to a relative 1e-6
    (rb_stability_largest_g3; the 'largest stable g3' line of ``rotbeam stability``).
    g3_max defaults to the model's mef.g3. MEF must be enabled (InvalidArgumentError). Raises
    rotbeam.RangeError ("the closed loop is unstable already with g3 = 0") when none is."""
    p, o = _model(model, "largest_g3")
    g3_max = o.control.mef_g3 if g3_max is None else real(g3_max, "g3_max")
    if g3_max < 0:
        raise ValueError(f"g3_max = {g3_max}: expected >= 0")
    g3, err = ctypes.c_double(), _lib.rb_error()
    check(_lib.rb_stability_largest_g3(ctypes.byref(p), ctypes.byref(o), g3_max,
                                       ctypes.byref(g3), ctypes.byref(err)), err)
    if math.isnan(g3.value):  # the library's finding (RB_OK, NaN): kept as the exception it was
        raise RangeError("the closed loop is unstable already with g3 = 0", RangeError.status)
    return g3.value


class Plant:
    """The open-loop plant x' = A x + B u, y = C x + D u about the steady spin (hub free, no
    controller): A, B, C, D (float64 arrays, nx x nx, nx x 2, 3 x nx, 3 x 2: the files of
    ``rotbeam linearize``), states, inputs, outputs (names), speed [rad/s].
    ``scipy.signal.StateSpace(*plant)`` (or ``plant.A, plant.B, ...``) builds the LTI system."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __iter__(self):
        return iter((self.A, self.B, self.C, self.D))

    def __repr__(self):
        return (f"<rotbeam.Plant: {len(self.states)} states, inputs {self.inputs}, "
                f"outputs {self.outputs}>")


def _plant_from_handle(h, speed):
    """The Plant held by the rb_plant handle h (destroyed here, also on an error)."""
    try:
        nx, nu, ny = ctypes.c_int(), ctypes.c_int(), ctypes.c_int()
        _lib.rb_plant_size(h, ctypes.byref(nx), ctypes.byref(nu), ctypes.byref(ny))
        nx, nu, ny = nx.value, nu.value, ny.value
        mats = {}
        for which, shape in (("A", (nx, nx)), ("B", (nx, nu)), ("C", (ny, nx)), ("D", (ny, nu))):
            ptr = _lib.rb_plant_matrix(h, which.encode())
            if not ptr:
                raise error_for(-2, None)
            mats[which] = np.ctypeslib.as_array(ptr, shape=shape).copy()
        states = [_lib.text(_lib.rb_plant_state_name(h, i)) for i in range(nx)]
    finally:
        _lib.rb_plant_destroy(h)
    return Plant(states=states, inputs=[_lib.text(_lib.rb_plant_input_name(i)) for i in range(nu)],
                 outputs=[_lib.text(_lib.rb_plant_output_name(i)) for i in range(ny)],
                 speed=speed, **mats)


def linearize(model):
    """Linearises the plant about the steady spin at motion.speed with the hub free
    (rb_plant_create). Inputs: hub torque, piezo moment at ppf.patch_length [N m];
    outputs: tip deflection [m], piezo sensor [rad], root torque [N m]; states: the
    generalized coordinates, then their rates."""
    p, o = _model(model, "linearize")
    h, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_plant_create(ctypes.byref(p), ctypes.byref(o), ctypes.byref(h),
                                  ctypes.byref(err)), err)
    return _plant_from_handle(h, o.speed)


# ---- tuning ------------------------------------------------------------------------------------

OBJECTIVES = ("damping", "decay")
ALGORITHMS = ("cobyla", "bobyqa", "sbplx")
GAINS = ("mef.g1", "mef.g2", "mef.g3", "ppf.gain")


class TuneResult:
    """The result of tune(): gains (dict name -> tuned value, in the order given), objective
    (min over the speeds of the least damping ratio or decay rate of the K lowest modes),
    verdict (worst over the speeds), start (the start it came from, 0-based), evaluations (all
    starts), nlopt_result (name, e.g. 'XTOL_REACHED'), bounds (dict name -> (lower, upper) as
    resolved), per_speed (dict of arrays over the speeds: speed, damping, decay, frequency,
    modes, verdict), model (the Model with the tuned gains and the tuned controllers
    enabled)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return f"<rotbeam.TuneResult: {self.gains}, objective {self.objective:.6g}>"


def _speed_evals(evals):
    return {"speed": np.array([e.speed for e in evals]),
            "damping": np.array([e.damping for e in evals]),
            "decay": np.array([e.decay for e in evals]),
            "frequency": np.array([e.frequency for e in evals]),
            "modes": np.array([e.modes for e in evals]),
            "verdict": [VERDICTS[e.verdict] for e in evals]}


def _tune_handle(p, o, gains, speeds, bounds, objective, modes, algorithm, starts, seed, xtol,
                 max_evals):
    h, err = ctypes.c_void_p(), _lib.rb_error()
    check(_lib.rb_tune_create(ctypes.byref(p), ctypes.byref(o), ctypes.byref(h),
                              ctypes.byref(err)), err)
    try:
        for g in gains:
            gi = GAINS.index(g)
            check(_lib.rb_tune_add_gain(h, gi, ctypes.byref(err)), err)
            if g in bounds:
                lo, hi = bounds[g]
                lo = math.nan if lo is None else real(lo, f"bounds[{g!r}] lower")
                hi = math.nan if hi is None else real(hi, f"bounds[{g!r}] upper")
                check(_lib.rb_tune_set_bounds(h, gi, lo, hi, ctypes.byref(err)), err)
        check(_lib.rb_tune_set_speeds(h, speeds, speeds.size, ctypes.byref(err)), err)
        check(_lib.rb_tune_set_objective(h, objective, modes, ctypes.byref(err)), err)
        check(_lib.rb_tune_set_algorithm(h, algorithm, ctypes.byref(err)), err)
        check(_lib.rb_tune_set_starts(h, starts, seed, ctypes.byref(err)), err)
        check(_lib.rb_tune_set_stopping(h, xtol, max_evals, ctypes.byref(err)), err)
        check(_lib.rb_tune_prepare(h, ctypes.byref(err)), err)
    except BaseException:
        _lib.rb_tune_destroy(h)
        raise
    return h


def _run_starts(h, n, threads, progress):
    """rb_tune_run_start for every start (on `threads` Python threads; each call releases the
    GIL), progress after each; the results in start order."""
    results = [None] * n
    lock, done = threading.Lock(), [0]

    def one(k):
        r, err = _lib.rb_tune_result(), _lib.rb_error()
        check(_lib.rb_tune_run_start(h, k, ctypes.byref(r), ctypes.byref(err)), err)
        results[k] = r
        with lock:
            done[0] += 1
        return k

    if threads == 1:
        for k in range(n):
            one(k)
            if progress is not None:
                progress(done[0] / n)
    else:
        with concurrent.futures.ThreadPoolExecutor(max_workers=threads) as ex:
            futures = [ex.submit(one, k) for k in range(n)]
            try:
                for f in concurrent.futures.as_completed(futures):
                    f.result()
                    if progress is not None:
                        progress(done[0] / n)
            except BaseException:
                for f in futures:
                    f.cancel()
                raise
    arr = (_lib.rb_tune_result * n)()
    for k, r in enumerate(results):
        arr[k] = r
    return arr


def tune(model, gains, speeds, bounds=None, objective="damping", modes=3, algorithm="cobyla",
         starts=8, seed=1, xtol=1e-6, max_evals=1000, threads=1, progress=None):
    """Controller gains that maximise the worst closed-loop damping (or decay rate) over the
    speeds, subject to stability at every speed (rb_tune: the result of ``rotbeam tune``).

    gains: names out of 'mef.g1', 'mef.g2', 'mef.g3', 'ppf.gain' (each once); speeds: hub
    speeds [rad/s]; bounds: dict name -> (lower, upper), None for a side keeps the library's
    default; objective: 'damping' or 'decay'; modes: K lowest modes in the objective
    (1..1000); algorithm: 'cobyla', 'bobyqa' or 'sbplx'; starts (1..10000) and seed of the
    start points; xtol (0 < xtol < 1) and max_evals (>= 1) per start; threads: Python threads
    running the starts (the result does not depend on it); progress: callable(fraction) after
    each start. Raises rotbeam.NoConvergenceError when no start found gains that are not
    unstable at every speed."""
    p, o = _model(model, "tune")
    if isinstance(gains, str):
        gains = [gains]
    gains = list(gains)
    if not gains or len(gains) > _lib.TUNE_MAX_GAINS:
        raise ValueError(f"gains: expected 1 to {_lib.TUNE_MAX_GAINS} of {', '.join(GAINS)}")
    for g in gains:
        choice(g, "gain", GAINS)
    if len(set(gains)) != len(gains):
        raise ValueError(f"gains {gains}: each gain at most once")
    bounds = dict(bounds or {})
    for g, b in bounds.items():
        if g not in gains:
            raise ValueError(f"bounds: '{g}' is not one of the gains tuned ({', '.join(gains)})")
        if not isinstance(b, (tuple, list)) or len(b) != 2:
            raise TypeError(f"bounds[{g!r}]: expected (lower, upper)")
    s = float_vector(speeds, "speeds", minimum=0.0)
    obj = choice(objective, "objective", OBJECTIVES)
    alg = choice(algorithm, "algorithm", ALGORITHMS)
    modes = integer(modes, "modes", 1, 1000)
    starts = integer(starts, "starts", 1, 10000)
    seed = integer(seed, "seed", 0, 2**64 - 1)
    xtol = real(xtol, "xtol")
    max_evals = integer(max_evals, "max_evals", 1, 2**31 - 1)
    threads = integer(threads, "threads", 1, 1024)
    if progress is not None and not callable(progress):
        raise TypeError("progress: expected a callable progress(fraction) or None")

    h = _tune_handle(p, o, gains, s, bounds, obj, modes, alg, starts, seed, xtol, max_evals)
    try:
        results = _run_starts(h, starts, threads, progress)
        best, err = _lib.rb_tune_result(), _lib.rb_error()
        check(_lib.rb_tune_pick(h, results, starts, ctypes.byref(best), ctypes.byref(err)), err)
        ng = len(gains)
        tuned = np.array(best.gains[:ng])
        ev = _lib.rb_tune_eval()
        per = (_lib.rb_tune_speed_eval * s.size)()
        check(_lib.rb_tune_evaluate(h, tuned, ctypes.byref(ev), per, ctypes.byref(err)), err)
        resolved = {}
        for k in range(ng):
            gi, lo, hi = ctypes.c_int(), ctypes.c_double(), ctypes.c_double()
            check(_lib.rb_tune_get_gain(h, k, ctypes.byref(gi), ctypes.byref(lo),
                                        ctypes.byref(hi)), None)
            resolved[GAINS[gi.value]] = (lo.value, hi.value)
    finally:
        _lib.rb_tune_destroy(h)
    values = {g: float(v) for g, v in zip(gains, tuned)}
    enable = {}
    if any(g.startswith("mef.") for g in gains):
        enable["mef.enabled"] = True
    if "ppf.gain" in gains:
        enable["ppf.enabled"] = True
    return TuneResult(gains=values, objective=best.objective, verdict=VERDICTS[best.verdict],
                      start=best.start, evaluations=best.evaluations,
                      nlopt_result=_lib.text(best.nlopt_result_name), bounds=resolved,
                      per_speed=_speed_evals(per), model=model.with_values({**enable, **values}))
