"""Rosbag regression: the committed bags (tests/rosbag/data/*.bag: sonar raw images with the
navigation, task, mode and tick topics of a scenario) replayed through the detection and the
avoidance (hrov_bringup/replay.launch, rosbag play --clock, stepped by replay.py so the result
does not depend on the machine's speed) reproduce the golden obstacle lists and avoidance
decisions (tests/rosbag/golden/NAME.json; refresh deliberately with refresh_goldens.py).

Each replay runs in its own process with its own roscore on a free port."""
import glob
import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import golden  # noqa: E402

BAGS = sorted(glob.glob(os.path.join(HERE, 'data', '*.bag')))
MAX_COMMITTED_MB = 20.0


def replay(bag, out):
    r = subprocess.run(['/usr/bin/python3', os.path.join(HERE, 'replay.py'), bag, out], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, 'replay of %s failed: %s%s' % (os.path.basename(bag), r.stdout, r.stderr)
    with open(out) as f:
        return json.load(f)


def test_committed_bag_data_is_small():
    assert BAGS, 'no regression bag in tests/rosbag/data'
    total = sum(os.path.getsize(b) for b in glob.glob(os.path.join(HERE, 'data', '*'))) / 1e6
    assert total <= MAX_COMMITTED_MB, 'tests/rosbag/data holds %.1f MB (max %.0f)' % (total, MAX_COMMITTED_MB)


@pytest.mark.parametrize('bag', BAGS, ids=[os.path.basename(b)[:-4] for b in BAGS])
def test_regression_bag_is_valid(bag):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), 'src', 'hrov_bringup', 'src'))
    from hrov_bringup import bag_validator
    rep = bag_validator.validate(bag)
    assert rep.ok, '\n'.join(str(p) for p in rep.problems)


@pytest.mark.parametrize('bag', BAGS, ids=[os.path.basename(b)[:-4] for b in BAGS])
def test_replay_reproduces_golden(bag, tmp_path):
    name = os.path.basename(bag)[:-4]
    gpath = os.path.join(HERE, 'golden', name + '.json')
    assert os.path.isfile(gpath), 'no golden %s: run tests/rosbag/refresh_goldens.py' % gpath
    with open(gpath) as f:
        g = json.load(f)
    got = replay(bag, str(tmp_path / 'replay.json'))
    s = got['stats']
    # every image and every tick gave its output (replay.py waits for all of them)
    assert s['pings_out'] == s['images'] and s['ticks_out'] == s['ticks'], s
    assert any(p['count'] > 0 for p in got['pings']), 'no obstacle detected in the whole replay'
    diffs = golden.compare(g, got)
    assert not diffs, '%s: the replay differs from %s:\n  %s' % (name, gpath, '\n  '.join(diffs))
