#!/usr/bin/python3
"""Object detection on real annotated forward-looking-sonar frames (issue 18): precision and
recall of the section 6.2 detector with the thesis defaults, with the robust options
(range gain normalisation, speckle filter, persistence, region contrast test; README "Robust
options"), with the learned region classifier of config/sonar_detection_aris.yaml (README
"Region classifier"), and of a plain global Otsu (no N20 walk), per frame and overall.

Data: the watertank-segmentation part of the Forward-Looking Sonar Marine Debris Datasets
(ARIS Explorer 3000 in a water tank; M. Valdenegro-Toro et al.), 1868 Cartesian fan images
320 x 480 with bounding boxes (COCO x y w h) of 11 classes: 10 debris classes and "Wall"
(the tank walls). Its repository carries no licence, so no frame is committed here: give the
directory that holds Images/ and BoxAnnotations/ with --dataset or HROV_FLS_DATASET; without
it the script says so and exits 0 (make bench goes on).

Method: every frame is unwarped to the detector's polar layout (one row per range sample, one
column per beam; the fan's apex, aperture and range span are fitted from the images' non-zero
area), detected with detect_sequence (one detector instance over the frames in file-number
order, so persistence sees consecutive pings), and every detection is mapped back to the
Cartesian image. A detection "lies on an object" when at least half of its pixels fall in a
debris box (grown by 3 px); detections on a Wall box are counted apart (the walls are real
echoes but not objects: they are false positives for obstacle detection and reported both
ways). An annotated debris object is found when a detection lying on it exists.
  precision = detections lying on an object / detections
  recall    = debris objects found / debris objects
Frames are taken in blocks of 4 consecutive file numbers every N (--every, default 16), and
the first frame of each block is not scored (for every detector alike): the persistence
filter cannot confirm anything on a sequence's first ping. The robust options were chosen on
the first half of the frame numbers (< 934) and are reported on the second half separately,
so the figure is not only a fit to the data it is scored on. --configs FILE.json replaces the
detector set ({"name": {detection keys}}), e.g. for such a parameter search.

usage: eval_fls_dataset.py [--dataset DIR] [--every N] [--configs FILE.json] [--json OUT] [--per-frame]
"""
import argparse
import atexit
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import numpy as np
from PIL import Image
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sonar_paths import find_executable  # noqa: E402

BEAMS = 256
CONFIGS = {
    # name: the detection section of a sonar config (config/sonar_detection.yaml keys)
    'plain_otsu': {'n20_max_count': 1000000000},  # the walk never moves: threshold = Otsu's
    'thesis': {},
    # chosen on frames < 934 (a search over the options, README "Robust options"): the best
    # precision at recall >= 0.8 there; persistence stays off (the dataset's frames are not
    # consecutive pings: neighbouring file numbers show different scenes)
    'robust': {'speckle_filter': 'median', 'speckle_window_px': 3, 'n20_max_count': 10},
    # the same, walking on until at most 3 small regions remain: precision before recall
    'robust_strict': {'speckle_filter': 'median', 'speckle_window_px': 3, 'n20_max_count': 3},
    # region contrast test (README "Robust options"), chosen on frames < 934 from 57 settings
    # drawn from n20_max_count {30, 45, 60} x background {annulus, range_row} x SNR {1, 1.5, 2}
    # dB x peak level {0, 203, 208, 213, 218}: the best precision there at recall >= 0.8. The walk
    # stops earlier (60 small regions allowed: more of every object is kept) and the test drops
    # the dim and low-contrast regions
    'contrast': {'n20_max_count': 60, 'region_contrast': 'annulus', 'region_min_snr_db': 1.5,
                 'region_min_peak_level': 208},
    # the best precision of that grid on frames < 934 at any recall >= 0.7: precision first
    'contrast_strict': {'region_contrast': 'range_row', 'region_min_snr_db': 1.5,
                        'region_min_peak_level': 213},
}
# Learned region classifier after the detector (README "Region classifier"): the detection
# section of config/sonar_detection_aris.yaml (n20_max_count 60 and 20 trees fitted by
# fit_region_classifier.py on frames < 934 only; frames >= 934 are held out).
ARIS_CLASSIFIER = os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', 'config',
                               'sonar_detection_aris.yaml')


