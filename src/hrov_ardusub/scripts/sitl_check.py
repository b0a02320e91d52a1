#!/usr/bin/env python3
"""The real check of issue 17: vehicle.launch against ArduSub SITL (not in CI: SITL is built
outside the repo, see the package README).

Starts ArduSub SITL (vectored_6dof), a ROS master on a free port and vehicle.launch with
mavlink_url tcp:127.0.0.1:5760, and flies: AUV-T, arm, descend and hold depth, two waypoints,
ROV-T and back, a heartbeat loss (SITL stopped with SIGSTOP), disarm. Then the parameter
restore after a normal exit and after a kill of ardusub_node. Prints a summary (and writes it
as JSON into the run directory); exits 1 when a check fails, 2 when the rig itself fails.

SITL has no DVL: a Water Linked DVL-A50 emulator here serves the velocity reports of dvl_node
(the real driver, TCP JSON) from SITL's true velocity (SIM_STATE on SITL's second port, 5762),
rotated into the body frame; the truth also measures the waypoint and depth errors. This
monitor link uses system id 254 and sends no heartbeat, no override and no MANUAL_CONTROL.

Every process is started in its own session and its pid written to RUN/pids; sitl_check.sh's
trap and this script's finally both end them (SIGCONT first, for a stopped SITL).
"""
import argparse
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time

from hrov_bringup.ros_testing import free_port  # noqa: F401 (one copy for every harness)
from hrov_bringup.ros_testing import wait_value as wait_for  # returns cond(); WaitTimeout is a TimeoutError

EARTH_RADIUS_M = 6378137.0
HOME = (33.810313, -118.393867, 0.0, 185.0)  # sea level: SITL's pressure is nonsense without it
SITL_PORT, MONITOR_PORT = 5760, 5762
MONITOR_SYSID = 254


def ne_from_latlon(lat0, lon0, lat, lon):
    """Flat-earth north/east (m) of (lat, lon) from (lat0, lon0), degrees."""
    n = math.radians(lat - lat0) * EARTH_RADIUS_M
    e = math.radians(lon - lon0) * EARTH_RADIUS_M * math.cos(math.radians(lat0))
    return n, e


def ned_to_body(vn, ve, vd, roll, pitch, yaw):
    """v_body = R_nb^T v_ned, R_nb = Rz(yaw) Ry(pitch) Rx(roll) (thesis eq. 2.2, ZYX Euler)."""
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    r = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
         [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
         [-sp, cp * sr, cp * cr]]
    v = (vn, ve, vd)
    return tuple(sum(r[i][j] * v[i] for i in range(3)) for j in range(3))


def dvl_velocity_report(vx, vy, vz, altitude, now_us, last_us):
    """One Water Linked DVL-A50 velocity report (json_v3.1 as in test/data/dvl_a50_lines.jsonl)."""
    c = 1e-6
    return json.dumps({
        'time': (now_us - last_us) / 1000.0, 'vx': vx, 'vy': vy, 'vz': vz, 'fom': 0.002,
        'covariance': [[c, 0.0, 0.0], [0.0, c, 0.0], [0.0, 0.0, c]], 'altitude': altitude,
        'transducers': [], 'velocity_valid': True, 'status': 0, 'format': 'json_v3.1', 'type': 'velocity',
        'time_of_validity': now_us, 'time_of_transmission': now_us}) + '\n'


def resolve_sitl(path, defaults=None):
    """(binary, defaults parm) from an ArduPilot tree or the ardusub binary inside one."""
    path = os.path.abspath(path)
    if os.path.isdir(path):
        tree, binary = path, os.path.join(path, 'build', 'sitl', 'bin', 'ardusub')
    else:
        binary = path
        tree = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(binary))))  # TREE/build/sitl/bin/ardusub
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        raise ValueError('no executable ArduSub SITL binary at %s' % binary)
    defaults = defaults or os.path.join(tree, 'Tools', 'autotest', 'default_params', 'sub-6dof.parm')
    if not os.path.isfile(defaults):
        raise ValueError('no defaults file %s (give --defaults Tools/autotest/default_params/sub-6dof.parm)' % defaults)
    return binary, defaults


