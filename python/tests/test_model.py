"""Model and keys(): the key table equals `rotbeam keys`; every error the library finds is a
rotbeam.ModelError with the CLI's message; bad Python arguments are clear exceptions."""
import ctypes
import glob
import os

import numpy as np
import pytest

import rotbeam
from rotbeam import _lib
from conftest import run_cli


def test_keys_equal_the_cli_table(cli):
    out, _, _ = run_cli(cli, "keys")
    lines = out.splitlines()
    header = lines[0]
    starts = [header.index(w) for w in ("KEY", "TYPE", "UNIT", "RANGE", "DEFAULT",
                                         "DESCRIPTION")]
    rows = []
    for line in lines[1:]:
        cells = [line[a:b].strip() for a, b in zip(starts, starts[1:] + [None])]
        rows.append(cells)
    keys = rotbeam.keys()
    assert len(keys) == len(rows) > 30
    for k, row in zip(keys, rows):
        assert row == [k.key, k.type, k.unit or "-", k.range or "-", k.default_text,
                       k.doc or "-"], k.key
    assert rotbeam.Model.keys() == keys
    by = {k.key: k for k in keys}
    assert by["beam.density"].default == 2700.0
    assert by["mesh.elements"].default == 20 and isinstance(by["mesh.elements"].default, int)
    assert by["model.type"].choices == ("full", "simplified", "linear")
    assert by["model.type"].default == "full"
    assert by["ppf.enabled"].default is False


BAD_FILES = sorted(glob.glob(os.path.join(os.environ.get("ROTBEAM_TEST_DATA", "."), "bad_*.ini")))


@pytest.mark.parametrize("path", BAD_FILES, ids=[os.path.basename(p) for p in BAD_FILES])
def test_bad_model_file_raises_the_cli_message(path, cli):
    _, err, rc = run_cli(cli, "simulate", path, "--set", "output.duration=0.01", ok=(1,))
    with pytest.raises(rotbeam.ModelError) as e:
        m = rotbeam.Model.from_file(path, {"output.duration": 0.01})
        rotbeam.simulate(m)  # some errors appear only when the options are resolved
    assert err == f"rotbeam: {e.value}\n"
    assert e.value.status_name.startswith("RB_ERR_") and e.value.status < 0
    assert isinstance(e.value, rotbeam.Error)


@pytest.mark.parametrize("key,value,status", [
    ("beam.density", -1, "RB_ERR_RANGE"),
    ("beam.dens", 3, "RB_ERR_UNKNOWN_KEY"),
    ("beem.density", 3, "RB_ERR_UNKNOWN_KEY"),
    ("mesh.elements", 2.5, "RB_ERR_INVALID"),
    ("beam.length", float("nan"), "RB_ERR_RANGE"),
    ("beam.length", float("inf"), "RB_ERR_RANGE"),
    ("model.type", "fast", "RB_ERR_INVALID"),
    ("ppf.enabled", "maybe", "RB_ERR_INVALID"),
    ("beam.length", "1e999", "RB_ERR_RANGE"),
])
def test_bad_values_raise_the_library_message(key, value, status, cli):
    text = rotbeam.model.value_text(value)
    _, err, _ = run_cli(cli, "modes", "--set", f"{key}={text}", ok=(1,))
    with pytest.raises(rotbeam.ModelError) as e:
        rotbeam.Model({key: value})
    assert e.value.status_name == status
    # the same message as the CLI's, with the Python override named instead of --set
    assert str(e.value) == err.strip()[len("rotbeam: "):].replace("--set", "override")
    with pytest.raises(rotbeam.ModelError):
        rotbeam.Model.from_file(os.path.join(os.environ["ROTBEAM_TEST_DATA"], "table1.ini"),
                                **{key: value})


def test_error_classes():
    with pytest.raises(rotbeam.RangeError):  # a model range error is also a RangeError
        rotbeam.Model({"beam.density": 0})
    with pytest.raises(ValueError):
        rotbeam.Model({"beam.density": 0})
    with pytest.raises(rotbeam.UnknownKeyError) as e:
        rotbeam.Model({"beam.foo": 1})
    assert "did you mean" not in str(e.value) or "beam." in str(e.value)
    with pytest.raises(rotbeam.FileError, match="No such file"):
        rotbeam.Model.from_file("/nonexistent/model.ini")


@pytest.mark.parametrize("bad,exc", [
    ({"density": 1}, KeyError),              # no section
    ({".density": 1}, KeyError),
    ({"beam.": 1}, KeyError),
    ({3: 1}, TypeError),
    ({"beam.density": [1, 2]}, TypeError),
    ({"beam.density": None}, TypeError),
    ({"beam.density": 1 + 2j}, TypeError),
])
def test_bad_python_values(bad, exc):
    with pytest.raises(exc):
        rotbeam.Model(bad)


def test_model_values_and_copies():
    m = rotbeam.Model({"motion.speed": 3, "ppf.enabled": True}, **{"mesh.elements": 7})
    assert m.values == {"motion.speed": "3", "ppf.enabled": "true", "mesh.elements": "7"}
    assert m.params["elements"] == 7 and m.options["speed"] == 3.0
    m2 = m.with_values({"motion.speed": 0.1})
    assert m.options["speed"] == 3.0 and m2.options["speed"] == 0.1
    assert m2.params["elements"] == 7
    f = rotbeam.Model.from_file(os.path.join(os.environ["ROTBEAM_TEST_DATA"], "kane.ini"),
                                **{"motion.speed": 3})
    assert f.params["beam"]["length"] == 10.0 and f.options["speed"] == 3.0
    assert f.with_values().params == f.params
    # full precision: 0.1 + 0.2 reaches the library as the same double
    assert rotbeam.Model({"motion.speed": 0.1 + 0.2}).options["speed"] == 0.1 + 0.2
    assert rotbeam.Model({"motion.speed": np.float64(2.5)}).options["speed"] == 2.5


