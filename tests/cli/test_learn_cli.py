"""CLI: `bearingsim train` on a small simulated dataset and `bearingsim classify` on records;
bad input exits 2 with one line naming the field."""

import json

import numpy as np
import pytest

SWEEP = """
[sweep]
name = "tiny"
seed = 3
[base]
bearing = "skf-6205-2rs-jem"
supported_mass = "3 kg"
balls = "quasi-static"
duration = "1.15 s"
discard = "0.1 s"
fs = "12 kHz"
sensor_fs = "12 kHz"
noise_density = 2e-4
defect_edge = "sharp"
defect_width = "0.5 mm"
defect_depth = "0.28 mm"
defect_angle = "-90 deg"
housing = true
[vary]
fault = ["healthy", "outer", "inner", "ball"]
rpm = [1730, 1797]
"""


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    from bearingsim.cli import main

    tmp = tmp_path_factory.mktemp("learn")
    cfg = tmp / "tiny.toml"
    cfg.write_text(SWEEP)
    try:
        main(["sweep", str(cfg), "--out", str(tmp / "tiny.zarr"), "--workers", "0", "--no-progress"])
    except SystemExit as exc:
        assert not exc.code
    return tmp


def test_train_then_classify(cli, store):
    model = store / "m.json"
    r = cli("train", store / "tiny.zarr", "--out", model, "--json", "--no-progress")
    assert r.code == 0, r.err
    d = r.json()
    assert d["n_cases"] == 8 and set(d["counts"]) == {"none", "outer", "inner", "ball"}
    assert "C=1" in d["cross_validation"] and model.is_file()
    # a record: one of the simulated outer-race cases, saved as an .npz with its rate and speed
    import xarray as xr

    ds = xr.open_zarr(store / "tiny.zarr")
    i = [str(v) for v in ds["label"].values.tolist()].index("outer")
    x = np.asarray(ds["accel_y"][i].values)
    np.savez(store / "rec.npz", x=x, fs=12e3, shaft_hz=float(ds["rpm"][i]) / 60, units="m/s^2")
    c = cli("classify", store / "rec.npz", "--model", model, "--bearing", "skf-6205-2rs-jem", "--json")
    assert c.code == 0, c.err
    out = c.json()
    assert len(out) == 1 and out[0]["diagnosis"] in ("none", "outer", "inner", "ball")
    assert sum(out[0]["probabilities"].values()) == pytest.approx(1.0)
    # its own training case: a model that fits its data calls it outer
    assert out[0]["diagnosis"] == "outer"


def test_bad_inputs_exit_2(cli, store, tmp_path):
    r = cli("train", tmp_path / "missing.zarr", "--out", tmp_path / "m.json")
    assert r.code == 2 and "dataset" in r.err and len(r.err.strip().splitlines()) == 1
    r = cli("train", store / "tiny.zarr", "--out", tmp_path / "m.pkl")
    assert r.code == 2 and "out" in r.err
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "bearingsim-classifier", "sha256": "0"}))
    np.savez(tmp_path / "r.npz", x=np.random.default_rng(0).normal(size=24000), fs=12e3, shaft_hz=29.95)
    r = cli("classify", tmp_path / "r.npz", "--model", bad, "--bearing", "skf-6205-2rs-jem")
    assert r.code == 2 and "model" in r.err and "unaltered" in r.err
