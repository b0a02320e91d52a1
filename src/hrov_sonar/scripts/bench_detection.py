#!/usr/bin/python3
"""Benchmark: C++ detector (detect_obstacles) against the scikit-image baseline.

Generates deterministic synthetic frames with make_synthetic_frame, then times, on the same
decoded image and in one run, the C++ detector in-process (detect_obstacles --bench N, image
decoding excluded) and the scikit-image pipeline of detect_skimage.py (imread excluded).
Prints the median times side by side and the speed ratio; also checks both agree.

Two kinds of frames: "typical" (make_synthetic_frame --seed N: water column, seabed band
with specks, three obstacles) and "worst" (adversarial, 2392 x 512, the thesis's raw size:
the whole frame coarse seabed speckle in G x G grains, which has no isolated pixels, and the
random blocky image of the N20 tests). The summary gives the typical and the worst-case C++
time side by side with the scikit-image reference.

With --region-contrast B (annulus or range_row; README "Robust options") every frame is
also timed with that region test on (--region-snr-db, --region-peak), in the same run, and the
median with it, without it and their ratio are printed.

usage: bench_detection.py [--rows 600 2392] [--seeds 1 2 3] [--repeat 15] [--no-worst] [--json]
                          [--region-contrast B] [--region-snr-db DB] [--region-peak L]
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


def bench_cpp(exe, path, repeat, extra=()):
    out = subprocess.run([exe, path, "--json", "--bench", str(repeat)] + list(extra), check=True,
                         capture_output=True, text=True).stdout
    res = json.loads(out)
    return res["timing_ms"]["median"], res


# Adversarial frames (make_synthetic_frame arguments), all 2392 x 512.
WORST_FRAMES = [
    ("speckle grain 2, 0..72", ["--speckle-grain", "2", "--speckle-max", "72",
                                "--seabed-start", "1", "--seed", "1"]),
    ("speckle grain 3, 0..120", ["--speckle-grain", "3", "--speckle-max", "120",
                                 "--seabed-start", "1", "--seed", "2"]),
    ("speckle grain 4, 0..200", ["--speckle-grain", "4", "--speckle-max", "200",
                                 "--seabed-start", "1", "--seed", "3"]),
    ("random blocky, 256 levels", ["--blocky", "256", "--seed", "3"]),
]


def same(a, b):
    if a["status"] != b["status"] or a["threshold"] != b["threshold"]:
        return False
    if a["status"] == "ok" and a["n20"] != b["n20"]:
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


def run_frame(gen, det, tmp, name, kind, gen_args, repeat, py_repeat, region=()):
    path = os.path.join(tmp, "".join(ch if ch.isalnum() else "_" for ch in name) + ".png")
    subprocess.run([gen, path] + gen_args, check=True)
    raw = io.imread(path)
    cpp_ms, cpp_res = bench_cpp(det, path, repeat)
    extra = {}
    if region:
        reg_ms, reg_res = bench_cpp(det, path, repeat, region)
        extra = {"region_median_ms": reg_ms, "region_min_ms": reg_res["timing_ms"]["min"],
                 "region_ratio": reg_ms / cpp_ms, "region_obstacles": len(reg_res["obstacles"]),
                 "obstacles": len(cpp_res["obstacles"])}
    py_ms, py_res = bench_python(raw, py_repeat)
    return {**extra, "kind": kind, "frame": name, "rows": int(raw.shape[0]), "cols": int(raw.shape[1]),
            "cpp_median_ms": cpp_ms, "cpp_min_ms": cpp_res["timing_ms"]["min"],
            "cpp_max_ms": cpp_res["timing_ms"]["max"], "skimage_median_ms": py_ms,
            "ratio": py_ms / cpp_ms, "steps": cpp_res["threshold_steps"],
            "status": cpp_res["status"], "proven_levels": cpp_res["n20_proven_levels"],
            "agree": same(cpp_res, py_res)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", type=int, nargs="+", default=[600, 2392])
    ap.add_argument("--cols", type=int, default=512)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--no-worst", action="store_true", help="skip the adversarial frames")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--region-contrast", choices=["annulus", "range_row"], default=None,
                    help="also time the region contrast test with this background")
    ap.add_argument("--region-snr-db", type=float, default=1.5)
    ap.add_argument("--region-peak", type=int, default=0)
    args = ap.parse_args(argv)
    region = ()
    if args.region_contrast:
        region = ("--region-contrast", args.region_contrast, "--region-snr-db",
                  repr(args.region_snr_db), "--region-peak", str(args.region_peak))
    gen = find_executable("make_synthetic_frame")
    det = find_executable("detect_obstacles")
    rows_out = []
    with tempfile.TemporaryDirectory() as tmp:
        for rows in args.rows:
            for seed in args.seeds:
                rows_out.append(run_frame(
                    gen, det, tmp, "synthetic %dx%d seed %d" % (rows, args.cols, seed),
                    "typical", ["--seed", str(seed), "--rows", str(rows), "--cols",
                                str(args.cols)], args.repeat, max(3, args.repeat // 3), region))
        if not args.no_worst:
            for name, gen_args in WORST_FRAMES:
                rows_out.append(run_frame(gen, det, tmp, name, "worst",
                                          gen_args + ["--rows", "2392", "--cols", "512"],
                                          args.repeat, 3, region))
    if args.json:
        print(json.dumps(rows_out))
    else:
        print("%-7s %-30s %6s %-24s %5s %10s %10s %10s %14s %8s %6s" % (
            "kind", "frame", "rows", "status", "steps", "C++ med ms", "C++ min ms",
            "C++ max ms", "skimage med ms", "ratio", "agree"))
        for r in rows_out:
            print("%-7s %-30s %6d %-24s %5d %10.3f %10.3f %10.3f %14.3f %7.1fx %6s" % (
                r["kind"], r["frame"], r["rows"], r["status"], r["steps"], r["cpp_median_ms"],
                r["cpp_min_ms"], r["cpp_max_ms"], r["skimage_median_ms"], r["ratio"],
                "yes" if r["agree"] else "NO"))
        if region:
            print("region contrast test (%s): C++ median without / with it, ratio, obstacles" %
                  " ".join(region))
            for r in rows_out:
                print("%-7s %-30s %10.3f ms %10.3f ms (min %.3f) %6.2fx  %d -> %d" % (
                    r["kind"], r["frame"], r["cpp_median_ms"], r["region_median_ms"],
                    r["region_min_ms"], r["region_ratio"], r["obstacles"], r["region_obstacles"]))
        for kind in ("typical", "worst"):
            sel = [r for r in rows_out if r["kind"] == kind]
            if not sel:
                continue
            w = max(sel, key=lambda r: r["cpp_median_ms"])
            print("%-7s: C++ slowest median %.3f ms (%s; skimage %.1f ms, %.1fx); "
                  "smallest ratio %.1fx" % (kind, w["cpp_median_ms"], w["frame"],
                                            w["skimage_median_ms"], w["ratio"],
                                            min(r["ratio"] for r in sel)))
    return 0 if all(r["agree"] for r in rows_out) else 1


if __name__ == "__main__":
    sys.exit(main())
