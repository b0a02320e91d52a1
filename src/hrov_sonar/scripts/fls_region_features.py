#!/usr/bin/python3
"""Why region tests do not separate debris from tank-floor texture (issue 18, README "Robust
options", region contrast test): features of every region the section 6.2 detector (thesis
defaults, or --config-json) keeps on the real annotated FLS frames of eval_fls_dataset.py, split into
true detections (on a debris box) and false ones (on no box; wall hits apart), with their
quartiles, and the share of each in the nearest quarter of the range.

Features (levels of the unwarped raw frame): area [px]; peak level; annulus SNR (mean level
over a ring 2..6 px around the region, other regions left out) and range-row SNR (median
level of the region's rows over all beams) in dB; shadow in dB (mean level of the 20 samples
behind the region's last sample in each of its beams against those rows' median level:
negative = darker than the floor); fill ratio (area / bounding box).

usage: fls_region_features.py [--dataset DIR] [--every N] [--config-json '{"n20_max_count": 60}']
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np
from PIL import Image
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import eval_fls_dataset as E  # noqa: E402
from sonar_paths import find_executable  # noqa: E402


def db(a, b):
    return 10.0 * np.log10(max(a, 1.0) / max(b, 1.0))


def features(raw, labels, j, rr, cc):
    h = raw.shape[0]
    r0, r1, c0, c1 = rr.min(), rr.max(), cc.min(), cc.max()
    pad = 8
    a0, a1, b0, b1 = max(0, r0 - pad), min(h, r1 + pad + 1), max(0, c0 - pad), min(raw.shape[1], c1 + pad + 1)
    m = np.zeros((a1 - a0, b1 - b0), bool)
    m[rr - a0, cc - b0] = True
    sub, fg = raw[a0:a1, b0:b1], labels[a0:a1, b0:b1] > 0
    mu = sub[m].mean()
    ring = ndimage.binary_dilation(m, iterations=6) & ~ndimage.binary_dilation(m, iterations=2) & ~fg
    rowmed = np.median(raw, axis=1)
    behind = []
    for c in range(c0, c1 + 1):
        e = rr[cc == c].max() + 1
        behind.append(raw[e:e + 20, c])
    behind = np.concatenate(behind)
    ref = np.median(rowmed[min(h - 1, r1 + 1):min(h, r1 + 21)])
    return dict(area=len(rr), peak=sub[m].max(), snr_annulus_db=db(mu, sub[ring].mean() if ring.any() else mu),
                snr_range_row_db=db(mu, np.median(rowmed[r0:r1 + 1])),
                shadow_db=db(behind.mean(), ref) if len(behind) else 0.0,
                fill=len(rr) / float((r1 - r0 + 1) * (c1 - c0 + 1)), near=rr.mean() < 0.25 * h)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--dataset', default=os.environ.get('HROV_FLS_DATASET', ''))
    ap.add_argument('--every', type=int, default=16)
    ap.add_argument('--config-json', default='{}', help='detection keys of the detector, JSON')
    a = ap.parse_args()
    img_dir, box_dir = os.path.join(a.dataset, 'Images'), os.path.join(a.dataset, 'BoxAnnotations')
    if not (a.dataset and os.path.isdir(img_dir) and os.path.isdir(box_dir)):
        print('fls_region_features: skipped: no annotated FLS dataset given (--dataset DIR or HROV_FLS_DATASET)')
        return 0
    names, polars, _listing, scored, _fan, cx, cy, tmp = E.unwarp_frames(img_dir, box_dir, a.every, 'fls_feat_')
    with open(os.path.join(tmp, 'list.txt'), 'w') as f:
        f.write('\n'.join(polars) + '\n')
    E.write_config(os.path.join(tmp, 'c.yaml'), json.loads(a.config_json))
    out = subprocess.run([find_executable('detect_sequence'), '--config', os.path.join(tmp, 'c.yaml'), '--list',
                          os.path.join(tmp, 'list.txt')], stdout=subprocess.PIPE, universal_newlines=True,
                         check=True).stdout
    results = [json.loads(line) for line in out.splitlines() if line.strip()]
    groups = {'true': [], 'false': [], 'wall': []}
    for n, path, res, sc in zip(names, polars, results, scored):
        if not sc:
            continue
        boxes_all = E.load_boxes(os.path.join(box_dir, n[:-4] + '.xml'))
        boxes = [b for b in boxes_all if b[0] != 'Wall']
        walls = [b for b in boxes_all if b[0] == 'Wall']
        raw = np.asarray(Image.open(path)).astype(np.float64)
        labels = np.zeros(raw.shape, np.int32)
        obs = [np.array(o['pixels']) for o in res.get('obstacles', [])]
        for j, px in enumerate(obs):
            labels[px[:, 0], px[:, 1]] = j + 1
        for j, px in enumerate(obs):
            x, y = cx[px[:, 0], px[:, 1]], cy[px[:, 0], px[:, 1]]

            def frac(b, g=3.0):
                _, bx, by, bw, bh = b
                return np.mean((x >= bx - g) & (x <= bx + bw + g) & (y >= by - g) & (y <= by + bh + g))
            f = features(raw, labels, j, px[:, 0], px[:, 1])
            if boxes and max(frac(b) for b in boxes) >= 0.5:
                groups['true'].append(f)
            elif walls and max(frac(b) for b in walls) >= 0.5:
                groups['wall'].append(f)
            else:
                groups['false'].append(f)
    print('fls_region_features: detector %s; %d true, %d false, %d wall detections' % (
        a.config_json, len(groups['true']), len(groups['false']), len(groups['wall'])))
    print('| feature | true: quartiles 25 / 50 / 75 | false (not a wall): quartiles 25 / 50 / 75 |')
    print('|---|---|---|')
    for k in ('area', 'peak', 'snr_annulus_db', 'snr_range_row_db', 'shadow_db', 'fill'):
        q = [np.percentile([f[k] for f in groups[g]], [25, 50, 75]) for g in ('true', 'false')]
        print('| %s | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f |' % ((k,) + tuple(q[0]) + tuple(q[1])))
    print('nearest quarter of the range: %.1f %% of the false detections, %.1f %% of the true ones' % (
        100 * np.mean([f['near'] for f in groups['false']]), 100 * np.mean([f['near'] for f in groups['true']])))
    return 0


if __name__ == '__main__':
    sys.exit(main())
