"""Console widgets through the model with a fake publisher (pytest-qt, offscreen, no master)."""
import math
import os
import sys

import numpy as np
import pytest
from PyQt5 import QtCore, QtGui

from hrov_msgs.msg import Alert, AlertResponse, ImageRequest, ModeRequest, NavState, OperationalMode
from sensor_msgs.msg import Image
from std_msgs.msg import Bool, String

from hrov_operator import console_model as cm
from hrov_operator.console_widget import ConsoleWindow, WINDOW_SIZE

import bagfix


class FakePublisher:
    def __init__(self):
        self.sent = []

    def __call__(self, topic, msg):
        self.sent.append((topic, msg))

    def on(self, topic):
        return [m for t, m in self.sent if t == topic]


@pytest.fixture
def console(qtbot):
    pub = FakePublisher()
    model = cm.ConsoleModel(publish=pub, now=lambda: 10.0)
    mode = OperationalMode()
    mode.mode, mode.name = OperationalMode.AUV_T, 'AUV-T'
    model.ingest('/topside/mode', mode)
    w = ConsoleWindow(model)
    qtbot.addWidget(w)
    w.show()
    return w, model, pub


def set_mode(model, value, pending=0):
    m = OperationalMode()
    m.mode, m.name, m.pending_alert, m.stopped = value, cm.MODE_NAMES[value], pending, bool(pending)
    model.ingest('/topside/mode', m)


@pytest.mark.parametrize('name,value', [('AUV-T', 3), ('ROV-T', 4), ('AUV-UNT', 1), ('ROV-UNT', 2)])
def test_mode_buttons_send_mode_requests(console, qtbot, name, value):
    w, model, pub = console
    qtbot.mouseClick(w.mode_buttons[name], QtCore.Qt.LeftButton)
    reqs = pub.on('/topside/cmd/mode_request')
    assert len(reqs) == 1 and isinstance(reqs[0], ModeRequest)
    assert reqs[0].mode == value and reqs[0].request_id == 1


def test_every_mode_button_in_turn_numbers_requests(console, qtbot):
    w, model, pub = console
    for name in ('ROV-T', 'AUV-T', 'AUV-UNT', 'ROV-UNT'):
        qtbot.mouseClick(w.mode_buttons[name], QtCore.Qt.LeftButton)
    reqs = pub.on('/topside/cmd/mode_request')
    assert [r.mode for r in reqs] == [4, 3, 1, 2]
    assert [r.request_id for r in reqs] == [1, 2, 3, 4]


@pytest.mark.parametrize('mode,expected', [(3, 1), (4, 2), (1, 3), (2, 4)])
def test_cable_button_requests_the_counterpart(console, qtbot, mode, expected):
    w, model, pub = console
    set_mode(model, mode)
    w.refresh()
    assert w.btn_cable.text() == ('Disconnect cable' if mode in (3, 4) else 'Connect cable')
    qtbot.mouseClick(w.btn_cable, QtCore.Qt.LeftButton)
    assert pub.on('/topside/cmd/mode_request')[-1].mode == expected


ALERTS = [  # appendix B: Fig. B.1 obstacle emergency, B.2 tether force, B.3 proximity in ROV
    (Alert.TYPE_OBSTACLE_EMERGENCY, ['switch_to_rov', 'continue'], True),
    (Alert.TYPE_TETHER_FORCE, ['disconnect', 'switch_to_rov', 'dismiss'], True),
    (Alert.TYPE_PROXIMITY, ['acknowledge'], False),
]


@pytest.mark.parametrize('typ,options,stops', ALERTS)
def test_alert_dialogs_answer_with_each_option(console, qtbot, typ, options, stops):
    w, model, pub = console
    for k, opt in enumerate(options):
        aid = 10 * typ + k + 1
        a = Alert()
        a.id, a.type, a.text, a.options, a.stops_vehicle, a.value = aid, typ, 'test alert', options, stops, 42.0
        if stops:
            set_mode(model, 3, pending=aid)
        model.ingest('/topside/alerts', a)
        assert aid in w.dialogs, 'no dialog for alert %d' % aid
        d = w.dialogs[aid]
        assert sorted(d.buttons) == sorted(options)
        w.refresh()
        assert w.alert_banner.isVisible()
        qtbot.mouseClick(d.buttons[opt], QtCore.Qt.LeftButton)
        ans = pub.on('/topside/cmd/alert_response')[-1]
        assert isinstance(ans, AlertResponse) and ans.alert_id == aid and ans.option == opt
        assert aid not in w.dialogs
        if stops:
            set_mode(model, 3, pending=0)
    assert len(pub.on('/topside/cmd/alert_response')) == len(options)


