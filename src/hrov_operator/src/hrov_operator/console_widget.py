"""PyQt5 widgets of the operator console (thesis 7.1.4, Fig. 7.2; alert dialogs of appendix B).

The window only reads a ConsoleModel and calls its actions; it never touches ROS, so it runs
the same live (console_ros.py), from a bag (console_snapshot.py) and in the tests.
"""
import math

import numpy as np
from PyQt5 import QtCore, QtGui, QtWidgets

from hrov_msgs.msg import ImageRequest

from . import console_model as cm
from . import palette

WINDOW_SIZE = (1280, 800)


def _fmt(v, unit, nd=1):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return 'no data'
    return ('%.' + str(nd) + 'f %s') % (v, unit)


def image_to_qimage(img):
    """sensor_msgs/Image (mono8, mono16, rgb8, bgr8, rgba8, bgra8) -> QImage (a copy)."""
    enc = img.encoding.lower()
    data = np.frombuffer(bytes(img.data), dtype=np.uint8)
    w, h, step = img.width, img.height, img.step
    if w == 0 or h == 0 or len(data) < step * h:
        raise cm.ConsoleError('image %dx%d step %d has %d bytes' % (w, h, step, len(data)))
    rows = data[:step * h].reshape(h, step)
    if enc in ('mono8', '8uc1'):
        arr, fmt = np.ascontiguousarray(rows[:, :w]), QtGui.QImage.Format_Grayscale8
    elif enc in ('mono16', '16uc1'):
        v = rows[:, :2 * w].copy().view('>u2' if img.is_bigendian else '<u2').astype(np.float64)
        top = v.max() or 1.0
        arr, fmt = np.ascontiguousarray((v * 255.0 / top).astype(np.uint8)), QtGui.QImage.Format_Grayscale8
    elif enc in ('rgb8', 'bgr8'):
        px = rows[:, :3 * w].reshape(h, w, 3)
        if enc == 'bgr8':
            px = px[:, :, ::-1]
        arr, fmt = np.ascontiguousarray(px), QtGui.QImage.Format_RGB888
    elif enc in ('rgba8', 'bgra8'):
        px = rows[:, :4 * w].reshape(h, w, 4)
        if enc == 'bgra8':
            px = px[:, :, [2, 1, 0, 3]]
        arr, fmt = np.ascontiguousarray(px), QtGui.QImage.Format_RGBA8888
    else:
        raise cm.ConsoleError('unsupported image encoding %r' % img.encoding)
    bpl = arr.strides[0]
    return QtGui.QImage(arr.data, w, h, bpl, fmt).copy()


