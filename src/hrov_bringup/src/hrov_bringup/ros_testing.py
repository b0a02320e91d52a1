"""Helpers for tests (and the SITL, rosbag-replay and Slurm harnesses) that run ROS nodes against
a private roscore on a free port (so that concurrent test runs and scenarios never share a
master), with bounded waits on conditions: one copy of free_port, wait_for / wait_value and
wait_master for every test of the stack."""
import contextlib
import os
import signal
import socket
import subprocess
import time
import xmlrpc.client


def free_port(kind=socket.SOCK_STREAM):
    """A port nobody listens on now (TCP by default; socket.SOCK_DGRAM for UDP)."""
    s = socket.socket(socket.AF_INET, kind)
    s.bind(('127.0.0.1', 0))
    p = s.getsockname()[1]
    s.close()
    return p


class WaitTimeout(AssertionError, TimeoutError):
    """A wait that ran out of time: an AssertionError for pytest, a TimeoutError for scripts."""


def wait_value(cond, timeout, what, poll=0.02, check=None, details=None):
    """Polls `cond` until it returns a truthy value, which is returned. `check()`, if given, runs
    before each poll and may raise (a process that must stay up has exited). After `timeout`
    seconds: WaitTimeout naming `what`, followed by `details()` if given (logs)."""
    deadline = time.monotonic() + timeout
    while True:
        if check is not None:
            check()
        v = cond()
        if v:
            return v
        if time.monotonic() >= deadline:
            msg = 'timed out after %.1f s waiting for %s' % (timeout, what)
            if details is not None:
                msg += '\n' + str(details())
            raise WaitTimeout(msg)
        time.sleep(poll)  # polling interval of the condition


def wait_for(cond, timeout, what, **kwargs):
    """wait_value(cond, timeout, what, ...) returning the seconds waited."""
    t0 = time.monotonic()
    wait_value(cond, timeout, what, **kwargs)
    return time.monotonic() - t0


def wait_master(uri, timeout=30.0, proc=None):
    """Waits until the ROS master at `uri` answers; returns an XML-RPC proxy to it. `proc`: the
    master's process, whose exit ends the wait at once."""
    proxy = xmlrpc.client.ServerProxy(uri)

    def up():
        try:
            return proxy.getSystemState('/ros_testing')[0] == 1
        except (OSError, xmlrpc.client.Error):
            return False

    def alive():
        if proc is not None and proc.poll() is not None:
            raise AssertionError('the ROS master %s exited (status %s)' % (uri, proc.returncode))
    wait_value(up, timeout, 'the ROS master at ' + uri, poll=0.1, check=alive)
    return proxy


def stop_process(p, timeout=20):
    """SIGINT to the process group of `p` (started with start_new_session=True), then SIGKILL."""
    os.killpg(p.pid, signal.SIGINT)
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()


@contextlib.contextmanager
def private_master(log_dir):
    """Starts roscore on a free port; yields the environment to run nodes against it."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port, ROS_LOG_DIR=str(log_dir),
               PATH='/usr/bin:' + os.environ.get('PATH', ''))
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        wait_master(env['ROS_MASTER_URI'], 30, core)
        yield env
    finally:
        stop_process(core)