class Procs:
    """Processes in their own sessions, each pid appended to a file the shell trap also reads."""

    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.pidfile = os.path.join(run_dir, 'pids')
        self.procs = {}

    def start(self, name, argv, env=None, cwd=None):
        log = open(os.path.join(self.run_dir, name + '.log'), 'ab')
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=cwd or self.run_dir,
                             start_new_session=True)
        with open(self.pidfile, 'a') as f:
            f.write('%d\n' % p.pid)
        self.procs[name] = p
        return p

    def stop(self, name, sig=signal.SIGINT, timeout=30.0):
        """Signals the process group; SIGKILL after timeout. Returns the exit code."""
        p = self.procs.get(name)
        if p is None:
            return None
        if p.poll() is None:
            for s in (signal.SIGCONT, sig):
                try:
                    os.killpg(p.pid, s)
                except ProcessLookupError:
                    pass
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
        return p.returncode

    def stop_all(self):
        for name in reversed(list(self.procs)):
            self.stop(name, signal.SIGTERM, 10.0)

    def log_text(self, name):
        with open(os.path.join(self.run_dir, name + '.log'), errors='replace') as f:
            return f.read()


class Monitor(threading.Thread):
    """SITL's second MAVLink port: the truth (SIM_STATE), the servo outputs and parameter reads."""

    def __init__(self, port):
        super().__init__(daemon=True)
        os.environ['MAVLINK20'] = '1'
        from pymavlink import mavutil
        self.mavutil = mavutil
        self.conn = mavutil.mavlink_connection('tcp:127.0.0.1:%d' % port, source_system=MONITOR_SYSID,
                                               source_component=mavutil.mavlink.MAV_COMP_ID_MISSIONPLANNER,
                                               dialect='ardupilotmega', autoreconnect=True)
        self.lock = threading.Lock()
        self.truth = None          # dict, newest SIM_STATE
        self.origin = None         # (lat, lon, alt) of the first SIM_STATE
        self.servo = None          # (time, [pwm 1..8])
        self.params = {}           # name -> (time, value)
        self.heartbeat = None      # (time, custom_mode, armed)
        self.truth_log = []        # (t, n, e, depth)
        self.stop = False

    def request_intervals(self):
        m = self.mavutil.mavlink
        for msg_id, hz in ((m.MAVLINK_MSG_ID_SIM_STATE, 10.0), (m.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW, 10.0)):
            self.conn.mav.command_long_send(1, 1, m.MAV_CMD_SET_MESSAGE_INTERVAL, 0, msg_id, 1e6 / hz, 0, 0, 0, 0, 0)

    def run(self):
        while not self.stop:
            try:
                msg = self.conn.recv_match(blocking=True, timeout=0.2)
            except OSError as exc:   # SITL gone (or stopped): pymavlink reconnects on the next call
                print('sitl_check: monitor link: %s' % exc, flush=True)
                time.sleep(0.5)
                continue
            if msg is None or msg.get_srcSystem() != 1:
                continue
            t = time.monotonic()
            typ = msg.get_type()
            with self.lock:
                if typ == 'SIM_STATE':
                    lat, lon = msg.lat_int * 1e-7, msg.lon_int * 1e-7
                    if self.origin is None:
                        self.origin = (lat, lon, msg.alt)
                    n, e = ne_from_latlon(self.origin[0], self.origin[1], lat, lon)
                    d = self.origin[2] - msg.alt
                    self.truth = {'t': t, 'n': n, 'e': e, 'd': d, 'vn': msg.vn, 've': msg.ve, 'vd': msg.vd,
                                  'roll': msg.roll, 'pitch': msg.pitch, 'yaw': msg.yaw}
                    self.truth_log.append((t, n, e, d))
                elif typ == 'SERVO_OUTPUT_RAW':
                    self.servo = (t, [getattr(msg, 'servo%d_raw' % k) for k in range(1, 9)])
                elif typ == 'PARAM_VALUE':
                    self.params[msg.param_id] = (t, msg.param_value)
                elif typ == 'HEARTBEAT' and msg.get_srcComponent() == 1:
                    self.heartbeat = (t, msg.custom_mode, bool(msg.base_mode & 128))

    def read_params(self, names, timeout=10.0):
        """{name: value}, each read fresh (PARAM_REQUEST_READ, re-sent every 0.5 s)."""
        t0 = time.monotonic()
        out = {}
        while len(out) < len(names):
            if time.monotonic() - t0 > timeout:
                raise TimeoutError('no PARAM_VALUE for %s' % ', '.join(sorted(set(names) - set(out))))
            for n in names:
                if n not in out:
                    self.conn.mav.param_request_read_send(1, 1, n.encode(), -1)
            end = time.monotonic() + 0.5
            while time.monotonic() < end and len(out) < len(names):
                with self.lock:
                    for n in names:
                        v = self.params.get(n)
                        if v is not None and v[0] >= t0:
                            out[n] = v[1]
                time.sleep(0.02)
        return out

    def get_truth(self):
        with self.lock:
            return dict(self.truth) if self.truth else None


