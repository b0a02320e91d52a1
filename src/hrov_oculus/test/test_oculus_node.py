"""The Oculus driver node end to end, against its own roscore on a free port: a small Oculus
peer of our own (TCP, loopback) answers the fire request with the three recorded M1200d pings
of test/data (ids renumbered so they keep increasing), the node is started by the shipped
oculus_perception.launch (driver and hrov_sonar's DetectionNodelet in one manager, shipped
oculus.yaml and sonar_detection_oculus.yaml): the detector reads /hrov/sonar/raw. Checked: the raw
image is in the detector's layout (mono8, 512 x 512, sonar_link) and the detector processes it;
OculusPing carries the device geometry; /diagnostics goes from OK to a named error when the
peer drops and back to OK when it returns."""
import os
import socket
import struct
import subprocess
import threading

import pytest
from hrov_bringup import ros_testing

HERE = os.path.dirname(os.path.abspath(__file__))
RECORDING = os.path.join(HERE, 'data', 'three_pings_8bit.raw')


def recorded_pings():
    data = open(RECORDING, 'rb').read()
    out, off = [], 0
    while off + 16 <= len(data):
        n = 16 + struct.unpack_from('<I', data, off + 10)[0]
        out.append(bytearray(data[off:off + n]))
        off += n
    assert len(out) == 3
    return out


class Peer:
    """Accepts one connection at a time, reads the 89-byte fire request, then sends a ping
    every 0.1 s until `drop()` or `close()`."""

    def __init__(self, port=0):
        self.pings = recorded_pings()
        self.fires = []
        self.sent = 0
        self._stop = threading.Event()
        self._drop = threading.Event()
        self.srv = socket.socket()
        self.srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.srv.bind(('127.0.0.1', port))
        self.srv.listen(2)
        self.srv.settimeout(0.2)
        self.port = self.srv.getsockname()[1]
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        pid = 1000
        while not self._stop.is_set():
            try:
                c, _ = self.srv.accept()
            except socket.timeout:
                continue
            c.settimeout(5)
            fire = b''
            while len(fire) < 89:
                chunk = c.recv(89 - len(fire))
                if not chunk:
                    break
                fire += chunk
            self.fires.append(fire)
            self._drop.clear()
            while not self._stop.is_set() and not self._drop.is_set():
                m = self.pings[pid % 3]
                struct.pack_into('<I', m, 53, pid)  # SimplePingResult (v1) ping id
                pid += 1
                try:
                    c.sendall(m)
                except OSError:
                    break
                self.sent += 1
                self._drop.wait(0.1)  # ping period of the peer
            c.close()

    def drop(self):
        self._drop.set()

    def close(self):
        self._stop.set()
        self._drop.set()
        self.thread.join(timeout=10)
        self.srv.close()


@pytest.fixture(scope='module')
def master(tmp_path_factory):
    """One private roscore on a free port for the module's tests."""
    with ros_testing.private_master(tmp_path_factory.mktemp('ros') / 'log') as env:
        yield env