class ImageView(QtWidgets.QWidget):
    """The decoded image as received; the ROI is drawn with the mouse (press, drag, release)."""
    roiDrawn = QtCore.pyqtSignal(int, int, int, int)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setMinimumSize(340, 240)
        self.qimage = None
        self.roi = None
        self._drag = None
        self.setMouseTracking(False)

    def set_image(self, qimage, roi):
        self.qimage, self.roi = qimage, roi
        self.update()

    def image_rect(self):
        """Where the image is drawn (aspect kept, centred)."""
        if self.qimage is None:
            return QtCore.QRectF(self.rect())
        W, H = self.width(), self.height()
        s = min(W / self.qimage.width(), H / self.qimage.height())
        w, h = self.qimage.width() * s, self.qimage.height() * s
        return QtCore.QRectF((W - w) / 2, (H - h) / 2, w, h)

    def to_image(self, pos):
        r = self.image_rect()
        s = self.qimage.width() / r.width()
        return (pos.x() - r.x()) * s, (pos.y() - r.y()) * s

    def to_widget(self, x, y):
        r = self.image_rect()
        s = r.width() / self.qimage.width()
        return QtCore.QPointF(r.x() + x * s, r.y() + y * s)

    def mousePressEvent(self, ev):
        if self.qimage is not None and ev.button() == QtCore.Qt.LeftButton:
            self._drag = (ev.pos(), ev.pos())

    def mouseMoveEvent(self, ev):
        if self._drag is not None:
            self._drag = (self._drag[0], ev.pos())
            self.update()

    def mouseReleaseEvent(self, ev):
        if self._drag is not None and ev.button() == QtCore.Qt.LeftButton:
            a, _ = self._drag
            self._drag = None
            x0, y0 = self.to_image(a)
            x1, y1 = self.to_image(ev.pos())
            self.roiDrawn.emit(int(round(x0)), int(round(y0)), int(round(x1)), int(round(y1)))
            self.update()

    def paintEvent(self, _ev):
        p = QtGui.QPainter(self)
        p.fillRect(self.rect(), QtGui.QColor(20, 20, 24))
        if self.qimage is None:
            p.setPen(QtGui.QColor(200, 200, 200))
            p.drawText(self.rect(), QtCore.Qt.AlignCenter, 'no data')
            return
        p.drawImage(self.image_rect(), self.qimage)
        pen = QtGui.QPen(QtGui.QColor(255, 210, 0), 2)
        p.setPen(pen)
        if self.roi is not None:
            x0, y0, x1, y1 = self.roi
            p.drawRect(QtCore.QRectF(self.to_widget(x0, y0), self.to_widget(x1, y1)))
        if self._drag is not None:
            pen.setStyle(QtCore.Qt.DashLine)
            p.setPen(pen)
            p.drawRect(QtCore.QRect(self._drag[0], self._drag[1]))


class MapView(QtWidgets.QWidget):
    """Top-down map (north up, east right): track, mission path / target, vehicle, ship."""

    def __init__(self, model, parent=None):
        super().__init__(parent)
        self.model = model
        self.setMinimumSize(260, 220)

    def extent(self):
        m = self.model
        pts = [(n, e) for _, n, e in m.track] + list(m.path) + [(0.0, 0.0)]
        if m.nav is not None:
            pts.append((m.nav.north, m.nav.east))
        if m.task is not None and m.task.type != 0:
            pts.append((m.task.target_north, m.task.target_east))
        ns, es = [p[0] for p in pts], [p[1] for p in pts]
        cn, ce = (max(ns) + min(ns)) / 2, (max(es) + min(es)) / 2
        half = max(10.0, (max(ns) - min(ns)) / 2 * 1.15, (max(es) - min(es)) / 2 * 1.15)
        return cn, ce, half

    def paintEvent(self, _ev):
        p = QtGui.QPainter(self)
        p.setRenderHint(QtGui.QPainter.Antialiasing)
        p.fillRect(self.rect(), QtGui.QColor(*palette.BACKGROUND))
        m = self.model
        cn, ce, half = self.extent()
        W, H = self.width(), self.height()
        s = min(W, H) / (2 * half)

        def px(n, e):
            return QtCore.QPointF(W / 2 + (e - ce) * s, H / 2 - (n - cn) * s)

        # grid every 10 m
        p.setPen(QtGui.QPen(QtGui.QColor(*palette.GRID), 0.5))
        step = 10.0 if half < 60 else 50.0
        for k in range(int(math.floor((ce - half * W / H) / step)), int(math.ceil((ce + half * W / H) / step)) + 1):
            a = px(cn, k * step)
            p.drawLine(QtCore.QPointF(a.x(), 0), QtCore.QPointF(a.x(), H))
        for k in range(int(math.floor((cn - half) / step)), int(math.ceil((cn + half) / step)) + 1):
            a = px(k * step, ce)
            p.drawLine(QtCore.QPointF(0, a.y()), QtCore.QPointF(W, a.y()))
        if m.path:
            p.setPen(QtGui.QPen(QtGui.QColor(*palette.PATH), 1.5, QtCore.Qt.DashLine))
            p.drawPolyline(QtGui.QPolygonF([px(n, e) for n, e in m.path]))
        if len(m.track) > 1:
            p.setPen(QtGui.QPen(QtGui.QColor(*palette.TRAJECTORY), 1.5))
            p.drawPolyline(QtGui.QPolygonF([px(n, e) for _, n, e in m.track]))
        if m.task is not None and m.task.type != 0:
            c = px(m.task.target_north, m.task.target_east)
            p.setPen(QtGui.QPen(QtGui.QColor(*palette.TARGET), 2))
            p.drawLine(c + QtCore.QPointF(-6, -6), c + QtCore.QPointF(6, 6))
            p.drawLine(c + QtCore.QPointF(-6, 6), c + QtCore.QPointF(6, -6))
        ship = px(0.0, 0.0)
        p.setPen(QtCore.Qt.NoPen)
        p.setBrush(QtGui.QColor(*palette.SHIP))
        p.drawPolygon(QtGui.QPolygonF([ship + QtCore.QPointF(0, -7), ship + QtCore.QPointF(-6, 5),
                                       ship + QtCore.QPointF(6, 5)]))
        if m.nav is not None:
            c = px(m.nav.north, m.nav.east)
            yaw = m.nav.yaw
            f = QtCore.QPointF(math.sin(yaw), -math.cos(yaw))   # heading in screen coordinates
            r = QtCore.QPointF(math.cos(yaw), math.sin(yaw))
            p.setBrush(QtGui.QColor(*palette.VEHICLE))
            p.drawPolygon(QtGui.QPolygonF([c + f * 10, c - f * 6 + r * 6, c - f * 6 - r * 6]))
        p.setPen(QtGui.QColor(220, 220, 220))
        p.drawText(6, 14, 'map (N up), grid %g m' % step)