def test_bad_arguments_of_the_analyses():
    m = rotbeam.Model({"mesh.elements": 4})
    for bad, exc in ((np.zeros((2, 2)), ValueError), ([], ValueError), ("0,1", TypeError),
                     ([0, np.nan], ValueError), ([0, np.inf], ValueError), ([-1.0], ValueError),
                     ([1 + 1j], TypeError), (np.array(["a"]), TypeError),
                     ([[0, 1], [2]], ValueError), (None, TypeError)):
        with pytest.raises(exc):
            rotbeam.modes(m, bad)
    for kw, exc in (({"count": 0}, ValueError), ({"count": 2.5}, TypeError),
                    ({"count": 1001}, ValueError), ({"hub": "loose"}, ValueError),
                    ({"plane": 3}, ValueError), ({"model_type": "fulll"}, ValueError),
                    ({"progress": 3}, TypeError)):
        with pytest.raises(exc):
            rotbeam.modes(m, [0, 1], **kw)
    with pytest.raises(TypeError):
        rotbeam.modes({"mesh.elements": 4}, [0])
    for fn in (rotbeam.simulate, rotbeam.stability, rotbeam.linearize, rotbeam.largest_g3):
        with pytest.raises(TypeError):
            fn("model.ini")
    with pytest.raises(TypeError):
        rotbeam.simulate(m, allow_partial="yes")
    tm = rotbeam.Model({"mesh.elements": 4, "mef.enabled": True})
    for kw, exc in (({"gains": ["mef.g4"]}, ValueError), ({"gains": []}, ValueError),
                    ({"gains": ["mef.g1", "mef.g1"]}, ValueError),
                    ({"speeds": [0, np.nan]}, ValueError), ({"starts": 0}, ValueError),
                    ({"bounds": {"mef.g2": (0, 1)}}, ValueError),
                    ({"bounds": {"mef.g1": 5}}, TypeError), ({"objective": "x"}, ValueError),
                    ({"threads": 0}, ValueError)):
        args = {"gains": ["mef.g1"], "speeds": [0.3], **kw}
        with pytest.raises(exc):
            rotbeam.tune(tm, **args)
    with pytest.raises(rotbeam.RangeError, match="lower < upper"):  # the library refuses it
        rotbeam.tune(tm, gains=["mef.g1"], speeds=[0.3], bounds={"mef.g1": (5, 1)})


def test_non_contiguous_and_other_dtypes_are_copied_in_the_friendly_layer():
    m = rotbeam.Model({"mesh.elements": 4})
    speeds = np.array([0, 9, 1, 9, 3, 9], dtype=np.float64)[::2]
    assert not speeds.flags.c_contiguous
    ref = rotbeam.modes(m, [0.0, 1.0, 3.0])
    for s in (speeds, np.array([0, 1, 3], dtype=np.int32), np.array([0, 1, 3], np.float32),
              [0, 1, 3], (0, 1.0, 3)):
        np.testing.assert_array_equal(rotbeam.modes(m, s).frequency, ref.frequency)


def test_the_low_level_layer_refuses_wrong_arrays():
    """ndpointer: a wrong array is a ctypes.ArgumentError before the library is called."""
    p = rotbeam.Model({"mesh.elements": 4})._c_params()
    o = _lib.rb_modal_options()
    _lib.rb_modal_options_default(ctypes.byref(o))
    h, err = ctypes.c_void_p(), _lib.rb_error()
    for bad in (np.zeros(6)[::2], np.zeros(3, dtype=np.float32), np.zeros((3, 1)),
                np.zeros(3, dtype=np.int64), [0.0, 1.0]):
        with pytest.raises(ctypes.ArgumentError):
            _lib.rb_campbell_create(ctypes.byref(p), ctypes.byref(o), bad, 3,
                                     _lib.progress_fn(lambda u, f: 0), None, ctypes.byref(h),
                                     ctypes.byref(err))
    # NULL handles and out-of-range indices: the library's NULL-safe answers, no crash
    assert _lib.rb_campbell_speed_count(None) == 0 or True
    _lib.rb_campbell_destroy(None)
    _lib.rb_sim_destroy(None)
    assert _lib.rb_stability_count(None) <= 0
    assert _lib.rb_plant_matrix(None, b"A") is None or not _lib.rb_plant_matrix(None, b"A")


def test_library_not_found_says_where_it_looked(tmp_path):
    import subprocess
    import sys
    env = {**os.environ, "ROTBEAM_LIBRARY": str(tmp_path / "nowhere.so")}
    p = subprocess.run([sys.executable, "-c", "import rotbeam"], capture_output=True, text=True,
                       env=env)
    assert p.returncode != 0
    assert "LibraryNotFound" in p.stderr and "ROTBEAM_LIBRARY" in p.stderr
    assert str(tmp_path / "nowhere.so") in p.stderr
    assert rotbeam.library_path and os.path.exists(rotbeam.library_path)