def test_node_feeds_the_detector_and_reports_a_lost_sonar(master, tmp_path):
    os.environ['ROS_MASTER_URI'] = master['ROS_MASTER_URI']
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from hrov_msgs.msg import SonarObstacles
    from hrov_oculus.msg import OculusPing
    from sensor_msgs.msg import Image

    peer = Peer()
    # The shipped launch file: driver + detector in one manager, shipped configs.
    node = subprocess.Popen(['roslaunch', 'hrov_oculus', 'oculus_perception.launch', 'host:=127.0.0.1',
                             'data_port:=%d' % peer.port], env=master, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, universal_newlines=True, start_new_session=True)
    try:
        rospy.init_node('oculus_node_test', anonymous=True, disable_signals=True)
        raws, pings, obstacles, diags = [], [], [], []
        rospy.Subscriber('/hrov/sonar/raw', Image, raws.append)
        rospy.Subscriber('/hrov/sonar/oculus/ping', OculusPing, pings.append)
        rospy.Subscriber('/hrov/sonar/obstacles', SonarObstacles, obstacles.append)
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda a: diags.extend(s for s in a.status if s.name == 'oculus: sonar'))
        ros_testing.wait_for(lambda: len(raws) >= 3 and len(pings) >= 3, 60, 'raw images and pings')
        # The fire request is the shipped config: M1200d, mode 1, 40 m, gain 50 %, gamma 127.
        fire = peer.fires[0]
        assert struct.unpack_from('<HHHHH', fire, 0)[0] == 0x4f53 and struct.unpack_from('<H', fire, 6)[0] == 0x15
        assert fire[16] == 1 and fire[19] == 127 and struct.unpack_from('<dd', fire, 21) == (40.0, 50.0)
        for m in raws:
            assert (m.width, m.height, m.encoding, m.step, m.header.frame_id) == (512, 512, 'mono8', 512, 'sonar_link')
            assert m.header.stamp.to_sec() > 0
        # Layout: 40 m over 512 rows, 130 deg over 512 columns. The 2 m, +-30 deg ping fills
        # rows <= 2 / (40 / 512) and the columns within +-30 deg, nothing else.
        img = raws[-1].data
        rows = [d for d in range(512) if any(img[d * 512:(d + 1) * 512])]
        cols = [c for c in range(512) if any(img[d * 512 + c] for d in range(26))]
        assert rows and max(rows) <= int(2.0 / (40.0 / 512)) and max(rows) >= 20, rows[-3:]
        fov = 130.0
        assert abs(((cols[0] - 256) * fov / 512) - (-30.0)) <= 0.3 and abs(((cols[-1] - 256) * fov / 512) - 30.0) <= 0.3
        p = pings[-1]
        assert (p.image.width, p.image.height, p.image.encoding) == (256, 703, 'mono8')
        assert len(p.bearings_rad) == 256 and abs(p.range_resolution_m - 0.0028421889710794315) < 1e-12
        assert abs(p.raw_max_range_m - 40.0) < 1e-9 and abs(p.raw_range_resolution_m - 40.0 / 512) < 1e-12
        ids = [q.ping_id for q in pings]
        assert ids == sorted(ids) and len(set(ids)) == len(ids)
        # The detector reads it as its own input.
        ros_testing.wait_for(lambda: len(obstacles) >= 2, 60, '/hrov/sonar/obstacles from the detector')
        assert obstacles[-1].status not in ('invalid_type', 'empty_image'), obstacles[-1].status
        assert obstacles[-1].header.frame_id == 'sonar_link'
        print('detector on the recorded pings: status %s, %d obstacles, threshold %d'
              % (obstacles[-1].status, len(obstacles[-1].obstacles), obstacles[-1].threshold))
        ros_testing.wait_for(lambda: diags and diags[-1].level == DiagnosticStatus.OK, 20, 'diagnostics OK')
        # The sonar drops the connection and stays away: a named error, the node lives on.
        peer.drop()
        peer.close()
        ros_testing.wait_for(lambda: diags[-1].level != DiagnosticStatus.OK and 'backoff' in diags[-1].message, 20,
                 'diagnostics reporting the lost sonar')
        vals = {kv.key: kv.value for kv in diags[-1].values}
        assert int(vals['disconnects']) >= 1, vals
        assert node.poll() is None, 'the launch ended when the sonar dropped'
        # It comes back on the same port: streaming again.
        n = len(raws)
        peer = Peer(int(peer.port))
        ros_testing.wait_for(lambda: len(raws) > n + 2 and diags[-1].level == DiagnosticStatus.OK, 60, 'reconnection')
    finally:
        peer.close()
        ros_testing.stop_process(node)
        rospy.signal_shutdown('test done')


@pytest.mark.parametrize('arg,text', [
    ('_range_m:=50', 'range_m = 50 outside [0.1, 40] (M1200d in master mode 1)'),
    ('_gain_percnt:=3', "/gain_percnt (known: "),
    ('_raw_width:=5', 'raw_width = 5 is outside [16, 4096]'),
    ('_ping_rate:=9', 'ping_rate = 9 is outside [0, 5]'),
])
def test_node_refuses_bad_parameters_naming_them(master, arg, text):
    name = 'oculus_bad_%d' % (abs(hash(arg)) % 100000)  # its own private namespace per case
    r = subprocess.run(['rosrun', 'hrov_oculus', 'oculus_node', '__name:=' + name, arg], env=master,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
    assert r.returncode != 0, r.stdout[-2000:]
    assert text in r.stdout, r.stdout[-2000:]
