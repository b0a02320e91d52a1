#!/usr/bin/python3
"""Side-by-side comparison of our DEBT-style codec (debt_codec) with OpenJPEG (opj_compress).

For each image and compression ratio R the byte budget is B = floor(width * height / R).
OpenJPEG's -r rate includes its own headers only approximately, so we search opj_compress's
-r until its .j2k codestream is the largest we find that is <= B, and then encode with our
codec at exactly that many bytes: both columns are at equal total file bytes (headers
included). OpenJPEG uses the irreversible 9/7 wavelet (-I), the better setting for lossy.

OpenJPEG has no spatial ROI, so the ROI column compares our codec with the ROI (centre
rectangle, --roi-shift S) against our codec without it (and OpenJPEG) inside that rectangle.

Images: synthetic underwater camera images (debt_codec synth) and natural photographs from
scikit-image (camera, astronaut, coffee, chelsea; colour ones converted to gray).

usage: compare_debt_openjpeg.py [--debt-codec PATH] [--ratios 100,500,1000] [--roi-shift 4]
                                [--synthetic 2] [--repeat 5] [--keep DIR]
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image


def find_debt_codec(arg):
    if arg:
        return arg
    here = os.path.dirname(os.path.realpath(__file__))
    for cand in [os.path.join(here, "debt_codec"),                       # installed / devel lib dir
                 os.path.join(here, "..", "..", "..", "devel", "lib", "hrov_comms", "debt_codec")]:
        if os.access(cand, os.X_OK):
            return cand
    found = shutil.which("debt_codec")
    if found:
        return found
    sys.exit("debt_codec not found: build the workspace or pass --debt-codec PATH")


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p.stdout


def kv(line):
    return dict(tok.split("=", 1) for tok in line.split() if "=" in tok)


def load_gray(path):
    return np.asarray(Image.open(path).convert("L"), dtype=np.float64)


def psnr(a, b, roi=None):
    if roi is not None:
        x0, y0, x1, y1 = roi
        a, b = a[y0:y1, x0:x1], b[y0:y1, x0:x1]
    mse = np.mean((a - b) ** 2)
    return float("inf") if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)


def opj_at_most(src, budget, ratio, tmp):
    """Largest OpenJPEG codestream <= budget found by adjusting -r; returns (path, bytes)."""
    out = os.path.join(tmp, "o.j2k")
    best = None
    r = float(ratio)
    lo, hi = None, None  # ratios giving <= budget (lo) and > budget (hi)
    for _ in range(12):
        run(["opj_compress", "-i", src, "-o", out, "-r", "%.4f" % r, "-I"])
        size = os.path.getsize(out)
        if size <= budget:
            if best is None or size > best[1]:
                shutil.copy(out, out + ".best")
                best = (out + ".best", size)
            lo = r if lo is None else min(lo, r)
            if size == budget:
                break
        else:
            hi = r if hi is None else max(hi, r)
        if lo is None:
            r *= max(1.01, size / budget * 1.01)
        elif hi is None:
            r /= 1.02
        else:
            r = 0.5 * (lo + hi)
            if hi - lo < 1e-3 * r:
                break
    return best  # None: OpenJPEG's smallest codestream is above the budget


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--debt-codec")
    ap.add_argument("--ratios", default="100,500,1000")
    ap.add_argument("--roi-shift", type=int, default=4)
    ap.add_argument("--synthetic", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=5, help="codec runs per timing (median)")
    ap.add_argument("--keep", help="directory to keep the decoded images in")
    a = ap.parse_args()
    debt = find_debt_codec(a.debt_codec)
    if not shutil.which("opj_compress") or not shutil.which("opj_decompress"):
        sys.exit("opj_compress/opj_decompress not found (Debian package libopenjp2-tools)")
    ratios = [float(r) for r in a.ratios.split(",")]
    tmp = tempfile.mkdtemp(prefix="debt_cmp_")
    images = []
    for s in range(a.synthetic):
        p = os.path.join(tmp, "synthetic_%d.png" % (s + 1))
        run([debt, "synth", p, "--seed", str(s + 1)])
        images.append(("synthetic%d 768x492" % (s + 1), p))
    try:
        import skimage.data as data
        from skimage.color import rgb2gray
        for name in ["camera", "astronaut", "coffee", "chelsea"]:
            im = getattr(data, name)()
            if im.ndim == 3:
                im = (rgb2gray(im) * 255.0 + 0.5).astype(np.uint8)
            p = os.path.join(tmp, name + ".png")
            Image.fromarray(im).save(p)
            images.append(("%s %dx%d" % (name, im.shape[1], im.shape[0]), p))
    except ImportError:
        print("scikit-image not available: natural photographs skipped (python3-skimage)")

    hdr = ("%-22s %6s %6s %6s | %8s %8s | %9s %9s %9s | %7s %7s" %
           ("image", "ratio", "budget", "bytes", "ours dB", "opj dB", "ROI+shift", "ROI off", "ROI opj",
            "enc ms", "dec ms"))
    print("PSNR at equal total file bytes (headers included); ROI = centre rectangle, shift %d" % a.roi_shift)
    print(hdr)
    print("-" * len(hdr))
    wins = total = roi_wins = 0
    no_opj = []
    for name, src in images:
        ref = load_gray(src)
        h, w = ref.shape
        roi = (w * 3 // 8, h * 3 // 8, w * 5 // 8, h * 5 // 8)
        roi_arg = "%d,%d,%d,%d" % roi
        for ratio in ratios:
            budget = int(math.floor(w * h / ratio))
            found = opj_at_most(src, budget, ratio, tmp)
            opj_png = os.path.join(tmp, "opj.png")
            if found is None:  # OpenJPEG cannot go this low: ours at the budget itself
                nbytes, q_opj, q_opj_roi = budget, float("nan"), float("nan")
                no_opj.append("%s 1:%g" % (name.split()[0], ratio))
            else:
                opj, nbytes = found
                run(["opj_decompress", "-i", opj, "-o", opj_png])
                q_opj = psnr(ref, load_gray(opj_png))
                q_opj_roi = psnr(ref, load_gray(opj_png), roi)
            ours_bin, ours_png = os.path.join(tmp, "d.bin"), os.path.join(tmp, "d.png")
            enc = kv(run([debt, "encode", src, ours_bin, "--bytes", str(nbytes), "--repeat", str(a.repeat)]))
            dec = kv(run([debt, "decode", ours_bin, ours_png, "--repeat", str(a.repeat)]))
            if os.path.getsize(ours_bin) != nbytes:
                raise RuntimeError("debt_codec wrote %d bytes, budget %d" % (os.path.getsize(ours_bin), nbytes))
            out = load_gray(ours_png)
            q, q_roi_off = psnr(ref, out), psnr(ref, out, roi)
            run([debt, "encode", src, ours_bin, "--bytes", str(nbytes), "--roi", roi_arg,
                 "--roi-shift", str(a.roi_shift)])
            run([debt, "decode", ours_bin, ours_png])
            q_roi = psnr(ref, load_gray(ours_png), roi)
            if a.keep and found is not None:
                os.makedirs(a.keep, exist_ok=True)
                tag = "%s_%g" % (name.split()[0], ratio)
                shutil.copy(opj_png, os.path.join(a.keep, tag + "_opj.png"))
                shutil.copy(ours_png, os.path.join(a.keep, tag + "_ours_roi.png"))
            total += 1
            wins += not (q < q_opj)  # nan (no OpenJPEG stream that small) counts as a win
            roi_wins += q_roi > q_roi_off
            print("%-22s %6g %6d %6d | %8.2f %8.2f | %9.2f %9.2f %9.2f | %7.2f %7.2f" %
                  (name, ratio, budget, nbytes, q, q_opj, q_roi, q_roi_off, q_opj_roi,
                   float(enc["ms"]), float(dec["ms"])))
    print("-" * len(hdr))
    print("ours >= OpenJPEG (whole image): %d of %d; ROI with shift > ROI off: %d of %d" %
          (wins, total, roi_wins, total))
    if no_opj:
        print("OpenJPEG cannot produce a codestream within the budget (opj dB = nan): " + ", ".join(no_opj))
    shutil.rmtree(tmp, ignore_errors=True)
    return 0 if wins == total else 1


if __name__ == "__main__":
    sys.exit(main())
