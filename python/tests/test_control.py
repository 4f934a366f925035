"""stability(), largest_g3(), linearize() and tune() equal `rotbeam stability`, `linearize`
and `tune` for the same model, to the last bit where the CLI prints full precision and to the
CLI's printed digits where it does not."""
import math
import re

import numpy as np
import pytest

import rotbeam
from conftest import assert_same, read_csv, read_matrix, run_cli, sets

PAPER = {"model.type": "simplified", "motion.speed": 0.3, "mesh.elements": 10,
         "ppf.enabled": True, "mef.enabled": True, "mef.g1": 90, "mef.g2": 30, "mef.g3": 30}
STABILITY_CASES = [
    PAPER,                                                   # unstable (g3 past the bound)
    {**PAPER, "mef.g3": 10},                                 # stable
    {**PAPER, "mef.g3": 10, "control.sample_time": 0.02, "control.delay": 0.01},  # digital
    {"mesh.elements": 6, "motion.speed": 2},                 # prescribed hub, no control
    {"model.type": "full", "mesh.elements": 5, "motion.profile": "torque",
     "beam.damping_stiffness": 1e-4, "ppf.enabled": True},   # free hub, PPF
]


def text(values):
    return {k: rotbeam.model.value_text(v) for k, v in values.items()}


@pytest.mark.parametrize("values", STABILITY_CASES, ids=range(len(STABILITY_CASES)))
def test_stability_equals_cli(values, cli, tmp_path):
    out = tmp_path / "eig.csv"
    stdout, _, rc = run_cli(cli, "stability", *sets(text(values)), "-o", out, ok=(0, 3))
    c = read_csv(out)
    m = rotbeam.Model(values)
    s = rotbeam.stability(m)
    assert_same(np.arange(1, len(s) + 1), c["index"], "index")
    for py, col in (("re", "re_per_s"), ("im", "im_per_s"), ("frequency", "frequency_rad_s"),
                    ("frequency_hz", "frequency_hz"), ("damping_ratio", "damping_ratio")):
        assert_same(getattr(s, py), c[col], col)
    assert_same(s.rigid.astype(float), c["rigid"], "rigid")
    assert_same(s.eigenvalues, c["re_per_s"] + 1j * c["im_per_s"], "eigenvalues")
    assert re.search(r"^verdict: (\w+)$", stdout, re.M).group(1) == s.verdict
    assert (rc == 3) == (s.verdict == "unstable") == (not s.stable)
    line = re.search(r"^effective hub inertia[^:]*: (\S+)", stdout, re.M).group(1)
    if math.isnan(s.effective_inertia):
        assert line == "none"
    else:
        assert line == "%.6g" % s.effective_inertia
    least = re.search(r"^least damped: #(\d+)", stdout, re.M)
    assert (least and int(least.group(1)) - 1) == (s.least_damped if least else None) or \
        (least is None and s.least_damped is None)
    assert s.sample_time == m.options["control"]["sample_time"]
    g3 = re.search(r"^largest stable g3 for these gains: (\S+)", stdout, re.M)
    if g3:  # printed for an unstable loop with MEF
        if g3.group(1) == "none":
            with pytest.raises(rotbeam.RangeError, match="unstable already with g3 = 0"):
                rotbeam.largest_g3(m)
        else:
            assert "%.6g" % rotbeam.largest_g3(m) == g3.group(1)


def test_largest_g3_bounds_the_paper_gain():
    # NOTES.md: with an ideal loop g3 < about I_h / I_b = 24.7 for Table 1
    g3 = rotbeam.largest_g3(rotbeam.Model(PAPER))
    # The effective hub inertia I_h + I_b - (1 + g3) C_v M^-1 C_v^T is affine in g3: its zero
    # from two g3 values (a Schur complement, not an eigenvalue verdict) bounds the bisection.
    j0 = rotbeam.stability(rotbeam.Model({**PAPER, "mef.g3": 0})).effective_inertia
    j1 = rotbeam.stability(rotbeam.Model({**PAPER, "mef.g3": 1})).effective_inertia
    g3_zero = j0 / (j0 - j1)
    assert 20 < g3_zero < 26 and g3 <= g3_zero * (1 + 1e-6)
    assert rotbeam.stability(rotbeam.Model({**PAPER, "mef.g3": g3 * 0.999})).stable
    assert not rotbeam.stability(rotbeam.Model({**PAPER, "mef.g3": g3 * 1.01})).stable
    assert rotbeam.largest_g3(rotbeam.Model(PAPER), g3_max=5) == 5
    with pytest.raises(rotbeam.InvalidArgumentError, match="MEF is not enabled"):
        rotbeam.largest_g3(rotbeam.Model())


