#!/usr/bin/python3
"""Reference (baseline) implementation of the sonar obstacle detection with scikit-image.

This is the straightforward pipeline of thesis section 7.1.3 / Fig. 6.4, written the way the
thesis describes it: exposure.adjust_gamma (eq. (6.3)), filters.threshold_otsu, and for every
candidate threshold a fresh measure.label + regionprops to count N20. The C++ detector
(detect_obstacles) must give the same threshold and obstacles; test/test_skimage_agreement.py
checks it and scripts/bench_detection.py compares the speed.

usage: detect_skimage.py RAW.png [--range 60] [--fov 60] [--exponent 1.3] [--gain 0.1]
                         [--max-steps 255] [--json]
Exit 2 when the image cannot be read.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
from skimage import exposure, filters, io, measure


def detect(raw, max_range_m=60.0, fov_deg=60.0, exponent=1.3, gain=0.1, n20_area_px=20,
           n20_max_count=30, min_obstacle_area_px=10, max_steps=255):
    """Runs the pipeline on a uint8 2-D image; returns a dict like detect_obstacles --json."""
    out = {"status": "ok", "message": "", "rows": 0, "cols": 0, "otsu_threshold": -1,
           "threshold": -1, "n20": 0, "threshold_steps": 0, "num_regions": 0,
           "obstacles": []}
    raw = np.asarray(raw)
    if raw.size == 0:
        out.update(status="empty_image", message="sonar image is empty (0 pixels)")
        return out
    if raw.ndim >= 2:
        out["rows"], out["cols"] = int(raw.shape[0]), int(raw.shape[1])
    if raw.ndim != 2 or raw.dtype != np.uint8:
        out.update(status="invalid_type",
                   message="sonar image must be mono8, got %s %s" % (raw.dtype, raw.shape))
        return out
    rows, cols = raw.shape
    # Eq. (6.3) y = c x^r: adjust_gamma(image, gamma=r, gain=c) (exponent 1.3, gain 0.1; the
    # thesis text "c = 1.3, r = 0.1" saturates everything, see README.md).
    img = exposure.adjust_gamma(raw, gamma=exponent, gain=gain)
    levels = np.unique(img)
    t = int(filters.threshold_otsu(img))
    out["otsu_threshold"] = out["threshold"] = t
    top = int(levels[-1])
    if t == top:
        out.update(status="uniform_image",
                   message="all pixels have the same transformed grey level %d" % top)
        return out
    # Improved Otsu, Fig. 6.4: relabel at every candidate threshold.
    steps = 0
    failed = False
    while True:
        labels = measure.label(img > t, connectivity=2)
        props = measure.regionprops(labels)
        n20 = sum(1 for p in props if p.area < n20_area_px)
        if n20 <= n20_max_count:
            break
        if steps >= max_steps:
            failed = True
            out["message"] = "N20 = %d > %d after the maximum of %d threshold steps" % (
                n20, n20_max_count, max_steps)
            break
        t = int(levels[levels > t][0])  # next populated grey level
        steps += 1
    out.update(threshold=t, n20=int(n20), threshold_steps=steps, num_regions=len(props))
    if not failed and t >= top:
        failed = True
        out["message"] = ("N20 stayed above %d until the foreground vanished" % n20_max_count)
    if failed:
        out["status"] = "threshold_search_failed"
        return out
    obstacles = []
    for p in props:
        if p.area <= min_obstacle_area_px:
            continue
        r, c = p.centroid
        # Range: eq. (6.5) at the region's near edge on the centroid bearing (smallest row
        # of the region in the rounded centroid column; README "Obstacle position").
        coords = p.coords
        near_col = int(min(max(np.floor(c + 0.5), coords[:, 1].min()), coords[:, 1].max()))
        near_row = int(coords[coords[:, 1] == near_col, 0].min())
        obstacles.append({
            "centroid_px": [float(r), float(c)],
            "area_px": int(p.area),
            "distance_m": near_row * max_range_m / rows,                # eq. (6.5), near edge
            "centroid_distance_m": float(r) * max_range_m / rows,       # eq. (6.5), centroid
            "near_px": [near_row, near_col],
            "bearing_deg": (float(c) - 0.5 * cols) * fov_deg / cols,  # column 0 = -fov/2
            "side": "left" if c < 0.5 * cols else "right",            # eq. (6.6)
        })
    obstacles.sort(key=lambda o: o["distance_m"])
    out["obstacles"] = obstacles
    out["closest_distance_m"] = obstacles[0]["distance_m"] if obstacles else None
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("image")
    ap.add_argument("--range", type=float, default=60.0, dest="range_m")
    ap.add_argument("--fov", type=float, default=60.0)
    ap.add_argument("--exponent", type=float, default=1.3)
    ap.add_argument("--gain", type=float, default=0.1)
    ap.add_argument("--max-steps", type=int, default=255)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    if not os.path.isfile(args.image):
        print("detect_skimage: cannot read image '%s' (no such file)" % args.image,
              file=sys.stderr)
        return 2
    try:
        raw = io.imread(args.image)
    except Exception as e:  # noqa: BLE001 - any decoder error means unreadable
        print("detect_skimage: cannot read image '%s': %s" % (args.image, e), file=sys.stderr)
        return 2
    res = detect(raw, args.range_m, args.fov, args.exponent, args.gain,
                 max_steps=args.max_steps)
    res["image"] = args.image
    if args.json:
        print(json.dumps(res))
    else:
        print("status %s %s" % (res["status"], res["message"]))
        print("otsu %d threshold %d steps %d n20 %d" % (
            res["otsu_threshold"], res["threshold"], res["threshold_steps"], res["n20"]))
        for o in res["obstacles"]:
            print("%10.3f %10.3f %8d %10.3f %10.3f %s" % (
                o["centroid_px"][0], o["centroid_px"][1], o["area_px"], o["distance_m"],
                o["bearing_deg"], o["side"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
