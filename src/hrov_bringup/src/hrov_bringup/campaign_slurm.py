"""Slurm back end of the seeded campaign (issue 20): one job array over the shards of a campaign
and a merge job that depends on it.

    campaign submit SCENARIO --slurm --worlds N --tasks T --out DIR [...]

writes DIR/slurm/array.sbatch (task I runs `campaign SCENARIO --shard I/T`) and
DIR/slurm/merge.sbatch (`campaign merge DIR`), submits the array and, right after it, the merge
with --dependency=afterany:ARRAY (submitted at once: with a small MinJobAge a dependency on a
job that has already left the controller counts as met), and records the job ids in
DIR/slurm/jobs.json.

Everything a task writes stays in DIR (a shared filesystem on a cluster): its log
(slurm/task_I.log), its state file (slurm/task_I.state: `running <epoch> <job>`, then
`exited <rc> <epoch>` or `terminated <signal> <epoch>`), ROS_HOME, the matplotlib cache and the XDG cache and config folders
under slurm/home/I, each world's run folder and result file. Each world's run starts its own ROS master
on a free port (run_scenario). No state is kept in $HOME.

This module runs no ROS code: it writes scripts, calls sbatch / squeue and reads files.
"""
import json
import os
import re
import shlex
import shutil
import subprocess
import time

STATE_RE = re.compile(r'^(running|exited|terminated)\s+(\S+)(?:\s+(\S+))?')
# Bounds of what a user types (`campaign submit`): Slurm's own limits are larger, these are the
# physically sensible ones for a campaign of scenario runs.
MAX_TASKS = 10000
MAX_TIME_PER_WORLD_MIN = 24 * 60


class SlurmError(Exception):
    """Slurm could not be used (no sbatch, a refused submission, a malformed answer)."""


def slurm_dir(out):
    return os.path.join(out, 'slurm')


def find_setup():
    """The catkin workspace's setup.bash of the current environment (first entry of
    CMAKE_PREFIX_PATH that has one), or None."""
    for p in os.environ.get('CMAKE_PREFIX_PATH', '').split(':'):
        f = os.path.join(p, 'setup.bash')
        if p and os.path.isfile(f) and os.path.isfile(os.path.join(p, '.catkin')):
            return f
    return None


def _q(s):
    return shlex.quote(str(s))


def write_scripts(out, campaign_cmd, run_args, tasks, setup=None, time_min=None, cpus=1, partition=None,
                  sbatch_args=()):
    """Writes the array and merge batch scripts; returns their paths.

    campaign_cmd: argv that starts this campaign command (interpreter + script);
    run_args: the `campaign` arguments of one shard without --shard and --out."""
    sd = slurm_dir(out)
    os.makedirs(sd, exist_ok=True)
    home = os.path.join(sd, 'home')
    head = ['#!/bin/bash']
    common = ['#SBATCH --chdir=%s' % out]
    if partition:
        common.append('#SBATCH --partition=%s' % partition)
    common += ['#SBATCH %s' % a for a in sbatch_args]
    src = ['set +u', 'source %s' % _q(setup), 'set -u'] if setup else []
    array = head + [
        '#SBATCH --job-name=hrov-campaign',
        '#SBATCH --array=0-%d' % (tasks - 1),
        '#SBATCH --output=%s' % os.path.join(sd, 'task_%a.log'),
        '#SBATCH --cpus-per-task=%d' % cpus,
    ] + (['#SBATCH --time=%d' % time_min] if time_min else []) + common + [
        '# written by `campaign submit`: task I of the array runs shard I/N of the campaign',
        'set -u',
        'export ROS_HOME=%s/"$SLURM_ARRAY_TASK_ID"' % _q(home),
        'export MPLCONFIGDIR="$ROS_HOME/matplotlib" XDG_CACHE_HOME="$ROS_HOME/cache" XDG_CONFIG_HOME="$ROS_HOME/config"',
        'mkdir -p "$MPLCONFIGDIR" "$XDG_CACHE_HOME" "$XDG_CONFIG_HOME"',
        'state=%s/task_"$SLURM_ARRAY_TASK_ID".state' % _q(sd),
    ] + src + [
        'echo "running $(date +%s) ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}" > "$state"',
        'child=',
        "trap 'echo \"terminated TERM $(date +%s)\" > \"$state\"; [ -n \"$child\" ] && kill -TERM $child; "
        "wait $child; exit 143' TERM INT",
        '%s %s --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --out %s &' % (
            ' '.join(_q(c) for c in campaign_cmd), ' '.join(_q(a) for a in run_args), _q(out)),
        'child=$!',
        'wait $child',
        'rc=$?',
        'echo "exited $rc $(date +%s)" > "$state"',
        'exit $rc',
    ]
    merge = head + [
        '#SBATCH --job-name=hrov-campaign-merge',
        '#SBATCH --output=%s' % os.path.join(sd, 'merge.log'),
        '#SBATCH --cpus-per-task=1',
    ] + common + [
        '# written by `campaign submit`: merges the shards once the array has ended (afterany)',
        'set -u',
        'export ROS_HOME=%s/merge' % _q(home),
        'export MPLCONFIGDIR="$ROS_HOME/matplotlib" XDG_CACHE_HOME="$ROS_HOME/cache" XDG_CONFIG_HOME="$ROS_HOME/config"',
        'mkdir -p "$MPLCONFIGDIR" "$XDG_CACHE_HOME" "$XDG_CONFIG_HOME"',
    ] + src + [
        '%s merge %s' % (' '.join(_q(c) for c in campaign_cmd), _q(out)),
    ]
    paths = {}
    for name, lines in (('array.sbatch', array), ('merge.sbatch', merge)):
        p = os.path.join(sd, name)
        with open(p, 'w') as f:
            f.write('\n'.join(lines) + '\n')
        os.chmod(p, 0o755)
        paths[name] = p
    return paths


