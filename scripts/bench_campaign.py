#!/usr/bin/python3
"""Campaign throughput on this machine (issue 20, `make bench`): the same seeded worlds run
with `campaign --jobs 1` and `--jobs 2`, worlds per hour of each and the per-world cost
(wall seconds of one world run alone, and CPU seconds per world), from which the README
extrapolates to a cluster.

    scripts/bench_campaign.py [--worlds 4] [--seed 11] [--scenario avoid_waypoint]
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time


def run(campaign, scenario, worlds, seed, jobs, out):
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    p = subprocess.run(['/usr/bin/python3', campaign, scenario, '--worlds', str(worlds), '--seed', str(seed),
                        '--jobs', str(jobs), '--out', out], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True)
    wall = time.time() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
    with open(os.path.join(out, 'shard_0_of_1.json')) as f:
        res = json.load(f)
    errors = res['summary']['errors']
    walls = [r['wall_s'] for r in res['rows']]
    return {'jobs': jobs, 'worlds': worlds, 'wall_s': round(wall, 1), 'worlds_per_hour': round(worlds * 3600.0 / wall, 1),
            'cpu_s_per_world': round(cpu / worlds, 1), 'world_wall_s': sorted(walls), 'errors': errors,
            'exit': p.returncode}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--worlds', type=int, default=4)
    ap.add_argument('--seed', type=int, default=11)
    ap.add_argument('--scenario', default='avoid_waypoint')
    args = ap.parse_args()
    if not 1 <= args.worlds <= 1000:
        ap.error('--worlds %d is out of bounds [1, 1000]' % args.worlds)
    campaign = subprocess.run(['rospack', 'find', 'hrov_bringup'], stdout=subprocess.PIPE, universal_newlines=True,
                              check=True).stdout.strip() + '/scripts/campaign'
    tmp = tempfile.mkdtemp(prefix='bench_campaign_')
    try:
        rows = [run(campaign, args.scenario, args.worlds, args.seed, j, os.path.join(tmp, 'jobs%d' % j)) for j in (1, 2)]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print('%-6s %7s %9s %14s %16s %s' % ('jobs', 'worlds', 'wall (s)', 'worlds / hour', 'CPU s / world', 'per-world wall (s)'))
    for r in rows:
        print('%-6d %7d %9.1f %14.1f %16.1f %s%s' % (r['jobs'], r['worlds'], r['wall_s'], r['worlds_per_hour'],
                                                     r['cpu_s_per_world'], r['world_wall_s'],
                                                     '  (%d errors)' % r['errors'] if r['errors'] else ''))
    print('speed-up of --jobs 2 over --jobs 1: %.2fx' % (rows[1]['worlds_per_hour'] / rows[0]['worlds_per_hour']))
    print(json.dumps(rows))
    return 0 if all(r['errors'] == 0 for r in rows) else 1


if __name__ == '__main__':
    sys.exit(main())
