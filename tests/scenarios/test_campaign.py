"""The campaign command (hrov_bringup/scripts/campaign) without simulating: its random ship
fields are deterministic, keep the 15 m gap, keep the start and goal clear and load in the
simulator (world_distance); sharding covers every world exactly once; merge joins shards and
refuses shards of another campaign."""
import importlib.machinery
import importlib.util
import json
import math
import subprocess

import yaml


def _campaign():
    path = subprocess.run(['rospack', 'find', 'hrov_bringup'], stdout=subprocess.PIPE, universal_newlines=True,
                          check=True).stdout.strip() + '/scripts/campaign'
    loader = importlib.machinery.SourceFileLoader('campaign', path)
    spec = importlib.util.spec_from_loader('campaign', loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod, path


def test_worlds_deterministic_gap_and_valid(tmp_path):
    c, _ = _campaign()
    for k in range(6):
        w = c.make_world(11, k)
        assert w == c.make_world(11, k)
        polys = [o['points'] for o in w['obstacles']]
        assert 4 <= len(polys) <= 7
        for i, p in enumerate(polys):
            for q in polys[i + 1:]:
                assert c._poly_dist(p, q) >= 15.0 - 1e-6
            for v in p:
                for (n, e) in ((0.0, 0.0), (200.0, 0.0)):
                    assert math.hypot(v[0] - n, v[1] - e) >= 20.0 - 1e-6
        f = tmp_path / ('w%d.yaml' % k)
        f.write_text(yaml.safe_dump(w, default_flow_style=None, sort_keys=False))
        out = subprocess.run(['rosrun', 'hrov_sim', 'world_distance', '--world', str(f)], input='0,0,0,23\n0,200,0,23\n',
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
        assert out.returncode == 0, out.stderr
        d = [float(line.split(',')[1]) for line in out.stdout.splitlines()]
        assert len(d) == 2 and min(d) >= 20.0 - 1e-3
    assert c.make_world(11, 0) != c.make_world(12, 0)


def test_shards_partition_and_merge(tmp_path):
    c, path = _campaign()
    n, worlds = 3, 7
    assert sorted(k for i in range(n) for k in range(worlds) if k % n == i) == list(range(worlds))
    for i in range(n):
        rows = [{'world': k, 'seed': 5 + k, 'goal_reached': k != 4, 'emergencies': 1 if k == 2 else 0,
                 'collision': False, 'min_true_distance_m': 3.0 + k, 'time_to_goal_s': 500.0 + k, 'wall_s': 1.0}
                for k in range(worlds) if k % n == i]
        (tmp_path / ('shard_%d_of_%d.json' % (i, n))).write_text(json.dumps(
            {'scenario': 'avoid_waypoint', 'seed': 5, 'worlds': worlds, 'gap_m': 15.0, 'rows': rows,
             'summary': c.summary(rows)}))
    out = subprocess.run(['/usr/bin/python3', path, 'merge', str(tmp_path)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert out.returncode == 0, out.stdout
    merged = json.loads((tmp_path / 'merged.json').read_text())
    s = merged['summary']
    assert [r['world'] for r in merged['rows']] == list(range(worlds))
    assert s['success'] == 5 and s['goal_reached'] == 6 and s['emergencies'] == 1 and s['collisions'] == 0
    assert s['missing_worlds'] == [] and s['min_true_distance_m'] == 3.0
    # A shard of another campaign is refused.
    (tmp_path / 'shard_9_of_10.json').write_text(json.dumps(
        {'scenario': 'avoid_waypoint', 'seed': 6, 'worlds': worlds, 'gap_m': 15.0, 'rows': [], 'summary': {}}))
    out = subprocess.run(['/usr/bin/python3', path, 'merge', str(tmp_path)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert out.returncode == 2 and 'another campaign' in out.stdout
