"""The one-pass analysis (issue 16) on tests/rosbag/data/avoid_waypoint.bag (t = 70-130 s of
avoid_waypoint: navigation, task status, mode, thruster commands, sonar images, and the live
avoidance output as /regression/live/*), no ROS master: the bag reader (one pass, each message
to the collectors of its topic, in the order of a read of that topic alone, remaps), each
capability's collector against an independent rosbag read, the criteria on the collected data,
the capability list (no duplicate kinds, every scenario's kinds known, no import side effects,
no import cycles) and the figures drawn by forked processes. The tether, comms and fault
collectors, whose topics that bag lacks, are checked on a small bag written here."""
import ast
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import rosbag
import rospy

HERE = os.path.dirname(os.path.abspath(__file__))
PKG_SRC = os.path.join(os.path.dirname(HERE), 'src')
sys.path.insert(0, PKG_SRC)
from hrov_bringup import analysis, bagdata, bagreader, metrics, metrics_avoidance as ma  # noqa: E402
from hrov_bringup import metrics_comms as mc, metrics_faults as mf, metrics_tether as mt  # noqa: E402

BAG = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(HERE))), 'tests', 'rosbag', 'data',
                   'avoid_waypoint.bag')
# The live avoidance output under the names the avoidance capability reads; the navigation
# estimate also stands in for the ground truth (the crop has none).
REMAP = {'/regression/live/avoidance_status': '/hrov/avoidance/status',
         '/regression/live/sonar_obstacles': '/hrov/sonar/obstacles',
         '/hrov/nav/state': ['/hrov/nav/state', '/sim/ground_truth']}


def raw(topics, bag=BAG):
    with rosbag.Bag(bag) as b:
        return [(t, m, bt) for t, m, bt in b.read_messages(topics=list(topics))]


class Recorder:
    def __init__(self, topics):
        self.topics = tuple(topics)
        self.got = []

    def add(self, topic, msg, bag_t):
        self.got.append((topic, msg.header.stamp.to_nsec(), bag_t.to_nsec()))


@pytest.fixture(scope='module')
def run():
    return analysis.load(BAG, remap=REMAP)


# ----------------------------------------------------------------------------- the reader
def test_reader_gives_each_collector_its_topics_in_the_order_of_a_read_alone():
    a = Recorder(['/hrov/nav/state', '/hrov/thrusters/command'])
    b = Recorder(['/hrov/thrusters/command', '/hrov/control/task_status', '/not/in/the/bag'])
    counts = bagreader.read(BAG, [a, b])
    for rec in (a, b):
        want = [(t, m.header.stamp.to_nsec(), bt.to_nsec()) for t, m, bt in raw(rec.topics)]
        assert rec.got == want
    assert len(a.got) == 2400 and len(b.got) == 1321
    with rosbag.Bag(BAG) as bg:
        assert counts == {k: v.message_count for k, v in bg.get_type_and_topic_info().topics.items()}
    assert counts['/hrov/sonar/raw'] == 120


def test_reader_remaps_and_refuses_a_missing_bag(tmp_path):
    r = Recorder(['/hrov/avoidance/status', '/regression/live/avoidance_status'])
    bagreader.read(BAG, [r], remap={'/regression/live/avoidance_status': '/hrov/avoidance/status'})
    assert len(r.got) == 1200 and {x[0] for x in r.got} == {'/hrov/avoidance/status'}
    two = Recorder(['/hrov/nav/state', '/sim/ground_truth'])
    bagreader.read(BAG, [two], remap={'/hrov/nav/state': ['/hrov/nav/state', '/sim/ground_truth']})
    assert [x[0] for x in two.got[:2]] == ['/hrov/nav/state', '/sim/ground_truth'] and len(two.got) == 2400
    with pytest.raises(bagreader.BagReadError, match='no bag'):
        bagreader.read(str(tmp_path / 'none.bag'), [r])


# ----------------------------------------------------------------------------- core
def test_core_collector_matches_an_independent_read(run):
    nav = raw(['/hrov/nav/state'])
    assert len(run.nav.t) == len(nav) == 1200
    assert np.array_equal(run.nav.t, [m.header.stamp.to_sec() for _, m, _ in nav])
    assert np.array_equal(run.nav.north, [m.north for _, m, _ in nav])
    assert np.array_equal(run.truth.yaw, [m.yaw for _, m, _ in nav])
    cmd = raw(['/hrov/thrusters/command'])
    assert run.cmd.shape == (1200, 9)
    assert np.array_equal(run.cmd[:, 1:], [list(m.rpm) for _, m, _ in cmd])
    tasks = raw(['/hrov/control/task_status'])
    assert [x[:4] for x in run.tasks] == [(m.header.stamp.to_sec(), m.name, m.type, m.state) for _, m, _ in tasks]
    assert run.mode_sequence() == ['AUV-T'] and run.mode_at(np.array([100.0]))[0] == 'AUV-T'
    assert len(run.selected.t) == 0 and run.selected.depth_valid.shape == (0,)
    assert run.topics['/hrov/nav/state'] == 1200