def test_alert_answered_elsewhere_closes_its_dialog(console):
    w, model, pub = console
    a = Alert()
    a.id, a.type, a.options, a.stops_vehicle = 5, Alert.TYPE_TETHER_FORCE, ['disconnect', 'dismiss'], True
    set_mode(model, 3, pending=5)
    model.ingest('/topside/alerts', a)
    assert 5 in w.dialogs
    set_mode(model, 1, pending=0)          # e.g. a mode request answered it
    model._notify('alert')
    assert 5 not in w.dialogs and not pub.on('/topside/cmd/alert_response')


def test_answer_with_an_option_the_alert_lacks_is_refused(console):
    _w, model, _pub = console
    a = Alert()
    a.id, a.options = 3, ['acknowledge']
    model.ingest('/topside/alerts', a)
    with pytest.raises(cm.ConsoleError, match='no option'):
        model.answer_alert(3, 'disconnect')


def camera_image(w=768, h=492):
    img = Image()
    img.width, img.height, img.encoding, img.step = w, h, 'mono8', w
    yy, xx = np.mgrid[0:h, 0:w]
    img.data = ((xx + yy) % 256).astype(np.uint8).tobytes()
    return img


def test_drawing_an_roi_sends_an_image_request(console, qtbot):
    w, model, pub = console
    model.ingest('/topside/camera/image', camera_image())
    qtbot.mouseClick(w.btn_camera, QtCore.Qt.LeftButton)
    assert pub.on('/topside/cmd/image_request')[-1].source == ImageRequest.CAMERA
    w.refresh()
    qtbot.wait(20)                      # let the layout settle before mapping pixels
    view = w.image_view
    a = view.to_widget(100, 50).toPoint()
    b = view.to_widget(400, 300).toPoint()
    qtbot.mousePress(view, QtCore.Qt.LeftButton, pos=a)
    qtbot.mouseMove(view, b)
    qtbot.mouseRelease(view, QtCore.Qt.LeftButton, pos=b)
    r = pub.on('/topside/cmd/image_request')[-1]
    s = 768 / view.image_rect().width()          # image pixels per widget pixel
    tol = math.ceil(s) + 1
    assert r.roi_enabled and r.source == ImageRequest.CAMERA
    assert abs(r.x0 - 100) <= tol and abs(r.y0 - 50) <= tol and abs(r.x1 - 400) <= tol and abs(r.y1 - 300) <= tol
    # drawn backwards and beyond the image: sorted and clipped
    qtbot.mousePress(view, QtCore.Qt.LeftButton, pos=view.to_widget(700, 480).toPoint())
    qtbot.mouseRelease(view, QtCore.Qt.LeftButton, pos=view.to_widget(900, 20).toPoint() + QtCore.QPoint(50, 0))
    r = pub.on('/topside/cmd/image_request')[-1]
    assert r.x1 == 768 and r.x0 < r.x1 and r.y0 < r.y1
    w.spin_shift.setValue(40)
    w.spin_shift.editingFinished.emit()
    w.spin_ratio.setValue(50)
    w.spin_ratio.editingFinished.emit()
    r = pub.on('/topside/cmd/image_request')[-1]
    assert r.roi_shift == 40 and r.compression_ratio == 50.0 and r.roi_enabled
    qtbot.mouseClick(w.btn_clear_roi, QtCore.Qt.LeftButton)
    assert not pub.on('/topside/cmd/image_request')[-1].roi_enabled


def test_image_request_limits_are_enforced(console):
    _w, model, _pub = console
    with pytest.raises(cm.ConsoleError):
        model.set_compression(0.5)
    with pytest.raises(cm.ConsoleError):
        model.set_roi_shift(101)
    with pytest.raises(cm.ConsoleError, match='empty ROI'):
        model.set_roi(10, 10, 10, 50)