class DvlEmulator(threading.Thread):
    """A DVL-A50 on TCP serving velocity reports at 8 Hz from the SITL truth (body frame)."""

    def __init__(self, monitor, seabed_depth_m=30.0):
        super().__init__(daemon=True)
        self.monitor = monitor
        self.seabed = seabed_depth_m
        self.server = socket.socket()
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind(('127.0.0.1', 0))
        self.server.listen(2)
        self.server.settimeout(0.2)
        self.port = self.server.getsockname()[1]
        self.stop = False
        self.reports = 0

    def run(self):
        while not self.stop:
            try:
                client, _ = self.server.accept()
            except socket.timeout:
                continue
            last = int(time.time() * 1e6)
            try:
                while not self.stop:
                    time.sleep(0.125)
                    tr = self.monitor.get_truth()
                    if tr is None or time.monotonic() - tr['t'] > 1.0:
                        continue   # SITL stopped: no report, as a DVL without power
                    vx, vy, vz = ned_to_body(tr['vn'], tr['ve'], tr['vd'], tr['roll'], tr['pitch'], tr['yaw'])
                    now = int(time.time() * 1e6)
                    client.sendall(dvl_velocity_report(vx, vy, vz, self.seabed - tr['d'], now, last).encode())
                    last = now
                    self.reports += 1
            except OSError:
                pass
            finally:
                client.close()


class Check:
    """Results: named checks with pass/fail and the measured numbers."""

    def __init__(self):
        self.items = []
        self.numbers = {}

    def check(self, name, ok, detail=''):
        self.items.append((name, bool(ok), detail))
        print('sitl_check: %s %s%s' % ('PASS' if ok else 'FAIL', name, ': ' + detail if detail else ''), flush=True)
        return ok

    def number(self, name, value):
        self.numbers[name] = value
        print('sitl_check: %s = %s' % (name, value), flush=True)