def _sbatch(args, sbatch='sbatch'):
    exe = shutil.which(sbatch)
    if exe is None:
        raise SlurmError('sbatch not found on PATH (is Slurm installed, and SLURM_CONF set?)')
    p = subprocess.run([exe, '--parsable'] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=60)
    if p.returncode != 0:
        raise SlurmError('sbatch %s refused (exit %d): %s' % (' '.join(args), p.returncode, p.stderr.strip()))
    jid = p.stdout.strip().split(';')[0]
    if not jid.isdigit():
        raise SlurmError('sbatch answered %r, expected a job id' % p.stdout.strip())
    return jid


def submit(out, scripts, tasks, sbatch='sbatch'):
    """Submits the array, then at once the merge job after it (afterany). Returns the job ids,
    also written to DIR/slurm/jobs.json."""
    array = _sbatch([scripts['array.sbatch']], sbatch)
    try:
        merge = _sbatch(['--dependency=afterany:%s' % array, scripts['merge.sbatch']], sbatch)
    except SlurmError:
        subprocess.run(['scancel', array], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        raise
    jobs = {'array_job': array, 'merge_job': merge, 'tasks': tasks, 'submitted': time.time()}
    with open(os.path.join(slurm_dir(out), 'jobs.json'), 'w') as f:
        json.dump(jobs, f, indent=2)
    return jobs


def read_state(out, i):
    """(state, detail) of array task i from its state file: ('not started', '') without one."""
    p = os.path.join(slurm_dir(out), 'task_%d.state' % i)
    try:
        with open(p) as f:
            line = f.read().strip()
    except OSError:
        return 'not started', ''
    m = STATE_RE.match(line)
    if not m:
        return 'unknown', 'malformed state file %s: %r' % (p, line[:80])
    kind, a, b = m.groups()
    if kind == 'running':
        return 'running', 'job %s since %s' % (b or '?', time.strftime('%H:%M:%S', time.localtime(float(a))))
    if kind == 'exited':
        return ('done' if a == '0' else 'failed'), 'exit %s' % a
    return 'failed', 'terminated by SIG%s (time limit or scancel)' % a


def queue_states(job):
    """{task index: Slurm state} of an array job still known to the controller ({} when squeue is
    not available or the job has left it)."""
    exe = shutil.which('squeue')
    if exe is None or job is None:
        return {}
    try:
        p = subprocess.run([exe, '-h', '-r', '-j', str(job), '-o', '%K %T'], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, universal_newlines=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    states = {}
    for line in p.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].isdigit():
            states[int(parts[0])] = parts[1]
    return states


def load_jobs(out):
    try:
        with open(os.path.join(slurm_dir(out), 'jobs.json')) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def shard_states(out, n_shards, queue=None, queue_answers=None):
    """Per shard: its state (done, running, pending, failed, not started), taking the queue's word
    for tasks that have not written a state file, and calling a task whose state file still says
    running but that the queue no longer knows 'failed' (killed without a chance to write)."""
    jobs = load_jobs(out)
    if queue is None:
        queue = queue_states(jobs['array_job']) if jobs else {}
    if queue_answers is None:
        queue_answers = bool(jobs) and _queue_answers()
    res = []
    for i in range(n_shards):
        st, detail = read_state(out, i)
        q = queue.get(i)
        if st == 'not started' and q:
            st, detail = q.lower(), 'queue: %s' % q
        elif st == 'running' and not q and queue_answers:
            st, detail = 'failed', 'killed while running (no exit recorded, gone from the queue)'
        res.append({'shard': i, 'state': st, 'detail': detail})
    return res


def _queue_answers():
    """Whether squeue can be asked at all (so that an empty answer means 'gone')."""
    exe = shutil.which('squeue')
    if exe is None:
        return False
    try:
        p = subprocess.run([exe, '-h', '-o', '%i'], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return p.returncode == 0


def failure_reason(out, shard, n_shards):
    """Why the worlds of a shard have no result, for the merged table."""
    st, detail = read_state(out, shard)
    log = os.path.join(slurm_dir(out), 'task_%d.log' % shard)
    where = ' (log %s)' % log if os.path.exists(log) else ''
    if st == 'not started':
        return 'no result: shard %d/%d never started%s' % (shard, n_shards, where)
    return 'no result: shard %d/%d %s, %s%s' % (shard, n_shards, st, detail, where)