class PayloadPlot(QtWidgets.QWidget):
    """Payload sent / received per frame (bits) against time (from /topside/link/stats)."""

    def __init__(self, model, parent=None):
        super().__init__(parent)
        self.model = model
        self.setMinimumSize(260, 110)

    def paintEvent(self, _ev):
        p = QtGui.QPainter(self)
        p.setRenderHint(QtGui.QPainter.Antialiasing)
        p.fillRect(self.rect(), QtGui.QColor(250, 250, 250))
        p.setPen(QtGui.QColor(60, 60, 60))
        p.drawText(6, 14, 'payload per frame (bits): sent / received')
        data = list(self.model.payload)
        if not data:
            p.drawText(self.rect(), QtCore.Qt.AlignCenter, 'no data (no /topside/link/stats)')
            return
        arr = np.array(data, dtype=float)
        t0, t1 = arr[:, 0].min(), arr[:, 0].max()
        finite = arr[:, 1:][np.isfinite(arr[:, 1:])]
        top = max(1.0, float(finite.max()) if finite.size else 1.0) * 1.1
        L, T, R, B = 44, 22, self.width() - 8, self.height() - 18
        p.drawLine(L, B, R, B)
        p.drawLine(L, T, L, B)
        p.drawText(2, T + 10, '%d' % top)
        p.drawText(2, B, '0')
        p.drawText(L, self.height() - 3, '%.0f s' % t0)
        p.drawText(R - 50, self.height() - 3, '%.0f s' % t1)
        span = max(1e-6, t1 - t0)
        for col, colour in ((1, palette.SENT), (2, palette.RECEIVED)):
            pts = [QtCore.QPointF(L + (t - t0) / span * (R - L), B - v / top * (B - T))
                   for t, v in zip(arr[:, 0], arr[:, col]) if math.isfinite(v)]
            if pts:
                p.setPen(QtGui.QPen(QtGui.QColor(*colour), 1.5))
                p.drawPolyline(QtGui.QPolygonF(pts))