def test_event_times_are_those_of_the_snapshot_module(run):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), 'hrov_operator', 'src'))
    from hrov_operator import snapshots
    assert run.event_times() == snapshots.event_times(BAG)
    # the mode is latched with stamp 0: its record time is used
    assert run.event_times() == [(pytest.approx(69.989), 'mode', 'AUV-T')]


def test_rundata_alone_reads_the_core_only_and_capabilities_read_lazily():
    r = bagdata.RunData(BAG)
    assert r.data == {} and len(r.nav.t) == 1200 and len(r.truth.t) == 0
    # the series nobody uses are read on first access only
    assert 'applied' not in r.__dict__
    assert r.applied.shape == (0, 9) and len(r.mission.t) == 0 and 'current' in r.__dict__
    with pytest.raises(AttributeError):
        r.no_such_series
    a = ma.avoidance_data(r)   # not remapped: the bag has no /hrov/avoidance/status
    assert len(a.status_t) == 0 and r.data['avoidance'] is a


def test_core_criteria(run):
    u = np.array([m.u for _, m, _ in raw(['/hrov/nav/state'])])
    r = metrics.max_speed(run, {'bound': 5.0}, {})
    assert r['value'] == float(np.max(np.abs(u))) and r['pass']
    assert not metrics.max_speed(run, {'bound': 0.1}, {})['pass']
    r = metrics.waypoint_error(run, {'bound': 1.0}, {})
    assert r['value'] is None and not r['pass'] and 'no waypoint task' in r['detail']   # never done in the crop
    r = metrics.depth_hold(run, {'bound': 0.5}, {})
    assert not r['pass'] and r['detail'] == 'no selected references'
    r = metrics.mode_sequence(run, {'expected': ['AUV-T']}, {})
    assert r['pass'] and not metrics.mode_sequence(run, {'expected': ['ROV-T']}, {})['pass']
    assert metrics.script_status(run, {'expected': 'done'}, {'script_status': 'done'})['pass']


# ----------------------------------------------------------------------------- avoidance
def test_avoidance_collector_matches_an_independent_read(run):
    a = run.data['avoidance']
    st = raw(['/regression/live/avoidance_status'])
    assert len(a.status_t) == 1200
    assert list(a.method) == [m.method for _, m, _ in st]
    assert np.array_equal(a.closest, [m.closest_distance_m for _, m, _ in st])
    obs = raw(['/regression/live/sonar_obstacles'])
    assert len(a.det_closest) == 120
    assert len(a.detections) == sum(1 for _, m, _ in obs for o in m.obstacles if math.isfinite(o.north)) > 0
    # the README's counts of this bag's decisions: BK-fuzzy 688, gradual 329, reactive 182 ticks
    n = {k: int(np.sum(a.method == k)) for k in ('bk_fuzzy', 'gradual', 'reactive')}
    assert abs(n['bk_fuzzy'] - 688) <= 1 and abs(n['gradual'] - 329) <= 1 and abs(n['reactive'] - 182) <= 1, n


def test_avoidance_criteria(run):
    a = run.data['avoidance']
    d = np.append(np.diff(a.status_t), np.median(np.diff(a.status_t)))
    r = ma.method_time(run, {'min_total_s': 10.0, 'require': ['bk_fuzzy', 'gradual']}, {})
    want = round(sum(round(float(d[a.method == k].sum()), 2) for k in ma.METHODS if k != 'none'), 2)
    assert r['value'] == want and r['pass'] and r['detail']['reactive'] > 0
    r = ma.method_time(run, {'require': ['emergency']}, {})
    assert not r['pass'] and r['detail']['missing'] == ['emergency']
    nav = raw(['/hrov/nav/state'])
    dist = min(math.hypot(m.north - 200.0, m.east) for _, m, _ in nav)
    r = ma.goal_reached(run, {'target': [200.0, 0.0], 'radius_m': 2.5}, {})
    assert r['value'] == round(dist, 3) and not r['pass']          # still 2 km short at the end of the crop
    assert ma.goal_reached(run, {'target': [200.0, 0.0], 'radius_m': dist + 1.0}, {})['pass']
    r = ma.emergencies(run, {'bound': 0}, {})
    assert r['value'] == 0 and r['pass']


