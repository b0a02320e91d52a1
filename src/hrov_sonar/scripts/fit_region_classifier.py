#!/usr/bin/python3
"""Fits the region classifier (issue 18, README "Region classifier", region_classifier.h): a
learned second stage after the section 6.2 detector that keeps or drops each region the
improved Otsu keeps, on the real annotated FLS frames of eval_fls_dataset.py.

The detector runs with --base-json (default {"n20_max_count": 60}: a permissive walk, recall
~0.93) through `detect_sequence --features`, which prints every candidate's feature vector as
the C++ core computes it (the model is fitted on exactly what it will see). A region is
labelled true when it lies on a debris box (half its pixels in the box grown by 3 px, the rule
of eval_fls_dataset.py); wall hits and regions on nothing are false. Gradient-boosted
regression trees (scikit-learn GradientBoostingClassifier, log-loss; --trees, --depth,
--learning-rate) are fitted on the scored frames with file number < --split (934: the
tuning half every option of this package was chosen on) only. The minimum score is chosen on
those frames too, from out-of-fold scores (5 folds, grouped by blocks of 16 file numbers):
the highest precision with object recall >= --min-recall. The frames >= --split are
held out: reported, never used to fit or choose.

Output (--out): a sonar config (config/sonar_detection.yaml format) with the base detection
keys and region_classifier_trees / _bias / _min_score: the learning rate and the initial
log-odds are folded into the leaf values and the bias, so score = bias + sum of leaves.
These are numbers fitted to the dataset's statistics; no pixel is written.

Needs scikit-learn (e.g. a venv created with --system-site-packages; not a package
dependency: only this fitting tool uses it).

usage: fit_region_classifier.py [--dataset DIR] [--out FILE.yaml] [--trees N] [--depth D]
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import eval_fls_dataset as E  # noqa: E402
from sonar_paths import find_executable  # noqa: E402

FEATURES = ['range_min_frac', 'range_max_frac', 'bearing_frac', 'area_px', 'extent_bearing_px', 'peak_level',
            'mean_level', 'snr_annulus_db', 'snr_range_row_db', 'behind_db', 'window_std', 'neighbours_50px']


def collect(dataset, every, base, scores=False):
    """Features, labels (1 on a debris box), object ids (frame, box) and frame numbers of every
    candidate of the scored frames, and the number of debris objects per scored frame."""
    img_dir, box_dir = os.path.join(dataset, 'Images'), os.path.join(dataset, 'BoxAnnotations')
    names, _paths, listing, scored, _fan, cx, cy, tmp = E.unwarp_frames(img_dir, box_dir, every, 'fls_fit_')
    with open(os.path.join(tmp, 'list.txt'), 'w') as f:
        f.write('\n'.join(listing) + '\n')
    E.write_config(os.path.join(tmp, 'c.yaml'), base)
    out = subprocess.run([find_executable('detect_sequence'), '--config', os.path.join(tmp, 'c.yaml'), '--list',
                          os.path.join(tmp, 'list.txt'), '--features'], stdout=subprocess.PIPE,
                         universal_newlines=True, check=True).stdout
    results = [json.loads(line) for line in out.splitlines() if line.strip()]
    X, y, obj, frame, objects = [], [], [], [], {}
    for n, res, sc in zip(names, results, scored):
        if not sc:
            continue
        k = E.frame_number(n)
        boxes = [b for b in E.load_boxes(os.path.join(box_dir, n[:-4] + '.xml')) if b[0] != 'Wall']
        objects[k] = len(boxes)
        for ob in res.get('obstacles', []):
            px = np.array(ob['pixels'])
            x, yy = cx[px[:, 0], px[:, 1]], cy[px[:, 0], px[:, 1]]
            fo = [np.mean((x >= bx - 3) & (x <= bx + bw + 3) & (yy >= by - 3) & (yy <= by + bh + 3))
                  for _, bx, by, bw, bh in boxes]
            on = bool(fo) and max(fo) >= 0.5
            X.append(([ob['score']] if scores else []) + ob['features'])
            y.append(1 if on else 0)
            obj.append(int(np.argmax(fo)) if on else -1)
            frame.append(k)
    return np.array(X, float), np.array(y), np.array(obj), np.array(frame), objects


def precision_recall(keep, y, obj, frame, n_objects):
    det = int(keep.sum())
    hit = keep & (y == 1)
    found = len(set(zip(frame[hit], obj[hit])))
    return (hit.sum() / det if det else float('nan')), found / n_objects


def best_threshold(score, y, obj, frame, n_objects, min_recall):
    best = None
    for q in np.unique(score):
        p, r = precision_recall(score >= q, y, obj, frame, n_objects)
        if r >= min_recall and (best is None or p > best[1]):
            best = (q, p, r)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--dataset', default=os.environ.get('HROV_FLS_DATASET', ''))
    ap.add_argument('--every', type=int, default=16)
    ap.add_argument('--base-json', default='{"n20_max_count": 60}', help='detection keys of the first stage')
    ap.add_argument('--split', type=int, default=934, help='fit on file numbers below this')
    ap.add_argument('--trees', type=int, default=20)
    ap.add_argument('--depth', type=int, default=3)
    ap.add_argument('--learning-rate', type=float, default=0.3)
    ap.add_argument('--min-recall', type=float, default=0.8)
    ap.add_argument('--out', default='')
    a = ap.parse_args()
    if not (a.dataset and os.path.isdir(os.path.join(a.dataset, 'Images'))):
        print('fit_region_classifier: skipped: no annotated FLS dataset given (--dataset DIR or HROV_FLS_DATASET)')
        return 0
    try:
        from sklearn.ensemble import GradientBoostingClassifier
        from sklearn.model_selection import GroupKFold, cross_val_predict
    except ImportError:
        print('fit_region_classifier: needs scikit-learn (pip install scikit-learn in a venv)')
        return 1
    base = json.loads(a.base_json)
    X, y, obj, frame, objects = collect(a.dataset, a.every, base)
    if X.shape[1] != len(FEATURES):
        print('fit_region_classifier: %d features from detect_sequence, expected %d' % (X.shape[1], len(FEATURES)))
        return 1
    tr, te = frame < a.split, frame >= a.split
    n_tr = sum(v for k, v in objects.items() if k < a.split)
    n_te = sum(v for k, v in objects.items() if k >= a.split)
    model = GradientBoostingClassifier(n_estimators=a.trees, max_depth=a.depth, learning_rate=a.learning_rate,
                                       random_state=0)
    oof = cross_val_predict(model, X[tr], y[tr], groups=frame[tr] // 16, cv=GroupKFold(5),
                            method='decision_function')
    best = best_threshold(oof, y[tr], obj[tr], frame[tr], n_tr, a.min_recall)
    if best is None:
        print('fit_region_classifier: no score bound reaches recall %.2f on the fitting frames' % a.min_recall)
        return 1
    min_score = float(best[0])
    model.fit(X[tr], y[tr])
    score = model.decision_function(X)
    print('fit_region_classifier: %d candidates (%d on an object), fitted on %d of frames < %d, %d held out; '
          '%d trees of depth %d, learning rate %g' % (len(y), int(y.sum()), int(tr.sum()), a.split, int(te.sum()),
                                                      a.trees, a.depth, a.learning_rate))
    print('first stage alone: P / R %.3f / %.3f (frames < %d), %.3f / %.3f (>= %d)' % (
        precision_recall(tr, y, obj, frame, n_tr) + (a.split,) + precision_recall(te, y, obj, frame, n_te) +
        (a.split,)))
    print('min score %.4f (out-of-fold P / R %.3f / %.3f on frames < %d)' % (min_score, best[1], best[2], a.split))
    keep = score >= min_score
    print('with the classifier: P / R %.3f / %.3f (frames < %d, fitted on), %.3f / %.3f (frames >= %d, held out)' % (
        precision_recall(keep & tr, y, obj, frame, n_tr) + (a.split,) +
        precision_recall(keep & te, y, obj, frame, n_te) + (a.split,)))
    imp = model.feature_importances_
    print('feature importances: ' + ', '.join('%s %.2f' % (FEATURES[i], imp[i]) for i in np.argsort(-imp)))
    if not a.out:
        return 0
    # score = init + lr * sum(leaf values): fold lr into the leaves and init into the bias.
    bias = float(model.decision_function(X[:1])[0] -
                 sum(a.learning_rate * est.predict(X[:1])[0] for est in model.estimators_[:, 0]))
    trees = []
    for est in model.estimators_[:, 0]:
        t = est.tree_
        leaf = t.children_left < 0
        trees.append(dict(feature=[int(f) if not lf else -1 for f, lf in zip(t.feature, leaf)],
                          threshold=[float(v) if not lf else 0.0 for v, lf in zip(t.threshold, leaf)],
                          left=[int(v) if not lf else -1 for v, lf in zip(t.children_left, leaf)],
                          right=[int(v) if not lf else -1 for v, lf in zip(t.children_right, leaf)],
                          value=[float(a.learning_rate * v) if lf else 0.0 for v, lf in zip(t.value[:, 0, 0], leaf)]))
    with open(a.out, 'w') as f:
        f.write('# Region classifier for the ARIS watertank frames (issue 18; README "Region classifier").\n'
                '# Written by scripts/fit_region_classifier.py: %d trees of depth %d (learning rate %g folded\n'
                '# into the leaves) fitted on the candidates of frames < %d only; min score chosen there\n'
                '# (out-of-fold, best precision at recall >= %.2f). Features: RegionFeature order of\n'
                '# include/hrov_sonar/region_classifier.h, on 434 x 256 polar frames: the model is only\n'
                '# meaningful for that sonar, layout and scene type. Numbers only, no pixels.\n'
                % (a.trees, a.depth, a.learning_rate, a.split, a.min_recall))
        f.write('detection:\n')
        for k, v in base.items():
            f.write('  %s: %s\n' % (k, json.dumps(v)))
        f.write('  region_classifier_bias: %r\n' % bias)
        f.write('  region_classifier_min_score: %r\n' % min_score)
        f.write('  region_classifier_trees:\n')
        for t in trees:
            f.write('    - {%s}\n' % ', '.join('%s: %s' % (k, json.dumps(t[k]))
                                               for k in ('feature', 'threshold', 'left', 'right', 'value')))
    print('fit_region_classifier: wrote %s' % a.out)
    # The C++ stage must give the same scores: run it with the written config.
    cfg = dict(base)
    cfg.update(region_classifier_trees=trees, region_classifier_bias=bias, region_classifier_min_score=min_score)
    Xk, _, _, _, _ = collect(a.dataset, a.every, cfg, scores=True)
    cpp, feats = Xk[:, 0], Xk[:, 1:]
    diff = np.abs(cpp - model.decision_function(feats)).max() if len(cpp) else 0.0
    print('check: %d regions kept by the C++ stage (%d expected), all scores >= min: %s, max |C++ - sklearn| score '
          '%.2e' % (len(cpp), int(keep.sum()), bool((cpp >= min_score).all()), diff))
    return 0 if diff < 1e-6 and len(cpp) == int(keep.sum()) else 1


if __name__ == '__main__':
    sys.exit(main())
