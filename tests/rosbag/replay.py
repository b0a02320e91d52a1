#!/usr/bin/python3
"""Stepped, deterministic replay of a regression bag through detection + avoidance.

  /usr/bin/python3 tests/rosbag/replay.py BAG OUT.json [--rate R]

Starts its own roscore on a free port (never 11311), launches hrov_bringup/replay.launch with
the player waiting for its subscribers and pausing at every /regression/live/sonar_obstacles
message, and steps it. rosbag 1.15's player pauses *before* publishing a message of a pause
topic (tools/rosbag/src/player.cpp, doPublish), so the pause topic is the live run's
detection output, which the bag records 35 ms after its image and before the next tick's
navigation state and command (record_regression_bag); the stepper resumes once the replay's
detection has published that image's obstacles and OctoMap cloud (same stamp). So each image
is fully processed, and its obstacles are in the avoidance's input queue, before any later
tick is played, whatever the machine's load.
Between images the player runs at --rate (default 2). The avoidance decides each tick (thruster
command) on the navigation state and task status stamped at or before it and the sonar data
stamped before it, whatever the order in which they arrive over their separate connections
(it waits for the tick's navigation state: hrov_avoidance/README.md), and its input queues are
deep enough for the ticks of one image interval, so the ticks need no pause. The replay ends
when every image and every tick has given its output.

OUT.json: {"pings": [per detection output], "ticks": [per avoidance status], "refs": [...],
"alerts": [...], "stats": {...}} with values rounded as in golden.py. Exit 0 on success, 1
when the replay did not complete (a missing output, a timeout: the message says which).
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import golden  # noqa: E402
from hrov_bringup.ros_testing import free_port  # noqa: E402

PLAYED = ('/hrov/nav/state', '/hrov/sonar/raw', '/hrov/control/task_status', '/hrov/mode', '/hrov/thrusters/command',
          '/hrov/alerts', '/hrov/alert_response', '/hrov/avoidance/enable')
# Played too, subscribed only by the stepper, and last: the player (--wait-for-subscribers)
# starts when the stepper subscribes to them, i.e. once everything else is connected.
GATE = ('/regression/live/sonar_obstacles', '/regression/live/avoidance_status')
OUTPUT_TIMEOUT_S = 20.0     # wall time without any progress before the replay is declared failed
PAUSE_TIMEOUT_S = 10.0      # wall time the player may take to reach the pause after an image


class Stepper(object):
    def __init__(self, bag_topics):
        import rospy
        from hrov_msgs.msg import AvoidanceStatus, Alert, References, SonarObstacles, ThrusterRpm
        from sensor_msgs.msg import Image, PointCloud2
        from std_srvs.srv import SetBool
        self.rospy = rospy
        self.lock = threading.Condition()
        self.pings, self.ticks, self.refs, self.alerts = [], [], [], []
        self.clouds = set()
        self.waiting = None          # ('ping', stamp) or ('tick', stamp)
        self.last_event = time.time()
        self.error = None
        self.resumes = 0
        self.played_ticks = 0
        self.bag_topics = bag_topics
        self.subs = [
            rospy.Subscriber('/hrov/sonar/obstacles', SonarObstacles, self.on_obstacles, queue_size=100, tcp_nodelay=True),
            rospy.Subscriber('/hrov/sonar/octomap_points', PointCloud2, self.on_cloud, queue_size=100, tcp_nodelay=True),
            rospy.Subscriber('/hrov/avoidance/status', AvoidanceStatus, self.on_status, queue_size=5000, tcp_nodelay=True),
            rospy.Subscriber('/hrov/refs/avoidance', References, self.on_refs, queue_size=5000, tcp_nodelay=True),
            rospy.Subscriber('/hrov/fsm/alert_request', Alert, self.on_alert, queue_size=100, tcp_nodelay=True),
            rospy.Subscriber('/hrov/sonar/raw', Image, self.on_raw, queue_size=10, tcp_nodelay=True, buff_size=2 ** 22),
            rospy.Subscriber('/hrov/thrusters/command', ThrusterRpm, self.on_tick, queue_size=5000, tcp_nodelay=True),
        ]
        self.SetBool = SetBool
        self.live_pings, self.live_ticks = [], []
        self.gate_subs = []

    def open_gate(self):
        from hrov_msgs.msg import AvoidanceStatus, SonarObstacles
        rospy = self.rospy
        self.gate_subs = [
            rospy.Subscriber(GATE[0], SonarObstacles, lambda m: self.live_pings.append(golden.ping_record(m)), queue_size=1000),
            rospy.Subscriber(GATE[1], AvoidanceStatus, lambda m: self.live_ticks.append(golden.tick_record(m)), queue_size=5000),
        ]

    # --- played inputs (the player is paused right after publishing these) ---
    def on_raw(self, m):
        with self.lock:
            self.expect(('ping', m.header.stamp.to_nsec()))

    def on_tick(self, m):
        with self.lock:
            self.played_ticks += 1
            self.last_event = time.time()

    def expect(self, what):
        if self.waiting is not None and self.error is None:
            self.error = 'the player went on before the output for %s at t=%.3f' % (self.waiting[0], self.waiting[1] * 1e-9)
        self.waiting = what
        self.last_event = time.time()
        self.check_done()

    # --- outputs ---
    def on_obstacles(self, m):
        with self.lock:
            self.pings.append(golden.ping_record(m))
            self.last_event = time.time()
            self.check_done()

    def on_cloud(self, m):
        with self.lock:
            self.clouds.add(m.header.stamp.to_nsec())
            self.last_event = time.time()
            self.check_done()

    def on_status(self, m):
        with self.lock:
            self.ticks.append(golden.tick_record(m))
            self.last_event = time.time()

    def on_refs(self, m):
        with self.lock:
            self.refs.append(golden.refs_record(m))

    def on_alert(self, m):
        with self.lock:
            self.alerts.append(golden.alert_record(m))

    def check_done(self):
        w = self.waiting
        if w is None:
            return
        if any(p['_nsec'] == w[1] for p in self.pings[-3:]) and w[1] in self.clouds:
            self.waiting = None
            self.lock.notify_all()
            self.resume_async()

    def resume_async(self):
        self.pending_resume = True
        self.lock.notify_all()

    def connections_ready(self, manager='/replay_manager'):
        """Every played topic of the bag is connected from the player to the manager, and the
        outputs to us."""
        import rosgraph
        from xmlrpc.client import ServerProxy
        master = rosgraph.Master('/replay_stepper')
        try:
            uri = master.lookupNode('/player')
        except Exception:
            return False
        code, _, info = ServerProxy(uri).getBusInfo('/replay_stepper')
        if code != 1:
            return False
        try:
            mgr = master.lookupNode(manager)
        except Exception:
            return False
        mgr_host = mgr.split('//')[1].split(':')[0]
        connected = {}
        for c in info:
            # [id, destination, direction, transport, topic, connected, ...]
            if c[2] == 'o' and c[5]:
                connected.setdefault(c[4], []).append(c[1])
        for t in self.bag_topics:
            dests = connected.get(t, [])
            if not any(manager in d or mgr_host in d for d in dests):
                return False
        return all(s.get_num_connections() > 0 for s in self.subs)


def run(bag, rate=2.0, timeout_s=600.0):
    import rosbag
    with rosbag.Bag(bag) as b:
        in_bag = set(b.get_type_and_topic_info().topics)
        topics = sorted(in_bag & set(PLAYED))
        missing = [t for t in GATE if t not in in_bag]
        if missing:
            raise RuntimeError('%s has no %s (record it with record_regression_bag)' % (bag, ', '.join(missing)))
        n_images = b.get_message_count(topic_filters=['/hrov/sonar/raw'])
        n_ticks = b.get_message_count(topic_filters=['/hrov/thrusters/command'])
        # One pause per image: every image needs its live detection output, after it in the bag.
        order = [(t, m.header.stamp.to_nsec()) for t, m, _ in b.read_messages(topics=['/hrov/sonar/raw', GATE[0]])]
    pending = []
    for topic, stamp in order:
        if topic == '/hrov/sonar/raw':
            pending.append(stamp)
        elif stamp in pending:
            pending.remove(stamp)
    if pending:
        raise RuntimeError('%s: %d images have no %s after them (e.g. the image at t=%.3f); re-record it with '
                           'record_regression_bag' % (bag, len(pending), GATE[0], pending[0] * 1e-9))
    if sum(1 for t, _ in order if t == GATE[0]) != n_images:
        raise RuntimeError('%s: %d images but %d %s messages (one each expected)' % (
            bag, n_images, sum(1 for t, _ in order if t == GATE[0]), GATE[0]))
    port = free_port()
    env = dict(os.environ)
    env['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % port
    env['PATH'] = '/usr/bin:' + env.get('PATH', '')
    logdir = os.environ.get('HROV_REPLAY_LOG_DIR') or os.path.join('/tmp', 'hrov_replay_%d' % port)
    os.makedirs(logdir, exist_ok=True)
    env['ROS_LOG_DIR'] = logdir
    os.environ['ROS_MASTER_URI'] = env['ROS_MASTER_URI']
    os.environ['ROS_LOG_DIR'] = logdir
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=open(os.path.join(logdir, 'roscore.log'), 'w'),
                            stderr=subprocess.STDOUT, start_new_session=True)
    launch = None
    t_start = time.time()
    try:
        import rosgraph
        deadline = time.time() + 30
        while not rosgraph.is_master_online(env['ROS_MASTER_URI']):
            if time.time() > deadline or core.poll() is not None:
                raise RuntimeError('roscore on port %d did not come up (see %s/roscore.log)' % (port, logdir))
            time.sleep(0.1)
        launch_log = open(os.path.join(logdir, 'launch.log'), 'w')
        launch = subprocess.Popen(['roslaunch', '-p', str(port), 'hrov_bringup', 'replay.launch', 'bag:=%s' % os.path.abspath(bag),
                                   'rate:=%g' % rate, 'wait_for_subscribers:=true', 'use_sim_time:=false',
                                   'pause_topics:=%s' % GATE[0], 'required:=false'],
                                  env=env, stdin=subprocess.DEVNULL, stdout=launch_log, stderr=subprocess.STDOUT,
                                  start_new_session=True)
        import rospy
        rospy.init_node('replay_stepper', disable_signals=True)
        st = Stepper(topics)
        st.pending_resume = False
        deadline = time.time() + 60
        while not st.connections_ready():
            if time.time() > deadline or launch.poll() is not None:
                raise RuntimeError('replay.launch did not connect within 60 s (see %s/launch.log)' % logdir)
            time.sleep(0.1)
        rospy.wait_for_service('/player/pause_playback', timeout=30)
        pause = rospy.ServiceProxy('/player/pause_playback', st.SetBool, persistent=True)
        t_play = time.time()
        st.open_gate()   # the player starts when these connect
        end = time.time() + timeout_s

        def complete():
            return len(st.pings) >= n_images and len(st.ticks) >= n_ticks and st.waiting is None

        def counts():
            return '%d of %d images and %d of %d ticks gave their output (%d ticks played)' % (
                len(st.pings), n_images, len(st.ticks), n_ticks, st.played_ticks)

        def resume():
            """Resumes the player from the pause at the live output of the image just processed."""
            st.lock.release()
            try:
                # The player may not have reached that pause yet: SetBool(false) answers success
                # only when it changed a pause (the player serves it every 0.1 s while paused,
                # once per message while playing); retry until it did.
                until = time.time() + PAUSE_TIMEOUT_S
                while not pause(False).success:
                    if time.time() > until:
                        raise RuntimeError('the player did not pause at the live detection output within %.0f s' %
                                           PAUSE_TIMEOUT_S)
                    time.sleep(0.002)
            except rospy.ServiceException:
                raise RuntimeError('the player ended before the live detection output of the last image')
            finally:
                st.lock.acquire()

        with st.lock:
            while not complete():
                if st.error:
                    raise RuntimeError(st.error)
                if launch.poll() is not None:
                    raise RuntimeError('replay.launch ended early: %s (see %s/launch.log)' % (counts(), logdir))
                idle = time.time() - st.last_event
                if st.pending_resume:
                    st.pending_resume = False
                    st.resumes += 1
                    resume()
                    st.last_event = time.time()
                    continue
                if idle > OUTPUT_TIMEOUT_S:
                    if st.waiting is not None:
                        raise RuntimeError('no output for the image at t=%.3f within %.0f s: %s (see %s)' % (
                            st.waiting[1] * 1e-9, OUTPUT_TIMEOUT_S, counts(), logdir))
                    raise RuntimeError('no output for %.0f s: %s (see %s)' % (OUTPUT_TIMEOUT_S, counts(), logdir))
                if time.time() > end:
                    raise RuntimeError('replay longer than %.0f s: %s' % (timeout_s, counts()))
                st.lock.wait(0.05)
        if len(st.ticks) > n_ticks or len(st.pings) > n_images:
            raise RuntimeError('more outputs than inputs: %s' % counts())
        wall = time.time() - t_play
        out = golden.assemble(st.pings, st.ticks, st.refs, st.alerts)
        out['live'] = golden.live_agreement(st.live_pings, st.live_ticks, st.pings, st.ticks)
        out['stats'] = {'images': n_images, 'ticks': n_ticks, 'pings_out': len(st.pings), 'ticks_out': len(st.ticks),
                        'play_wall_s': round(wall, 2), 'total_wall_s': round(time.time() - t_start, 2), 'rate': rate}
        return out
    finally:
        for p in (launch, core):
            if p is not None and p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
        for p in (launch, core):
            if p is None:
                continue
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bag')
    ap.add_argument('out')
    ap.add_argument('--rate', type=float, default=2.0)
    a = ap.parse_args()
    try:
        out = run(a.bag, rate=a.rate)
    except RuntimeError as exc:
        print('replay: %s' % exc, file=sys.stderr)
        return 1
    with open(a.out, 'w') as f:
        json.dump(out, f, indent=1, sort_keys=True)
    s = out['stats']
    print('replay: %d images -> %d detection outputs, %d ticks -> %d decisions, %.1f s wall (play %.1f s)' % (
        s['images'], s['pings_out'], s['ticks'], s['ticks_out'], s['total_wall_s'], s['play_wall_s']))
    return 0


if __name__ == '__main__':
    sys.exit(main())