class Flight:
    """The ROS side: the topics of vehicle.launch and the operator's commands."""

    def __init__(self):
        import rospy
        from hrov_msgs.msg import Alert, AutopilotStatus, NavState, OperationalMode, TaskStatus
        self.rospy = rospy
        rospy.init_node('sitl_check', anonymous=True, disable_signals=True)
        self.status = self.nav = self.task = self.mode = None
        self.alerts = []
        self.unexpected = []
        self.fault_alerts = []   # issue 19's fault detections (report-only on the vehicle), answered
        self.auto_answer = True
        self.lock = threading.Lock()
        rospy.Subscriber('/hrov/vehicle/autopilot', AutopilotStatus, lambda m: setattr(self, 'status', m))
        rospy.Subscriber('/hrov/nav/state', NavState, lambda m: setattr(self, 'nav', m))
        rospy.Subscriber('/hrov/control/task_status', TaskStatus, lambda m: setattr(self, 'task', m))
        rospy.Subscriber('/hrov/mode', OperationalMode, lambda m: setattr(self, 'mode', m))
        rospy.Subscriber('/hrov/alerts', Alert, self._alert)
        from hrov_msgs.msg import AlertResponse, ModeRequest, Waypoint
        self.AlertResponse, self.ModeRequest, self.Waypoint = AlertResponse, ModeRequest, Waypoint
        self.mode_pub = rospy.Publisher('/hrov/mode_request', ModeRequest, queue_size=2, latch=True)
        self.wp_pub = rospy.Publisher('/hrov/control/waypoint', Waypoint, queue_size=2, latch=True)
        self.answer_pub = rospy.Publisher('/hrov/alert_response', AlertResponse, queue_size=5)
        self.request_id = 0

    def _alert(self, a):
        with self.lock:
            self.alerts.append((time.monotonic(), a))
        if self.auto_answer and a.text.startswith('vehicle:') and a.options:
            # Not provoked (e.g. SITL late on a loaded machine): answered once the heartbeat is
            # back (the node keeps the hold while it is lost), and counted.
            self.unexpected.append(a.text)
            threading.Thread(target=self._answer_when_alive, args=(a,), daemon=True).start()
        elif self.auto_answer and a.text.startswith('fault:') and a.options:
            # A fault detection of the navigation (vehicle.launch: report only, the sensor is still
            # used). The operator here is this checker: it answers "continue", and the alerts are
            # counted and listed in the summary, not failed on (the detectors' thresholds come
            # from the simulator's sensor models).
            self.fault_alerts.append(a.text)
            self.answer(a, 'continue' if 'continue' in a.options else a.options[0])

    def _answer_when_alive(self, a):
        try:
            wait_for(lambda: self.status is not None and self.status.heartbeat_alive, 30, 'heartbeat')
        except TimeoutError:
            return
        self.answer(a)

    def alerts_since(self, t0, text=''):
        with self.lock:
            return [a for t, a in self.alerts if t >= t0 and text in a.text]

    def answer(self, alert, option='continue'):
        r = self.AlertResponse()
        r.header.stamp = self.rospy.Time.now()
        r.alert_id, r.option = alert.id, option
        self.answer_pub.publish(r)

    def request_mode(self, value):
        self.request_id += 1
        m = self.ModeRequest()
        m.header.stamp = self.rospy.Time.now()
        m.request_id, m.mode = self.request_id, value
        self.mode_pub.publish(m)
        wait_for(lambda: self.mode is not None and self.mode.mode == value, 20, 'mode %d' % value)

    def waypoint(self, name, north, east, depth, speed=0.3, radius=0.5):
        w = self.Waypoint()
        w.header.stamp = self.rospy.Time.now()
        w.header.frame_id = 'map_ned'
        w.name, w.north, w.east, w.depth, w.speed, w.radius = name, north, east, depth, speed, radius
        self.wp_pub.publish(w)

    def arm(self, on, timeout=90.0):
        from std_srvs.srv import SetBool
        self.rospy.wait_for_service('/ardusub/arm', 20)
        call = self.rospy.ServiceProxy('/ardusub/arm', SetBool)
        end = time.monotonic() + timeout
        last = ''
        while time.monotonic() < end:
            res = call(on)
            last = res.message
            if res.success:
                try:
                    wait_for(lambda: self.status is not None and self.status.armed == on, 5.0, 'armed=%s' % on)
                    return True
                except TimeoutError:
                    pass   # ArduSub refused (pre-arm checks): its STATUSTEXT is in the SITL log; retry
            time.sleep(1.0)
        raise TimeoutError('could not %s within %.0f s (last answer: %s)' % ('arm' if on else 'disarm', timeout, last))