class AlertDialog(QtWidgets.QDialog):
    """An alert of appendix B (Fig. B.1-B.3) with one button per option the alert carries."""
    answered = QtCore.pyqtSignal(int, str)

    def __init__(self, alert, parent=None):
        super().__init__(parent)
        self.alert = alert
        self.setWindowTitle(cm.ALERT_TITLES.get(alert.type, 'Alert'))
        lay = QtWidgets.QVBoxLayout(self)
        title = QtWidgets.QLabel('<b>%s</b>' % cm.ALERT_TITLES.get(alert.type, 'Alert'))
        lay.addWidget(title)
        lay.addWidget(QtWidgets.QLabel(alert.text))
        if math.isfinite(alert.value) and alert.value != 0.0:
            unit = 'N' if alert.type == alert.TYPE_TETHER_FORCE else 'm'
            lay.addWidget(QtWidgets.QLabel('measured: %.2f %s' % (alert.value, unit)))
        if alert.stops_vehicle:
            lay.addWidget(QtWidgets.QLabel('The vehicle is stopped until you answer.'))
        row = QtWidgets.QHBoxLayout()
        self.buttons = {}
        for opt in alert.options:
            b = QtWidgets.QPushButton(cm.OPTION_LABELS.get(opt, opt))
            b.setObjectName('option_' + opt)
            b.clicked.connect(lambda _c=False, o=opt: self._answer(o))
            row.addWidget(b)
            self.buttons[opt] = b
        lay.addLayout(row)

    def _answer(self, option):
        self.answered.emit(self.alert.id, option)
        self.accept()


