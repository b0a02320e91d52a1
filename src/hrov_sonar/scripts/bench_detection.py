#!/usr/bin/python3
"""Benchmark: C++ detector (detect_obstacles) against the scikit-image baseline.

Generates deterministic synthetic frames with make_synthetic_frame, then times, on the same
decoded image and in one run, the C++ detector in-process (detect_obstacles --bench N, image
decoding excluded) and the scikit-image pipeline of detect_skimage.py (imread excluded).
Prints the median times side by side and the speed ratio; also checks both agree.

usage: bench_detection.py [--rows 600 2392] [--seeds 1 2 3] [--repeat 15] [--json]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sonar_paths import find_executable  # noqa: E402
import detect_skimage  # noqa: E402
from skimage import io  # noqa: E402


def bench_python(raw, repeat):
    times = []
    res = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = detect_skimage.detect(raw)
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times), res


def bench_cpp(exe, path, repeat):
    out = subprocess.run([exe, path, "--json", "--bench", str(repeat)], check=True,
                         capture_output=True, text=True).stdout
    res = json.loads(out)
    return res["timing_ms"]["median"], res


def same(a, b):
    if a["status"] != b["status"] or a["threshold"] != b["threshold"]:
        return False
    if len(a["obstacles"]) != len(b["obstacles"]):
        return False
    key = lambda o: (o["centroid_px"][0], o["centroid_px"][1])  # noqa: E731
    for x, y in zip(sorted(a["obstacles"], key=key), sorted(b["obstacles"], key=key)):
        if x["area_px"] != y["area_px"]:
            return False
        if any(abs(p - q) > 0.01 for p, q in zip(x["centroid_px"], y["centroid_px"])):
            return False
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", type=int, nargs="+", default=[600, 2392])
    ap.add_argument("--cols", type=int, default=512)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    gen = find_executable("make_synthetic_frame")
    det = find_executable("detect_obstacles")
    rows_out = []
    with tempfile.TemporaryDirectory() as tmp:
        for rows in args.rows:
            for seed in args.seeds:
                path = os.path.join(tmp, "frame_%d_%d.png" % (rows, seed))
                subprocess.run([gen, path, "--seed", str(seed), "--rows", str(rows),
                                "--cols", str(args.cols)], check=True)
                raw = io.imread(path)
                cpp_ms, cpp_res = bench_cpp(det, path, args.repeat)
                py_ms, py_res = bench_python(raw, max(3, args.repeat // 3))
                rows_out.append({"rows": rows, "cols": args.cols, "seed": seed,
                                 "cpp_median_ms": cpp_ms, "skimage_median_ms": py_ms,
                                 "ratio": py_ms / cpp_ms, "steps": cpp_res["threshold_steps"],
                                 "agree": same(cpp_res, py_res)})
    if args.json:
        print(json.dumps(rows_out))
    else:
        print("%6s %5s %5s %6s %12s %14s %8s %6s" % ("rows", "beams", "seed", "steps",
                                                     "C++ med ms", "skimage med ms", "ratio",
                                                     "agree"))
        for r in rows_out:
            print("%6d %5d %5d %6d %12.3f %14.3f %7.1fx %6s" % (
                r["rows"], r["cols"], r["seed"], r["steps"], r["cpp_median_ms"],
                r["skimage_median_ms"], r["ratio"], "yes" if r["agree"] else "NO"))
        worst = max(r["cpp_median_ms"] for r in rows_out)
        print("C++ worst median %.3f ms; smallest ratio %.1fx" % (
            worst, min(r["ratio"] for r in rows_out)))
    return 0 if all(r["agree"] for r in rows_out) else 1


if __name__ == "__main__":
    sys.exit(main())
