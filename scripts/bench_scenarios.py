#!/usr/bin/python3
"""Real-time factor of every scenario on this machine (make bench): each scenario once at
rtf 0 (as fast as possible, figures off), in one run, printed as a table. The wall time is
measured from the roslaunch start to the end of the run, start-up included, so the factor
is a lower bound of the simulation loop's own. Target: under_ice, with every component running,
at >= 25x real time on 2 cores (issue 18; issue 8's 10x is met).

Then the threading side by side (issue 18): under_ice and manual_mode_switch alternated
--ab-rounds times on the manager's worker pool (shared_thread:=false, the threading before
session 13) and on the one shared callback thread (the default), with the medians and their
ratio; the machine is shared and noisy, so only the medians of alternated runs are compared."""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

SCENARIOS = ['manual_mode_switch', 'tether_effect', 'tether_effect_free', 'tether_emergency', 'virtual_tether',
             'virtual_tether_blackout', 'avoid_waypoint', 'avoid_path_following', 'dynamic_obstacle_emergency',
             'under_ice']
TARGETS = {'under_ice': 25.0}
AB_SCENARIOS = ['under_ice', 'manual_mode_switch']


def tick_wait(out):
    """The wall time a lockstep tick waited for its answers (run_scenario's tick_profile.json,
    hrov_sim/TickProfile), as 'median / mean'; '-' without the file."""
    try:
        with open(os.path.join(out, 'tick_profile.json')) as f:
            rows = {r['name']: r for r in json.load(f)['rows']}
        return '%.2f / %.2f' % (rows['wait']['median_ms'], rows['wait']['mean_ms'])
    except (OSError, ValueError, KeyError):
        return '-'


def run(name, out, launch_args=()):
    """One run at rtf 0 into out: (metrics or None, exit status)."""
    cmd = ['rosrun', 'hrov_bringup', 'run_scenario', name, '--rtf', '0', '--out', out, '--no-figures']
    for arg in launch_args:
        cmd += ['--launch-arg', arg]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    try:
        with open(os.path.join(out, 'metrics.json')) as f:
            return json.load(f), p.returncode
    except (OSError, ValueError):
        return None, p.returncode


def rtf_of(m):
    return m['sim_duration_s'] / m['wall_duration_s'] if m and m['wall_duration_s'] else 0.0


def threading_side_by_side(names, rounds, tmp):
    """Worker pool vs shared callback thread, alternated; returns 1 if a run failed."""
    print('\n| scenario | round | worker pool (shared_thread:=false) | shared callback thread | same run |')
    print('|---|---|---|---|---|')
    bad = 0
    for name in names:
        got = {'pool': [], 'shared': []}
        for r in range(1, rounds + 1):
            cells, sims = [], []
            for key, args in (('pool', ('shared_thread:=false',)), ('shared', ())):
                m, rc = run(name, os.path.join(tmp, 'ab_%s_%s%d' % (name, key, r)), args)
                if not m or not m['passed']:
                    bad = 1
                    cells.append('FAIL (exit %d)' % rc)
                    continue
                got[key].append(rtf_of(m))
                sims.append(m['sim_duration_s'])
                cells.append('%.1fx (%.1f s wall)' % (rtf_of(m), m['wall_duration_s']))
            same = 'yes' if len(sims) == 2 and sims[0] == sims[1] else 'NO'
            print('| %s | %d | %s | %s | %s |' % (name, r, cells[0], cells[1], same))
            sys.stdout.flush()
        mp, ms = (statistics.median(got[k]) if got[k] else 0.0 for k in ('pool', 'shared'))
        tgt = TARGETS.get(name)
        mark = '' if tgt is None else ' (target >= %.0fx: %s)' % (tgt, 'met' if ms >= tgt else 'NOT met')
        print('| %s | median | **%.1fx** | **%.1fx**%s | %.2fx |' % (name, mp, ms, mark, ms / mp if mp else 0.0))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('scenarios', nargs='*', default=SCENARIOS)
    ap.add_argument('--ab-rounds', type=int, default=3,
                    help='alternated rounds of the threading side by side (0: skip it)')
    a = ap.parse_args()
    if not 0 <= a.ab_rounds <= 20:
        ap.error('--ab-rounds = %d is outside [0, 20]' % a.ab_rounds)
    tmp = tempfile.mkdtemp(prefix='bench_scen_')
    print('| scenario | components | sim s | wall s | real-time factor | tick wait, median / mean ms | criteria |')
    print('|---|---|---|---|---|---|---|')
    worst = 0
    for name in a.scenarios:
        out = os.path.join(tmp, name)
        m, rc = run(name, out)
        if m is None:
            print('| %s | | | | (no metrics: exit %d) | | |' % (name, rc))
            worst = 1
            continue
        from hrov_bringup import scenario as scen
        sc = scen.load(name)
        comps = [k for k in ('tether', 'acoustic', 'perception', 'camera', 'avoidance') if sc['launch_args'].get(k)]
        rtf = rtf_of(m)
        tgt = TARGETS.get(name)
        mark = '' if tgt is None else (' (target >= %.0fx: %s)' % (tgt, 'met' if rtf >= tgt else 'NOT met'))
        print('| %s | %s | %.1f | %.1f | **%.1fx**%s | %s | %s |' % (
            name, ', '.join(comps) or 'backbone', m['sim_duration_s'], m['wall_duration_s'], rtf, mark,
            tick_wait(out), 'pass' if m['passed'] else 'FAIL'))
        sys.stdout.flush()
    if a.ab_rounds:
        worst |= threading_side_by_side(AB_SCENARIOS, a.ab_rounds, tmp)
    return worst


if __name__ == '__main__':
    sys.exit(main())
