#!/usr/bin/env python3
"""The resolved names of the simulated stack's ROS graph (issue 16: relative topic names "keeping
today's resolved names").

Starts sim.launch with every feature on (tether, force observer, acoustic link, perception with
the camera, avoidance, recording, a scripted operator) and one process per nodelet
(use_nodelets:=false, so every topic is listed with the node that uses it), waits until the
simulation has advanced 2 s (every lockstep participant is up and acknowledging), and lists
'pub|sub TOPIC NODE' for every topic, sorted, plus every parameter name. The test compares this
with tests/graph/expected_graph.txt; `graph_names.py --update` rewrites that file (do it only for
a deliberate change of names, and say so in the commit).
"""
import argparse
import difflib
import os
import subprocess
import sys
import tempfile
import time
import xmlrpc.client

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'src', 'hrov_bringup', 'src'))
from hrov_bringup.ros_testing import private_master, stop_process, wait_for  # noqa: E402

EXPECTED = os.path.join(HERE, 'expected_graph.txt')
# Parameters that name this run (paths, ports) rather than the stack: compared by name only.
LAUNCH_ARGS = ['tether:=true', 'force_observer:=true', 'acoustic:=true', 'perception:=true',
               'camera:=true', 'avoidance:=true', 'use_nodelets:=false', 'rtf:=0']


def scenario_args():
    """A scripted operator and a bag need files: take them from the manual_mode_switch scenario."""
    share = subprocess.run(['rospack', 'find', 'hrov_bringup'], stdout=subprocess.PIPE,
                           universal_newlines=True, check=True).stdout.strip()
    script = os.path.join(share, 'scenarios', 'manual_mode_switch_operator.yaml')
    return ['script:=' + script] if os.path.exists(script) else []


def snapshot(env):
    master = xmlrpc.client.ServerProxy(env['ROS_MASTER_URI'])
    _, _, (pubs, subs, _srvs) = master.getSystemState('/graph_names')
    lines = set()
    for kind, table in (('pub', pubs), ('sub', subs)):
        for topic, nodes in table:
            for n in nodes:
                if n.startswith('/rostopic') or n == '/rosout' or topic == '/rosout':
                    continue
                lines.add('%s %s %s' % (kind, topic, n))
    _, _, names = master.getParamNames('/graph_names')
    for p in names:
        if p.startswith('/roslaunch') or p.startswith('/run_id') or p.startswith('/rosversion') \
                or p.startswith('/rosdistro'):
            continue
        lines.add('param %s' % p)
    return sorted(lines)


def sim_time(env):
    out = subprocess.run(['rosparam', 'get', '/use_sim_time'], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, universal_newlines=True)
    if out.returncode != 0:
        return 0.0
    try:
        r = subprocess.run(['rostopic', 'echo', '-n', '1', '/clock/clock/secs'], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True,
                           timeout=20)
        return float(r.stdout.split()[0])
    except (IndexError, ValueError, subprocess.TimeoutExpired):
        return 0.0


def collect():
    with tempfile.TemporaryDirectory() as d, private_master(d) as env:
        cmd = ['roslaunch', '--wait', 'hrov_bringup', 'sim.launch', 'bag:=' + os.path.join(d, 'run.bag'),
               'logbook:=' + os.path.join(d, 'logbook.txt'), 'result:=' + os.path.join(d, 'result.json')]
        cmd += LAUNCH_ARGS + scenario_args()
        p = subprocess.Popen(cmd, env=env, stdout=open(os.path.join(d, 'launch.log'), 'w'),
                             stderr=subprocess.STDOUT, start_new_session=True)
        try:
            try:
                wait_for(lambda: p.poll() is not None or sim_time(env) >= 2.0, 180, 'simulation time 2 s')
            except AssertionError as e:
                raise AssertionError(str(e) + '; launch log:\n' + open(os.path.join(d, 'launch.log')).read()[-4000:])
            if p.poll() is not None:
                raise RuntimeError('sim.launch exited early:\n' + open(os.path.join(d, 'launch.log')).read()[-3000:])
            return snapshot(env)
        finally:
            stop_process(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--update', action='store_true', help='rewrite tests/graph/expected_graph.txt')
    a = ap.parse_args()
    got = collect()
    if a.update:
        with open(EXPECTED, 'w') as f:
            f.write('\n'.join(got) + '\n')
        print('wrote %d lines to %s' % (len(got), EXPECTED))
        return 0
    want = open(EXPECTED).read().split('\n')[:-1]
    diff = list(difflib.unified_diff(want, got, 'expected', 'now', lineterm='', n=0))
    print('\n'.join(diff) if diff else 'graph: %d names as expected' % len(got))
    return 1 if diff else 0


if __name__ == '__main__':
    t0 = time.monotonic()
    rc = main()
    sys.exit(rc)
