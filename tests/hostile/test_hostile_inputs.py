"""Hostile input (issue 14): files, arguments and signals, as a careless or hostile user would
give them. Each case names what it guards; each failed before the fix it covers.

- absurd but finite numbers in missions, worlds and scenarios are refused naming the field,
  its value and the bound; duplicate YAML keys are refused (yaml-cpp and PyYAML);
- readers are bounded (a 50 MB mission, /dev/zero);
- run_scenario refuses a bad world, an unwritable --out, a bad --rtf and unknown launch_args
  with exit 2 before anything starts;
- SIGINT, SIGTERM (`timeout`) and a cancelled campaign leave no process of the run behind.
"""
import os
import signal
import struct
import subprocess
import time
import zlib

import pytest
import yaml

from hrov_bringup import limits as lim
from hrov_bringup import procs, ros_testing


def _pkg(p):
    return subprocess.run(['rospack', 'find', p], stdout=subprocess.PIPE, universal_newlines=True,
                          check=True).stdout.strip()


def _run(cmd, timeout=60, env=None):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=timeout, env=env)


# ---------------------------------------------------------------- the one source of bounds

def test_python_bounds_mirror_the_cpp_header():
    # limits.py reads limits.h: the same values, and range_error words errors as rangeError.
    assert lim.AREA_HALF_WIDTH_M == 5000.0 and lim.DEPTH_RATING_M == 100.0
    assert lim.range_error('initial.depth', 1e308, 0.0, 100.0, 'm') == 'initial.depth = 1e+308 is outside [0, 100] m'
    assert lim.range_error('x', float('nan'), 0, 1) == 'x = nan is not finite'
    assert lim.range_error('x', 0.0, 0, 1, lo_open=True) == 'x = 0 is outside (0, 1]'
    assert lim.range_error('x', True, 0, 1) is not None  # a bool is not a number
    assert lim.range_error('x', 0.5, 0, 1) is None


def test_pyyaml_duplicate_keys_refused():
    with pytest.raises(lim.DuplicateKeyError, match=r"duplicate key 'a' \(line 3\), first at line 1"):
        lim.load_yaml_text('a: 1\nb: 2\na: 3\n')
    with pytest.raises(lim.DuplicateKeyError, match="duplicate key 'depth'"):
        lim.load_yaml_text('initial: {depth: 1, depth: 2}\n')
    assert lim.load_yaml_text('a: 1\nb: {a: 2}\n') == {'a': 1, 'b': {'a': 2}}


def test_shipped_yaml_has_no_duplicate_keys():
    # Every configuration, scenario, operator script and world the stack ships.
    files = []
    for pkg, sub in (('hrov_bringup', 'config'), ('hrov_bringup', 'scenarios'), ('hrov_sim', 'worlds'),
                     ('hrov_comms', 'config'), ('hrov_sonar', 'config'), ('hrov_tether', 'config'),
                     ('hrov_avoidance', 'config'), ('hrov_operator', 'config')):
        d = os.path.join(_pkg(pkg), sub)
        if os.path.isdir(d):
            files += [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.endswith('.yaml')]
    assert len(files) > 30
    for f in files:
        lim.load_yaml(f)  # raises DuplicateKeyError naming the key and lines


# ---------------------------------------------------------------- missions

@pytest.mark.parametrize('text, expect', [
    ('LINE 0 0 1e308 0\n', 'LINE n2 = 1e+308 is outside [-5000, 5000] m'),
    ('LAWNMOWER 0 0 0 1e308 1e308 3 LEFT\n', 'LAWNMOWER leg_m = 1e+308 is outside'),
    ('RADIUS 1e308\nWAYPOINT 1 1\n', 'RADIUS radius_m = 1e+308 is outside [0.1, 100] m'),
    ('WAYPOINT 1e308 1e308\n', 'WAYPOINT north = 1e+308 is outside'),
])
def test_check_mission_refuses_absurd_numbers(tmp_path, text, expect):
    f = tmp_path / 'm.mission'
    f.write_text(text)
    r = _run(['rosrun', 'hrov_control', 'check_mission', str(f)])
    assert r.returncode == 1, r.stdout
    assert expect in r.stderr
    assert 'inf m' not in r.stdout and 'nan' not in r.stdout