class ConsoleWindow(QtWidgets.QMainWindow):
    def __init__(self, model, title='HROV operator console', dialogs=True):
        super().__init__()
        self.model = model
        self.dialogs_enabled = dialogs
        self.dialogs = {}        # alert id -> AlertDialog
        self.setWindowTitle(title)
        self.resize(*WINDOW_SIZE)
        central = QtWidgets.QWidget()
        self.setCentralWidget(central)
        outer = QtWidgets.QVBoxLayout(central)
        self.alert_banner = QtWidgets.QLabel('')
        self.alert_banner.setStyleSheet('background:#c62828;color:white;font-weight:bold;padding:4px')
        self.alert_banner.setVisible(False)
        outer.addWidget(self.alert_banner)
        grid = QtWidgets.QHBoxLayout()
        outer.addLayout(grid, 1)
        grid.addLayout(self._image_column(), 3)
        grid.addLayout(self._status_column(), 2)
        grid.addLayout(self._control_column(), 2)
        model.listeners.append(self._on_change)
        self.refresh()

    # ---------------------------------------------------------------- layout
    def _image_column(self):
        col = QtWidgets.QVBoxLayout()
        row = QtWidgets.QHBoxLayout()
        self.btn_sonar = QtWidgets.QRadioButton('Sonar')
        self.btn_camera = QtWidgets.QRadioButton('Camera')
        self.btn_sonar.setChecked(self.model.image_source == ImageRequest.SONAR)
        self.btn_camera.setChecked(self.model.image_source == ImageRequest.CAMERA)
        self.btn_sonar.toggled.connect(lambda on: on and self._guard(self.model.set_image_source, ImageRequest.SONAR))
        self.btn_camera.toggled.connect(lambda on: on and self._guard(self.model.set_image_source, ImageRequest.CAMERA))
        row.addWidget(self.btn_sonar)
        row.addWidget(self.btn_camera)
        row.addStretch(1)
        col.addLayout(row)
        self.image_view = ImageView()
        self.image_view.roiDrawn.connect(self._roi_drawn)
        col.addWidget(self.image_view, 1)
        self.image_info = QtWidgets.QLabel('no data')
        col.addWidget(self.image_info)
        form = QtWidgets.QHBoxLayout()
        form.addWidget(QtWidgets.QLabel('compression ratio'))
        self.spin_ratio = QtWidgets.QSpinBox()
        self.spin_ratio.setRange(*cm.RATIO_RANGE)
        self.spin_ratio.setValue(int(self.model.compression_ratio))
        self.spin_ratio.editingFinished.connect(lambda: self._guard(self.model.set_compression, self.spin_ratio.value()))
        form.addWidget(self.spin_ratio)
        form.addWidget(QtWidgets.QLabel('ROI shift'))
        self.spin_shift = QtWidgets.QSpinBox()
        self.spin_shift.setRange(*cm.ROI_SHIFT_RANGE)
        self.spin_shift.setValue(self.model.roi_shift)
        self.spin_shift.editingFinished.connect(lambda: self._guard(self.model.set_roi_shift, self.spin_shift.value()))
        form.addWidget(self.spin_shift)
        self.btn_clear_roi = QtWidgets.QPushButton('Clear ROI')
        self.btn_clear_roi.clicked.connect(lambda: self._guard(self.model.clear_roi))
        form.addWidget(self.btn_clear_roi)
        col.addLayout(form)
        col.addWidget(QtWidgets.QLabel('Payload'))
        self.payload_plot = PayloadPlot(self.model)
        col.addWidget(self.payload_plot)
        return col

    def _status_column(self):
        col = QtWidgets.QVBoxLayout()
        self.mode_label = QtWidgets.QLabel('mode: unknown')
        self.mode_label.setStyleSheet('font-size:20px;font-weight:bold;padding:4px')
        col.addWidget(self.mode_label)
        box = QtWidgets.QGroupBox('Vehicle')
        form = QtWidgets.QFormLayout(box)
        self.values = {}
        for key in ('depth', 'altitude', 'heading', 'speed', 'position', 'task', 'references', 'tether',
                    'tension', 'obstacle', 'link'):
            lab = QtWidgets.QLabel('no data')
            self.values[key] = lab
            form.addRow(key, lab)
        col.addWidget(box)
        # The real vehicle's autopilot (hrov_ardusub); hidden in simulation, where there is none.
        self.autopilot_box = QtWidgets.QGroupBox('Autopilot (ArduSub)')
        form = QtWidgets.QFormLayout(self.autopilot_box)
        self.autopilot_values = {}
        for key in ('armed', 'flight mode', 'heartbeat', 'battery', 'motors', 'outputs'):
            lab = QtWidgets.QLabel('no data')
            lab.setWordWrap(True)
            self.autopilot_values[key] = lab
            form.addRow(key, lab)
        self.autopilot_box.setVisible(False)
        col.addWidget(self.autopilot_box)
        # The vertical avoidance's decision (issue 21); hidden until the vehicle reports one
        # (the vertical avoidance is off by default).
        self.vertical_box = QtWidgets.QGroupBox('Vertical avoidance')
        form = QtWidgets.QFormLayout(self.vertical_box)
        self.vertical_values = {}
        for key in ('decision', 'cost around', 'cost under', 'cost over', 'obstacle', 'passage depth', 'clearance'):
            lab = QtWidgets.QLabel('no data')
            self.vertical_values[key] = lab
            form.addRow(key, lab)
        self.vertical_box.setVisible(False)
        col.addWidget(self.vertical_box)
        self.map_view = MapView(self.model)
        col.addWidget(self.map_view, 1)
        return col

    def _control_column(self):
        col = QtWidgets.QVBoxLayout()
        box = QtWidgets.QGroupBox('Operational mode')
        g = QtWidgets.QGridLayout(box)
        self.mode_buttons = {}
        for i, name in enumerate(('AUV-T', 'ROV-T', 'AUV-UNT', 'ROV-UNT')):
            b = QtWidgets.QPushButton(name)
            b.setObjectName('mode_' + name)
            b.setCheckable(True)
            b.clicked.connect(lambda _c=False, n=name: self._guard(self.model.request_mode, n))
            g.addWidget(b, i // 2, i % 2)
            self.mode_buttons[name] = b
        self.btn_cable = QtWidgets.QPushButton('Disconnect cable')
        self.btn_cable.clicked.connect(lambda: self._guard(self.model.toggle_cable))
        g.addWidget(self.btn_cable, 2, 0, 1, 2)
        self.chk_avoid = QtWidgets.QCheckBox('obstacle avoidance')
        self.chk_avoid.setChecked(self.model.avoidance)
        self.chk_avoid.clicked.connect(lambda on: self._guard(self.model.set_avoidance, on))
        g.addWidget(self.chk_avoid, 3, 0, 1, 2)
        # Co-control (issue 21): the DOF the operator takes; the vehicle keeps the others.
        self.dof_checks = {}
        row = QtWidgets.QHBoxLayout()
        for name, bit in cm.DOF_BITS:
            c = QtWidgets.QCheckBox(name)
            c.setObjectName('dof_' + name.split('/')[0])
            row.addWidget(c)
            self.dof_checks[bit] = c
        g.addLayout(row, 4, 0, 1, 2)
        self.btn_cocontrol = QtWidgets.QPushButton('Co-control (ticked DOF)')
        self.btn_cocontrol.setObjectName('btn_cocontrol')
        self.btn_cocontrol.clicked.connect(lambda: self._guard(self.model.set_dof_mask, self._ticked_mask()))
        g.addWidget(self.btn_cocontrol, 5, 0, 1, 2)
        self.dof_label = QtWidgets.QLabel('DOF: -')
        self.dof_label.setObjectName('dof_label')
        self.dof_label.setWordWrap(True)
        g.addWidget(self.dof_label, 6, 0, 1, 2)
        col.addWidget(box)

        box = QtWidgets.QGroupBox('Mission')
        g = QtWidgets.QGridLayout(box)
        self.btn_load = QtWidgets.QPushButton('Load mission...')
        self.btn_load.clicked.connect(self._load_mission)
        self.btn_start = QtWidgets.QPushButton('Start mission')
        self.btn_start.clicked.connect(lambda: self._guard(self.model.start_mission))
        self.btn_stop = QtWidgets.QPushButton('Stop (abort task)')
        self.btn_stop.clicked.connect(lambda: self._guard(self.model.stop_mission))
        g.addWidget(self.btn_load, 0, 0)
        g.addWidget(self.btn_start, 0, 1)
        g.addWidget(self.btn_stop, 0, 2)
        self.wp = {}
        for j, (k, v) in enumerate((('north', 0.0), ('east', 0.0), ('depth', 5.0), ('speed', 0.5))):
            s = QtWidgets.QDoubleSpinBox()
            s.setRange(-10000 if k in ('north', 'east') else 0.0, 10000 if k in ('north', 'east') else (60 if k == 'depth' else 2.0))
            s.setDecimals(1)
            s.setSingleStep(0.1 if k == 'speed' else 1.0)
            s.setValue(v)
            s.setPrefix(k[0].upper() + ' ')
            self.wp[k] = s
            g.addWidget(s, 1 + j // 2, j % 2)
        self.btn_wp = QtWidgets.QPushButton('Send waypoint')
        self.btn_wp.clicked.connect(lambda: self._guard(self.model.send_waypoint, self.wp['north'].value(),
                                                        self.wp['east'].value(), self.wp['depth'].value(),
                                                        self.wp['speed'].value()))
        g.addWidget(self.btn_wp, 1, 2, 2, 1)
        col.addWidget(box)

        box = QtWidgets.QGroupBox('Logbook')
        v = QtWidgets.QVBoxLayout(box)
        self.log_view = QtWidgets.QPlainTextEdit()
        self.log_view.setReadOnly(True)
        self.log_view.setLineWrapMode(QtWidgets.QPlainTextEdit.NoWrap)
        self.log_view.setStyleSheet('font-family:monospace;font-size:10px')
        v.addWidget(self.log_view, 1)
        row = QtWidgets.QHBoxLayout()
        self.note_edit = QtWidgets.QLineEdit()
        self.note_edit.setPlaceholderText('operator note')
        self.note_edit.returnPressed.connect(self._send_note)
        self.btn_note = QtWidgets.QPushButton('Add note')
        self.btn_note.clicked.connect(self._send_note)
        row.addWidget(self.note_edit, 1)
        row.addWidget(self.btn_note)
        v.addLayout(row)
        col.addWidget(box, 1)
        self.status_line = QtWidgets.QLabel('')
        self.status_line.setWordWrap(True)
        col.addWidget(self.status_line)
        return col

    # ---------------------------------------------------------------- actions
    def _guard(self, fn, *args):
        """Runs an operator action; a refused one shows its reason in the status line."""
        try:
            r = fn(*args)
            self.status_line.setText('')
            return r
        except cm.ConsoleError as exc:
            self.status_line.setText('<span style="color:#c62828">%s</span>' % exc)
            return None
        finally:
            self.refresh()

    def _roi_drawn(self, x0, y0, x1, y1):
        info = self.model.image_info()
        w, h = (info[0], info[1]) if info else (None, None)
        self._guard(self.model.set_roi, x0, y0, x1, y1, w, h)

    def _send_note(self):
        if self._guard(self.model.add_note, self.note_edit.text()) is not None:
            self.note_edit.clear()

    def _load_mission(self):
        path, _ = QtWidgets.QFileDialog.getOpenFileName(self, 'Mission file', '', 'Missions (*.txt *.mis);;All (*)')
        if path:
            self._guard(self.model.load_mission, path)

    def _on_change(self, kind):
        if kind == 'alert':
            self._sync_dialogs()

    def _sync_dialogs(self):
        pending = {a.id: a for a in self.model.pending_alerts()}
        for aid in list(self.dialogs):
            if aid not in pending:
                self.dialogs.pop(aid).close()
        if not self.dialogs_enabled:
            return
        for aid, a in pending.items():
            if aid not in self.dialogs:
                d = AlertDialog(a, self)
                d.answered.connect(lambda i, o: self._guard(self.model.answer_alert, i, o))
                self.dialogs[aid] = d
                d.show()

    def _ticked_mask(self):
        return sum(bit for bit, c in self.dof_checks.items() if c.isChecked())

    def _refresh_dof(self):
        """Per DOF: whose it is (the mask the vehicle reports) and where its reference comes
        from (/topside/refs/status); the tick boxes follow the vehicle's mask when it changes."""
        m = self.model
        mask = m.dof_mask
        if mask != getattr(self, '_shown_mask', None):
            for bit, c in self.dof_checks.items():
                c.setChecked(bool(mask & bit))
            self._shown_mask = mask
        st = m.refs_status
        src = list(getattr(st, 'dof_source', b'')) if st is not None else []
        if isinstance(src, (bytes, bytearray)):
            src = list(src)
        names = {0: 'off', 1: 'mission', 2: 'joystick', 3: 'avoidance', 4: 'hold'}
        parts = []
        for i, (name, bit) in enumerate(cm.DOF_BITS):
            who = 'operator' if mask & bit else 'vehicle'
            parts.append('%s: %s%s' % (name.split('/')[0], who, (' (%s)' % names.get(src[i], '?')) if i < len(src) else ''))
        self.dof_label.setText('DOF mask %s\n%s' % (cm.mask_name(mask), ', '.join(parts)))

    # ---------------------------------------------------------------- display
    def refresh(self):
        m = self.model
        name = m.mode_name
        stop = ' STOPPED' if (m.mode is not None and m.mode.stopped) else ''
        self.mode_label.setText('mode: %s%s' % (name, stop))
        col = palette.MODE_COLOURS_HEX.get(name, '#777777')
        self.mode_label.setStyleSheet('font-size:20px;font-weight:bold;padding:4px;color:white;background:%s' % col)
        for n, b in self.mode_buttons.items():
            b.setChecked(n == name)
        self._refresh_dof()
        conn = m.cable_connected()
        self.btn_cable.setText('Connect cable' if conn is False else 'Disconnect cable')
        self.btn_cable.setEnabled(conn is not None)
        v = self.values
        nav = m.nav
        if nav is not None:
            v['depth'].setText(_fmt(nav.depth, 'm', 2))
            v['altitude'].setText(_fmt(nav.altitude, 'm', 2))
            v['heading'].setText('%.1f deg' % (math.degrees(nav.yaw) % 360.0))
            v['speed'].setText('%.2f m/s (w %+.2f)' % (m.speed(), nav.w))
            v['position'].setText('N %.1f  E %.1f m' % (nav.north, nav.east))
        t = m.task
        if t is not None:
            states = {0: 'idle', 1: 'running', 2: 'paused', 3: 'done', 4: 'aborted'}
            if t.type == 0:
                v['task'].setText('none')
            elif math.isfinite(t.distance_to_target):
                v['task'].setText('%s %s, %.1f m to target' % (t.name or '-', states.get(t.state, '?'), t.distance_to_target))
            else:   # no target (e.g. the task is done): NaN in the status
                v['task'].setText('%s %s' % (t.name or '-', states.get(t.state, '?')))
        if m.refs_status is not None:
            v['references'].setText('%s (rejected %d)' % (m.refs_status.source_name, m.refs_status.rejected))
        v['tether'].setText('no data' if conn is None else ('connected' if conn else 'disconnected'))
        v['tension'].setText(_fmt(m.tension, 'N'))
        v['obstacle'].setText(_fmt(m.obstacle, 'm'))
        age = m.last_frame_age()
        lost = m.link.get('lost')
        link = 'no data' if age is None else 'last frame %.1f s ago' % age
        if lost is not None:
            link += ', %d frames lost' % lost
        v['link'].setText(link)
        v['link'].setStyleSheet('color:#c62828' if age is not None and age > 5.0 else '')
        ap = m.autopilot_view()
        self.autopilot_box.setVisible(ap is not None)
        for key, (text, alarm) in (ap or {}).items():
            self.autopilot_values[key].setText(text)
            self.autopilot_values[key].setStyleSheet('color:#c62828;font-weight:bold' if alarm else '')
        vv = m.vertical_view()
        self.vertical_box.setVisible(vv is not None)
        for key, text in (vv or {}).items():
            self.vertical_values[key].setText(text)
        if vv is not None:   # the chosen option in bold, as the mode label names the mode
            chosen = m.vertical['decision']
            for opt in ('around', 'under', 'over'):
                self.vertical_values['cost ' + opt].setStyleSheet('font-weight:bold' if opt == chosen else '')
        pend = m.pending_alerts()
        self.alert_banner.setVisible(bool(pend))
        if pend:
            a = pend[-1]
            self.alert_banner.setText('ALERT %d: %s: %s  [%s]' % (a.id, cm.ALERT_TITLES.get(a.type, 'alert'), a.text,
                                                                   ' / '.join(cm.OPTION_LABELS.get(o, o) for o in a.options)))
        img = m.images[m.image_source]
        qimg = None
        if img is not None:
            try:
                qimg = image_to_qimage(img)
            except cm.ConsoleError as exc:
                self.status_line.setText(str(exc))
        self.image_view.set_image(qimg, m.roi if m.image_source == ImageRequest.CAMERA else None)
        info = m.image_info()
        src = 'sonar' if m.image_source == ImageRequest.SONAR else 'camera'
        if info is None:
            self.image_info.setText('%s: no data' % src)
        else:
            ratio = 'compression %.1f:1' % info[2] if info[2] else 'compression ratio requested %.0f:1' % m.compression_ratio
            self.image_info.setText('%s image %d x %d px, %s%s' % (src, info[0], info[1], ratio,
                                                                  ', ROI %s' % (m.roi,) if m.roi else ''))
        text = '\n'.join(cm.format_log_line(*e) for e in m.logbook[-200:])
        if text != self.log_view.toPlainText():
            self.log_view.setPlainText(text)
            self.log_view.verticalScrollBar().setValue(self.log_view.verticalScrollBar().maximum())
        self.map_view.update()
        self.payload_plot.update()

    def grab_png(self, path):
        """Renders the window (and any open alert dialog over it) to a PNG."""
        self.refresh()
        QtWidgets.QApplication.processEvents()
        pix = self.grab()
        if self.dialogs:
            p = QtGui.QPainter(pix)
            for d in self.dialogs.values():
                dp = d.grab()
                p.drawPixmap((pix.width() - dp.width()) // 2, (pix.height() - dp.height()) // 2, dp)
            p.end()
        if not pix.save(path, 'PNG'):
            raise cm.ConsoleError('cannot write %s' % path)
        return path
