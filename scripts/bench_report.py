#!/usr/bin/python3
"""Report time of one recorded run (make bench; issue 16): `run_scenario NAME --report-only` on the
same bag with the analysis of commit OLD (default 79d4d9a, before the one-pass analysis: the bag
read about ten times, figures and snapshots drawn one after the other) and with this tree's,
alternately, N times each; prints the medians and their ratio, and checks that both wrote the
same metrics.json (every criterion value, key for key).

    scripts/bench_report.py [RUN_DIR] [--repeat N] [--old COMMIT] [--jobs J]

RUN_DIR holds run.bag (and operator_result.json, metrics.json) of a finished run, e.g. the one
`make demo` leaves in runs/demo; without it, under_ice is simulated once into a temporary folder
(about 75 s of simulated time). The old code is taken from git (`git archive OLD` of
src/hrov_bringup and src/hrov_operator into a temporary folder, put first on PYTHONPATH); without
git history that half is skipped with a note. Each report runs in a fresh folder holding a link to
the bag, so no run reads another's figures.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def old_tree(commit, dest):
    """Extracts the old analysis; None and a note when git cannot."""
    try:
        os.makedirs(dest, exist_ok=True)
        arch = subprocess.run(['git', '-C', ROOT, 'archive', commit, 'src/hrov_bringup', 'src/hrov_operator'],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, check=True).stdout
        subprocess.run(['tar', '-x', '-C', dest], input=arch, check=True)
    except (OSError, subprocess.CalledProcessError) as exc:
        err = getattr(exc, 'stderr', b'') or b''
        print('note: no git history for %s (%s): the old report time is skipped' % (
            commit, err.decode(errors='replace').strip() or exc))
        return None
    return dest


def fresh_dir(run_dir, parent, label):
    d = tempfile.mkdtemp(prefix=label + '_', dir=parent)
    os.symlink(os.path.abspath(os.path.join(run_dir, 'run.bag')), os.path.join(d, 'run.bag'))
    # metrics.json is not copied: the report must write it (a report that fails before it would
    # otherwise leave the run's own file behind and pass as a 0.1 s report).
    for f in ('operator_result.json', 'logbook.txt'):
        if os.path.isfile(os.path.join(run_dir, f)):
            shutil.copy(os.path.join(run_dir, f), d)
    return d


def report(script, scenario, out, pythonpath=None, extra=()):
    env = dict(os.environ)
    if pythonpath:
        env['PYTHONPATH'] = os.pathsep.join(pythonpath + [env.get('PYTHONPATH', '')])
    t0 = time.time()
    p = subprocess.run(['/usr/bin/python3', script, scenario, '--out', out, '--report-only'] + list(extra),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, env=env)
    dt = time.time() - t0
    # exit 1: the run's criteria failed, the report itself was made
    if not os.path.isfile(os.path.join(out, 'metrics.json')) or p.returncode not in (0, 1):
        raise SystemExit('report failed (exit %d) in %s:\n%s' % (p.returncode, out, p.stdout[-3000:]))
    return dt


def load_metrics(d):
    with open(os.path.join(d, 'metrics.json')) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('run_dir', nargs='?', default=None)
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--old', default='79d4d9a')
    ap.add_argument('--jobs', type=int, default=None, help='--jobs of the new report (default its own)')
    ap.add_argument('--keep', action='store_true', help='keep the temporary folders')
    a = ap.parse_args()
    if a.repeat < 1:
        ap.error('--repeat must be >= 1, got %d' % a.repeat)
    tmp = tempfile.mkdtemp(prefix='bench_report_')
    try:
        run_dir = a.run_dir
        if run_dir is None:
            run_dir = os.path.join(tmp, 'under_ice')
            print('simulating under_ice once into %s ...' % run_dir)
            subprocess.run(['rosrun', 'hrov_bringup', 'run_scenario', 'under_ice', '--rtf', '0', '--out', run_dir,
                            '--no-figures'], stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        if not os.path.isfile(os.path.join(run_dir, 'run.bag')):
            raise SystemExit('no run.bag in %s' % run_dir)
        scenario = load_metrics(run_dir).get('scenario') if os.path.isfile(os.path.join(run_dir, 'metrics.json')) \
            else 'under_ice'
        new_script = os.path.join(ROOT, 'src', 'hrov_bringup', 'scripts', 'run_scenario')
        new_path = [os.path.join(ROOT, 'src', 'hrov_bringup', 'src'), os.path.join(ROOT, 'src', 'hrov_operator', 'src')]
        old = old_tree(a.old, os.path.join(tmp, 'old'))
        extra = ['--jobs', str(a.jobs)] if a.jobs else []
        size = os.path.getsize(os.path.join(run_dir, 'run.bag')) / 1e6
        print('report of %s (%s, %.0f MB bag), %d run(s) each, alternating old and new' % (
            scenario, run_dir, size, a.repeat))
        times = {'old': [], 'new': []}
        last = {}
        for i in range(a.repeat):
            if old:
                d = fresh_dir(run_dir, tmp, 'old')
                times['old'].append(report(os.path.join(old, 'src', 'hrov_bringup', 'scripts', 'run_scenario'),
                                           scenario, d, [os.path.join(old, 'src', 'hrov_bringup', 'src'),
                                                         os.path.join(old, 'src', 'hrov_operator', 'src')]))
                last['old'] = d
            d = fresh_dir(run_dir, tmp, 'new')
            times['new'].append(report(new_script, scenario, d, new_path, extra))
            last['new'] = d
            print('  run %d: old %s s, new %.1f s' % (i + 1, '%.1f' % times['old'][-1] if old else '-', times['new'][-1]))
        med = {k: statistics.median(v) for k, v in times.items() if v}
        print('| analysis | median report time (s) | runs (s) |')
        print('|---|---|---|')
        for k in ('old', 'new'):
            if k in med:
                print('| %s (%s) | %.1f | %s |' % (k, a.old if k == 'old' else 'this tree', med[k],
                                                  ', '.join('%.1f' % x for x in times[k])))
        status = 0
        if 'old' in med:
            print('ratio old / new: %.2f' % (med['old'] / med['new']))
            # the validator's detail names the bag's folder: compare with it replaced
            mo, mn = [json.loads(json.dumps(load_metrics(last[k])).replace(last[k], 'RUN_DIR')) for k in ('old', 'new')]
            if mo == mn:
                print('metrics.json: identical (old and new)')
            else:
                status = 1
                for k in sorted(set(mo) | set(mn)):
                    if mo.get(k) != mn.get(k):
                        print('metrics.json differs at %s:\n  old %s\n  new %s' % (k, mo.get(k), mn.get(k)))
        if scenario == 'under_ice':
            print('target (issue 16): the under_ice report in <= 30 s: %s' % (
                'met' if med['new'] <= 30.0 else 'NOT met (%.1f s)' % med['new']))
        return status
    finally:
        if a.keep:
            print('kept %s' % tmp)
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    sys.exit(main())
