"""Child processes of run_scenario and campaign, and their teardown on every exit path.

roslaunch starts every node (and the master) in a session of its own (os.setsid), so killing
roslaunch's process group does not reach them. Each run therefore marks its whole process
tree with an environment variable, HROV_RUN_IDS (the ids of every enclosing run, ':'
separated, inherited by every descendant), and the teardown ends every process still
carrying its id: SIGINT to roslaunch first (it stops the nodes, the recorder closes the bag),
then SIGTERM and SIGKILL to whatever remains, each wait bounded.

install_signal_handlers() turns SIGINT, SIGTERM and SIGHUP into a Terminated exception in the
main thread, so `timeout`, Ctrl-C, a closed terminal and an exception all take the same
`finally` path.
"""
import os
import signal
import subprocess
import threading
import time
import uuid

ENV_VAR = 'HROV_RUN_IDS'


class Terminated(Exception):
    """A terminating signal arrived; exit status 128 + signum."""

    def __init__(self, signum):
        super().__init__('terminated by %s' % signal.Signals(signum).name)
        self.signum = signum


def _raise(signum, _frame):
    raise Terminated(signum)


def install_signal_handlers():
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, _raise)


def ignore_signals():
    """While tearing down: a second Ctrl-C must not cut the teardown short."""
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, signal.SIG_IGN)


def new_run_env(env=None):
    """A copy of env (default os.environ) marked with a new run id; returns (id, env)."""
    env = dict(os.environ if env is None else env)
    rid = uuid.uuid4().hex[:12]
    env[ENV_VAR] = ':'.join(x for x in (env.get(ENV_VAR, ''), rid) if x)
    return rid, env


def processes_of(run_id):
    """PIDs of the live processes (not zombies) whose environment carries run_id."""
    pids = []
    me = os.getpid()
    for d in os.listdir('/proc'):
        if not d.isdigit() or int(d) == me:
            continue
        try:
            with open('/proc/%s/environ' % d, 'rb') as f:
                env = f.read()
            with open('/proc/%s/stat' % d, 'rb') as f:
                state = f.read().rsplit(b')', 1)[1].split()[0]
        except OSError:  # gone, or another user's
            continue
        if state == b'Z':
            continue
        for kv in env.split(b'\0'):
            if kv.startswith(ENV_VAR.encode() + b'=') and run_id.encode() in kv.split(b'=', 1)[1].split(b':'):
                pids.append(int(d))
                break
    return pids


def _signal_all(pids, sig):
    for p in pids:
        try:
            os.kill(p, sig)
        except OSError:
            pass


def sweep(run_id, term_wait_s=5.0, kill_wait_s=5.0):
    """Ends every process of run_id: SIGTERM, then SIGKILL after term_wait_s. Returns the
    number of processes that were still alive, and raises RuntimeError if some survive."""
    pids = processes_of(run_id)
    found = len(pids)
    for sig, wait_s in ((signal.SIGTERM, term_wait_s), (signal.SIGKILL, kill_wait_s)):
        if not pids:
            break
        _signal_all(pids, sig)
        deadline = time.monotonic() + wait_s
        while pids and time.monotonic() < deadline:
            time.sleep(0.05)
            pids = processes_of(run_id)
    if pids:
        raise RuntimeError('processes %s of run %s survived SIGKILL' % (pids, run_id))
    return found


def stop_process(proc, grace_s, first=signal.SIGINT):
    """Sends `first` to proc's process group (it was started in a session of its own) and
    waits up to grace_s; then SIGKILL. Returns its exit status."""
    if proc.poll() is not None:
        return proc.returncode
    try:
        os.killpg(proc.pid, first)
    except OSError:
        pass
    try:
        return proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except OSError:
            pass
        return proc.wait(timeout=10)


class Children:
    """The child processes of a campaign (thread-safe): started in sessions of their own,
    all stopped together by stop_all(); none is started once stopping has begun."""

    def __init__(self):
        self._lock = threading.Lock()
        self._procs = []
        self._stopping = False

    def popen(self, cmd, **kw):
        with self._lock:
            if self._stopping:
                raise Terminated(signal.SIGTERM)
            p = subprocess.Popen(cmd, start_new_session=True, **kw)
            self._procs.append(p)
            return p

    def stopping(self):
        """Whether stop_all() has begun (a child that ended then was stopped, not finished)."""
        with self._lock:
            return self._stopping

    def stop_all(self, grace_s):
        with self._lock:
            self._stopping = True
            procs = list(self._procs)
        for p in procs:  # each tears its own run down
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except OSError:
                    pass
        deadline = time.monotonic() + grace_s
        for p in procs:
            stop_process(p, max(0.1, deadline - time.monotonic()), first=signal.SIGTERM)
