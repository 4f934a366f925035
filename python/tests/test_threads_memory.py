"""Python threads run simulations at the same time (the GIL is released in the library) with
the results of sequential runs; memory does not grow over 1000 repeated calls."""
import ctypes
import gc
import os
import threading
import time

import numpy as np
import pytest

import rotbeam
from conftest import assert_same


def test_two_threads_give_the_sequential_results():
    models = [rotbeam.Model({"output.duration": 1.5, "initial.tip_deflection": 0.01,
                             "mesh.elements": 12}),
              rotbeam.Model({"output.duration": 1.5, "model.type": "simplified",
                             "motion.profile": "spinup", "motion.speed": 2,
                             "motion.spinup_time": 1, "mesh.elements": 12})]
    sequential = [rotbeam.simulate(m) for m in models]
    results, entered = [None, None], [threading.Event(), threading.Event()]
    met = [False, False]

    def run(k):
        def progress(f):
            # Rendezvous inside the library's run: each thread waits here until the other one
            # is inside its own run too. Were the GIL held through rb_sim_run, the other thread
            # could not get there and the wait would time out.
            if not entered[k].is_set():
                entered[k].set()
                met[k] = entered[1 - k].wait(timeout=60)
        results[k] = rotbeam.simulate(models[k], progress=progress)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert met == [True, True], "the two runs were never inside the library at the same time"
    for k in range(2):
        assert_same(results[k].data, sequential[k].data, f"thread {k}")
        assert results[k].stats["steps"] == sequential[k].stats["steps"]


def test_threads_share_one_model():
    m = rotbeam.Model({"mesh.elements": 6})
    ref = rotbeam.modes(m, np.linspace(0, 5, 20))
    out = [None] * 4

    def run(k):
        out[k] = rotbeam.modes(m, np.linspace(0, 5, 20))
    ts = [threading.Thread(target=run, args=(k,)) for k in range(4)]
    [t.start() for t in ts]
    [t.join() for t in ts]
    for r in out:
        assert_same(r.frequency, ref.frequency, "frequency")
        assert_same(r.branch, ref.branch, "branch")


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd",
                                               "usmblks", "fsmblks", "uordblks", "fordblks",
                                               "keepcost")]


def heap_bytes():
    """Bytes in use in the malloc heap (glibc's mallinfo2: uordblks + mmapped hblkhd): unlike
    RSS it sees a leak of a few hundred bytes per call."""
    libc = ctypes.CDLL(None)
    libc.mallinfo2.restype = _Mallinfo2
    m = libc.mallinfo2()
    return m.uordblks + m.hblkhd


def test_memory_does_not_grow_over_1000_calls():
    """simulate (also stopped by the step limit), modes, stability, linearize, freqresp, reduce,
    tune and a rejected model release everything: the malloc heap in use grows by less than
    16 KiB over 1000 rounds (measured: +1.3 KiB under pytest, +2.6 to +5.2 KiB standalone;
    glibc's smallest block is 32 bytes, so one block leaked per round adds >= 31 KiB: the
    run's q0 left unfreed adds +162 KiB, which RSS, +88 KiB, did not see; the 2 tune speeds
    +32 KiB; a kept rb_sim +31 MiB), and RSS by less than 512 KiB."""
    sim = rotbeam.Model({"output.duration": 0.02, "mesh.elements": 3,
                         "initial.tip_deflection": 0.01})
    ctl = rotbeam.Model({"model.type": "simplified", "mesh.elements": 3, "mef.enabled": True,
                         "mef.g1": 1, "mef.g2": 1, "mef.g3": 30})

    def calls():
        rotbeam.simulate(sim)
        rotbeam.modes(sim, [0, 1], count=2)
        rotbeam.stability(ctl)
        rotbeam.linearize(ctl)
        rotbeam.freqresp(ctl, [0.5, 1, 2], loop="closed")
        rotbeam.reduce(ctl, 2)
        rotbeam.tune(ctl, ["mef.g3"], [0, 1], starts=1, max_evals=5, modes=2)
        with pytest.raises(rotbeam.ModelError):
            rotbeam.Model({"beam.density": -1})
        with pytest.raises(rotbeam.SolverError):
            rotbeam.simulate(sim.with_values({"solver.max_steps": 2}))

    for _ in range(100):  # warm-up: allocator pools, lazily loaded code
        calls()
    gc.collect()
    before, heap_before = rss_kib(), heap_bytes()
    for _ in range(1000):
        calls()
    gc.collect()
    grown, heap_grown = rss_kib() - before, (heap_bytes() - heap_before) / 1024
    print(f"RSS {before} KiB after 100 rounds, +{grown} KiB after 1000 more "
          f"({9 * 1000} calls); heap {heap_grown:+.1f} KiB")
    assert heap_grown < 16, f"the heap grew by {heap_grown:.1f} KiB over 1000 rounds"
    assert grown < 512, f"RSS grew by {grown} KiB over 1000 rounds"


def test_memory_does_not_grow_over_crossings_elastodyn_locus():
    """The handles of crossings (rb_campbell + rb_crossings), elastodyn and locus (rb_locus, its
    Python setup callback), also on a failing locus, are all released: the malloc heap in use
    does not grow over 1000 rounds (a leaked rb_crossings or rb_locus adds 100 KiB or more; the
    bound, 16 KiB against a measured +0.2 KiB, is below one 32-byte block per round)."""
    m = rotbeam.Model({"model.type": "simplified", "mesh.elements": 3})
    ctl = m.with_values({"mef.enabled": True, "mef.g1": 1, "mef.g2": 1})

    def calls():
        assert len(rotbeam.crossings(m, [1, 2], speeds=[0, 3, 6], count=2)) == 2
        rotbeam.elastodyn(m, 1.0)
        assert len(rotbeam.locus(ctl, "mef.g3", [0, 30], modes=2).crossings) == 1
        with pytest.raises(rotbeam.ModelError):
            rotbeam.locus(ctl, "beam.density", [-1, 1])

    for _ in range(100):
        calls()
    gc.collect()
    before = heap_bytes()
    for _ in range(1000):
        calls()
    gc.collect()
    grown = (heap_bytes() - before) / 1024
    print(f"heap {before / 1024:.0f} KiB after 100 rounds, {grown:+.1f} KiB after 1000 more")
    assert grown < 16, f"the heap grew by {grown:.1f} KiB over 1000 rounds"
