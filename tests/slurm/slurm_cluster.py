"""A private single-node Slurm cluster on loopback for the tests (issue 20): munged with a
temporary key and socket, slurmctld and slurmd in the foreground (-D) with a temporary
slurm.conf (its own ports, proctrack/linuxproc, task/none, no cgroups, MinJobAge 4 s so that
finished jobs leave the queue quickly), all under one directory. Run as root, as CI is.

    with SlurmCluster(tmpdir) as c:
        subprocess.run(['sbatch', ...], env=c.env())

Every exit path (the with block, an exception, the test failing) stops the daemons; when a
daemon does not come up, SlurmStartError carries the end of its own log.
"""
import os
import shutil
import signal
import subprocess
import time

from hrov_bringup import ros_testing

NODE = 'hrovnode'


class SlurmStartError(RuntimeError):
    pass


def _tail(path, n=25):
    try:
        with open(path, errors='replace') as f:
            return ''.join(f.readlines()[-n:])
    except OSError:
        return '(no log %s)' % path


class SlurmCluster:
    def __init__(self, root, cpus=None):
        self.root = os.path.abspath(root)
        self.cpus = cpus or os.cpu_count() or 1
        self.procs = []
        self.conf = os.path.join(self.root, 'slurm.conf')
        self.munge_dir = os.path.join(self.root, 'munge')
        self.socket = os.path.join(self.munge_dir, 'munge.socket')

    def env(self, base=None):
        e = dict(os.environ if base is None else base)
        e['SLURM_CONF'] = self.conf
        return e

    def _spawn(self, name, cmd, log):
        out = open(os.path.join(self.root, name + '.out'), 'w')
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=self.env(), start_new_session=True)
        self.procs.append((name, p, log))
        return p

    def _wait(self, what, cond, timeout):
        def alive():
            for name, p, log in self.procs:
                if p.poll() is not None:
                    raise SlurmStartError('%s exited with %s while waiting for %s; its log:\n%s\n%s' % (
                        name, p.returncode, what, _tail(log), _tail(os.path.join(self.root, name + '.out'))))
        try:
            ros_testing.wait_value(cond, timeout, what, poll=0.2, check=alive)
        except ros_testing.WaitTimeout as exc:
            raise SlurmStartError('%s; logs:\n%s' % (exc, '\n'.join('--- %s\n%s' % (n, _tail(l))
                                                                     for n, _, l in self.procs)))

    def start(self, timeout=60.0):
        for exe in ('munged', 'slurmctld', 'slurmd', 'sbatch', 'sinfo'):
            if shutil.which(exe) is None and not os.path.exists('/usr/sbin/' + exe):
                raise SlurmStartError('%s is not installed (scripts/setup.sh installs slurmctld, slurmd, '
                                      'slurm-client and munge)' % exe)
        os.makedirs(self.munge_dir, mode=0o755, exist_ok=True)
        os.chmod(self.root, 0o755)
        os.chmod(self.munge_dir, 0o755)  # munged: socket dir 0755, seed dir not group-writable
        key = os.path.join(self.munge_dir, 'munge.key')
        with open(key, 'wb') as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o600)
        mlog = os.path.join(self.munge_dir, 'munged.log')
        self._spawn('munged', ['/usr/sbin/munged', '-F', '--force', '--socket=' + self.socket, '--key-file=' + key,
                               '--pid-file=' + os.path.join(self.munge_dir, 'munged.pid'), '--log-file=' + mlog,
                               '--seed-file=' + os.path.join(self.munge_dir, 'munged.seed')], mlog)
        self._wait('the munge socket', lambda: os.path.exists(self.socket), timeout)
        for d in ('state', 'spool'):
            os.makedirs(os.path.join(self.root, d), exist_ok=True)
        r = self.root
        conf = {
            'ClusterName': 'hrovtest', 'SlurmctldHost': 'localhost(127.0.0.1)',
            'SlurmctldPort': ros_testing.free_port(), 'SlurmdPort': ros_testing.free_port(),
            'AuthType': 'auth/munge', 'CredType': 'cred/munge', 'AuthInfo': 'socket=' + self.socket,
            'ProctrackType': 'proctrack/linuxproc', 'TaskPlugin': 'task/none',
            'SelectType': 'select/cons_tres', 'SelectTypeParameters': 'CR_Core',
            'SchedulerType': 'sched/backfill', 'MpiDefault': 'none',
            'StateSaveLocation': r + '/state', 'SlurmdSpoolDir': r + '/spool',
            'SlurmctldPidFile': r + '/slurmctld.pid', 'SlurmdPidFile': r + '/slurmd.pid',
            'SlurmctldLogFile': r + '/slurmctld.log', 'SlurmdLogFile': r + '/slurmd.log',
            'SlurmUser': 'root', 'SlurmdUser': 'root', 'MinJobAge': 4, 'ReturnToService': 2, 'KillWait': 10,
            'JobCompType': 'jobcomp/none', 'AccountingStorageType': 'accounting_storage/none',
            'JobAcctGatherType': 'jobacct_gather/none',
        }
        with open(self.conf, 'w') as f:
            for k, v in conf.items():
                f.write('%s=%s\n' % (k, v))
            f.write('NodeName=%s NodeAddr=127.0.0.1 CPUs=%d State=UNKNOWN\n' % (NODE, self.cpus))
            f.write('PartitionName=hrov Nodes=%s Default=YES MaxTime=INFINITE State=UP\n' % NODE)
        self._spawn('slurmctld', ['/usr/sbin/slurmctld', '-D', '-i', '-f', self.conf], r + '/slurmctld.log')
        self._spawn('slurmd', ['/usr/sbin/slurmd', '-D', '-N', NODE, '-f', self.conf], r + '/slurmd.log')
        self._wait('the node to be idle (sinfo)', self._idle, timeout)
        return self

    def _idle(self):
        p = subprocess.run(['sinfo', '-h', '-n', NODE, '-o', '%T'], env=self.env(), stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, universal_newlines=True, timeout=20)
        return p.returncode == 0 and p.stdout.strip() == 'idle'

    def queue(self):
        p = subprocess.run(['squeue', '-h', '-r', '-o', '%i %T'], env=self.env(), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=20)
        if p.returncode != 0:
            raise RuntimeError('squeue: %s' % p.stderr.strip())
        return [line.split() for line in p.stdout.splitlines() if line.strip()]

    def stop(self):
        for name, p, _ in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        for name, p, _ in reversed(self.procs):
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=5)
        self.procs = []

    def __enter__(self):
        try:
            return self.start()
        except BaseException:
            self.stop()
            raise

    def __exit__(self, *exc):
        self.stop()
        return False