def test_other_commands(console, qtbot, tmp_path):
    w, model, pub = console
    qtbot.mouseClick(w.chk_avoid, QtCore.Qt.LeftButton, pos=QtCore.QPoint(8, w.chk_avoid.height() // 2))
    b = pub.on('/topside/cmd/avoidance_enable')
    assert isinstance(b[-1], Bool) and b[-1].data is True
    w.wp['north'].setValue(12.0)
    w.wp['east'].setValue(-4.0)
    qtbot.mouseClick(w.btn_wp, QtCore.Qt.LeftButton)
    wp = pub.on('/topside/cmd/waypoint')[-1]
    assert (wp.north, wp.east, wp.depth, wp.speed) == (12.0, -4.0, 5.0, 0.5)
    qtbot.mouseClick(w.btn_stop, QtCore.Qt.LeftButton)
    assert pub.on('/topside/cmd/task_command')[-1] == String(data='abort')
    qtbot.mouseClick(w.btn_start, QtCore.Qt.LeftButton)          # nothing loaded: refused, shown
    assert not pub.on('/topside/cmd/mission') and 'no mission' in w.status_line.text()
    mf = tmp_path / 'm.txt'
    mf.write_text('SPEED 0.5\nWAYPOINT 10 0\n')
    model.load_mission(str(mf))
    ms = pub.on('/topside/cmd/mission')[-1]
    assert ms.name == 'm.txt' and 'WAYPOINT 10 0' in ms.text
    qtbot.keyClicks(w.note_edit, 'wreck in sight')
    qtbot.mouseClick(w.btn_note, QtCore.Qt.LeftButton)
    assert pub.on('/topside/cmd/note')[-1].data == 'wreck in sight'
    assert w.note_edit.text() == ''


def test_logbook_is_shown_and_saved(qtbot, tmp_path):
    model = cm.ConsoleModel(now=lambda: 3.0, run_dir=str(tmp_path))
    w = ConsoleWindow(model)
    qtbot.addWidget(w)
    from hrov_msgs.msg import LogEntry
    e = LogEntry()
    e.category, e.text = LogEntry.MODE, 'AUV-T -> ROV-T (operator)'
    model.ingest('/topside/logbook', e)
    w.refresh()
    assert 'AUV-T -> ROV-T' in w.log_view.toPlainText()
    text = (tmp_path / 'console_logbook.txt').read_text()
    assert 'MODE' in text and 'AUV-T -> ROV-T' in text


def test_status_and_missing_data(console):
    w, model, _pub = console
    s = NavState()
    s.north, s.east, s.depth, s.altitude, s.yaw, s.u, s.v = 5.0, 6.0, 12.5, 3.2, math.radians(90), 0.3, 0.4
    model.ingest('/topside/nav/state', s)
    w.refresh()
    assert w.values['depth'].text() == '12.50 m'
    assert w.values['heading'].text() == '90.0 deg'
    assert w.values['speed'].text().startswith('0.50 m/s')
    assert w.values['tension'].text() == 'no data' and w.values['obstacle'].text() == 'no data'
    assert w.values['link'].text() == 'last frame 0.0 s ago'
    from std_msgs.msg import Float64
    model.ingest('/topside/tether/tension', Float64(data=85.0))
    model.ingest('/topside/obstacle_distance', Float64(data=14.2))
    w.refresh()
    assert w.values['tension'].text() == '85.0 N' and w.values['obstacle'].text() == '14.2 m'
    from hrov_msgs.msg import TaskStatus
    ts = TaskStatus(type=TaskStatus.TYPE_WAYPOINT, state=TaskStatus.STATE_RUNNING, name='wp', distance_to_target=12.34)
    model.ingest('/topside/task_status', ts)
    w.refresh()
    assert w.values['task'].text() == 'wp running, 12.3 m to target'
    ts.state, ts.distance_to_target = TaskStatus.STATE_DONE, float('nan')   # a finished task has no target
    model.ingest('/topside/task_status', ts)
    w.refresh()
    assert w.values['task'].text() == 'wp done'


def test_screenshot_png(console, tmp_path):
    w, model, _pub = console
    s = NavState()
    s.north, s.east, s.depth = 10.0, 5.0, 8.0
    model.ingest('/topside/nav/state', s)
    out = str(tmp_path / 'console.png')
    w.grab_png(out)
    img = QtGui.QImage(out)
    assert not img.isNull()
    assert (img.width(), img.height()) == (w.width(), w.height())
    assert abs(img.width() - WINDOW_SIZE[0]) <= 80 and img.height() == WINDOW_SIZE[1]
    # not blank: many colours and both light and dark regions
    small = img.scaled(160, 100)
    colours = {small.pixel(x, y) for x in range(160) for y in range(100)}
    assert len(colours) > 30
    grey = [QtGui.qGray(small.pixel(x, y)) for x in range(160) for y in range(100)]
    assert min(grey) < 60 and max(grey) > 200


def test_console_from_bag(tmp_path, qapp):
    from hrov_operator import console_snapshot
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    m = console_snapshot.model_at(bag, 7.0)
    assert m.mode_name == 'AUV-T' and m.mode.pending_alert == 1
    assert [a.id for a in m.pending_alerts()] == [1]
    assert m.nav.north == pytest.approx(14.0) and m.task.name == 'wp'
    out = console_snapshot.render(bag, 7.0, str(tmp_path / 'console_0007.0.png'))
    img = QtGui.QImage(out)
    assert img.width() >= 1200 and img.height() == WINDOW_SIZE[1]
    m0 = console_snapshot.model_at(bag, 3.0)
    assert m0.alerts == {} and m0.nav.north == pytest.approx(6.0)


def test_link_stats_and_tether_state(console, tmp_path):
    w, model, _pub = console
    from hrov_msgs.msg import LinkStats, TetherState
    import rospy
    for k, (ev, nbytes) in enumerate([(0, 40), (1, 120), (2, 30), (1, 200)]):
        f = LinkStats()
        f.header.stamp = rospy.Time.from_sec(2.0 + k)
        f.event, f.frame_bytes = ev, nbytes
        if nbytes == 200:
            f.groups, f.group_bits = ['hrov_state', 'image'], [174, 1200]
        model.ingest('/topside/link/stats', f)
    assert [(t, s, r) for t, s, r in model.payload if s == s] == [(2.0, 320.0, pytest.approx(float('nan'), nan_ok=True))]
    assert [r for _t, _s, r in model.payload if r == r] == [960.0, 1600.0]
    assert model.link['lost'] == 1
    ts = TetherState()
    ts.connected, ts.tension = False, 12.5
    model.ingest('/topside/tether/tension', ts)
    model.ingest('/topside/camera/image', camera_image(100, 50))
    model.image_source = ImageRequest.CAMERA
    w.refresh()
    assert w.values['tension'].text() == '12.5 N' and w.values['tether'].text() == 'disconnected'
    assert w.btn_cable.text() == 'Connect cable'
    assert w.values['link'].text() == 'last frame 0.0 s ago, 1 frames lost'
    assert model.image_info() == (100, 50, pytest.approx(100 * 50 * 8 / 1200.0))
    assert 'compression 33.3:1' in w.image_info.text()
    out = str(tmp_path / 'c.png')
    w.grab_png(out)


def test_snapshot_is_quiet_headless(tmp_path):
    """A headless snapshot (as the run report makes, about 45 per make demo) prints none of the
    offscreen plugin's 'This plugin does not support propagateSizeHints()' lines and no
    XDG_RUNTIME_DIR warning; a real Qt message would still get through (qt_message)."""
    import subprocess
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    env = {k: v for k, v in os.environ.items() if k not in ('DISPLAY', 'WAYLAND_DISPLAY', 'XDG_RUNTIME_DIR',
                                                            'QT_QPA_PLATFORM')}
    code = ('import sys\n'
            'from hrov_operator import console_snapshot as cs\n'
            'cs.render(sys.argv[1], 7.0, sys.argv[2])\n'
            'from PyQt5 import QtCore\n'
            'QtCore.qWarning(b"a real warning")\n')
    r = subprocess.run([sys.executable, '-c', code, bag, str(tmp_path / 'c.png')], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / 'c.png').exists()
    assert 'does not support' not in r.stderr and 'XDG_RUNTIME_DIR' not in r.stderr, r.stderr
    assert 'a real warning' in r.stderr


# ---- co-control (issue 21): the DOF mask with the mode buttons --------------------------------
def set_co(model, value, mask):
    m = OperationalMode()
    m.mode, m.dof_mask = value, mask
    m.name = cm.MODE_NAMES[value] if not mask else ('CO-T' if value == 3 else 'CO-UNT')
    model.ingest('/topside/mode', m)


@pytest.mark.parametrize('start,ticks,mode,mask', [
    (3, ['yaw'], 3, 8), (1, ['surge', 'yaw'], 1, 9), (4, ['heave'], 3, 4), (2, ['sway', 'surge'], 1, 3),
    (3, [], 3, 0)])
def test_cocontrol_button_sends_the_ticked_mask(console, qtbot, start, ticks, mode, mask):
    w, model, pub = console
    set_mode(model, start)
    w.refresh()
    for c in w.dof_checks.values():
        c.setChecked(False)
    for t in ticks:
        w.findChild(QtCore.QObject, 'dof_' + t).setChecked(True)
    qtbot.mouseClick(w.btn_cocontrol, QtCore.Qt.LeftButton)
    req = pub.on('/topside/cmd/mode_request')[-1]
    assert (req.mode, req.dof_mask) == (mode, mask)
    assert any('DOF mask none -> %s requested' % cm.mask_name(mask) in text for _, cat, text in model.logbook
               if cat == 'CONSOLE'), model.logbook


def test_cocontrol_shown_and_kept_across_the_cable(console, qtbot):
    w, model, pub = console
    set_co(model, 3, 8)
    from hrov_msgs.msg import SelectionStatus
    st = SelectionStatus()
    st.dof_source, st.dof_mask = [4, 4, 4, 2], 8
    model.ingest('/topside/refs/status', st)
    w.refresh()
    assert model.mode_name == 'CO-T'
    assert 'mode: CO-T' in w.mode_label.text()
    assert w.dof_checks[8].isChecked() and not w.dof_checks[1].isChecked()
    assert 'yaw: operator (joystick)' in w.dof_label.text() and 'surge: vehicle (hold)' in w.dof_label.text()
    qtbot.mouseClick(w.btn_cable, QtCore.Qt.LeftButton)   # disconnect keeps the mask
    req = pub.on('/topside/cmd/mode_request')[-1]
    assert (req.mode, req.dof_mask) == (1, 8)
    qtbot.mouseClick(w.mode_buttons['AUV-T'], QtCore.Qt.LeftButton)   # the AUV button gives the DOF back
    req = pub.on('/topside/cmd/mode_request')[-1]
    assert (req.mode, req.dof_mask) == (3, 0)
    set_co(model, 4, 0)
    w.refresh()
    assert not any(c.isChecked() for c in w.dof_checks.values())


@pytest.mark.parametrize('mode,mask,says', [(4, 8, 'only to the AUV modes'), (3, 16, 'outside [0, 15]'),
                                            (3, -1, 'outside [0, 15]'), (3, 2.0, 'outside [0, 15]')])
def test_bad_masks_are_refused_before_sending(console, mode, mask, says):
    w, model, pub = console
    with pytest.raises(cm.ConsoleError, match=says.replace('[', r'\[').replace(']', r'\]')):
        model.request_mode(mode, mask)
    assert not pub.on('/topside/cmd/mode_request')


def autopilot_status(**kw):
    from hrov_msgs.msg import AutopilotStatus
    a = AutopilotStatus()
    a.heartbeat_alive, a.armed, a.custom_mode, a.flight_mode = True, False, 19, 'MANUAL'
    a.flight_mode_wanted, a.flight_mode_confirmed, a.heartbeat_age_s = 'MANUAL', True, 0.3
    a.battery_voltage, a.battery_remaining = 15.8, 0.72
    a.passthrough, a.neutral_reason = 'active', 'disarmed'
    for k, v in kw.items():
        setattr(a, k, v)
    return a


def test_autopilot_view_shows_what_the_ardusub_node_publishes(qtbot):
    """hrov_ardusub's /hrov/vehicle/autopilot through the wired link: armed, flight mode,
    heartbeat age, battery and the passthrough switch; hidden in simulation (no autopilot)."""
    clock = [100.0]
    model = cm.ConsoleModel(now=lambda: clock[0])
    w = ConsoleWindow(model)
    qtbot.addWidget(w)
    w.show()
    assert not w.autopilot_box.isVisible()        # simulation: nothing to show
    assert cm.AUTOPILOT_TOPIC in cm.OPTIONAL      # subscribed when the vehicle side publishes it
    model.ingest(cm.AUTOPILOT_TOPIC, autopilot_status())
    w.refresh()
    v = w.autopilot_values
    assert w.autopilot_box.isVisible()
    assert v['armed'].text() == 'disarmed'
    assert v['flight mode'].text() == 'MANUAL'
    assert v['heartbeat'].text() == '0.3 s ago'
    assert v['battery'].text() == '15.8 V, 72 %'
    assert v['motors'].text() == 'active'
    assert v['outputs'].text() == 'neutral: disarmed'
    assert 'c62828' not in v['heartbeat'].styleSheet()
    # No new message for 2 s: the age grows on the console itself and turns red.
    clock[0] += 2.0
    w.refresh()
    assert v['heartbeat'].text() == '2.3 s ago' and 'c62828' in v['heartbeat'].styleSheet()
    # Armed and driving; then a GCS switches ArduSub to ALT_HOLD and the heartbeat is lost.
    model.ingest(cm.AUTOPILOT_TOPIC, autopilot_status(armed=True, neutral_reason=''))
    w.refresh()
    assert v['armed'].text() == 'ARMED' and v['outputs'].text() == 'following the command'
    model.ingest(cm.AUTOPILOT_TOPIC, autopilot_status(
        armed=True, custom_mode=2, flight_mode='ALT_HOLD', flight_mode_confirmed=False, heartbeat_alive=False,
        heartbeat_age_s=2.4, battery_voltage=float('nan'), battery_remaining=float('nan'),
        neutral_reason='autopilot heartbeat lost'))
    w.refresh()
    assert v['flight mode'].text() == 'ALT_HOLD (wanted MANUAL)' and 'c62828' in v['flight mode'].styleSheet()
    assert v['heartbeat'].text() == '2.4 s ago (LOST)' and 'c62828' in v['heartbeat'].styleSheet()
    assert v['battery'].text() == 'no data'
    assert v['outputs'].text() == 'neutral: autopilot heartbeat lost'
    # Wrench mode (no switch) and a refused switch.
    model.ingest(cm.AUTOPILOT_TOPIC, autopilot_status(passthrough='idle'))
    w.refresh()
    assert v['motors'].text() == 'ArduSub allocates (wrench mode)'
    model.ingest(cm.AUTOPILOT_TOPIC, autopilot_status(passthrough='failed', heartbeat_age_s=float('inf')))
    w.refresh()
    assert v['motors'].text() == 'failed' and 'c62828' in v['motors'].styleSheet()
    assert v['heartbeat'].text() == 'never'


def vertical_report(t, decision, phase, note='', decided=False, **kw):
    """A report as hrov_avoidance's verticalReportJson writes it (vertical_test.cpp checks that
    format on the C++ side): keys in that order, +inf and NaN as null."""
    import json
    d = {'t': t, 'decision': decision, 'phase': phase, 'active': phase != 'idle', 'decided': decided,
         'cost_around': None, 'cost_under': None, 'cost_over': None, 'range_m': None, 'depth_ref_m': None,
         'clearance_m': None, 'note': note}
    d.update(kw)
    return String(data=json.dumps(d, separators=(',', ':')))


def test_vertical_avoidance_box_and_logbook(qtbot, tmp_path):
    """The vertical decision from /topside/avoidance/vertical (hrov_avoidance publishes it on
    hrov/avoidance/vertical, the wired link relays it): the box shows the decision, its three
    costs (the chosen one bold, infeasible ones named), the obstacle range, passage depth and the
    clearance once proven; the logbook (and its file) gets one line per decision or phase
    change, none for a repeated report."""
    model = cm.ConsoleModel(now=lambda: 400.0, run_dir=str(tmp_path))
    w = ConsoleWindow(model)
    qtbot.addWidget(w)
    w.show()
    assert cm.VERTICAL_TOPIC in cm.OPTIONAL
    assert not w.vertical_box.isVisible()          # vertical avoidance off: nothing shown
    n0 = len(model.logbook)
    # The keel of an ice wall: under is cheapest, the vehicle heaves down probing.
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(
        331.2, 'under', 'heave', decided=True, cost_around=82.9, cost_under=33.1, range_m=40.0, depth_ref_m=14.3,
        note='horizontal way blocked at 40 m: cost around 82.9, under 33.1, over inf: under'))
    w.refresh()
    v = w.vertical_values
    assert w.vertical_box.isVisible()
    assert v['decision'].text() == 'under (heave)'
    assert v['cost around'].text() == '82.9 m' and v['cost under'].text() == '33.1 m'
    assert v['cost over'].text() == 'infeasible'
    assert 'bold' in v['cost under'].styleSheet() and 'bold' not in v['cost around'].styleSheet()
    assert v['obstacle'].text() == '40.0 m' and v['passage depth'].text() == '14.3 m'
    assert v['clearance'].text() == 'probing'
    assert model.logbook[-1] == (331.2, 'AVOID', 'vertical avoidance: under (cost around 82.9 m, under 33.1 m, '
                                                 'over infeasible; obstacle at 40.0 m)')
    # The same state again (e.g. the latched message on a reconnect): no new line.
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(
        331.2, 'under', 'heave', cost_around=82.9, cost_under=33.1, range_m=40.0, depth_ref_m=14.3))
    assert len(model.logbook) == n0 + 1
    # The fan sees the way free: passing under with the proven clearance.
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(
        352.0, 'under', 'pass', cost_around=82.9, cost_under=33.1, range_m=20.6, depth_ref_m=23.5, clearance_m=5.7,
        note='way free at 23.3 m: passing under at 23.5 m for 40.6 m'))
    w.refresh()
    assert v['decision'].text() == 'under (pass)' and v['clearance'].text() == '5.7 m'
    assert v['passage depth'].text() == '23.5 m'
    assert model.logbook[-1] == (352.0, 'AVOID', 'vertical avoidance: under, pass, clearance 5.7 m at 23.5 m '
                                                 '(way free at 23.3 m: passing under at 23.5 m for 40.6 m)')
    # Passed: back to the mission's depth.
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(390.5, 'none', 'idle', note="passed: the mission's depth resumes",
                                                    cost_around=82.9, cost_under=33.1))
    w.refresh()
    assert v['decision'].text() == 'none' and v['cost under'].text() == '-' and v['clearance'].text() == '-'
    assert len(model.logbook) == n0 + 3
    # Around (no vertical way): the horizontal methods go on.
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(
        420.0, 'around', 'idle', decided=True, cost_around=30.2, range_m=38.0,
        note='horizontal way blocked at 38 m: cost around 30.2, under inf, over inf: around'))
    w.refresh()
    assert v['decision'].text() == 'around' and 'bold' in v['cost around'].styleSheet()
    assert v['cost under'].text() == v['cost over'].text() == 'infeasible'
    with open(os.path.join(str(tmp_path), 'console_logbook.txt')) as f:
        lines = [l for l in f.read().splitlines() if 'AVOID' in l]
    assert len(lines) == 4 and 'vertical avoidance: around' in lines[-1]


@pytest.mark.parametrize('text,says', [
    ('not json', 'not JSON'),
    ('[1, 2]', 'must be a JSON object'),
    ('{"t": 1, "decision": "sideways", "phase": "idle"}', "decision = 'sideways'"),
    ('{"t": 1, "decision": "under", "phase": "dive"}', "phase = 'dive'"),
    ('{"t": -3, "decision": "under", "phase": "idle"}', 't = -3'),
    ('{"t": 1, "decision": "under", "phase": "pass", "clearance_m": -2}', 'clearance_m = -2'),
    ('{"t": 1, "decision": "under", "phase": "pass", "cost_under": "cheap"}', "cost_under = 'cheap'"),
])
def test_bad_vertical_reports_are_logged_and_the_last_good_one_kept(text, says):
    model = cm.ConsoleModel(now=lambda: 5.0)
    model.ingest(cm.VERTICAL_TOPIC, vertical_report(1.0, 'over', 'heave', decided=True, cost_over=30.0))
    good = dict(model.vertical)
    model.ingest(cm.VERTICAL_TOPIC, String(data=text))
    assert model.vertical == good
    assert model.logbook[-1][1] == 'ERROR' and says in model.logbook[-1][2], model.logbook[-1]
