"""The campaign on a real Slurm (issue 20): a private single-node cluster on loopback
(slurm_cluster.py: munged, slurmctld, slurmd from Debian), `campaign submit --slurm` of a 4-world
campaign as a 2-task array with a dependent merge job, compared world by world with a local
run of the same seed; resubmitting resumes (no world runs again); a cancelled task shows as
failed worlds in the merged table and leaves no process behind; no state lands in $HOME.
"""
import json
import os
import subprocess
import sys
import time

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slurm_cluster import SlurmCluster  # noqa: E402

PY = '/usr/bin/python3'
SEED = 1
WORLDS = 4
# A world's row under Slurm and in the local run are compared exactly, outcome included (goal,
# times, distances, emergencies, track), all but what names the machine or the folder. Before
# the uplink bundles and tick clocks (issue 16) two runs of a world on a loaded machine (two
# Slurm tasks and the local run on two cores) could differ: world 0 of seed 1 reached its goal
# after 574 s in one run and 875 s in another, and once had an obstacle emergency under Slurm
# and none locally; the test then compared only the worlds.
NOT_COMPARED = ('wall_s', 'run_dir', 'world_file')


def _campaign_path():
    return subprocess.run(['rospack', 'find', 'hrov_bringup'], stdout=subprocess.PIPE, universal_newlines=True,
                          check=True).stdout.strip() + '/scripts/campaign'


