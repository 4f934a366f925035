"""simulate() equals `rotbeam simulate` for the same model: every column, every row, to the
last bit, and the integrator statistics; early stops and Ctrl-C."""
import os
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import rotbeam
from conftest import ROOT, assert_same, read_csv, run_cli, sets

CASES = [
    # (model file relative to the repository, values)
    (None, {"output.duration": 0.5, "initial.tip_deflection": 0.01, "mesh.elements": 8}),
    ("examples/kane_spinup.ini", {"output.duration": 1.5, "output.step": 0.05,
                                  "mesh.elements": 6}),
    ("tests/data/torque_ramp.ini", {"output.duration": 0.3, "mesh.elements": 5}),
    (None, {"model.type": "simplified", "motion.speed": 0.3, "output.duration": 1,
            "output.step": 0.1, "initial.tip_deflection": 0.005, "mesh.elements": 10,
            "ppf.enabled": True, "mef.enabled": True, "mef.g1": 90, "mef.g2": 30,
            "mef.g3": 10, "control.sample_time": 0.01, "control.delay": 0.005}),
    (None, {"model.type": "linear", "motion.profile": "torque", "motion.torque": 0.5,
            "output.duration": 0.4, "beam.damping_mass": 0.1, "mesh.elements": 4}),
]

STATS = re.compile(r"(\d+) steps?, (\d+) residuals?, (\d+) Jacobians?, (\d+) Newton "
                   r"iterations?, (\d+) Newton failures?, (\d+) error-test failures?")


def model_of(path, values):
    return rotbeam.Model.from_file(os.path.join(ROOT, path), values) if path else \
        rotbeam.Model(values)


def cli_run(cli, path, values, out, ok=(0,)):
    args = ["simulate"] + ([os.path.join(ROOT, path)] if path else []) + sets(
        {k: rotbeam.model.value_text(v) for k, v in values.items()}) + ["-o", out]
    return run_cli(cli, *args, ok=ok)


@pytest.mark.parametrize("case", CASES, ids=range(len(CASES)))
def test_simulate_equals_cli(case, cli, tmp_path):
    path, values = case
    out = tmp_path / "sim.csv"
    _, err, _ = cli_run(cli, path, values, out)
    c = read_csv(out)
    r = rotbeam.simulate(model_of(path, values))
    assert r.complete and r.stop_reason == "done" and r.stop_message is None
    assert list(c) == list(r.columns)
    assert len(r) == c["t_s"].size > 3
    for name in r.columns:
        assert_same(r[name], c[name], name)
    cli_stats = [int(x) for x in STATS.search(err).groups()]
    assert cli_stats == [r.stats[k] for k in ("steps", "residual_evals", "jacobian_evals",
                                               "newton_iters", "newton_fails",
                                               "error_test_fails")]


def test_early_stop_keeps_rows_like_the_cli(cli, tmp_path):
    # solver.max_steps limits one output interval, so the stop comes from an unstable ideal
    # MEF loop (g3 past its bound): the step size collapses after some rows
    values = {"output.duration": 1, "initial.tip_deflection": 0.01, "model.type": "simplified",
              "motion.speed": 0.3, "ppf.enabled": "true", "mef.enabled": "true", "mef.g1": 90,
              "mef.g2": 30, "mef.g3": 30, "mesh.elements": 6}
    out = tmp_path / "sim.csv"
    _, err, rc = cli_run(cli, None, values, out, ok=(4,))
    c = read_csv(str(out) + ".partial")
    with pytest.raises(rotbeam.SolverError) as e:
        rotbeam.simulate(rotbeam.Model(values))
    r = e.value.result
    assert e.value.status_name == "RB_ERR_SOLVER"
    assert not r.complete and len(r) == c["t_s"].size > 1
    for name in r.columns:
        assert_same(r[name], c[name], name)
    reason = re.search(r"stopped at t = \S+ s: (.*); partial results", err).group(1)
    assert reason in str(e.value) and r.stop_message == str(e.value)
    # the reason is rb_stop_reason's name, not the message: the step size collapsed
    assert r.stop_reason == "step-size collapse" and r.stop_reason in rotbeam.STOP_REASONS
    # allow_partial returns the same rows instead of raising
    r2 = rotbeam.simulate(rotbeam.Model(values), allow_partial=True)
    assert not r2.complete and r2.stop_reason == r.stop_reason and r2.stop_message == r.stop_message
    assert_same(r2.data, r.data, "allow_partial rows")


def test_progress_callback_and_exception_stop_the_run():
    m = rotbeam.Model({"output.duration": 1, "initial.tip_deflection": 0.01,
                       "mesh.elements": 4})
    seen = []
    full = rotbeam.simulate(m, progress=seen.append)
    assert seen and max(seen) == pytest.approx(1.0) and seen == sorted(seen)

    class Stop(Exception):
        pass

    def stop(f):
        if f > 0.3:
            raise Stop()
    with pytest.raises(Stop) as e:
        rotbeam.simulate(m, progress=stop)
    part = e.value.result
    assert 0 < len(part) < len(full)
    assert_same(part.data, full.data[: len(part)], "rows before the stop")
    again = rotbeam.simulate(m)  # nothing left behind
    assert_same(again.data, full.data, "a run after the stopped one")


def test_ctrl_c_stops_the_run_cleanly(tmp_path):
    """A real SIGINT during a long run: KeyboardInterrupt with the rows so far, then the
    interpreter goes on (the next run works)."""
    script = textwrap.dedent("""
        import os, signal, threading, time, rotbeam
        m = rotbeam.Model({'output.duration': 1e5, 'initial.tip_deflection': 0.01,
                           'mesh.elements': 20})
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.time()
        try:
            rotbeam.simulate(m)
            print('not interrupted')
        except KeyboardInterrupt as e:
            print('interrupted', len(e.result), e.result.complete, round(time.time() - t0, 1))
        r = rotbeam.simulate(rotbeam.Model({'output.duration': 0.1}))
        print('after', len(r), r.complete)
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.split("\n")
    word, rows, complete, secs = lines[0].split()
    assert word == "interrupted" and int(rows) > 0 and complete == "False"
    assert float(secs) < 30, "the interrupt took effect late"
    assert lines[1] == "after 11 True"
    assert "Exception ignored" not in p.stderr


def test_result_layout():
    r = rotbeam.simulate(rotbeam.Model({"output.duration": 0.1, "output.step": 0.01,
                                        "mesh.elements": 3}))
    assert r.data.shape == (11, 15) and r.data.dtype == np.float64
    assert r.t[3] == 0.03 and r.t[-1] == 0.1  # the CSV's times, without binary noise
    assert r["hub_speed"] is not None and r.stats["steps"] > 0 and r.stats["wall_time"] > 0
    # the names of earlier versions are aliases of the unit-suffixed columns (docs/columns.md)
    assert r.t is r.t_s and r["hub_speed"] is r["hub_speed_rad_s"] and r.mef_torque is r.mef_torque_n_m
    assert r.columns[:3] == ("t_s", "tip_deflection_m", "tip_axial_m")


def test_more_rows_than_the_first_buffer():
    """70 001 rows: more than the 65 536 rows reserved first; the buffer grows, no row lost."""
    m = rotbeam.Model({"model.type": "simplified", "mesh.elements": 2, "output.duration": 70,
                       "output.step": 0.001, "motion.speed": 0.5})
    r = rotbeam.simulate(m)
    assert len(r) == 70001 and r.complete
    assert_same(r.t, np.array([rotbeam._lib.rb_sim_output_time(k * 0.001, 0.001)
                               for k in range(70001)]), "t")
    assert np.all(r.hub_speed == 0.5)