def aris_classifier():
    import yaml
    with open(ARIS_CLASSIFIER) as f:
        return yaml.safe_load(f)['detection']


def frame_number(name):
    m = re.search(r'(\d+)\.(png|xml)$', name)
    return int(m.group(1)) if m else -1


def load_boxes(xml_path):
    root = ET.parse(xml_path).getroot()
    boxes = []
    for obj in root.findall('object'):
        b = obj.find('bndbox')
        x, y, w, h = (float(b.find(k).text) for k in ('x', 'y', 'w', 'h'))
        boxes.append((obj.find('name').text, x, y, w, h))
    return boxes


def fit_fan(paths):
    """Apex (x, y), half aperture (rad), near and far range (px) from the non-zero area."""
    acc = None
    for p in paths:
        m = np.asarray(Image.open(p)) > 0
        acc = m.astype(np.int32) if acc is None else acc + m
    mask = acc >= 0.5 * acc.max()
    ys, xl, xr = [], [], []
    for y in range(mask.shape[0]):
        xs = np.nonzero(mask[y])[0]
        if len(xs) > 5:
            ys.append(y)
            xl.append(xs[0])
            xr.append(xs[-1])
    ys, xl, xr = np.array(ys), np.array(xl), np.array(xr)
    sel = (ys > ys[0] + 30) & (ys < ys[-1] - 5)  # straight edges only (not the arcs)
    pl, pr = np.polyfit(ys[sel], xl[sel], 1), np.polyfit(ys[sel], xr[sel], 1)
    ya = (pr[1] - pl[1]) / (pl[0] - pr[0])
    xa = np.polyval(pl, ya)
    half = np.arctan(0.5 * (pl[0] - pr[0]))
    col = np.nonzero(mask[:, int(round(xa))])[0]
    return xa, ya, abs(half), ya - col[-1] + 2, ya - col[0] - 2


def polar_grid(fan, rows):
    xa, ya, half, r0, r1 = fan
    r = r0 + (r1 - r0) * (np.arange(rows) + 0.5) / rows
    th = -half + 2 * half * (np.arange(BEAMS) + 0.5) / BEAMS
    rr, tt = np.meshgrid(r, th, indexing='ij')
    return xa + rr * np.sin(tt), ya - rr * np.cos(tt)  # x, y of each polar pixel


def write_config(path, det):
    with open(path, 'w') as f:
        f.write('detection:%s\n' % ('' if det else ' {}'))
        for k, v in det.items():
            f.write('  %s: %s\n' % (k, ('true' if v else 'false') if isinstance(v, bool) else
                                     json.dumps(v) if isinstance(v, (list, dict)) else v))


def score(frames, results, cx, cy):
    per = []
    tot = dict(det=0, on_obj=0, on_wall=0, objects=0, found=0)
    for fr, res in zip(frames, results):
        boxes = [b for b in fr['boxes'] if b[0] != 'Wall']
        walls = [b for b in fr['boxes'] if b[0] == 'Wall']
        found = [False] * len(boxes)
        n_det = n_obj = n_wall = 0
        for ob in res.get('obstacles', []):
            px = np.array(ob['pixels'])
            x, y = cx[px[:, 0], px[:, 1]], cy[px[:, 0], px[:, 1]]
            n_det += 1

            def frac(b, g=3.0):
                _, bx, by, bw, bh = b
                return np.mean((x >= bx - g) & (x <= bx + bw + g) & (y >= by - g) & (y <= by + bh + g))
            fo = [frac(b) for b in boxes]
            if fo and max(fo) >= 0.5:
                n_obj += 1
                found[int(np.argmax(fo))] = True
            elif walls and max(frac(b) for b in walls) >= 0.5:
                n_wall += 1
        per.append(dict(frame=fr['name'], detections=n_det, on_object=n_obj, on_wall=n_wall, objects=len(boxes),
                        found=sum(found), status=res.get('status')))
        tot['det'] += n_det
        tot['on_obj'] += n_obj
        tot['on_wall'] += n_wall
        tot['objects'] += len(boxes)
        tot['found'] += sum(found)
    p = tot['on_obj'] / tot['det'] if tot['det'] else float('nan')
    p_nowall = tot['on_obj'] / (tot['det'] - tot['on_wall']) if tot['det'] > tot['on_wall'] else float('nan')
    r = tot['found'] / tot['objects'] if tot['objects'] else float('nan')
    return dict(precision=p, precision_walls_excluded=p_nowall, recall=r, **tot), per


