"""Joystick mapping on recorded js events (fixtures/js_logitech.bin) and the keyboard teleop."""
import math
import os

import pytest

from hrov_operator import teleop

FIX = os.path.join(os.path.dirname(__file__), 'fixtures', 'js_logitech.bin')


def replay():
    """Yields (event, state) after each event of the fixture."""
    with open(FIX, 'rb') as f:
        events = teleop.parse_js_events(f.read())
    st = teleop.JoystickState()
    for ev in events:
        st.apply(ev)
        yield ev, st


def refs_after(time_ms, mapping=None):
    mapping = mapping or teleop.load_mapping()
    for ev, st in replay():
        if ev[0] == time_ms:
            return teleop.joy_to_refs(st.axes, st.buttons, mapping)
    raise AssertionError('no event at %d ms' % time_ms)


def test_fixture_parses_into_logitech_layout():
    states = list(replay())
    assert len(states) == 26
    st = states[-1][1]
    assert len(st.buttons) == 11 and len(st.axes) == 8
    assert st.axes[1] == pytest.approx(1.0)          # forward = +1 (ROS joy convention)
    assert st.axes[0] == pytest.approx(16384 / 32767.0)
    assert st.axes[4] == pytest.approx(-1.0)
    assert st.buttons[4] == 0


def test_bad_stream_length_is_refused():
    with pytest.raises(teleop.TeleopError, match='multiple of 8'):
        teleop.parse_js_events(b'\0' * 9)


def test_deadman_gates_everything():
    assert refs_after(1000) is None                  # full stick, dead-man not held
    r = refs_after(1100)
    assert r['surge'] == pytest.approx(0.5)          # scale 0.5 at full stick
    assert refs_after(1600) is None                  # released


def test_axis_scaling_and_deadzone():
    r = refs_after(1200)
    a = 16384 / 32767.0
    assert r['sway'] == pytest.approx(-0.5 * (a - 0.1) / 0.9)       # left = port = negative sway
    r = refs_after(1300)
    assert r['yaw_rate'] == pytest.approx(-math.radians(30.0), rel=1e-4)
    r = refs_after(1400)
    assert r['heave'] == 0.0                          # inside the deadzone
    r = refs_after(1500)
    assert r['heave'] == pytest.approx(0.3)           # full down = descend (positive down)
    assert teleop.deadzone(0.1, 0.1) == 0.0 and teleop.deadzone(1.0, 0.1) == 1.0
    assert teleop.deadzone(-0.55, 0.1) == pytest.approx(-0.5)


def test_clamping_to_table_a2_limits():
    m = teleop.load_mapping({'axes': {'surge': {'axis': 1, 'scale': 2.0}, 'yaw_rate': {'axis': 3, 'scale': -5.0}}})
    r = refs_after(1300, m)
    assert r['surge'] == pytest.approx(0.5)
    assert r['yaw_rate'] == pytest.approx(-math.radians(32.0))
    assert r['sway'] == 0.0 and r['heave'] == 0.0    # unmapped


def test_teleop_sends_zero_once_on_release_and_when_stale():
    tel = teleop.JoyTeleop(teleop.load_mapping())
    assert tel.tick(0.0) is None
    tel.joy([0.0, 1.0], [0, 0, 0, 0, 1], 1.0)
    assert tel.tick(1.05)['surge'] == pytest.approx(0.5)
    tel.joy([0.0, 1.0], [0, 0, 0, 0, 0], 1.1)
    assert tel.tick(1.15) == {d: 0.0 for d in teleop.DOFS}
    assert tel.tick(1.25) is None
    tel.joy([0.0, 1.0], [0, 0, 0, 0, 1], 2.0)
    assert tel.tick(2.1)['surge'] == pytest.approx(0.5)
    assert tel.tick(2.6) == {d: 0.0 for d in teleop.DOFS}   # joystick lost (0.6 s > stale_s)
    assert tel.tick(2.7) is None


def test_mapping_errors_are_listed():
    with pytest.raises(teleop.TeleopError) as e:
        teleop.load_mapping({'deadzone': 1.5, 'axes': {'roll': {'axis': 2}, 'surge': {'axis': -1}}, 'colour': 1})
    msg = str(e.value)
    for part in ('deadzone', 'roll', 'axes.surge.axis', 'colour'):
        assert part in msg


def test_shipped_config_is_the_default():
    cfg = teleop.load_mapping(os.path.join(os.path.dirname(__file__), '..', 'config', 'joy_logitech.yaml'))
    d = teleop.load_mapping()
    assert cfg['deadman_button'] == d['deadman_button'] and cfg['deadzone'] == d['deadzone']
    for dof in teleop.DOFS:
        assert cfg['axes'][dof]['axis'] == d['axes'][dof]['axis']
        assert cfg['axes'][dof]['scale'] == pytest.approx(d['axes'][dof]['scale'], rel=1e-4)


def test_keyboard_steps_clamps_and_stops():
    k = teleop.KeyboardTeleop(step_speed=0.2)
    assert k.key('w') and k.cmd['surge'] == pytest.approx(0.2)
    for _ in range(5):
        k.key('w')
    assert k.cmd['surge'] == pytest.approx(0.5)      # clamped
    k.key('q')
    assert k.cmd['yaw_rate'] == pytest.approx(-math.radians(5.0))
    assert not k.key('z')                             # unknown key: nothing
    k.key(' ')
    assert all(v == 0.0 for v in k.cmd.values())
    k.key('x')
    assert k.quit


def test_references_message():
    r = teleop.references_msg({'surge': 0.1, 'sway': -0.2, 'heave': 0.05, 'yaw_rate': 0.3})
    from hrov_msgs.msg import References
    assert r.source == References.SOURCE_JOYSTICK
    assert (r.surge, r.sway, r.heave, r.yaw_rate) == (0.1, -0.2, 0.05, 0.3)
    assert r.surge_valid and r.sway_valid and r.heave_valid and r.yaw_rate_valid
    assert not r.depth_valid and not r.yaw_valid
