"""locus(): the root locus against one model key, against references computed here: the ideal
MEF loop's g3 bound from this test's own finite-element hub coupling (the effective hub inertia
I_h + I_b - (1 + g3) c' M^-1 c must stay positive; docs/equations.md) and its mesh limit
I_h / I_b; stability() at the same values; and the CSV and message of `rotbeam locus` (a
consistency check)."""
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import rotbeam
from conftest import assert_same, read_csv, run_cli, sets

MEF = {"model.type": "simplified", "mef.enabled": "true", "mef.g1": 90, "mef.g2": 30,
       "motion.speed": 0.3}


def hub_coupling(p):
    """c' M^-1 c of the clamped beam's transverse field (cubic Hermite elements, uniform beam,
    written here): c = int rho A (r + x) N dx, the inertia the hub's rotation couples into the
    beam; it tends to I_b = int rho A (r + x)^2 dx as the mesh is refined."""
    b, ne = p["beam"], p["elements"]
    rho_a, L, r = b["density"] * b["area"], b["length"], p["hub"]["radius"]
    h = L / ne
    Me = rho_a * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                     [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    t, w = np.polynomial.legendre.leggauss(4)
    s = (t + 1) / 2
    N = np.array([1 - 3 * s ** 2 + 2 * s ** 3, h * (s - 2 * s ** 2 + s ** 3), 3 * s ** 2 - 2 * s ** 3,
                  h * (s ** 3 - s ** 2)])
    n = 2 * (ne + 1)
    M, c = np.zeros((n, n)), np.zeros(n)
    for e in range(ne):
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += Me
        c[2 * e:2 * e + 4] += N @ (w * h / 2 * rho_a * (r + e * h + s * h))
    M, c = M[2:, 2:], c[2:]  # the clamped root node
    I_b = rho_a * ((r + L) ** 3 - r ** 3) / 3
    return c @ np.linalg.solve(M, c), I_b


@pytest.mark.parametrize("elements", [6, 20])
def test_g3_boundary_is_where_the_effective_hub_inertia_vanishes(elements):
    m = rotbeam.Model({**MEF, "mesh.elements": elements})
    loc = rotbeam.locus(m, "mef.g3", np.arange(0, 31, 3.0), modes=3)
    cmc, I_b = hub_coupling(m.params)
    I_h = m.params["hub"]["inertia"]
    bound = (I_h + I_b) / cmc - 1
    assert len(loc.crossings) == 1
    x = loc.crossings[0]
    assert x.value == pytest.approx(bound, rel=1e-6)
    # the mesh limit c' M^-1 c -> I_b: g3 < I_h / I_b = 24.7 for Table 1
    assert I_h / I_b == pytest.approx(24.7, abs=0.01)
    assert x.value == pytest.approx(I_h / I_b, rel=2e-3 if elements == 6 else 4e-4)
    # unstable above; an eigenvalue from infinity (a singular mass matrix), no branch
    assert x.unstable_above and x.branch is None and x.eigenvalue.real > 1e6
    below = loc.value < x.value
    assert not loc.unstable[below].any() and loc.unstable[~below].all()
    assert list(loc.verdict[~below]) == ["unstable"] * int((~below).sum())


def test_locus_points_are_the_eigenvalues_of_stability():
    """At every value the K branches are the K lowest non-rigid eigenvalues of stability() at
    that value (the same numbers), with its verdict; the MAC is NaN at the first value."""
    m = rotbeam.Model({**MEF, "mesh.elements": 6, "ppf.enabled": True})
    values = [0.0, 5.0, 12.5, 20.0, 26.0]
    K = 4
    loc = rotbeam.locus(m, "mef.g3", values, modes=K)
    assert loc.eigenvalues.shape == (5, K) and loc.mac.shape == (5, K)
    assert_same(loc.value, values, "value")
    for i, v in enumerate(values):
        s = rotbeam.stability(m.with_values({"mef.g3": v}))
        ref = s.eigenvalues[~s.rigid][:K]
        assert_same(np.sort_complex(loc.eigenvalues[i]), np.sort_complex(ref), f"g3 = {v}")
        assert loc.verdict[i] == s.verdict and loc.unstable[i] == (s.verdict == "unstable")
    assert np.all(np.isnan(loc.mac[0]))
    assert np.all((loc.mac[1:] > 0.5) & (loc.mac[1:] <= 1 + 1e-12))
    f = np.hypot(loc.re, loc.im)
    assert_same(loc.frequency, f, "frequency")
    assert_same(loc.damping_ratio, -loc.re / f, "damping_ratio")


def test_locus_follows_a_branch_through_a_veering():
    """PPF filter frequency swept through the first clamped mode (4.30 rad/s, gain 0.002, filter
    damping 0.01, at rest): tracked by eigenvector, the beam branch keeps the beam's frequency
    while the filter branch follows omega_f, although their order by frequency swaps."""
    m = rotbeam.Model({"model.type": "simplified", "mesh.elements": 6, "ppf.enabled": True,
                       "ppf.gain": 0.002, "ppf.damping": 0.01, "motion.speed": 0})
    wf = np.arange(3.0, 5.61, 0.2)
    loc = rotbeam.locus(m, "ppf.frequency", wf, modes=2)
    far = np.abs(wf - 4.30) > 0.25
    w1 = rotbeam.modes(rotbeam.Model({"mesh.elements": 6}), [0], count=1,
                       model_type="simplified").frequency[0, 0]
    branch_f = np.argmin(np.abs(loc.im[0] - wf[0]))  # the filter's branch at the first value
    assert np.all(np.abs(loc.im[far, branch_f] - wf[far]) < 0.05)  # a swap would be off by > 0.25
    assert np.all(np.abs(loc.im[far, 1 - branch_f] - w1) < 0.05)  # a swap would be off by > 0.25
    assert loc.crossings == []


DIGITAL = {"model.type": "simplified", "mesh.elements": 4, "beam.damping_stiffness": 1e-4,
           "ppf.enabled": "true", "ppf.gain": 0.8, "ppf.damping": 0.3, "ppf.frequency": 4.3,
           "control.sample_time": 0.01, "motion.speed": 0}


def test_digital_loop_boundaries_agree_with_stability(cli):
    """A digital PPF loop (T = 0.01 s) destabilised by its delay, stable again, unstable again:
    at each located boundary stability() on either side (2e-6 relative) gives the verdicts the
    crossing says, the rightmost eigenvalue just above it is on the unit circle (|z| = 1 to 1e-5)
    at the crossing's angle; the CLI prints the same boundaries and angles."""
    m = rotbeam.Model(DIGITAL)
    loc = rotbeam.locus(m, "control.delay", np.arange(0, 0.81, 0.04), modes=3)
    assert [x.unstable_above for x in loc.crossings] == [True, False, True]
    for x in loc.crossings:
        assert x.sample_time == 0.01 and x.branch is not None
        verdicts = []
        for side in (-2e-6, 2e-6):
            s = rotbeam.stability(m.with_values({"control.delay": x.value * (1 + side)}))
            verdicts.append(s.verdict == "unstable")
            k = np.argmax(s.re)
        assert verdicts == ([False, True] if x.unstable_above else [True, False])
        assert abs(np.exp(s.re[k] * 0.01) - 1) < 1e-5
        assert x.angle == pytest.approx(s.im[k] * 0.01, rel=1e-3)
        assert x.angle == x.eigenvalue.imag * 0.01
    stdout, _, _ = run_cli(cli, "locus", *sets(DIGITAL), "--vary", "control.delay=0:0.04:0.8",
                           "--modes", 3)
    lines = [ln for ln in stdout.splitlines() if "stability boundary" in ln]
    assert len(lines) == 3
    for ln, x in zip(lines, loc.crossings):
        assert f"boundary at {x.value:.9g} (unstable {'above' if x.unstable_above else 'below'}" in ln
        assert f"branch {x.branch} crosses the unit circle |z| = 1 at angle {x.angle:.6g} rad" in ln


def test_an_exception_in_the_model_setup_stops_the_locus():
    """The model of each value is built in Python (the library's setup callback): an exception
    raised there stops the locus and propagates as it was."""
    class Stop(Exception):
        pass

    class Flaky(rotbeam.Model):
        calls = 0

        def with_values(self, values=None, **kw):
            Flaky.calls += 1
            if Flaky.calls == 3:
                raise Stop("third value")
            return super().with_values(values, **kw)
    m = Flaky({**MEF, "mesh.elements": 4})
    with pytest.raises(Stop, match="third value"):
        rotbeam.locus(m, "mef.g3", np.arange(0, 31, 3.0))
    assert Flaky.calls == 3  # nothing called after the failure


def test_ctrl_c_stops_the_locus():
    """A real SIGINT during a long locus (20000 values, some 25 s): KeyboardInterrupt at the next
    value, not at the end, then the interpreter goes on (the next locus works)."""
    script = textwrap.dedent("""
        import os, signal, threading, time, numpy as np, rotbeam
        m = rotbeam.Model({'model.type': 'simplified', 'mef.enabled': True, 'mef.g1': 90,
                           'mef.g2': 30, 'mesh.elements': 10})
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.time()
        try:
            rotbeam.locus(m, 'mef.g3', np.linspace(0, 20, 20000))
            print('not interrupted')
        except KeyboardInterrupt:
            print('interrupted', round(time.time() - t0, 1))
        print('after', len(rotbeam.locus(m, 'mef.g3', [0, 30]).crossings))
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.split("\n")
    word, secs = lines[0].split()
    assert word == "interrupted" and float(secs) < 5, "the interrupt took effect late"
    assert lines[1] == "after 1"
    assert "Exception ignored" not in p.stderr


def test_two_loci_run_at_once_in_threads():
    """Two threads are inside rb_locus_create at the same time (each waits in its per-value model
    setup until the other is in its own: the GIL is released between the callbacks) and get the
    sequential results."""
    entered = [threading.Event(), threading.Event()]
    met = [False, False]

    class Meeting(rotbeam.Model):
        def with_values(self, values=None, **kw):
            k = self.k
            if not entered[k].is_set():
                entered[k].set()
                met[k] = entered[1 - k].wait(timeout=60)
            return super().with_values(values, **kw)
    cases = [({**MEF, "mesh.elements": 6}, "mef.g3", np.arange(0, 31, 3.0)),
             (DIGITAL, "control.delay", np.arange(0, 0.41, 0.04))]
    sequential = [rotbeam.locus(rotbeam.Model(v), key, x, modes=3) for v, key, x in cases]
    out = [None, None]

    def run(k):
        m = Meeting(cases[k][0])
        m.k = k
        out[k] = rotbeam.locus(m, cases[k][1], cases[k][2], modes=3)
    ts = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    [t.start() for t in ts]
    [t.join() for t in ts]
    assert met == [True, True]
    for k in range(2):
        assert_same(out[k].eigenvalues, sequential[k].eigenvalues, f"thread {k}")
        assert out[k].crossings == sequential[k].crossings


def test_locus_equals_cli(cli, tmp_path):
    values = {**MEF, "mesh.elements": 6, "ppf.enabled": "true"}
    out = tmp_path / "locus.csv"
    stdout, _, _ = run_cli(cli, "locus", *sets(values), "--vary", "mef.g3=0:2:30", "--modes", 3,
                           "-o", out)
    c = read_csv(out)
    loc = rotbeam.locus(rotbeam.Model(values), "mef.g3", np.arange(0, 31, 2.0), modes=3)
    K = 3
    assert_same(np.repeat(loc.value, K), c["value"], "value")
    assert_same(np.tile(np.arange(1, K + 1), loc.value.size), c["branch"], "branch")
    for py, col in (("re", "re_per_s"), ("im", "im_per_s"), ("frequency", "frequency_rad_s"),
                    ("damping_ratio", "damping_ratio"), ("mac", "mac")):
        assert_same(getattr(loc, py).reshape(-1), c[col], col)
    assert_same(np.repeat(loc.unstable, K).astype(float), c["unstable"], "unstable")
    assert len(loc.crossings) == 1
    assert f"mef.g3: stability boundary at {loc.crossings[0].value:.9g} (unstable above" in stdout


def test_locus_bad_arguments():
    m = rotbeam.Model({**MEF, "mesh.elements": 4})
    with pytest.raises(TypeError, match="rotbeam.Model"):
        rotbeam.locus(MEF, "mef.g3", [0, 1])
    with pytest.raises(TypeError, match="section.key"):
        rotbeam.locus(m, 3, [0, 1])
    with pytest.raises(KeyError, match="section.key"):
        rotbeam.locus(m, "g3", [0, 1])
    with pytest.raises(ValueError, match="at least 2"):
        rotbeam.locus(m, "mef.g3", [1.0])
    with pytest.raises(ValueError, match="increase strictly"):
        rotbeam.locus(m, "mef.g3", [0, 2, 2])
    with pytest.raises(ValueError, match="finite"):
        rotbeam.locus(m, "mef.g3", [0, np.inf])
    with pytest.raises(ValueError, match="modes = 65"):
        rotbeam.locus(m, "mef.g3", [0, 1], modes=65)
    with pytest.raises(rotbeam.UnknownKeyError) as e:
        rotbeam.locus(m, "mef.g4", [0, 1])
    assert isinstance(e.value, rotbeam.ModelError) and "mef.g4" in str(e.value)
    # a value the key refuses: the model's error, with the override as the CLI would apply it
    with pytest.raises(rotbeam.ModelError, match=r"beam.density=-1'.*out of range"):
        rotbeam.locus(m, "beam.density", [-1, 2700])
    # a key that does not enter the loop
    with pytest.raises(rotbeam.InvalidArgumentError, match="does not change|same"):
        rotbeam.locus(m, "solver.rtol", [1e-6, 1e-5])