# ----------------------------------------------------------------------------- absent topics
def test_capabilities_without_their_topics_fail_with_a_reason(run):
    assert not run.data['tether'].has_tether and not run.data['tether'].has_estimate
    r = mt.connected_fraction(run, {'bound': 0.5}, {})
    assert not r['pass'] and '/hrov/tether/state' in r['detail']
    assert not mt.alert_count(run, {'expected': 0}, {})['pass']
    r = mc.frames_within_budget(run, {}, {})
    assert not r['pass'] and 'no frame was sent' in r['detail']
    r = mf.fault_marks(run, {'expected': 1}, {})
    assert r['value'] == 0 and not r['pass']
    assert mf.false_alarms(run, {}, {})['pass']


def _header(t, frame='map_ned'):
    from std_msgs.msg import Header
    return Header(stamp=rospy.Time.from_sec(t), frame_id=frame)


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory):
    """Tether state, wrenches, link statistics, fault marks and detections, with known values."""
    from geometry_msgs.msg import Vector3
    from hrov_msgs.msg import Alert, FaultDetection, FaultEvent, LinkStats, TetherState, Wrench6
    p = str(tmp_path_factory.mktemp('bag') / 'small.bag')
    with rosbag.Bag(p, 'w') as b:
        for k in range(20):
            t = 1.0 + 0.1 * k
            conn = k < 15
            fx = -4.0 * k if conn else 0.0
            b.write('/hrov/tether/state', TetherState(header=_header(t, 'base_link_frd'), connected=conn,
                                                      force_body=Vector3(fx, 1.0, 0.0), tension=abs(fx),
                                                      detector_state='armed'), rospy.Time.from_sec(t))
            b.write('/sim/external_wrench', Wrench6(header=_header(t), tau=[fx, 0, 0, 0, 0, 0]), rospy.Time.from_sec(t))
            b.write('/topside/link/stats', LinkStats(header=_header(t), direction=k % 2, event=LinkStats.SENT,
                                                     frame_bytes=100 + k, budget_bytes=110, groups=['hrov_state'],
                                                     group_bits=[8 * (100 + k)]), rospy.Time.from_sec(t))
        b.write('/hrov/fsm/alert_request', Alert(header=_header(2.3), type=Alert.TYPE_TETHER_FORCE, value=-52.0,
                                                 text='tether'), rospy.Time.from_sec(2.3))
        b.write('/sim/faults', FaultEvent(header=_header(1.5), event='start', kind='stuck', target='depth'),
                rospy.Time.from_sec(1.5))
        b.write('/hrov/faults/detections', FaultDetection(header=_header(1.2), kind='depth_jump', target='depth',
                                                          active=True), rospy.Time.from_sec(1.2))
        b.write('/hrov/faults/detections', FaultDetection(header=_header(1.8), kind='depth_stuck', target='depth',
                                                          active=True), rospy.Time.from_sec(1.8))
    return p


def test_tether_comms_faults_collectors(small_bag):
    from hrov_msgs.msg import Alert
    run = analysis.load(small_bag)
    td = run.data['tether']
    assert td.has_tether and len(td.state.t) == 20 and td.wrench.shape == (20, 7)
    assert np.allclose(td.state.fx[:15], -4.0 * np.arange(15)) and td.detector == ['armed'] * 20
    assert td.tether_alerts() == [(pytest.approx(2.3), Alert.TYPE_TETHER_FORCE, -52.0, 'tether')]
    r = mt.connected_fraction(run, {'bound': 0.7}, {})
    assert r['value'] == 0.75 and r['pass']
    r = mt.max_tension(run, {'bound': 60.0}, {})
    assert r['value'] == 56.0 and r['pass']
    r = mt.alert_count(run, {'expected': 1}, {})
    assert r['pass']
    d = run.data['comms']
    assert len(d.frames) == 20 and [f[6] for f in d.frames] == list(range(100, 120))
    r = mc.frames_within_budget(run, {}, {})
    assert r['value'] == 9 and not r['pass']           # 111..119 bytes over the 110-byte budget
    assert r['detail']['operator_to_vehicle']['sent'] == 10
    fd = run.data['faults']
    assert [x[1:4] for x in fd.marks] == [('start', 'stuck', 'depth')]
    r = mf.detection_delay(run, {'fault': {'kind': 'stuck', 'target': 'depth'}, 'detect': 'depth_stuck',
                                 'bound': 0.5}, {})
    assert r['value'] == 0.3 and r['pass']
    r = mf.false_alarms(run, {}, {})
    assert r['value'] == 1 and not r['pass'] and 'depth_jump' in r['detail']['alarms'][0]


