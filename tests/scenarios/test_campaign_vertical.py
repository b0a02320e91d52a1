"""The campaign's vertical family (hrov_bringup/campaign_vertical.py, issue 21): its worlds are
deterministic, hold both kinds, keep the start and goal clear, always leave a vertical passage
(under the keel above the seabed margin, or over the ridge below the surface) that the fan at
the start depth cannot see past, and load in the simulator (world_distance). No simulation."""
import os
import subprocess
import sys

import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                'src', 'hrov_bringup', 'src'))
from hrov_bringup import campaign_vertical as cv  # noqa: E402


def test_worlds_deterministic_with_a_vertical_passage(tmp_path):
    kinds = set()
    for k in range(12):
        w, depth, kind = cv.make_world(5, k)
        assert (w, depth, kind) == cv.make_world(5, k)
        kinds.add(kind)
        ob = w['obstacles'][0]
        seabed = w['seabed']['depth_m']
        if kind == 'keel':
            assert ob['top_depth'] == 0.0 and depth < ob['bottom_depth']
            assert seabed - ob['bottom_depth'] >= 30.0  # free water under the keel
        else:
            assert ob['bottom_depth'] == seabed and depth > ob['top_depth']
            assert ob['top_depth'] >= 20.0  # free water over the ridge
            assert seabed - depth >= 8.0  # the fan's lower edge meets the seabed beyond 60 m
        f = tmp_path / ('w%d.yaml' % k)
        f.write_text(yaml.safe_dump(w, default_flow_style=None, sort_keys=False))
        out = subprocess.run(['rosrun', 'hrov_sim', 'world_distance', '--world', str(f)],
                             input='0,0,0,%f\n0,%f,0,%f\n' % (depth, cv.GOAL_N, depth),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        assert out.returncode == 0, out.stderr
        d = [float(line.split(',')[1]) for line in out.stdout.splitlines()]
        assert len(d) == 2 and min(d) >= 20.0, d
    assert kinds == {'keel', 'over'}
    assert cv.make_world(5, 0) != cv.make_world(6, 0)


def test_run_files(tmp_path):
    spath, wpath, geo = cv.write_run('avoid_vertical_keel', str(tmp_path), 3, 1)
    with open(spath) as f:
        doc = yaml.safe_load(f)
    assert doc['world'] == wpath and os.path.isfile(doc['operator_script'])
    assert doc['launch_args']['avoidance_vertical'] is True
    assert doc['initial']['depth'] == geo['start_depth_m']
    from hrov_bringup import scenario
    assert scenario.load(spath)['name']