def test_check_mission_bounded_on_huge_files(tmp_path):
    # 50 MB of bad lines gave 2.9 M error lines; /dev/zero was read without bound.
    f = tmp_path / 'huge.mission'
    with open(f, 'w') as fh:
        fh.write('FLY 1 2\n' * (50 * 1024 * 1024 // 8))
    t0 = time.monotonic()
    r = _run(['rosrun', 'hrov_control', 'check_mission', str(f)], timeout=30)
    assert r.returncode == 1
    assert 'is larger than 1048576 bytes' in r.stderr
    assert len(r.stderr.splitlines()) < 5
    r = _run(['rosrun', 'hrov_control', 'check_mission', '/dev/zero'], timeout=30)
    assert r.returncode == 1 and 'is larger than' in r.stderr
    assert time.monotonic() - t0 < 30
    # Many errors within the cap: the first 20 and a count.
    f.write_text('FLY 1 2\n' * 5000)
    r = _run(['rosrun', 'hrov_control', 'check_mission', str(f)])
    assert r.returncode == 1
    assert '... and 4980 more' in r.stderr
    assert len(r.stderr.splitlines()) <= 23


# ---------------------------------------------------------------- worlds

WORLDS = {
    'sphere': ('name: t\nobstacles: [{name: a, type: sphere, center: [0, 0, 5], radius: 1.0e+308}]\n',
               'obstacles[0].radius = 1e+308 is outside (0, 1000] m (line 2)'),
    'box': ('name: t\nobstacles: [{name: a, type: box, center: [0, 0, 5], size: [1.0e+308, 1, 1]}]\n',
            'obstacles[0].size[0] = 1e+308 is outside (0, 1000] m'),
    'seabed': ('name: t\nseabed: {depth_m: 1.0e+308}\n', 'seabed.depth_m = 1e+308 is outside (0, 1000] m'),
    'duplicate': ('name: t\nseabed: {depth_m: 30, depth_m: 40}\n', "seabed: duplicate key 'depth_m' (line 2)"),
    'mesh_missing': ('name: t\nobstacles: [{name: a, type: mesh, file: none.obj, position: [0, 0, 5]}]\n',
                     "obstacles[0].file: mesh file"),
    'malformed': ('name: [t\n', 'YAML syntax error'),
}


@pytest.mark.parametrize('case', sorted(WORLDS))
def test_check_world_refuses(tmp_path, case):
    text, expect = WORLDS[case]
    f = tmp_path / 'w.yaml'
    f.write_text(text)
    r = _run(['rosrun', 'hrov_sim', 'check_world', str(f)])
    assert r.returncode == 1, r.stdout
    assert expect in r.stderr


def test_shipped_worlds_load():
    d = os.path.join(_pkg('hrov_sim'), 'worlds')
    files = sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith('.yaml'))
    r = _run(['rosrun', 'hrov_sim', 'check_world'] + files)
    assert r.returncode == 0, r.stderr


# ---------------------------------------------------------------- run_scenario: refused up front

def _scenario(tmp_path, **changes):
    """manual_mode_switch with changes (key -> value; 'initial.depth' style for nested keys;
    raw=TEXT appends TEXT to the file)."""
    d = os.path.join(_pkg('hrov_bringup'), 'scenarios')
    with open(os.path.join(d, 'manual_mode_switch.yaml')) as f:
        doc = yaml.safe_load(f)
    raw = changes.pop('raw', '')
    operator_raw = changes.pop('operator_raw', '')
    for k, v in changes.items():
        if '.' in k:
            a, b = k.split('.')
            doc[a][b] = v
        else:
            doc[k] = v
    with open(os.path.join(d, 'manual_mode_switch_operator.yaml')) as f:
        (tmp_path / 'manual_mode_switch_operator.yaml').write_text(f.read() + operator_raw)
    p = tmp_path / 'hostile.yaml'
    p.write_text(yaml.safe_dump(doc, sort_keys=False) + raw)
    return str(p)


def _run_scenario(args, tmp_path, timeout=60):
    out = tmp_path / 'out'
    r = _run(['rosrun', 'hrov_bringup', 'run_scenario'] + args + ['--out', str(out), '--no-figures'],
             timeout=timeout)
    return r, out


@pytest.mark.parametrize('changes, expect', [
    ({'initial.depth': 1.0e308}, 'initial.depth = 1e+308 is outside [0, 100] m (depth rating)'),
    ({'initial.north': -1.0e9}, 'initial.north = -1e+09 is outside [-5000, 5000] m'),
    ({'max_wall_time_s': float('nan')}, 'max_wall_time_s = nan is not finite'),
    ({'max_sim_time_s': 1.0e308}, 'max_sim_time_s = 1e+308 is outside (0, 86400] s'),
    ({'rtf': float('inf')}, 'rtf = inf is not finite'),
    ({'launch_args': {'bogus_arg': 1}}, 'launch_args.bogus_arg: sim.launch has no such argument'),
    ({'criteria': [{'name': 'w', 'kind': 'waypoint_error', 'bound': float('nan')}]},
     'criteria[0].bound = nan is not finite'),
    ({'raw': 'max_sim_time_s: 10\n'}, "duplicate key 'max_sim_time_s'"),
    ({'operator_raw': 'name: again\n'}, "duplicate key 'name'"),
])
def test_run_scenario_refuses_bad_scenarios(tmp_path, changes, expect):
    r, out = _run_scenario([_scenario(tmp_path, **changes)], tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert expect in r.stderr
    assert 'Traceback' not in r.stderr
    assert not (out / 'launch.log').exists()  # nothing started


@pytest.mark.parametrize('case', ['sphere', 'mesh_missing', 'malformed'])
def test_run_scenario_refuses_bad_world_before_starting(tmp_path, case):
    text, expect = WORLDS[case]
    w = tmp_path / 'w.yaml'
    w.write_text(text)
    r, out = _run_scenario(['manual_mode_switch', '--world', str(w)], tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert expect in r.stderr and 'nothing started' in r.stderr
    assert 'Traceback' not in r.stderr and 'FAILED' not in r.stdout
    assert not (out / 'launch.log').exists()


@pytest.mark.parametrize('rtf', ['nan', 'inf', '-1', '1e9', 'fast'])
def test_run_scenario_refuses_bad_rtf(tmp_path, rtf):
    r, _ = _run_scenario(['manual_mode_switch', '--rtf=' + rtf], tmp_path)
    assert r.returncode == 2
    assert '--rtf' in r.stderr and 'Traceback' not in r.stderr


@pytest.mark.parametrize('arg, expect', [
    ('shared_thread', "--launch-arg 'shared_thread': expected NAME:=VALUE"),
    (':=1', "--launch-arg ':=1': expected NAME:=VALUE"),
    ('bogus_arg:=1', '--launch-arg bogus_arg: sim.launch has no such argument'),
    ('bag:=/tmp/x.bag', '--launch-arg bag is set by run_scenario itself'),
    ('tick_profile:=/tmp/p.json', '--launch-arg tick_profile is set by run_scenario itself'),
    ('startup_settle_s:=1', '--launch-arg startup_settle_s is set by run_scenario itself'),  # 0: the operator holds t = 0
])
def test_run_scenario_refuses_bad_launch_args(tmp_path, arg, expect):
    r, out = _run_scenario(['manual_mode_switch', '--launch-arg', arg], tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert expect in r.stderr and 'Traceback' not in r.stderr
    assert not (out / 'launch.log').exists()  # nothing started


@pytest.mark.parametrize('rounds', ['-1', '21'])
def test_bench_scenarios_refuses_out_of_range_rounds(rounds):
    bench = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'scripts', 'bench_scenarios.py')
    r = _run(['/usr/bin/python3', bench, '--ab-rounds', rounds])
    assert r.returncode == 2
    assert '--ab-rounds = %s is outside [0, 20]' % rounds in r.stderr and 'Traceback' not in r.stderr


def test_run_scenario_unwritable_out(tmp_path):
    r = _run(['rosrun', 'hrov_bringup', 'run_scenario', 'manual_mode_switch', '--out', '/proc/x'])
    assert r.returncode == 2
    assert 'cannot write the output folder /proc/x' in r.stderr
    assert 'Traceback' not in r.stderr


# ---------------------------------------------------------------- tools

def _png(path, w, h, bit_depth=8, color_type=0):
    """A black PNG (color_type 0 grey, 2 RGB) written without OpenCV."""
    ch = {0: 1, 2: 3}[color_type]
    row = b'\0' + bytes(w * ch * bit_depth // 8)

    def chunk(t, d):
        return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, bit_depth, color_type, 0, 0, 0))
                + chunk(b'IDAT', zlib.compress(row * h)) + chunk(b'IEND', b''))


def test_codec_decode_is_bounded_and_keys_must_be_private(tmp_path):
    key = str(tmp_path / 'k.key')
    assert _run(['rosrun', 'hrov_comms', 'hrov_codec', 'keygen', key]).returncode == 0
    assert os.stat(key).st_mode & 0o777 == 0o600
    t0 = time.monotonic()
    r = _run(['rosrun', 'hrov_comms', 'hrov_codec', 'decode', '--key', key, '/dev/zero'], timeout=20)
    assert r.returncode != 0 and '/dev/zero is larger than 1048576 bytes' in r.stderr
    assert time.monotonic() - t0 < 20
    frame = tmp_path / 'f.bin'
    frame.write_bytes(bytes(range(256)) * 4)
    os.chmod(key, 0o644)
    r = _run(['rosrun', 'hrov_comms', 'hrov_codec', 'decode', '--key', key, str(frame)])
    assert r.returncode != 0
    assert 'is readable by group/others (mode 0644)' in r.stderr and 'chmod 600' in r.stderr


@pytest.mark.parametrize('bits, color, what', [(16, 0, '1 channel(s) of 16 bit'), (8, 2, '3 channel(s) of 8 bit')])
def test_detect_obstacles_refuses_non_mono8(tmp_path, bits, color, what):
    f = str(tmp_path / 'x.png')
    _png(f, 64, 100, bits, color)
    r = _run(['rosrun', 'hrov_sonar', 'detect_obstacles', f, '--json'])
    assert r.returncode == 2, r.stdout
    assert what in r.stderr and 'mono8' in r.stderr and f in r.stderr
    assert 'obstacles' not in r.stdout
    _png(f, 64, 100, 8, 0)  # mono8 is still read
    assert _run(['rosrun', 'hrov_sonar', 'detect_obstacles', f, '--json']).returncode == 0


def test_validate_bag_names_the_file(tmp_path):
    rnd = tmp_path / 'random.bag'
    rnd.write_bytes(bytes((i * 7919 + 13) % 256 for i in range(4096)))
    r = _run(['rosrun', 'hrov_bringup', 'validate_bag', str(rnd)])
    assert r.returncode == 2
    assert '%s is not a ROS bag' % rnd in r.stderr and 'Traceback' not in r.stderr
    src = os.path.join(os.path.dirname(__file__), '..', 'rosbag', 'data', 'avoid_waypoint.bag')
    cut = tmp_path / 'cut.bag'
    with open(src, 'rb') as f:
        cut.write_bytes(f.read(os.path.getsize(src) // 2))
    r = _run(['rosrun', 'hrov_bringup', 'validate_bag', str(cut)])
    assert r.returncode == 2
    assert str(cut) in r.stderr and 'rosbag reindex %s' % cut in r.stderr


# ---------------------------------------------------------------- signals: no orphans

def _wait(cond, timeout_s, what, tag):
    ros_testing.wait_for(cond, timeout_s, what, poll=0.1, details=lambda: procs.processes_of(tag))


def _marked_env(tag):
    env = dict(os.environ)
    env[procs.ENV_VAR] = tag
    return env


@pytest.fixture
def run_tag():
    """A mark every process of the run under test inherits; whatever is left is ended after
    the test (and the test fails on it)."""
    tag = 'hostile%d' % os.getpid() + str(time.monotonic_ns() % 100000)
    yield tag
    procs.sweep(tag)


@pytest.mark.parametrize('how', ['SIGINT', 'SIGTERM', 'timeout'])
def test_signal_tears_the_run_down(tmp_path, run_tag, how):
    cmd = ['rosrun', 'hrov_bringup', 'run_scenario', 'manual_mode_switch', '--rtf', '1', '--no-figures',
           '--out', str(tmp_path / 'out')]
    if how == 'timeout':
        cmd = ['timeout', '25'] + cmd  # well after the stack is up, even on a loaded machine
    p = subprocess.Popen(cmd, env=_marked_env(run_tag), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        # The master, roslaunch and the nodes are up.
        _wait(lambda: len(procs.processes_of(run_tag)) >= 8, 60, 'the run\'s 8 processes', run_tag)
        if how != 'timeout':
            p.send_signal(getattr(signal, how))
        rc = p.wait(timeout=90)
    finally:
        if p.poll() is None:
            p.kill()
    assert rc == (124 if how == 'timeout' else 128 + getattr(signal, how)), p.stderr.read()
    _wait(lambda: not procs.processes_of(run_tag), 10, 'no process of the run left', run_tag)


def test_cancelled_campaign_tears_every_run_down(tmp_path, run_tag):
    p = subprocess.Popen(['rosrun', 'hrov_bringup', 'campaign', 'avoid_waypoint', '--worlds', '2', '--jobs', '2',
                          '--out', str(tmp_path / 'camp')], env=_marked_env(run_tag), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    try:
        # Both simulations are up (each: master, roslaunch, manager, operator ...).
        _wait(lambda: len(procs.processes_of(run_tag)) >= 16, 90, 'the 16 processes of 2 runs', run_tag)
        p.send_signal(signal.SIGTERM)
        rc = p.wait(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
    assert rc == 128 + signal.SIGTERM, p.stderr.read()
    _wait(lambda: not procs.processes_of(run_tag), 10, 'no process of the run left', run_tag)