def _wait_for(what, cond, timeout, every=1.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        v = cond()
        if v:
            return v
        time.sleep(every)
    raise AssertionError('timed out after %d s waiting for %s' % (timeout, what))


def _job_gone(cluster, job):
    return not any(j[0].split('_')[0] == str(job) for j in cluster.queue())


def _procs_mentioning(text):
    found = []
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                cmd = f.read().replace(b'\0', b' ').decode(errors='replace')
        except OSError:
            continue
        if text in cmd:
            found.append('%s: %s' % (pid, cmd[:200]))
    return found


def _submit(campaign, env, out, worlds, tasks):
    p = subprocess.run([PY, campaign, 'submit', 'avoid_waypoint', '--slurm', '--worlds', str(worlds), '--tasks',
                        str(tasks), '--jobs', '1', '--seed', str(SEED), '--out', out], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert p.returncode == 0, p.stdout
    with open(os.path.join(out, 'slurm', 'jobs.json')) as f:
        return json.load(f)


@pytest.fixture
def cluster(tmp_path):
    with SlurmCluster(str(tmp_path / 'cluster')) as c:
        yield c


def test_slurm_campaign_matches_a_local_run(cluster, tmp_path):
    campaign = _campaign_path()
    home = tmp_path / 'home'
    home.mkdir()
    env = cluster.env()
    env['HOME'] = str(home)
    out = str(tmp_path / 'slurm_run')
    jobs = _submit(campaign, env, out, WORLDS, 2)
    # The same campaign locally, beside it.
    local_out = str(tmp_path / 'local_run')
    local_env = dict(env, HOME=str(tmp_path / 'local_home'))  # the local run's ~/.ros is not the tasks'
    local = subprocess.Popen([PY, campaign, 'avoid_waypoint', '--worlds', str(WORLDS), '--seed', str(SEED), '--jobs', '1',
                              '--out', local_out], env=local_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True)
    try:
        _wait_for('a task to run', lambda: os.path.exists(os.path.join(out, 'slurm', 'task_0.state')), 300)
        st = subprocess.run([PY, campaign, 'status', out], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True, timeout=60)
        assert st.returncode == 0 and 'shard 0/2: running' in st.stdout, st.stdout
        _wait_for('the merge job', lambda: _job_gone(cluster, jobs['merge_job']) and
                  os.path.exists(os.path.join(out, 'merged.json')), 1500, every=2.0)
        local_stdout, _ = local.communicate(timeout=1500)
    finally:
        if local.poll() is None:
            local.terminate()
            local.wait(timeout=120)
    assert local.returncode == 0, local_stdout[-3000:]
    with open(os.path.join(out, 'merged.json')) as f:
        merged = json.load(f)
    with open(os.path.join(local_out, 'shard_0_of_1.json')) as f:
        here = json.load(f)
    assert [r['world'] for r in merged['rows']] == list(range(WORLDS))
    for a, b in zip(merged['rows'], here['rows']):
        assert 'error' not in a, a
        diff = {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if k not in NOT_COMPARED and a.get(k) != b.get(k)}
        assert not diff, 'world %d: Slurm and local runs differ (Slurm, local): %s' % (a['world'], diff)
        with open(a['world_file']) as fa, open(b['world_file']) as fb:
            assert fa.read().split('\n', 1)[1] == fb.read().split('\n', 1)[1], 'world %d: other world' % a['world']
    for k in ('runs', 'errors', 'gap_worlds'):
        assert merged['summary'][k] == here['summary'][k], k
    st = subprocess.run([PY, campaign, 'status', out], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                        universal_newlines=True, timeout=60)
    assert '%d/%d worlds with a result' % (WORLDS, WORLDS) in st.stdout and 'merged: yes' in st.stdout, st.stdout
    assert st.stdout.count(': done') == 2, st.stdout
    page = open(os.path.join(out, 'index.html')).read()
    assert page.count('<img src="report/world_') == WORLDS
    for f in ('min_distance.png', 'time_to_goal.png', 'world_000.png'):
        assert os.path.getsize(os.path.join(out, 'report', f)) > 1000
    # Resubmitting resumes: every world has a result, none runs again, the table is the same.
    jobs2 = _submit(campaign, env, out, WORLDS, 2)
    assert jobs2['array_job'] != jobs['array_job']
    _wait_for('the second merge job', lambda: _job_gone(cluster, jobs2['merge_job']) and
              os.path.getmtime(os.path.join(out, 'merged.json')) > jobs2['submitted'], 300)
    with open(os.path.join(out, 'merged.json')) as f:
        again = json.load(f)
    assert again['rows'] == merged['rows']
    for i in range(2):
        log = open(os.path.join(out, 'slurm', 'task_%d.log' % i)).read()
        assert 'already have a result, not rerun' in log and 'run_scenario:' not in log, log[-2000:]
    assert os.listdir(str(home)) == [], 'state written to $HOME: %s' % os.listdir(str(home))


def test_cancelled_task_shows_as_failed_worlds(cluster, tmp_path):
    campaign = _campaign_path()
    env = cluster.env()
    out = str(tmp_path / 'cancelled')
    jobs = _submit(campaign, env, out, 2, 2)
    # Once task 1's world is simulating (its launch log exists), cancel that task.
    _wait_for('task 1 to start its world', lambda: os.path.exists(os.path.join(out, 'runs', '001', 'launch.log')), 300)
    subprocess.run(['scancel', '%s_1' % jobs['array_job']], env=env, check=True, timeout=60)
    _wait_for('the merge job', lambda: _job_gone(cluster, jobs['merge_job']) and
              os.path.exists(os.path.join(out, 'merged.json')), 900, every=2.0)
    with open(os.path.join(out, 'merged.json')) as f:
        merged = json.load(f)
    rows = {r['world']: r for r in merged['rows']}
    assert sorted(rows) == [0, 1], 'a silent gap: %s' % sorted(rows)
    assert 'error' not in rows[0], rows[0]
    assert 'error' in rows[1] and 'shard 1/2' in rows[1]['error'] and 'terminated' in rows[1]['error'], rows[1]
    assert merged['summary']['errors'] == 1 and merged['summary']['missing_worlds'] == [1]
    page = open(os.path.join(out, 'index.html')).read()
    assert page.index('terminated') < page.index('<td>0</td>'), 'the failed world is not listed first'
    # Nothing of the cancelled run is left: no run_scenario, roslaunch, master or node.
    _wait_for('the cancelled run to be gone', lambda: not _procs_mentioning(os.path.join(out, 'runs', '001')), 60)


def test_slurm_fault_campaign_gives_the_local_table(cluster, tmp_path):
    """The fault family (issue 19) on the same engine: `campaign submit fault_campaign --family
    faults --slurm` (2 runs as a 2-task array: run 0 healthy, run 1 with its seeded fault) merges
    into the same rows and the same table as the local `campaign fault_campaign --family faults`."""
    from hrov_bringup import campaign_faults
    campaign = _campaign_path()
    env = cluster.env()
    env['HOME'] = str(tmp_path / 'home')
    os.makedirs(env['HOME'])
    out = str(tmp_path / 'slurm_faults')
    runs = 2
    p = subprocess.run([PY, campaign, 'submit', 'fault_campaign', '--family', 'faults', '--slurm', '--worlds', str(runs),
                        '--tasks', '2', '--jobs', '1', '--seed', str(SEED), '--out', out], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert p.returncode == 0, p.stdout
    with open(os.path.join(out, 'slurm', 'jobs.json')) as f:
        jobs = json.load(f)
    local_out = str(tmp_path / 'local_faults')
    local = subprocess.run([PY, campaign, 'fault_campaign', '--family', 'faults', '--worlds', str(runs), '--seed',
                            str(SEED), '--jobs', '1', '--out', local_out], env=dict(env, HOME=str(tmp_path / 'lh')),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=1500)
    assert local.returncode == 0, local.stdout[-3000:]
    _wait_for('the merge job', lambda: _job_gone(cluster, jobs['merge_job']) and
              os.path.exists(os.path.join(out, 'merged.json')), 1500, every=2.0)
    with open(os.path.join(out, 'merged.json')) as f:
        merged = json.load(f)
    with open(os.path.join(local_out, 'shard_0_of_1.json')) as f:
        here = json.load(f)
    assert merged.get('family') == 'faults'
    assert [r['world'] for r in merged['rows']] == list(range(runs))
    # The end of a run's bag (sim_s, and healthy_s of a healthy run) is the recorder's stop, a
    # tick or two apart between two runs of the same seed; everything else is the same.
    timed = ('sim_s', 'healthy_s')
    skip = NOT_COMPARED + ('scenario_file',) + timed
    for a, b in zip(merged['rows'], here['rows']):
        assert 'error' not in a, a
        diff = {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if k not in skip and a.get(k) != b.get(k)}
        assert not diff, 'run %d: Slurm and local runs differ (Slurm, local): %s' % (a['world'], diff)
        for k in timed:
            assert abs(a[k] - b[k]) <= 0.5, (a['world'], k, a[k], b[k])
    assert merged['rows'][1]['fault'] is not None and merged['rows'][0]['fault'] is None
    merged['summary'].pop('missing_worlds')
    assert set(merged['summary']) == set(here['summary'])
    for k, v in merged['summary'].items():
        w = here['summary'][k]
        if isinstance(v, float) and isinstance(w, float):
            assert v == pytest.approx(w, rel=0.01), (k, v, w)
        else:
            assert v == w, (k, v, w)

    def flat(rows):
        return campaign_faults.table([dict(r, wall_s=0.0) for r in rows], campaign_faults.summary(rows))
    same_end = [dict(a, **{k: b[k] for k in timed}) for a, b in zip(merged['rows'], here['rows'])]
    assert flat(same_end) == flat(here['rows'])
    log = open(os.path.join(out, 'slurm', 'merge.log')).read()
    assert 'detected' in log and 'false alarms' in log, log[-2000:]