@pytest.mark.parametrize("values", [
    {"model.type": "simplified", "motion.speed": 0.3, "mesh.elements": 6},
    {"model.type": "full", "motion.speed": 2, "mesh.elements": 4, "ppf.patch_length": 0.3,
     "beam.damping_mass": 0.05},
], ids=["simplified", "full"])
def test_linearize_equals_cli(values, cli, tmp_path):
    run_cli(cli, "linearize", *sets(text(values)), "-o", tmp_path / "plant")
    pl = rotbeam.linearize(rotbeam.Model(values))
    for name in "ABCD":
        assert_same(getattr(pl, name), read_matrix(tmp_path / "plant" / f"{name}.csv"), name)
    desc = (tmp_path / "plant" / "plant.txt").read_text()
    for k, name in enumerate(pl.states):
        assert re.search(rf"^\s+{k + 1}\s+{re.escape(name)}\s", desc, re.M), name
    for k, name in enumerate(pl.inputs + pl.outputs):
        assert re.search(rf"^\s+\d+\s+{name}\s", desc, re.M), name
    assert pl.inputs == ["hub_torque", "piezo_moment"]
    assert pl.outputs == ["tip_deflection", "piezo_sensor", "root_torque"]
    A, B, C, D = pl
    assert A.shape == (len(pl.states),) * 2 and B.shape == (A.shape[0], 2)
    assert C.shape == (3, A.shape[0]) and D.shape == (3, 2)


def test_linearize_is_a_scipy_state_space():
    signal = pytest.importorskip("scipy.signal")
    # 10 elements: the piezo patch end L/10 (a node of the plant's mesh) is a node anyway
    values = {"model.type": "simplified", "motion.speed": 0.3, "mesh.elements": 10}
    pl = rotbeam.linearize(rotbeam.Model(values))
    sys = signal.StateSpace(*pl)
    # The open-loop poles of the plant are the eigenvalues of the free-hub system without
    # control: those of rotbeam.stability for the same model (no controller enabled).
    assert sys.A is not None and np.array_equal(sys.A, pl.A) and sys.outputs == 3
    ev = np.linalg.eigvals(sys.A)
    poles = ev[ev.imag >= 0]
    s = rotbeam.stability(rotbeam.Model({**values, "motion.profile": "torque"}))
    nonrigid = np.abs(poles) > 1e-6
    assert np.allclose(np.sort(np.abs(poles[nonrigid])),
                       np.sort(s.frequency[~s.rigid]), rtol=1e-8)


TUNE = {"model.type": "simplified", "mesh.elements": 6, "mef.g1": 10, "mef.g2": 5,
        "mef.g3": 2, "ppf.enabled": False}