def test_surfaced_from_the_answer_to_the_surface():
    from types import SimpleNamespace
    t = np.arange(0.0, 60.0, 0.05)
    # at 6 m until the answer at 10 s, then up at 0.25 m/s (24 s to the surface)
    depth = np.where(t < 10.0, 6.0, np.maximum(0.0, 6.0 - 0.25 * (t - 10.0)))
    log = [(10.0, 'MODE', 'alert 1 answered: surface'), (10.05, 'MODE', 'surfacing from 6.00 m at 0.25 m/s')]
    run = SimpleNamespace(logbook=log, truth=SimpleNamespace(t=t, depth=depth))
    r = mf.surfaced(run, {'bound': 30.0, 'max_rate': 0.3}, {})
    assert r['pass'] and abs(r['value'] - 22.0) < 0.1, r  # below 0.5 m after 5.5 / 0.25 s
    assert abs(r['detail']['max_ascent_m_s'] - 0.25) < 0.01 and len(r['detail']['logbook']) == 2
    assert not mf.surfaced(run, {'bound': 20.0}, {})['pass']           # too slow for the bound
    assert not mf.surfaced(run, {'bound': 30.0, 'max_rate': 0.2}, {})['pass']  # faster than allowed
    never = SimpleNamespace(logbook=log, truth=SimpleNamespace(t=t, depth=np.full_like(t, 6.0)))
    r = mf.surfaced(never, {'bound': 30.0}, {})
    assert not r['pass'] and r['value'] is None and r['detail']['min_depth_m'] == 6.0
    r = mf.surfaced(SimpleNamespace(logbook=[], truth=run.truth), {'bound': 30.0}, {})
    assert not r['pass'] and 'no alert answered' in r['detail']


# ----------------------------------------------------------------------------- the capability list
def test_kinds_are_unique_and_every_scenario_kind_is_known():
    kinds = analysis.criteria()
    assert len(kinds) == sum(len(c.criteria) for c in analysis.CAPABILITIES)
    import yaml
    sdir = os.path.join(os.path.dirname(HERE), 'scenarios')
    used = set()
    for f in os.listdir(sdir):
        if f.endswith('.yaml') and not f.endswith('_operator.yaml'):
            with open(os.path.join(sdir, f)) as fh:
                used |= {c['kind'] for c in (yaml.safe_load(fh) or {}).get('criteria', [])}
    assert used and not used - set(kinds), used - set(kinds)
    dup = analysis.capabilities('core') + (analysis.Capability('x', criteria={'max_speed': None}),)
    with pytest.raises(analysis.AnalysisError, match="'max_speed' is declared by both core and x"):
        analysis.criteria(dup)
    with pytest.raises(analysis.AnalysisError, match='unknown capability'):
        analysis.capabilities('core', 'sonar')


def test_evaluate_in_order_and_unknown_kind(run):
    sc = {'criteria': [{'name': 'speed', 'kind': 'max_speed', 'bound': 5.0},
                       {'name': 'methods', 'kind': 'method_time', 'min_total_s': 1.0}]}
    out = analysis.evaluate(run, sc, {})
    assert list(out) == ['speed', 'methods'] and out['speed']['pass'] and out['methods']['pass']
    with pytest.raises(analysis.AnalysisError, match="unknown kind 'no_such_kind'"):
        analysis.evaluate(run, {'criteria': [{'name': 'x', 'kind': 'no_such_kind'}]}, {})


def test_imports_have_no_side_effects_and_no_cycles():
    # importing every module leaves the core criteria and RunData as they are defined
    code = ('import sys; sys.path.insert(0, %r)\n'
            'from hrov_bringup import metrics, bagdata\n'
            'core = dict(metrics.CRITERIA); init = bagdata.RunData.__init__\n'
            'import hrov_bringup.analysis, hrov_bringup.scenario\n'
            'assert metrics.CRITERIA == core and bagdata.RunData.__init__ is init\n'
            'print(sorted(core))') % PKG_SRC
    p = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split('\n')[0] == str(sorted(['waypoint_error', 'depth_hold', 'mode_sequence', 'script_status',
                                                    'cross_track_rms', 'max_speed']))
    # the graph of `from . import x` (module level and inside functions) has no cycle
    pdir = os.path.join(PKG_SRC, 'hrov_bringup')
    graph = {}
    for f in os.listdir(pdir):
        if f.endswith('.py'):
            tree = ast.parse(open(os.path.join(pdir, f)).read())
            deps = set()
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and node.level == 1:
                    deps |= {node.module} if node.module else {a.name for a in node.names}
            graph[f[:-3]] = deps
    assert 'importlib' not in open(os.path.join(pdir, 'metrics.py')).read()
    state = {}

    def visit(n, path):
        if state.get(n) == 'done':
            return
        assert state.get(n) != 'open', 'import cycle: %s' % ' -> '.join(path + [n])
        state[n] = 'open'
        for d in sorted(graph.get(n, ())):
            visit(d, path + [n])
        state[n] = 'done'
    for n in sorted(graph):
        visit(n, [])


