"""The campaign command (hrov_bringup/scripts/campaign): its random ship fields are
deterministic, keep the 15 m gap (free width between hull surfaces, crossing hulls 0 m), keep
the start and goal clear and load in the simulator (world_distance); worlds with a narrower
passage are reported apart from the success rate; sharding covers every world exactly once;
merge joins shards and refuses shards of another campaign; one simulated world end to end
(about a minute)."""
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
    # The world's own narrowest passage is what the generator promised.
    assert c.min_hull_gap([o['points'] for o in c.make_world(11, 0)['obstacles']]) >= 15.0 - c.ROUND_TOL_M


def test_gap_is_the_free_width_between_hull_surfaces():
    c, _ = _campaign()
    a = c._hull(0, 0, 0, 28, 4)
    # Two hulls crossing like a plus sign: no vertex inside the other, but no gap at all.
    assert c._poly_dist(a, c._hull(0, 0, math.pi / 2, 28, 4)) == 0.0
    # Side by side, 10 m between the hull surfaces (centres 14 m apart, 4 m wide hulls).
    assert abs(c._poly_dist(a, c._hull(0, 14, 0, 28, 4)) - 10.0) < 1e-9
    assert abs(c.min_hull_gap([a, c._hull(0, 14, 0, 28, 4), c._hull(0, 40, 0, 28, 4)]) - 10.0) < 1e-9
    assert c.min_hull_gap([a]) == float('inf')
    # With --gap 10 some worlds have a passage < 15 m: they exist and are found.
    narrow = [k for k in range(12) if c.min_hull_gap([o['points'] for o in c.make_world(3, k, 10.0)['obstacles']]) < 15.0]
    assert narrow


def test_worlds_without_a_15m_passage_are_reported_apart():
    c, _ = _campaign()
    base = {'emergencies': 0, 'collision': False, 'min_true_distance_m': 4.0, 'time_to_goal_s': 500.0, 'wall_s': 1.0}
    rows = [dict(base, world=k, seed=k, goal_reached=True, has_gap=True, min_hull_gap_m=16.0, ships=5) for k in range(19)]
    rows.append(dict(base, world=19, seed=19, goal_reached=False, has_gap=True, min_hull_gap_m=15.5, ships=6))
    rows.append(dict(base, world=20, seed=20, goal_reached=False, emergencies=1, has_gap=False, min_hull_gap_m=11.0,
                     ships=7, time_to_goal_s=None))
    s = c.summary(rows)
    assert s['gap_worlds'] == 20 and s['success'] == 19 and s['success_rate'] == 0.95
    assert s['no_gap_worlds'] == [20] and s['no_gap_success'] == 0 and s['target_met']
    assert s['median_time_to_goal_s'] == 500.0 and s['emergencies'] == 1
    t = c.table(rows, s)
    assert 'passage < 15 m (apart)' in t and 'not in the rate): [20]' in t and 'MET' in t
    rows[0]['collision'] = True  # a collision anywhere fails the target
    assert not c.summary(rows)['target_met']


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


def test_one_world_end_to_end(tmp_path):
    """One simulated world (seed 1, world 0, ~1 min): the campaign runs the scenario, evaluates
    the bag against the world file and writes the row. This is the world where a hull corner
    showing 9.6 m away at the edge of the field of view, 4.4 m off the path, 0.5 s after the
    reactive method had turned away from it, stopped the vehicle under the literal reading of
    6.3.4 (hrov_avoidance README, emergency corridor): no emergency now, goal reached, no
    collision."""
    _, path = _campaign()
    out = subprocess.run(['/usr/bin/python3', path, 'avoid_waypoint', '--worlds', '1', '--seed', '1', '--jobs', '1',
                          '--out', str(tmp_path)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:]
    res = json.loads((tmp_path / 'shard_0_of_1.json').read_text())
    row = res['rows'][0]
    assert 'error' not in row, row
    assert row['ships'] >= 4 and row['min_hull_gap_m'] >= 15.0 - 0.02 and row['has_gap']
    assert row['goal_reached'] and not row['collision'] and row['min_true_distance_m'] >= 1.0, row
    assert row['emergencies'] == 0, row
    assert 0.0 < row['time_to_goal_s'] < row['sim_s']
    s = res['summary']
    assert s['runs'] == 1 and s['gap_worlds'] == 1 and s['success'] == 1 and s['target_met']
