"""The C++ detector (detect_obstacles) and the scikit-image baseline (detect_skimage.py) give
the same threshold and obstacles on the same frames; the tool's CLI behaves as documented.

Run: /usr/bin/python3 -m pytest test/test_skimage_agreement.py
(needs the workspace built; HROV_SONAR_BIN_DIR may point at devel/lib/hrov_sonar).
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from skimage import io

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
from sonar_paths import find_executable  # noqa: E402
import detect_skimage  # noqa: E402


@pytest.fixture(scope="module")
def exes():
    return find_executable("detect_obstacles"), find_executable("make_synthetic_frame")


def run_cpp(exe, path, *extra):
    out = subprocess.run([exe, path, "--json", *extra], check=True, capture_output=True,
                         text=True).stdout
    return json.loads(out)


def assert_same(cpp, ref):
    assert cpp["status"] == ref["status"], (cpp["message"], ref["message"])
    assert cpp["otsu_threshold"] == ref["otsu_threshold"]
    assert cpp["threshold"] == ref["threshold"]
    assert cpp["threshold_steps"] == ref["threshold_steps"]
    if cpp["status"] == "ok":
        assert cpp["n20"] == ref["n20"]
        assert cpp["num_regions"] == ref["num_regions"]
    assert len(cpp["obstacles"]) == len(ref["obstacles"])
    key = lambda o: (o["centroid_px"][0], o["centroid_px"][1])  # noqa: E731
    for a, b in zip(sorted(cpp["obstacles"], key=key), sorted(ref["obstacles"], key=key)):
        assert a["area_px"] == b["area_px"]
        assert abs(a["centroid_px"][0] - b["centroid_px"][0]) < 0.01
        assert abs(a["centroid_px"][1] - b["centroid_px"][1]) < 0.01
        assert abs(a["distance_m"] - b["distance_m"]) < 1e-4
        assert abs(a["centroid_distance_m"] - b["centroid_distance_m"]) < 1e-4
        assert a["near_px"] == b["near_px"]
        assert abs(a["bearing_deg"] - b["bearing_deg"]) < 1e-4
        assert a["side"] == b["side"]


@pytest.mark.parametrize("seed,rows,cols", [(1, 600, 512), (2, 600, 512), (3, 600, 512),
                                            (4, 400, 256), (5, 1200, 512), (6, 2392, 512)])
def test_synthetic_frames_agree(tmp_path, exes, seed, rows, cols):
    det, gen = exes
    path = str(tmp_path / "f.png")
    truth = str(tmp_path / "f.json")
    subprocess.run([gen, path, "--seed", str(seed), "--rows", str(rows), "--cols", str(cols),
                    "--truth", truth], check=True)
    raw = io.imread(path)
    cpp = run_cpp(det, path)
    ref = detect_skimage.detect(raw)
    assert_same(cpp, ref)
    # And the obstacles are the blobs (specks rejected).
    blobs = json.load(open(truth))["blobs"]
    assert cpp["status"] == "ok"
    assert len(cpp["obstacles"]) == len(blobs)


@pytest.mark.parametrize("grain,speckle_max,seed", [(2, 72, 1), (3, 120, 2), (2, 200, 3)])
def test_worst_case_speckle_frames_agree(tmp_path, exes, grain, speckle_max, seed):
    # The whole frame coarse speckle (no isolated pixels): the early-exit N20 search settles
    # the low levels; the result must be the relabel-every-threshold reference's.
    det, gen = exes
    path = str(tmp_path / "w.png")
    subprocess.run([gen, path, "--speckle-grain", str(grain), "--speckle-max",
                    str(speckle_max), "--seabed-start", "1", "--seed", str(seed)], check=True)
    cpp = run_cpp(det, path)
    assert cpp["n20_proven_levels"] > 0  # the search was exercised
    assert_same(cpp, detect_skimage.detect(io.imread(path)))
    exact = run_cpp(det, path, "--search-budget", "0")
    assert exact["n20_proven_levels"] == 0
    assert_same(exact, detect_skimage.detect(io.imread(path)))


@pytest.mark.parametrize("exponent,gain,max_steps", [(1.3, 0.1, 0), (0.1, 1.3, 255),
                                                     (2.0, 0.5, 255), (1.0, 1.0, 3)])
def test_other_parameters_agree(tmp_path, exes, exponent, gain, max_steps):
    det, gen = exes
    path = str(tmp_path / "f.png")
    subprocess.run([gen, path, "--seed", "9"], check=True)
    cpp = run_cpp(det, path, "--exponent", str(exponent), "--gain", str(gain),
                  "--max-steps", str(max_steps))
    ref = detect_skimage.detect(io.imread(path), exponent=exponent, gain=gain,
                                max_steps=max_steps)
    assert_same(cpp, ref)


def test_literal_thesis_reading_does_not_separate_obstacles(tmp_path, exes):
    # y = 1.3 x^0.1 maps every raw level >= 1 to >= 190 (and >= 19 to 255): the frame
    # merges into one region or nothing is found; the three blobs are never separated.
    det, gen = exes
    for seed in (1, 2, 3):
        path = str(tmp_path / ("f%d.png" % seed))
        truth = str(tmp_path / ("f%d.json" % seed))
        subprocess.run([gen, path, "--seed", str(seed), "--truth", truth], check=True)
        cpp = run_cpp(det, path, "--exponent", "0.1", "--gain", "1.3")
        ref = detect_skimage.detect(io.imread(path), exponent=0.1, gain=1.3)
        assert_same(cpp, ref)
        n_blobs = len(json.load(open(truth))["blobs"])
        frame_px = cpp["rows"] * cpp["cols"]
        merged = any(o["area_px"] > frame_px // 2 for o in cpp["obstacles"])
        assert merged or len(cpp["obstacles"]) != n_blobs
        # The default reading (exponent 1.3, gain 0.1) finds exactly the blobs.
        assert len(run_cpp(det, path)["obstacles"]) == n_blobs


def make_png(tmp_path, name, array):
    path = str(tmp_path / name)
    io.imsave(path, array, check_contrast=False)
    return path


@pytest.mark.parametrize("name,array", [
    ("black.png", np.zeros((100, 128), np.uint8)),
    ("white.png", np.full((100, 128), 255, np.uint8)),
    ("one.png", np.full((1, 1), 200, np.uint8)),
    ("salt.png", (np.random.default_rng(3).random((200, 200)) < 0.05).astype(np.uint8) * 255),
    ("halves.png", np.vstack([np.full((20, 40), 255, np.uint8), np.zeros((20, 40), np.uint8)])),
    ("noise.png", np.random.default_rng(4).integers(0, 256, (150, 130), dtype=np.uint8)),
])
def test_edge_images_agree(tmp_path, exes, name, array):
    det, _ = exes
    path = make_png(tmp_path, name, array)
    assert_same(run_cpp(det, path), detect_skimage.detect(io.imread(path)))


def test_cli_errors_and_table(tmp_path, exes):
    det, gen = exes
    r = subprocess.run([det, str(tmp_path / "missing.png")], capture_output=True, text=True)
    assert r.returncode == 2 and "cannot read image" in r.stderr
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"this is not a png")
    r = subprocess.run([det, str(bad), "--json"], capture_output=True, text=True)
    assert r.returncode == 2 and "cannot read image" in r.stderr
    r = subprocess.run([det], capture_output=True, text=True)
    assert r.returncode == 2
    r = subprocess.run([det, "x.png", "--range", "-3"], capture_output=True, text=True)
    assert r.returncode == 2 and "--range" in r.stderr
    path = str(tmp_path / "f.png")
    subprocess.run([gen, path, "--seed", "2"], check=True)
    r = subprocess.run([det, path, "--range", "30"], capture_output=True, text=True, check=True)
    assert "closest obstacle" in r.stdout and "bearing_deg" in r.stdout
    js = run_cpp(det, path, "--range", "30")
    for o in js["obstacles"]:
        assert set(o) == {"centroid_px", "area_px", "distance_m", "centroid_distance_m",
                          "near_px", "bearing_deg", "side"}
        assert abs(o["centroid_distance_m"] - o["centroid_px"][0] * 30.0 / js["rows"]) < 1e-5
        # The range is read at the near edge: the region's first row in the centroid column.
        assert abs(o["distance_m"] - o["near_px"][0] * 30.0 / js["rows"]) < 1e-9
        assert o["near_px"][1] == int(np.floor(o["centroid_px"][1] + 0.5))
        assert o["distance_m"] <= o["centroid_distance_m"]
    colour = make_png(tmp_path, "colour.png", np.zeros((10, 10, 3), np.uint8) + 7)
    # Not mono8: an input error (exit 2), not "no obstacles" (issue 14).
    r = subprocess.run([det, colour, "--json"], capture_output=True, text=True)
    assert r.returncode == 2 and "mono8" in r.stderr and r.stdout == ""
    assert detect_skimage.detect(io.imread(colour))["status"] == "invalid_type"
