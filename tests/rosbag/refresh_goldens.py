#!/usr/bin/python3
"""Rewrites the rosbag-regression goldens deliberately: replays every tests/rosbag/data/*.bag
(or the named ones) twice, refuses when the two replays differ (the replay must be
deterministic), and writes tests/rosbag/golden/NAME.json.

  /usr/bin/python3 tests/rosbag/refresh_goldens.py [NAME ...] [--once]
(with the workspace's devel/setup.bash sourced)."""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import golden  # noqa: E402


def replay(bag, out):
    r = subprocess.run(['/usr/bin/python3', os.path.join(HERE, 'replay.py'), bag, out], capture_output=True, text=True)
    sys.stdout.write(r.stdout)
    if r.returncode != 0:
        raise SystemExit('refresh_goldens: replay of %s failed: %s' % (bag, r.stderr))
    with open(out) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('names', nargs='*')
    ap.add_argument('--once', action='store_true', help='one replay only (skip the determinism check)')
    a = ap.parse_args()
    bags = [os.path.join(HERE, 'data', n + '.bag') for n in a.names] or sorted(glob.glob(os.path.join(HERE, 'data', '*.bag')))
    os.makedirs(os.path.join(HERE, 'golden'), exist_ok=True)
    tmp = tempfile.mkdtemp(prefix='rosbag_goldens_')
    for bag in bags:
        name = os.path.basename(bag)[:-4]
        first = replay(bag, os.path.join(tmp, name + '_1.json'))
        if not a.once:
            second = replay(bag, os.path.join(tmp, name + '_2.json'))
            strip = lambda d: dict((k, v) for k, v in d.items() if k != 'stats')  # noqa: E731
            if strip(first) != strip(second):
                diffs = golden.compare(first, second)
                raise SystemExit('refresh_goldens: two replays of %s differ (not deterministic):\n  %s'
                                 % (name, '\n  '.join(diffs) or '(below the tolerances)'))
            print('refresh_goldens: %s: two replays identical' % name)
        out = dict(first)
        out.pop('stats', None)
        out['bag'] = os.path.basename(bag)
        with open(os.path.join(HERE, 'golden', name + '.json'), 'w') as f:
            json.dump(out, f, indent=1, sort_keys=True)
            f.write('\n')
        print('refresh_goldens: wrote golden/%s.json (%d pings, %d ticks)' % (name, len(out['pings']), len(out['ticks'])))
    return 0


if __name__ == '__main__':
    sys.exit(main())
