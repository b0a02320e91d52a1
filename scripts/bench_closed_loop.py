#!/usr/bin/python3
"""Closed-loop real-time factor of a scenario: N runs as fast as possible (median), and by
default one run paced at rtf 1, with the metrics of both compared (lockstep: they match)."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


def run(name, rtf, out):
    subprocess.run(['rosrun', 'hrov_bringup', 'run_scenario', name, '--rtf', str(rtf), '--out', out, '--no-figures'],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, 'metrics.json')) as f:
        return json.load(f)


def summary(m):
    return {k: v['value'] for k, v in m['criteria'].items()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('scenario')
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--rtf1', type=int, default=1, help='1: also run at rtf 1 and compare the metrics')
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='bench_')
    rtfs, fast = [], None
    for i in range(a.repeat):
        m = run(a.scenario, 0, os.path.join(tmp, 'fast%d' % i))
        rtfs.append(m['sim_duration_s'] / m['wall_duration_s'])
        fast = fast or m
    print('| run | sim s | wall s | real-time factor |')
    print('|---|---|---|---|')
    print('| rtf 0 (as fast as possible), median of %d | %.1f | %.1f | **%.1fx** (min %.1f, max %.1f) |' % (
        a.repeat, fast['sim_duration_s'], fast['sim_duration_s'] / statistics.median(rtfs), statistics.median(rtfs),
        min(rtfs), max(rtfs)))
    if a.rtf1:
        slow = run(a.scenario, 1, os.path.join(tmp, 'rtf1'))
        print('| rtf 1 | %.1f | %.1f | %.2fx |' % (slow['sim_duration_s'], slow['wall_duration_s'],
                                                   slow['sim_duration_s'] / slow['wall_duration_s']))
        same = summary(fast) == summary(slow) and fast['mode_sequence'] == slow['mode_sequence']
        print()
        print('metrics at rtf 0: %s' % json.dumps(summary(fast)))
        print('metrics at rtf 1: %s' % json.dumps(summary(slow)))
        print('identical: %s' % same)
    return 0


if __name__ == '__main__':
    sys.exit(main())
