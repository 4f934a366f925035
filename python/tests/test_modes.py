"""modes() equals `rotbeam modes` for the same model, column by column, to the last bit."""
import numpy as np
import pytest

import rotbeam
from conftest import assert_same, read_csv, run_cli, sets

CASES = [
    # (model file or None, values, speeds, count, hub, plane, model_type)
    (None, {}, [0, 0.3, 1, 3, 4.5], 5, "clamped", "inplane", "simplified"),
    (None, {"mesh.elements": 12}, [0, 2, 4.5, 9], 4, "free", "inplane", "simplified"),
    (None, {"mesh.elements": 8, "beam.length": 2}, [3, 1, 0], 6, "clamped", "flapwise", "full"),
    ("kane.ini", {"mesh.elements": 10}, [0, 1, 2.5, 6], 3, "free", "inplane", "full"),
]


@pytest.mark.parametrize("case", CASES, ids=range(len(CASES)))
def test_modes_equal_cli(case, cli, data, tmp_path):
    path, values, speeds, count, hub, plane, mtype = case
    path = f"{data}/{path}" if path else None
    out = tmp_path / "modes.csv"
    args = ["modes"] + ([path] if path else []) + sets(values) + [
        "--speeds", ",".join(repr(float(s)) for s in speeds), "--count", count, "--hub", hub,
        "--plane", plane, "--model", mtype, "-o", out]
    run_cli(cli, *args)
    c = read_csv(out)
    m = rotbeam.Model.from_file(path, values) if path else rotbeam.Model(values)
    r = rotbeam.modes(m, speeds, count=count, hub=hub, plane=plane, model_type=mtype)
    n = len(speeds) * count
    assert c["speed_rad_s"].size == n
    assert_same(np.repeat(r.speed, count), c["speed_rad_s"], "speed")
    for py, col in (("mode", "mode"), ("frequency", "frequency_rad_s"),
                    ("frequency_hz", "frequency_hz"), ("lambda_", "lambda"),
                    ("omega_bar", "omega_bar"), ("branch", "branch"), ("field", "field"),
                    ("axial_fraction", "axial_fraction"), ("mac", "mac"),
                    ("ambiguous", "ambiguous")):
        a = getattr(r, py).reshape(-1)
        assert_same(a.astype(float) if a.dtype == bool else a, c[col], col)


@pytest.mark.parametrize("mtype", [None, "full", "simplified", "linear"])
def test_modes_default_model_is_model_type(mtype, cli, tmp_path):
    """Without model_type, modes() takes model.type, as `rotbeam modes` without --model does
    (it used to take 'simplified' whatever the model said, while the CLI's default is full)."""
    values = {"mesh.elements": 6, "hub.radius": 0.5, "beam.length": 0.9}
    if mtype:
        values["model.type"] = mtype
    out = tmp_path / "modes.csv"
    run_cli(cli, "modes", *sets(values), "--speeds", "0,2,4", "--count", "3", "-o", out)
    c = read_csv(out)
    r = rotbeam.modes(rotbeam.Model(values), [0, 2, 4], count=3)
    assert_same(r.frequency.reshape(-1), c["frequency_rad_s"], "frequency")
    assert r.options["model_type"] == (mtype or "full")
    # and the explicit choice is --model's
    run_cli(cli, "modes", *sets(values), "--speeds", "0,2,4", "--count", "3", "--model", "linear",
            "-o", out)
    lin = rotbeam.modes(rotbeam.Model(values), [0, 2, 4], count=3, model_type="linear")
    assert_same(lin.frequency.reshape(-1), read_csv(out)["frequency_rad_s"], "frequency")


def test_modes_shapes_and_types():
    r = rotbeam.modes(rotbeam.Model({"mesh.elements": 6}), [0, 1], count=3)
    assert r.frequency.shape == (2, 3) and r.frequency.dtype == np.float64
    assert r.branch.dtype.kind == "i" and r.ambiguous.dtype == bool
    assert np.all(np.diff(r.frequency, axis=1) > 0)
    # the first clamped frequency of the Table 1 beam is 4.30 rad/s (NOTES.md)
    assert abs(r.frequency[0, 0] - 4.30) < 0.01


def test_modes_progress_and_cancel():
    seen = []
    rotbeam.modes(rotbeam.Model({"mesh.elements": 4}), [0, 1, 2, 3], progress=seen.append)
    assert seen and seen[-1] == pytest.approx(1.0) and all(0 <= f <= 1 for f in seen)

    class Stop(Exception):
        pass

    def stop(f):
        raise Stop()
    with pytest.raises(Stop):
        rotbeam.modes(rotbeam.Model({"mesh.elements": 4}), [0, 1, 2, 3], progress=stop)


@pytest.mark.parametrize("case", CASES, ids=range(len(CASES)))
def test_mode_shapes_equal_cli(case, cli, data, tmp_path):
    path, values, speeds, count, hub, plane, mtype = case
    path = f"{data}/{path}" if path else None
    out = tmp_path / "shapes.csv"
    args = ["modes"] + ([path] if path else []) + sets(values) + [
        "--speeds", ",".join(repr(float(s)) for s in speeds), "--count", count, "--hub", hub,
        "--plane", plane, "--model", mtype, "-o", tmp_path / "modes.csv", "--shapes", out]
    run_cli(cli, *args)
    c = read_csv(out)
    node = c["point"] == "node"
    m = rotbeam.Model.from_file(path, values) if path else rotbeam.Model(values)
    r = rotbeam.modes(m, speeds, count=count, hub=hub, plane=plane, model_type=mtype,
                      shapes=True)
    plain = rotbeam.modes(m, speeds, count=count, hub=hub, plane=plane, model_type=mtype)
    assert_same(r.frequency, plain.frequency, "frequencies with and without shapes")
    ns, nm, nn = r.deflection.shape
    assert (ns, nm, nn) == (len(speeds), count, m.params["elements"] + 1)
    assert np.count_nonzero(node) == ns * nm * nn
    assert_same(np.tile(r.x, ns * nm), c["x_m"][node], "x")
    assert_same(r.deflection.reshape(-1), c["deflection"][node], "deflection")
    assert_same(r.slope.reshape(-1), c["slope_per_m"][node], "slope")
    assert_same(np.repeat(r.scale.reshape(-1), nn), c["scale"][node], "scale")
    assert_same(np.repeat(r.branch.reshape(-1), nn), c["branch"][node], "branch")
    hub_col = c["hub_angle_rad_per_m"][node]
    if hub == "clamped":
        assert np.all(np.isnan(r.hub_angle)) and set(hub_col.astype(str)) <= {"", "nan"}
    else:
        assert_same(np.repeat(r.hub_angle.reshape(-1), nn), hub_col.astype(float), "hub_angle")
    tip = r.deflection[..., -1]
    assert np.all(tip[r.scale == "tip"] == 1.0)
    assert hasattr(r, "axial_in_phase") == (mtype == "full")