def fly(args, procs, res):
    binary, defaults = resolve_sitl(args.sitl, args.defaults)
    res.number('sitl_binary', binary)
    env = dict(os.environ)
    env['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % free_port()
    os.environ['ROS_MASTER_URI'] = env['ROS_MASTER_URI']
    home = ','.join('%g' % v for v in HOME)
    t0 = time.monotonic()
    procs.start('sitl', [binary, '--model', 'vectored_6dof', '-I0', '-w', '--defaults', defaults, '--home', home])

    def port_open(port):
        with socket.socket() as s:
            s.settimeout(0.2)
            return s.connect_ex(('127.0.0.1', port)) == 0
    wait_for(lambda: procs.procs['sitl'].poll() is not None or port_open(SITL_PORT), 60, 'SITL on TCP 5760')
    if procs.procs['sitl'].poll() is not None:
        raise RuntimeError('SITL exited with %s: %s' % (procs.procs['sitl'].returncode, procs.log_text('sitl')[-2000:]))
    res.number('sitl_start_s', round(time.monotonic() - t0, 1))
    procs.start('roscore', ['roscore', '-p', env['ROS_MASTER_URI'].rsplit(':', 1)[1]], env=env)
    import rosgraph
    wait_for(lambda: rosgraph.is_master_online(env['ROS_MASTER_URI']), 30, 'the ROS master')
    monitor = Monitor(MONITOR_PORT)
    monitor.start()
    dvl = DvlEmulator(monitor)
    dvl.start()
    state_file = os.path.join(procs.run_dir, 'ardusub_params.txt')
    launch_args = ['mavlink_url:=tcp:127.0.0.1:%d' % SITL_PORT, 'dvl_host:=127.0.0.1', 'dvl_port:=%d' % dvl.port,
                   'state_file:=' + state_file, 'logbook:=' + os.path.join(procs.run_dir, 'logbook.txt'),
                   'water_density:=1025.0']
    flight = Flight()
    servo_fn = ['SERVO%d_FUNCTION' % k for k in range(1, 9)]

    def launch(run):
        flight.status = None
        t = time.monotonic()
        procs.start('vehicle%d' % run, ['roslaunch', '--wait', 'hrov_ardusub', 'vehicle.launch'] + launch_args, env=env)
        wait_for(lambda: flight.status is not None and flight.status.passthrough in ('active', 'failed'), 90,
                 'passthrough switch (run %d)' % run)
        if flight.status.passthrough == 'failed':
            raise RuntimeError('passthrough refused: %s' % flight.status.neutral_reason)
        wait_for(lambda: flight.status.flight_mode_confirmed, 20, 'flight mode %s' % flight.status.flight_mode_wanted)
        return time.monotonic() - t

    # ---- run 1: the flight, with the operator console attached (live, offscreen when there is
    # no display) for the whole of it; its logbook goes to the run folder
    res.number('switch_confirmed_s', round(launch(1), 1))
    console_env = dict(env)
    if not console_env.get('DISPLAY'):
        console_env['QT_QPA_PLATFORM'] = 'offscreen'
    console_dir = os.path.join(procs.run_dir, 'console')
    os.makedirs(console_dir, exist_ok=True)
    procs.start('console', ['rosrun', 'hrov_operator', 'console', '--run-dir', console_dir], env=console_env)
    monitor.request_intervals()
    wait_for(monitor.get_truth, 20, 'SIM_STATE from SITL')
    wait_for(lambda: monitor.heartbeat, 5, 'a heartbeat on the monitor link')
    fns = monitor.read_params(servo_fn)
    res.check('passthrough set in ArduSub', all(fns[n] == 1 for n in servo_fn), str([int(fns[n]) for n in servo_fn]))
    res.check('flight mode', flight.status.flight_mode == 'MANUAL' and monitor.heartbeat[1] == 19,
              'node %s, SITL heartbeat custom_mode %d' % (flight.status.flight_mode, monitor.heartbeat[1]))
    wait_for(lambda: flight.nav is not None, 30, '/hrov/nav/state')
    flight.request_mode(3)   # AUV-T
    t = time.monotonic()
    flight.arm(True)
    res.number('arm_s', round(time.monotonic() - t, 1))
    tr0 = monitor.get_truth()
    n0, e0 = flight.nav.north, flight.nav.east
    depth_ref = args.depth

    def leg(name, north, east, timeout):
        t = time.monotonic()
        flight.waypoint(name, north, east, depth_ref)
        wait_for(lambda: flight.task is not None and flight.task.name == name and flight.task.state == 3, timeout,
                 'waypoint %s done' % name, poll=0.1)
        dt = time.monotonic() - t
        tr = monitor.get_truth()
        err_truth = math.hypot(tr['n'] - tr0['n'] - (north - n0), tr['e'] - tr0['e'] - (east - e0))
        err_nav = math.hypot(flight.nav.north - north, flight.nav.east - east)
        return dt, err_truth, err_nav, tr

    dt, et, en, tr = leg('descend', n0, e0, args.leg_timeout)
    res.number('descend_to_%.1f_m_s' % depth_ref, round(dt, 1))
    # Depth hold, from the truth, while a task runs (a finished task has no references): over
    # the second leg, after a whole leg at depth (the descent ends when the stack is within
    # control.yaml's depth_tolerance_m, 0.5 m, so the first leg still has its tail); both legs
    # are reported too.
    t_both = time.monotonic()
    t_hold = None
    for k, (dn, de) in enumerate(((args.leg, 0.0), (args.leg, args.leg)), 1):
        t_leg = time.monotonic()
        t_hold = t_leg if k == 2 else t_hold
        dt, et, en, tr = leg('wp%d' % k, n0 + dn, e0 + de, args.leg_timeout)
        with monitor.lock:
            ds = [abs(d - tr0['d'] - depth_ref) for t, n, e, d in monitor.truth_log if t >= t_leg]
        res.number('wp%d_time_s' % k, round(dt, 1))
        res.number('wp%d_error_truth_m' % k, round(et, 3))
        res.number('wp%d_error_nav_m' % k, round(en, 3))
        res.number('wp%d_depth_max_abs_error_m' % k, round(max(ds), 3))
        # The stack's depth (pressure, calibrated at the start) against SITL's true depth change.
        res.number('wp%d_nav_depth_minus_truth_m' % k, round(flight.nav.depth - (tr['d'] - tr0['d']), 3))
        if k == 2:
            # A second console's picture of the vehicle at depth, mid-mission.
            png = os.path.join(procs.run_dir, 'console_sitl.png')
            shot = subprocess.run(['rosrun', 'hrov_operator', 'console', '--screenshot', png, '--wait', '3'],
                                  env=console_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  universal_newlines=True, timeout=120)
            res.check('console screenshot', shot.returncode == 0 and os.path.isfile(png) and
                      os.path.getsize(png) > 10000, '%s (exit %d) %s' % (png, shot.returncode, shot.stdout[-300:]))
        res.check('waypoint %d' % k, et <= args.wp_tol, 'true horizontal error %.2f m at done (tolerance %.2f m)' % (et, args.wp_tol))
    with monitor.lock:
        both = [d - tr0['d'] - depth_ref for t, n, e, d in monitor.truth_log if t >= t_both]
        ds = [d - tr0['d'] - depth_ref for t, n, e, d in monitor.truth_log if t >= t_hold]
    res.number('depth_both_legs_mean_rms_maxabs_m', [round(sum(both) / len(both), 3),
                                                   round(math.sqrt(sum(x * x for x in both) / len(both)), 3),
                                                   round(max(abs(x) for x in both), 3)])
    hold_s = time.monotonic() - t_hold
    res.number('depth_hold_window_s', round(hold_s, 1))
    res.number('depth_hold_mean_m', round(sum(ds) / len(ds), 3))
    res.number('depth_hold_rms_m', round(math.sqrt(sum(x * x for x in ds) / len(ds)), 3))
    res.number('depth_hold_max_abs_m', round(max(abs(x) for x in ds), 3))
    res.check('depth hold', max(abs(x) for x in ds) <= args.depth_tol, 'max |error| %.3f m over %.0f s (tolerance %.2f m)'
              % (max(abs(x) for x in ds), hold_s, args.depth_tol))
    # ROV and back
    t = time.monotonic()
    flight.request_mode(4)   # ROV-T
    tr_a = monitor.get_truth()
    wait_for(lambda: time.monotonic() - t >= 10.0, 15, 'ROV window', poll=0.2)
    tr_b = monitor.get_truth()
    flight.request_mode(3)
    res.number('rov_10s_drift_m', round(math.hypot(tr_b['n'] - tr_a['n'], tr_b['e'] - tr_a['e']), 3))
    res.number('rov_10s_depth_change_m', round(tr_b['d'] - tr_a['d'], 3))
    res.check('ROV-T and back', flight.mode.mode == 3, 'mode %d' % flight.mode.mode)
    # Heartbeat loss: drive back towards the start, stop SITL for 4 s.
    flight.waypoint('back', n0, e0, depth_ref)
    wait_for(lambda: flight.status.neutral_reason == '' and any(abs(p - 1500) > 1 for p in flight.status.pwm_us), 20,
             'live outputs')
    flight.auto_answer = False
    last_hb = monitor.heartbeat[0]
    t_stop = time.monotonic()
    os.killpg(procs.procs['sitl'].pid, signal.SIGSTOP)
    try:
        alert = wait_for(lambda: flight.alerts_since(t_stop, 'heartbeat'), 8, 'the heartbeat alert')[0]
        t_alert = time.monotonic() - t_stop
        t_alert_hb = time.monotonic() - last_hb
        neutral = wait_for(lambda: flight.status.neutral_reason == 'autopilot heartbeat lost' and
                           all(p == 1500 for p in flight.status.pwm_us), 3, 'neutral outputs')
        st = flight.status
    finally:
        t_cont = time.monotonic()
        os.killpg(procs.procs['sitl'].pid, signal.SIGCONT)
    res.number('heartbeat_alert_after_sigstop_s', round(t_alert, 2))
    res.number('heartbeat_alert_after_last_heartbeat_s', round(t_alert_hb, 2))
    res.check('heartbeat loss: alert and neutral', neutral and alert.stops_vehicle and not st.heartbeat_alive,
              'alert "%s" %.2f s after the last heartbeat' % (alert.text, t_alert_hb))
    # After SITL resumes: the held outputs reach ArduSub as 1500 until the operator answers.
    servo = wait_for(lambda: monitor.servo and monitor.servo[0] > t_cont + 1.0 and monitor.servo, 15, 'servo outputs')
    res.check('held neutral at ArduSub after the loss', all(p == 1500 for p in servo[1]), str(servo[1]))
    wait_for(lambda: flight.status.heartbeat_alive, 10, 'heartbeat back')
    flight.answer(alert)
    flight.auto_answer = True
    wait_for(lambda: flight.status.neutral_reason == '', 10, 'outputs live after the answer')
    dt, et, en, tr = leg('back', n0, e0, args.leg_timeout)
    res.number('back_time_s', round(dt, 1))
    res.number('back_error_truth_m', round(et, 3))
    # Any other alert from the vehicle interface during the flight (e.g. SITL late on a loaded machine).
    res.number('fault_alerts_answered_continue', len(flight.fault_alerts))
    for text in flight.fault_alerts:
        res.number('fault_alert', text)
    res.number('unprovoked_vehicle_alerts', len(flight.unexpected))
    res.check('no unprovoked vehicle alert', not flight.unexpected, '; '.join(flight.unexpected))
    flight.arm(False)
    res.check('disarmed', not flight.status.armed)
    # The console stayed up through the flight and saw it: the mode changes in its logbook.
    alive = procs.procs['console'].poll() is None
    procs.stop('console', signal.SIGINT, 20)
    book = os.path.join(console_dir, 'console_logbook.txt')
    text = open(book).read() if os.path.isfile(book) else ''
    res.check('console attached through the flight', alive and 'ROV-T' in text and 'AUV-T' in text,
              'alive %s; %s: %d lines' % (alive, book, text.count('\n')))
    # ---- normal exit: parameters restored
    rc = procs.stop('vehicle1', signal.SIGINT, 40)
    fns = monitor.read_params(servo_fn)
    res.check('restore after normal exit', all(fns[n] == 32 + k for k, n in enumerate(servo_fn, 1)) and
              not os.path.exists(state_file), 'roslaunch rc %s, %s' % (rc, [int(fns[n]) for n in servo_fn]))
    # ---- run 2 killed, run 3 restores from the state file
    launch(2)
    import rosnode
    import xmlrpc.client
    uri = rosnode.get_api_uri(rosgraph.Master('/sitl_check'), '/ardusub')
    pid = xmlrpc.client.ServerProxy(uri).getPid('/sitl_check')[2]
    os.kill(pid, signal.SIGKILL)
    procs.stop('vehicle2', signal.SIGINT, 40)   # required="true": roslaunch ends the rest
    fns = monitor.read_params(servo_fn)
    res.check('kill leaves passthrough and the state file', all(fns[n] == 1 for n in servo_fn) and os.path.exists(state_file),
              str([int(fns[n]) for n in servo_fn]))
    launch(3)
    rc = procs.stop('vehicle3', signal.SIGINT, 40)
    fns = monitor.read_params(servo_fn)
    res.check('restore after a kill (next run)', all(fns[n] == 32 + k for k, n in enumerate(servo_fn, 1)) and
              not os.path.exists(state_file), 'roslaunch rc %s, %s' % (rc, [int(fns[n]) for n in servo_fn]))
    res.number('dvl_reports_served', dvl.reports)
    res.number('total_s', round(time.monotonic() - t0, 1))
    monitor.stop = dvl.stop = True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('sitl', help='ArduPilot tree (with build/sitl/bin/ardusub) or the ardusub binary')
    ap.add_argument('--defaults', help='SITL defaults (default TREE/Tools/autotest/default_params/sub-6dof.parm)')
    ap.add_argument('--run-dir', default='', help='where logs and the summary go (default a new /tmp dir)')
    ap.add_argument('--depth', type=float, default=2.0, help='depth to hold, m (0.5..20)')
    ap.add_argument('--leg', type=float, default=5.0, help='waypoint leg length, m (1..50)')
    ap.add_argument('--leg-timeout', type=float, default=180.0, help='per waypoint, s (10..1800)')
    ap.add_argument('--wp-tol', type=float, default=1.0, help='true waypoint error allowed, m (0.1..10)')
    ap.add_argument('--depth-tol', type=float, default=0.3, help='depth hold error allowed, m (0.05..5)')
    args = ap.parse_args(argv)
    for name, lo, hi in (('depth', 0.5, 20), ('leg', 1, 50), ('leg_timeout', 10, 1800),
                         ('wp_tol', 0.1, 10), ('depth_tol', 0.05, 5)):
        v = getattr(args, name)
        if not (math.isfinite(v) and lo <= v <= hi):
            ap.error('--%s = %r is outside [%g, %g]' % (name.replace('_', '-'), v, lo, hi))
    run_dir = args.run_dir or '/tmp/sitl_check_%d' % os.getpid()
    os.makedirs(run_dir, exist_ok=True)
    procs = Procs(run_dir)
    res = Check()
    rc = 0
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(3))
    try:
        fly(args, procs, res)
    except Exception as exc:  # noqa: BLE001 - any failure of the rig is reported, then everything ended
        import traceback
        traceback.print_exc()
        res.check('rig', False, '%s: %s' % (type(exc).__name__, exc))
        rc = 2
    finally:
        procs.stop_all()
    failed = [n for n, ok, _ in res.items if not ok]
    with open(os.path.join(run_dir, 'summary.json'), 'w') as f:
        json.dump({'checks': [{'name': n, 'ok': ok, 'detail': d} for n, ok, d in res.items], 'numbers': res.numbers},
                  f, indent=1)
    print('sitl_check: %d checks, %d failed%s; logs in %s' % (len(res.items), len(failed),
                                                          ' (%s)' % ', '.join(failed) if failed else '', run_dir))
    return rc or (1 if failed else 0)


if __name__ == '__main__':
    sys.exit(main())