def unwarp_frames(img_dir, box_dir, every, prefix):
    """The annotated frames taken here (blocks of 4 consecutive file numbers every `every`),
    unwarped to the detector's polar layout into a temporary directory that is removed at exit
    (the unwarped frames are the dataset's: not kept). Shared by this script,
    fls_region_features.py and fit_region_classifier.py. Returns (names, paths, listing, scored,
    fan, cx, cy, tmp): fan as fit_fan, cx / cy as polar_grid; listing is the detect_sequence list, with an empty line where the file numbers
    are not consecutive (a new sequence: persistence resets); scored is False for the first
    frame of each sequence (persistence cannot confirm anything there), for every detector."""
    names = sorted((n for n in os.listdir(img_dir) if n.endswith('.png')), key=frame_number)
    names = [n for n in names if os.path.exists(os.path.join(box_dir, n[:-4] + '.xml'))]
    names = [n for n in names if frame_number(n) % every < 4]  # blocks of 4 consecutive pings
    fan = fit_fan([os.path.join(img_dir, n) for n in names[::max(1, len(names) // 40)]])
    cx, cy = polar_grid(fan, int(round(fan[4] - fan[3])))
    tmp = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, tmp, True)
    paths, listing, scored, prev = [], [], [], None
    for n in names:
        img = np.asarray(Image.open(os.path.join(img_dir, n))).astype(np.float32)
        polar = ndimage.map_coordinates(img, [cy, cx], order=1, mode='constant', cval=0.0)
        out = os.path.join(tmp, n)
        Image.fromarray(np.clip(polar + 0.5, 0, 255).astype(np.uint8)).save(out)
        k = frame_number(n)
        if prev is not None and k != prev + 1:
            listing.append('')
        listing.append(out)
        paths.append(out)
        scored.append(prev is not None and k == prev + 1)
        prev = k
    return names, paths, listing, scored, fan, cx, cy, tmp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--dataset', default=os.environ.get('HROV_FLS_DATASET', ''))
    ap.add_argument('--every', type=int, default=16, help='a block of 4 consecutive frames every N, default 16')
    ap.add_argument('--configs', default='', help='JSON file {name: {detection keys}} replacing the built-in set')
    ap.add_argument('--json', default='')
    ap.add_argument('--per-frame', action='store_true')
    a = ap.parse_args()
    if not (4 <= a.every <= 1000):
        ap.error('--every must be in [4, 1000], got %d' % a.every)
    configs = dict(CONFIGS)
    if os.path.exists(ARIS_CLASSIFIER):
        configs['classifier'] = aris_classifier()
    if a.configs:
        with open(a.configs) as f:
            configs = json.load(f)
    img_dir = os.path.join(a.dataset, 'Images') if a.dataset else ''
    box_dir = os.path.join(a.dataset, 'BoxAnnotations') if a.dataset else ''
    if not (a.dataset and os.path.isdir(img_dir) and os.path.isdir(box_dir)):
        print('eval_fls_dataset: skipped: no annotated FLS dataset given (--dataset DIR or HROV_FLS_DATASET with '
              'Images/ and BoxAnnotations/ of the marine-debris watertank-segmentation set; it has no licence, so it '
              'is not committed)')
        return 0
    names, _paths, listing, scored, fan, cx, cy, tmp = unwarp_frames(img_dir, box_dir, a.every, 'fls_eval_')
    rows = cx.shape[0]
    tool = find_executable('detect_sequence')
    frames = [dict(name=n, number=frame_number(n), boxes=load_boxes(os.path.join(box_dir, n[:-4] + '.xml')),
                   scored=sc) for n, sc in zip(names, scored)]
    with open(os.path.join(tmp, 'list.txt'), 'w') as f:
        f.write('\n'.join(listing) + '\n')
    print('eval_fls_dataset: %d frames (blocks of 4 every %d of %s, %d scored), fan apex (%.1f, %.1f) px, aperture %.1f deg, range '
          '%.0f..%.0f px -> polar %d x %d' % (len(frames), a.every, a.dataset, sum(f['scored'] for f in frames),
                                             fan[0], fan[1],
                                             2 * np.degrees(fan[2]), fan[3], fan[4], rows, BEAMS))
    summary = {}
    print('| detector | frames | detections | on an object | on a wall | objects | found | precision | '
          'precision (walls not counted) | recall | precision / recall, frames < 934 (tuning) | '
          'precision / recall, frames >= 934 | per frame: median P / R, frames with P and R >= 0.8 |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    for name, det in configs.items():
        cfg = os.path.join(tmp, name + '.yaml')
        write_config(cfg, det)
        cmd = [tool, '--config', cfg, '--list', os.path.join(tmp, 'list.txt')]
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        if p.returncode != 0:
            print('eval_fls_dataset: %s failed: %s' % (name, p.stderr.strip()))
            return 1
        results = [json.loads(line) for line in p.stdout.splitlines() if line.strip()]
        if len(results) != len(frames):
            print('eval_fls_dataset: %s: %d results for %d frames' % (name, len(results), len(frames)))
            return 1
        sc = [i for i, fr in enumerate(frames) if fr['scored']]
        tot, per = score([frames[i] for i in sc], [results[i] for i in sc], cx, cy)
        odd = [i for i in sc if frames[i]['number'] >= 934]
        tot_odd, _ = score([frames[i] for i in odd], [results[i] for i in odd], cx, cy)
        tune = [i for i in sc if frames[i]['number'] < 934]
        tot_tune, _ = score([frames[i] for i in tune], [results[i] for i in tune], cx, cy)
        summary[name] = dict(overall=tot, tune_frames=tot_tune, odd_frames=tot_odd, per_frame=per)
        # per frame (frames with at least one annotated object): P = 1 for a frame without detections
        fp = [r['on_object'] / r['detections'] if r['detections'] else 1.0 for r in per if r['objects']]
        fr = [r['found'] / r['objects'] for r in per if r['objects']]
        both = sum(1 for p_, r_ in zip(fp, fr) if p_ >= 0.8 and r_ >= 0.8)
        print('| %s | %d | %d | %d | %d | %d | %d | %.3f | %.3f | %.3f | %.3f / %.3f | %.3f / %.3f | %.2f / %.2f, '
              '%d of %d |' % (
                  name, len(sc), tot['det'], tot['on_obj'], tot['on_wall'], tot['objects'], tot['found'],
                  tot['precision'], tot['precision_walls_excluded'], tot['recall'], tot_tune['precision'],
                  tot_tune['recall'], tot_odd['precision'], tot_odd['recall'],
                  float(np.median(fp)), float(np.median(fr)), both, len(fp)))
        if a.per_frame:
            for r in per:
                print('    %s: %d detections, %d on an object, %d on a wall; %d of %d objects found (%s)' % (
                    r['frame'], r['detections'], r['on_object'], r['on_wall'], r['found'], r['objects'], r['status']))
    print('eval_fls_dataset: target precision >= 0.8 at recall >= 0.8 (issue 18)')
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(summary, f, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
