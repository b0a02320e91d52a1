"""The wired link refuses a bad throttle_s (hrov_bringup/config/wired_link.yaml) at start-up,
naming the entry, its value and the bound, instead of relaying unthrottled: the map form with
'/topic' keys (rosparam loads those as global parameters, so the throttle never applied and
/topside/nav/state ran at 20 Hz), a non-finite or out-of-range period, a topic that is not
relayed. The shipped file loads. Each case starts the nodelet standalone on a private master."""
import os
import subprocess

import pytest
import yaml

from hrov_bringup import ros_testing

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SHIPPED = os.path.join(ROOT, 'src', 'hrov_bringup', 'config', 'wired_link.yaml')
UPLINK = [['/hrov/nav/state', '/topside/nav/state', 'hrov_msgs/NavState']]


@pytest.fixture(scope='module')
def master():
    port = ros_testing.free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    p = subprocess.Popen(['rosmaster', '--core', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    proxy = ros_testing.wait_master(env['ROS_MASTER_URI'], 30, p)
    yield env, proxy
    p.terminate()
    p.wait(10)


def start(master, params, name, wait_s=8.0):
    """Runs the nodelet with `params` under /NAME; (exit code or None if still running, output)."""
    env, proxy = master
    for k, v in params.items():
        proxy.setParam('/test', '/%s/%s' % (name, k), v)
    p = subprocess.Popen(['rosrun', 'nodelet', 'nodelet', 'standalone', 'hrov_comms/WiredLinkNodelet',
                          '__name:=' + name], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        out, _ = p.communicate(timeout=wait_s)
        return p.returncode, out
    except subprocess.TimeoutExpired:
        p.terminate()
        out, _ = p.communicate(timeout=10)
        return None, out


@pytest.mark.parametrize('throttle, expected', [
    ({'a': 0.5}, 'throttle_s must be a list of [topic, period_s]'),
    ([['/topside/nav/state', float('nan')]], "throttle_s[0]: period_s = nan for '/topside/nav/state' is outside (0, 3600"),
    ([['/topside/nav/state', 0.0]], "throttle_s[0]: period_s = 0.000000 for '/topside/nav/state' is outside"),
    ([['/topside/nav/state', 1e9]], "is outside (0, 3600"),
    ([['/topside/nav/state']], 'throttle_s[0] must be [topic, period_s]'),
    ([['/topside/nav/state', 0.5], ['/topside/nav/state', 1.0]], "throttle_s[1]: topic '/topside/nav/state' is throttled twice"),
    ([['/topside/nav/stat', 0.5]], "throttle_s: topic '/topside/nav/stat' is not a relayed destination topic"),
], ids=['map', 'nan', 'zero', 'huge', 'short', 'twice', 'unknown'])
def test_bad_throttle_is_refused(master, throttle, expected):
    name = 'wl_%d' % abs(hash(repr(throttle)))
    rc, out = start(master, {'uplink': UPLINK, 'throttle_s': throttle}, name)
    assert rc not in (None, 0), 'accepted throttle_s = %r:\n%s' % (throttle, out)
    assert expected in out, out


def test_shipped_config_loads(master):
    """The shipped file is accepted: the nodelet comes up and advertises every relayed topic."""
    env, proxy = master
    with open(SHIPPED) as f:
        cfg = yaml.safe_load(f)
    assert isinstance(cfg['throttle_s'], list)
    for k, v in cfg.items():
        proxy.setParam('/test', '/wl_shipped/' + k, v)
    p = subprocess.Popen(['rosrun', 'nodelet', 'nodelet', 'standalone', 'hrov_comms/WiredLinkNodelet',
                          '__name:=wl_shipped'], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wanted = {dst for _, dst, _ in cfg['downlink'] + cfg['uplink']}
    def pubs():
        return {t for t, nodes in proxy.getSystemState('/test')[2][0] if '/wl_shipped' in nodes}

    def running():
        assert p.poll() is None, 'the shipped wired_link.yaml was refused:\n' + p.communicate()[0]
    try:
        ros_testing.wait_for(lambda: wanted <= pubs(), 30, 'the relayed topics to be advertised', poll=0.1,
                             check=running, details=lambda: 'missing: %s' % sorted(wanted - pubs()))
    finally:
        p.terminate()
        out = p.communicate(timeout=10)[0]
    assert 'FATAL' not in out, out
