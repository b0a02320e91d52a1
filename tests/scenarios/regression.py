"""Scenario regression: run a scenario, compare its metrics.json with a golden file.

A golden file (golden/NAME.json) maps metric paths to {"value": V, "tol": T}; a path is a
dot-separated key into metrics.json (e.g. criteria.depth_hold_error_m.value). Numbers must be
within tol of the golden value, anything else equal. `make goldens` rewrites the values
deliberately (the tolerances stay)."""
import json
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))


def golden_path(name):
    return os.path.join(HERE, 'golden', name + '.json')


def run(name, out, seed=1, rtf=0, figures=True, launch_args=()):
    cmd = ['rosrun', 'hrov_bringup', 'run_scenario', name, '--out', out, '--seed', str(seed), '--rtf', str(rtf)]
    for a in launch_args:
        cmd += ['--launch-arg', a]
    if not figures:
        cmd.append('--no-figures')
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    metrics_file = os.path.join(out, 'metrics.json')
    if not os.path.exists(metrics_file):
        raise AssertionError('run_scenario %s wrote no metrics (exit %d):\n%s' % (name, p.returncode, p.stdout[-3000:]))
    with open(metrics_file) as f:
        return p.returncode, json.load(f), p.stdout


def run_against_golden(name, out, figures=True):
    """Runs the scenario into out; fails unless it passed its criteria and every metric of
    golden/NAME.json is within tolerance (naming the metric, its value and the golden one).
    Returns the metrics."""
    with open(golden_path(name)) as f:
        golden = json.load(f)
    rc, m, log = run(name, out, figures=figures)
    assert rc == 0, '%s failed its criteria:\n%s' % (name, log[-2000:])
    bad = compare(m, golden)
    assert not bad, 'out of tolerance against %s:\n  ' % golden_path(name) + '\n  '.join(bad)
    return m


def run_twice_against_golden(name, tmp_path, check=None):
    """The golden-and-repeatability test: a first run against golden/NAME.json (check(m), if
    given, adds the scenario's own golden-independent assertions), then a second run with the
    same seed against the first, with the golden's tolerances. Returns both metrics."""
    m1 = run_against_golden(name, str(tmp_path / 'a'))
    if check:
        check(m1)
    with open(golden_path(name)) as f:
        golden = json.load(f)
    rc2, m2, out2 = run(name, str(tmp_path / 'b'))
    assert rc2 == 0, out2[-2000:]
    first = {k: dict(v, value=lookup(m1, k)) for k, v in golden.items()}
    bad = compare(m2, first, label='first run')
    assert not bad, 'two runs with the same seed differ:\n  ' + '\n  '.join(bad)
    return m1, m2


def lookup(metrics, path):
    v = metrics
    for k in path.split('.'):
        if not isinstance(v, dict) or k not in v:
            raise KeyError(path)
        v = v[k]
    return v


def compare(metrics, golden, label='golden'):
    """Returns a list of messages, one per metric out of tolerance."""
    bad = []
    for path, spec in golden.items():
        try:
            v = lookup(metrics, path)
        except KeyError:
            bad.append('%s: missing in metrics (%s %r)' % (path, label, spec['value']))
            continue
        g, tol = spec['value'], spec.get('tol', 0)
        if isinstance(g, (int, float)) and not isinstance(g, bool) and isinstance(v, (int, float)):
            if abs(v - g) > tol:
                bad.append('%s = %r, %s %r (tolerance %r)' % (path, v, label, g, tol))
        elif v != g:
            bad.append('%s = %r, %s %r' % (path, v, label, g))
    return bad


# Metrics that measure the machine, not the run (wall time), or name the run's folder.
WALL_METRICS = ('wall_duration_s', 'real_time_factor')


def exact_differences(m1, m2, bag1, bag2, ignore_topics=()):
    """Exact repetition (issue 16): the metrics other than wall-time ones, and every recorded
    topic's messages (count, bytes and bag time, in order), of two runs. Returns one line per
    difference: the metric, or the topic with its counts and the first message that differs.
    The bag times too since the recorder stores /tf at its transforms' stamp (session 12): before,
    a /tf message was stored at its arrival tick, now and then a tick apart from run to run."""
    import rosbag
    bad = []

    def strip(m):
        m = json.loads(json.dumps(m))
        for k in WALL_METRICS:
            m.pop(k, None)
        bag_valid = m.get('criteria', {}).get('bag_valid', {})
        bag_valid.pop('detail', None)  # names the bag's path
        return m
    a, b = strip(m1), strip(m2)
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            bad.append('metric %s: %r vs %r' % (k, a.get(k), b.get(k)))

    def topics(path):
        out = {}
        with rosbag.Bag(path) as bag:
            for topic, msg, t in bag.read_messages(raw=True):
                if topic not in ignore_topics:
                    out.setdefault(topic, []).append((t.to_sec(), msg[1]))
        return out
    ta, tb = topics(bag1), topics(bag2)
    for topic in sorted(set(ta) | set(tb)):
        x, y = ta.get(topic, []), tb.get(topic, [])
        first = next((i for i in range(min(len(x), len(y))) if x[i] != y[i]), None)
        if first is not None or len(x) != len(y):
            at = ' (first difference: message %d at t = %.2f s)' % (first, x[first][0]) if first is not None else ''
            bad.append('topic %s: %d vs %d messages%s' % (topic, len(x), len(y), at))
    return bad