# ----------------------------------------------------------------------------- figures
def test_figures_drawn_by_forked_processes(run, tmp_path):
    jobs = analysis.figure_jobs(run, {'obstacles': []}, str(tmp_path), {})
    names = [os.path.basename(p) for p, _ in jobs]
    assert names == ['trajectory_3d.png', 'motion.png', 'thrusters.png', 'avoidance_trajectory.png',
                     'avoidance_yaw.png', 'avoidance_methods.png']
    made = analysis.draw_figures(jobs, processes=2)
    assert made == [p for p, _ in jobs]
    for p in made:
        with open(p, 'rb') as f:
            assert f.read(8) == b'\x89PNG\r\n\x1a\n', p


def _segments(x):
    """The runs of non-NaN values of x (what a line plot draws)."""
    out, cur = [], []
    for v in x:
        if np.isnan(v):
            if cur:
                out.append(cur)
            cur = []
        else:
            cur.append(float(v))
    return out + ([cur] if cur else [])


def test_runs_of_draws_the_same_lines_with_fewer_points():
    from hrov_bringup import plots
    rng = np.random.default_rng(3)
    x = rng.normal(size=500)
    for p in (0.05, 0.5, 0.95):
        m = rng.random(500) < p
        (y,) = plots._runs_of(m, x)
        assert _segments(y) == _segments(np.where(m, x, np.nan))
        assert len(y) < 500 or m.all()


def test_report_jobs_run_in_forked_processes(tmp_path):
    from hrov_bringup import report_jobs
    assert report_jobs._chunks(list(range(7)), 3) == [[0, 1, 2], [3, 4], [5, 6]]
    assert report_jobs._chunks([1], 4) == [[1]]

    def write(name):
        def draw():
            p = str(tmp_path / name)
            with open(p, 'w') as f:
                f.write('%d' % os.getpid())
            return [p]
        return draw

    def broken():
        raise RuntimeError('no scene')
    tasks = [('a', write('a')), ('snapshot b', broken), ('c', write('c'))]
    made = report_jobs.run(tasks, 2)       # a snapshot that fails is reported, not fatal
    assert made == [str(tmp_path / 'a'), str(tmp_path / 'c')]
    assert all(open(p).read() != str(os.getpid()) for p in made)   # drawn by the workers
    with pytest.raises(RuntimeError, match='no scene'):
        report_jobs.run(report_jobs.figure_tasks([(str(tmp_path / 'f.png'), lambda p: broken())]), 1)


def test_report_jobs_a_failed_figure_stops_the_others_at_once(tmp_path):
    """A figure that fails fast while the others are slow: wait() raises at once (not after the
    slow ones), the pool is terminated and none of its workers is left."""
    import multiprocessing
    import time
    from hrov_bringup import report_jobs
    started = tmp_path / 'started'
    started.mkdir()

    def slow(p):
        (started / str(os.getpid())).write_text('')
        time.sleep(120)            # the work of a slow figure; it is never waited for

    def broken(p):
        for _ in range(200):       # fail once both slow figures are running
            if len(os.listdir(str(started))) >= 2:
                break
            time.sleep(0.05)
        raise RuntimeError('bad figure')
    jobs = [(str(tmp_path / 's1.png'), slow), (str(tmp_path / 's2.png'), slow), (str(tmp_path / 'f.png'), broken)]
    t0 = time.time()
    with pytest.raises(RuntimeError, match='bad figure'):
        report_jobs.run(report_jobs.figure_tasks(jobs), 3)
    assert time.time() - t0 < 60, 'wait() waited for the slow figures'
    workers = [int(n) for n in os.listdir(str(started))]
    assert len(workers) == 2
    assert not multiprocessing.active_children()
    for pid in workers:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)        # terminated and reaped
    assert report_jobs._TASKS == []
