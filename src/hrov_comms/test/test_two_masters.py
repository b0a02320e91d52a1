"""Two ROS masters joined only by the acoustic modems (thesis 7.2; launch/*_master.launch).

Starts two roscores on free ports (never 11311), the modem_emulator process (one AT-command TCP
server per modem end on 127.0.0.1), the vehicle gateway (vehicle_master.launch) on one master and
the topside gateway (topside_master.launch) on the other. Then checks both directions:
  topside /topside/cmd/waypoint  ->  vehicle /hrov/control/waypoint   (decoded, same values)
  vehicle /hrov/nav/state        ->  topside /topside/nav/state
and that nothing of the one master is visible on the other. Every process is stopped (its
process group, by pid) at the end, also on failure.

Run: /usr/bin/python3 -m pytest src/hrov_comms/test/test_two_masters.py (workspace sourced).
"""
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time

import pytest
import yaml

from hrov_bringup import ros_testing

TIMEOUT_S = 90.0  # wall seconds for each direction (frames every 3 s, slow shared machine)


class Procs:
    """Processes started by the test, each in its own process group; stopped by pid."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.procs = []

    def start(self, name, cmd, env, stdout=None):
        log = open(os.path.join(self.tmp, name + ".log"), "w")
        p = subprocess.Popen(cmd, env=env, stdout=stdout if stdout is not None else log, stderr=log,
                             start_new_session=True, text=True)
        self.procs.append((name, p, log))
        return p

    def stop_all(self):
        for name, p, log in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + 15.0
        for name, p, log in reversed(self.procs):
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait(timeout=5)
            log.close()

    def logs(self):
        out = []
        for name, p, log in self.procs:
            path = os.path.join(self.tmp, name + ".log")
            with open(path) as f:
                tail = f.read()[-1500:]
            out.append("---- %s (rc %s)\n%s" % (name, p.poll(), tail))
        return "\n".join(out)


def master_env(port, tmp, name):
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % port
    env["ROS_HOME"] = os.path.join(tmp, name)
    env["ROS_LOG_DIR"] = os.path.join(tmp, name, "log")
    env.pop("ROS_NAMESPACE", None)
    return env


def wait_master(port, proc, timeout=60.0):
    return ros_testing.wait_master("http://127.0.0.1:%d" % port, timeout, proc)


def topics(proxy):
    code, _, state = proxy.getSystemState("/test_two_masters")
    pubs = {t for t, _ in state[0]}
    subs = {t for t, _ in state[1]}
    return pubs, subs


def wait_for(pred, timeout, what, procs):
    ros_testing.wait_for(pred, timeout, what, poll=0.2, details=procs.logs)


def echo_result(p):
    """Parsed first message of a finished `rostopic echo -n 1`, or None while it runs."""
    if p.poll() is None:
        return None
    out = p.stdout.read()
    docs = [d for d in yaml.safe_load_all(out.replace("\n---", "\n---\n")) if isinstance(d, dict)]
    assert docs, "rostopic echo returned nothing: %r" % out
    return docs[0]


@pytest.fixture
def tmpdir_clean():
    d = tempfile.mkdtemp(prefix="hrov_two_masters_")
    yield d
    shutil.rmtree(d, ignore_errors=True)


def test_two_masters_link_both_directions(tmpdir_clean):
    if shutil.which("roscore", path="/usr/bin:" + os.environ.get("PATH", "")) is None:
        pytest.skip("roscore not installed")
    tmp = tmpdir_clean
    procs = Procs(tmp)
    try:
        vport, tport = ros_testing.free_port(), ros_testing.free_port()
        while tport == vport:
            tport = ros_testing.free_port()
        venv, tenv = master_env(vport, tmp, "vehicle"), master_env(tport, tmp, "topside")
        key = os.path.join(tmp, "link.key")
        subprocess.run(["rosrun", "hrov_comms", "hrov_codec", "keygen", key], env=venv, check=True,
                       capture_output=True, timeout=60)

        vcore = procs.start("roscore_vehicle", ["roscore", "-p", str(vport)], venv)
        tcore = procs.start("roscore_topside", ["roscore", "-p", str(tport)], tenv)
        vmaster = wait_master(vport, vcore)
        tmaster = wait_master(tport, tcore)

        # The emulator picks free ports and says which on its first stdout line.
        emu = procs.start("modem_emulator", ["rosrun", "hrov_comms", "modem_emulator", "--ship", "0,0,0",
                                             "--vehicle", "100,0,10"], venv, stdout=subprocess.PIPE)
        line = emu.stdout.readline()
        m = re.match(r"modem_emulator: topside 127\.0\.0\.1:(\d+) vehicle 127\.0\.0\.1:(\d+)", line)
        assert m, "unexpected emulator output %r\n%s" % (line, procs.logs())
        mtop, mveh = int(m.group(1)), int(m.group(2))

        procs.start("vehicle_launch", ["roslaunch", "--wait", "hrov_comms", "vehicle_master.launch",
                                       "modem_port:=%d" % mveh, "key_file:=" + key], venv)
        procs.start("topside_launch", ["roslaunch", "--wait", "hrov_comms", "topside_master.launch",
                                       "modem_port:=%d" % mtop, "key_file:=" + key], tenv)

        # Vehicle master: untethered (the vehicle applies acoustic commands only then), a state.
        procs.start("pub_mode", ["rostopic", "pub", "-l", "/hrov/mode", "hrov_msgs/OperationalMode",
                                 "{mode: 1, name: AUV-UNT}"], venv)
        procs.start("pub_nav", ["rostopic", "pub", "-r", "5", "/hrov/nav/state", "hrov_msgs/NavState",
                                "{north: 12.5, east: -3.25, depth: 15.0, altitude: 4.0, yaw: 0.5}"], venv)
        # Topside master: the operator's waypoint command.
        procs.start("pub_waypoint", ["rostopic", "pub", "-l", "/topside/cmd/waypoint", "hrov_msgs/Waypoint",
                                     "{name: wp1, north: 40.0, east: 10.5, depth: 12.0, speed: 0.5, radius: 2.0}"],
                    tenv)
        echo_wp = procs.start("echo_waypoint", ["rostopic", "echo", "-n", "1", "/hrov/control/waypoint"], venv,
                              stdout=subprocess.PIPE)
        echo_nav = procs.start("echo_nav", ["rostopic", "echo", "-n", "1", "/topside/nav/state"], tenv,
                               stdout=subprocess.PIPE)

        # Each gateway runs on its own master only.
        wait_for(lambda: "/hrov/control/waypoint" in topics(vmaster)[0], 60, "the vehicle gateway", procs)
        wait_for(lambda: "/topside/nav/state" in topics(tmaster)[0], 60, "the topside gateway", procs)
        assert "/topside/nav/state" not in topics(vmaster)[0]
        assert "/hrov/control/waypoint" not in topics(tmaster)[0]

        wp, nav = {}, {}

        def got_wp():
            r = echo_result(echo_wp)
            if r is not None:
                wp.update(r)
            return bool(wp)

        def got_nav():
            r = echo_result(echo_nav)
            if r is not None:
                nav.update(r)
            return bool(nav)

        wait_for(got_wp, TIMEOUT_S, "the waypoint on the vehicle master", procs)
        assert wp["north"] == pytest.approx(40.0, abs=0.01)
        assert wp["east"] == pytest.approx(10.5, abs=0.01)
        assert wp["depth"] == pytest.approx(12.0, abs=0.01)
        wait_for(got_nav, TIMEOUT_S, "the vehicle state on the topside master", procs)
        assert nav["north"] == pytest.approx(12.5, abs=0.05)
        assert nav["east"] == pytest.approx(-3.25, abs=0.05)
        assert nav["depth"] == pytest.approx(15.0, abs=0.01)
        for name, p, _ in procs.procs:
            if name.startswith(("roscore", "modem_emulator", "vehicle_launch", "topside_launch")):
                assert p.poll() is None, "%s exited early\n%s" % (name, procs.logs())
    finally:
        procs.stop_all()
    for name, p, _ in procs.procs:
        assert p.returncode is not None, name


def test_modem_emulator_refuses_bad_input(tmpdir_clean):
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:" + env.get("PATH", "")

    def run(*args):
        return subprocess.run(["rosrun", "hrov_comms", "modem_emulator"] + list(args), env=env, capture_output=True,
                              text=True, timeout=60)

    r = run("--topside-port", "70000")
    assert r.returncode == 2 and "--topside-port" in r.stderr, r.stderr
    r = run("--ship", "1,2")
    assert r.returncode == 2 and "N,E,D" in r.stderr, r.stderr
    bad = os.path.join(tmpdir_clean, "bad.yaml")
    with open(bad, "w") as f:
        f.write("modem:\n  burst_bit_rate: 8000\n  sound_sped_m_s: 1500\n")
    r = run("--config", bad)
    assert r.returncode == 1 and "sound_sped_m_s" in r.stderr, r.stderr
    with open(bad, "w") as f:
        f.write("modem:\n  packet_loss: 1.5\n")
    r = run("--config", bad)
    assert r.returncode == 1 and "packet_loss" in r.stderr, r.stderr