def test_tune_equals_cli(cli, tmp_path):
    out = tmp_path / "tuned.ini"
    stdout, _, _ = run_cli(cli, "tune", *sets(text(TUNE)), "--gains", "mef.g1,mef.g2",
                           "--speeds", "0.3,2", "--starts", 3, "--max-evals", 60,
                           "--bounds", "mef.g1=0:200", "-o", out)
    tuned = {}
    section = None
    for line in out.read_text().splitlines():
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line and not line.startswith(";"):
            k, v = (x.strip() for x in line.split("=", 1))
            tuned[f"{section}.{k}"] = v
    r = rotbeam.tune(rotbeam.Model(TUNE), gains=["mef.g1", "mef.g2"], speeds=[0.3, 2],
                     starts=3, max_evals=60, bounds={"mef.g1": (0, 200)})
    for g, v in r.gains.items():
        assert v == float(tuned[g]), g
    assert r.bounds["mef.g1"] == (0.0, 200.0)
    obj = re.search(r"^objective \(damping\): tuned (\S+)", stdout, re.M).group(1)
    assert "%.6g" % r.objective == obj.rstrip(",")
    assert r.verdict in ("stable", "marginal") and r.model.options["control"]["mef_enabled"]
    # threads give the same result (each start is deterministic)
    r2 = rotbeam.tune(rotbeam.Model(TUNE), gains=["mef.g1", "mef.g2"], speeds=[0.3, 2],
                      starts=3, max_evals=60, bounds={"mef.g1": (0, 200)}, threads=2)
    assert r2.gains == r.gains and r2.objective == r.objective
    # the tuned model's closed loop has that damping at the speeds, judged as tune does: the
    # eigenvalues below the middle of the open loop's gap between its modes 3 and 4 (the rigid
    # hub, then the free-hub beam modes f[0], f[1], f[2])
    def judged(w):
        f = rotbeam.modes(r.model, speeds=[w], count=3, hub="free", model_type="simplified").frequency[0]
        s = rotbeam.stability(r.model.with_values({"motion.speed": w}))
        return s.damping_ratio[~s.rigid & (s.frequency < (f[1] * f[2]) ** 0.5)].min()
    worst = min(judged(w) for w in (0.3, 2))
    assert worst == pytest.approx(r.objective, rel=1e-12, abs=1e-15)


def test_analysis_takes_no_run_setting():
    """Model.analysis is the operating point (rb_analysis_options); settings of a run change
    neither it nor the eigenvalues; motion.profile = torque frees the hub."""
    digital = {**PAPER, "mef.g3": 10, "control.sample_time": 0.02, "control.delay": 0.01}
    run = {"output.duration": 1234.5, "output.step": 0.5, "solver.rtol": 1e-3,
           "initial.tip_deflection": 0.05, "solver.method": "bdf", "motion.profile": "spinup"}
    a, b = rotbeam.Model(digital), rotbeam.Model({**digital, **run})
    assert a.analysis == b.analysis
    assert a.analysis["speed"] == 0.3 and a.analysis["hub"] == 0
    assert a.analysis["control"]["delay"] == 0.01
    sa, sb = rotbeam.stability(a), rotbeam.stability(b)
    assert np.array_equal(sa.re, sb.re) and np.array_equal(sa.im, sb.im)
    free = rotbeam.Model({"mesh.elements": 6, "motion.profile": "torque"})
    assert free.analysis["hub"] == 1
    assert math.isfinite(rotbeam.stability(free).effective_inertia)
    assert math.isnan(rotbeam.stability(rotbeam.Model({"mesh.elements": 6})).effective_inertia)


def test_delay_of_whole_periods_written_in_decimal():
    """control.delay = 0.3 s, 0.7 s with sample_time = 0.1 s: in binary 0.3 / 0.1 is
    2.9999999999999996, so floor() gives 2 periods and a rest of T - 3e-17 s; the rule of
    RB_DELAY_ROUND_TOL makes it 3 whole periods. Reference: the sampled-data loop is continuous
    in the delay from above, so the eigenvalues equal those of a delay 1e-5 T longer (not
    rounded, 3 periods plus 1e-5 T; measured: 3e-4 relative) within 5e-3 of the larger of
    |lambda| and 1 s^-1. Left as 2 periods + (T - 3e-17 s) the analysis gives other
    eigenvalues (measured 34%) and one fewer (the MEF's root-torque measurement contains
    I_b alpha'', so a command applied just before a sample differs from one applied at it)."""
    def eig(delay):
        return rotbeam.stability(rotbeam.Model({**PAPER, "mef.g3": 10, "control.sample_time": 0.1,
                                                "control.delay": delay})).eigenvalues

    for delay in (0.3, 0.7):
        assert delay / 0.1 != round(delay / 0.1)  # the binary quotient is not whole
        a, b = eig(delay), eig(delay + 1e-6)
        assert a.size == b.size, f"delay {delay}: {a.size} eigenvalues, {b.size} at +1e-5 T"
        for x, y in ((a, b), (b, a)):
            gap = np.array([np.min(np.abs(y - z)) / max(abs(z), 1.0) for z in x])
            assert gap.max() < 5e-3, f"delay {delay}: eigenvalue {x[gap.argmax()]} is " \
                                     f"{gap.max():.2e} from the delay 1e-5 T longer"
