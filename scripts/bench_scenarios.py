#!/usr/bin/python3
"""Real-time factor of every scenario on this machine (make bench): each scenario once at
rtf 0 (as fast as possible, figures off), in one run, printed as a table. The wall time is
measured from the roslaunch start to the end of the run, start-up included, so the factor
is a lower bound of the simulation loop's own. Target (issue 8): under_ice, with every
component running, at >= 10x real time on 2 cores."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

SCENARIOS = ['manual_mode_switch', 'tether_effect', 'tether_effect_free', 'tether_emergency', 'virtual_tether',
             'virtual_tether_blackout', 'avoid_waypoint', 'avoid_path_following', 'dynamic_obstacle_emergency',
             'under_ice']
TARGETS = {'under_ice': 10.0}


def tick_wait(out):
    """The wall time a lockstep tick waited for its answers (run_scenario's tick_profile.json,
    hrov_sim/TickProfile), as 'median / mean'; '-' without the file."""
    try:
        with open(os.path.join(out, 'tick_profile.json')) as f:
            rows = {r['name']: r for r in json.load(f)['rows']}
        return '%.2f / %.2f' % (rows['wait']['median_ms'], rows['wait']['mean_ms'])
    except (OSError, ValueError, KeyError):
        return '-'


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('scenarios', nargs='*', default=SCENARIOS)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix='bench_scen_')
    print('| scenario | components | sim s | wall s | real-time factor | tick wait, median / mean ms | criteria |')
    print('|---|---|---|---|---|---|---|')
    worst = 0
    for name in a.scenarios:
        out = os.path.join(tmp, name)
        p = subprocess.run(['rosrun', 'hrov_bringup', 'run_scenario', name, '--rtf', '0', '--out', out,
                            '--no-figures'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        try:
            with open(os.path.join(out, 'metrics.json')) as f:
                m = json.load(f)
        except (OSError, ValueError):
            print('| %s | | | | (no metrics: exit %d) | | |' % (name, p.returncode))
            worst = 1
            continue
        from hrov_bringup import scenario as scen
        sc = scen.load(name)
        comps = [k for k in ('tether', 'acoustic', 'perception', 'camera', 'avoidance') if sc['launch_args'].get(k)]
        rtf = m['sim_duration_s'] / m['wall_duration_s'] if m['wall_duration_s'] else 0.0
        tgt = TARGETS.get(name)
        mark = '' if tgt is None else (' (target >= %.0fx: %s)' % (tgt, 'met' if rtf >= tgt else 'NOT met'))
        print('| %s | %s | %.1f | %.1f | **%.1fx**%s | %s | %s |' % (
            name, ', '.join(comps) or 'backbone', m['sim_duration_s'], m['wall_duration_s'], rtf, mark,
            tick_wait(out), 'pass' if m['passed'] else 'FAIL'))
        sys.stdout.flush()
    return worst


if __name__ == '__main__':
    sys.exit(main())
