"""The shipped RViz configs (no display, no ROS master): every display is of a class whose
topic type is known (hrov_bringup.rviz_config, which the conventions rostest uses to check
the topics are published), and the saved window layout leaves the 3D view most of the window.

The layout is checked by restoring the file's QMainWindow State into a Qt main window with
RViz's dock and toolbar object names (the panel names, "Tools") on Qt's offscreen platform,
at the file's window size, and measuring the central widget (RViz's render panel)."""
import os
import sys

import pytest
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))
from hrov_bringup import rviz_config  # noqa: E402

FILES = rviz_config.shipped_rviz_files()
# The 3D view's share of the window at the file's own size (measured under Xvfb for
# hrov.rviz at 1400 x 900: 758 x 743 px, against 70 px of width before).
MIN_VIEW_WIDTH_SHARE = 0.5
MIN_VIEW_HEIGHT_SHARE = 0.7


def test_files_are_shipped():
    assert any(f.endswith('hrov_bringup/rviz/hrov.rviz') for f in FILES), FILES


@pytest.mark.parametrize('path', FILES, ids=os.path.basename)
def test_displays_known(path):
    topics, fixed, frames = rviz_config.requirements(path)
    assert topics and fixed == 'map', (topics, fixed)


def view_size(path):
    """(window w, h), (central widget w, h) with the file's layout restored."""
    os.environ.setdefault('QT_QPA_PLATFORM', 'offscreen')
    from PyQt5.QtCore import QByteArray
    from PyQt5.QtWidgets import QApplication, QDockWidget, QMainWindow, QWidget
    with open(path) as f:
        cfg = yaml.safe_load(f)
    geo = cfg.get('Window Geometry') or {}
    state = geo.get('QMainWindow State')
    assert state, '%s: no saved window layout (Window Geometry: QMainWindow State)' % path
    app = QApplication.instance() or QApplication([])
    mw = QMainWindow()
    central = QWidget()
    mw.setCentralWidget(central)
    mw.addToolBar('Tools').setObjectName('Tools')
    for p in cfg.get('Panels') or []:
        d = QDockWidget(p['Name'])
        d.setObjectName(p['Name'])
        d.setWidget(QWidget())
        mw.addDockWidget(1, d)   # Qt.LeftDockWidgetArea: the state moves each dock where it was saved
    mw.resize(int(geo['Width']), int(geo['Height']))
    assert mw.restoreState(QByteArray.fromHex(str(state).encode())), '%s: QMainWindow State does not restore' % path
    mw.show()
    for _ in range(10):
        app.processEvents()
    return (mw.width(), mw.height()), (central.width(), central.height())


@pytest.mark.parametrize('path', FILES, ids=os.path.basename)
def test_layout_leaves_the_3d_view_most_of_the_window(path):
    (w, h), (cw, ch) = view_size(path)
    assert cw >= MIN_VIEW_WIDTH_SHARE * w and ch >= MIN_VIEW_HEIGHT_SHARE * h, \
        '%s: the 3D view gets %d x %d px of a %d x %d window' % (path, cw, ch, w, h)
