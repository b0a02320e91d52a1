"""The console as it was at time T of a run, from the run's bag (for console_*.png in the run
folder). The bag holds the vehicle side (/hrov/...); the uplink list of
hrov_bringup/config/wired_link.yaml maps each to its /topside name, and a /topside topic recorded
in the bag itself is used instead of its /hrov source. Needs QT_QPA_PLATFORM=offscreen without X.

    from hrov_operator import console_snapshot
    console_snapshot.render('runs/x/run.bag', 130.2, 'runs/x/console_0130.2.png')
"""
import os

import yaml

from . import console_model as cm

_DEFAULT_UPLINK = [('/hrov/nav/state', '/topside/nav/state'), ('/hrov/mode', '/topside/mode'),
                   ('/hrov/mode_confirmation', '/topside/mode_confirmation'), ('/hrov/alerts', '/topside/alerts'),
                   ('/hrov/logbook', '/topside/logbook'), ('/hrov/control/task_status', '/topside/task_status'),
                   ('/hrov/control/errors', '/topside/control/errors'), ('/hrov/refs/status', '/topside/refs/status')]
# Vehicle topics the console would get once their topside relays exist.
_EXTRA = [('/hrov/control/path', '/topside/control/path')]


def uplink_map(wired_link_yaml=None):
    """{recorded topic: topside topic}."""
    pairs = list(_DEFAULT_UPLINK)
    path = wired_link_yaml
    if path is None:
        try:
            import rospkg
            path = os.path.join(rospkg.RosPack().get_path('hrov_bringup'), 'config', 'wired_link.yaml')
        except Exception:
            path = None
    if path and os.path.isfile(path):
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
        pairs = [(a, b) for a, b, *_ in doc.get('uplink', [])] or pairs
    out = dict(pairs + _EXTRA)
    for t in cm.SUBSCRIPTIONS:
        out.setdefault(t, t)
    for t in cm.OPTIONAL:
        out.setdefault(t, t)
    for src, dst in list(out.items()):
        out.setdefault(dst, dst)
    return out


def model_at(bag_path, t, run_dir=''):
    """A ConsoleModel fed with everything the console would have received up to time t (s)."""
    import rosbag
    import rospy
    if not os.path.isfile(bag_path):
        raise cm.ConsoleError('no bag %s' % bag_path)
    clock = {'t': 0.0}
    model = cm.ConsoleModel(now=lambda: clock['t'], run_dir=run_dir)
    mapping = uplink_map()
    with rosbag.Bag(bag_path) as bag:
        recorded = set(bag.get_type_and_topic_info().topics)
        use = {}
        for src, dst in mapping.items():
            if src not in recorded:
                continue
            if src != dst and dst in recorded:
                continue       # the topside copy itself was recorded: prefer it
            use[src] = dst
        if not use:
            return model
        for topic, msg, stamp in bag.read_messages(topics=sorted(use), end_time=rospy.Time.from_sec(max(t, 1e-9))):
            clock['t'] = stamp.to_sec()
            model.ingest(use[topic], msg)
    clock['t'] = float(t)
    return model


_APP = None


def app():
    """The process's QApplication (created once, offscreen when there is no display)."""
    global _APP
    from PyQt5 import QtWidgets
    if not os.environ.get('DISPLAY') and not os.environ.get('WAYLAND_DISPLAY'):
        os.environ.setdefault('QT_QPA_PLATFORM', 'offscreen')
    _APP = QtWidgets.QApplication.instance() or QtWidgets.QApplication(['hrov_console'])
    return _APP


def render(bag_path, t, out_png):
    """Renders the console at time t (s) of the run in bag_path to out_png; returns out_png."""
    app()
    from .console_widget import ConsoleWindow
    model = model_at(bag_path, t)
    w = ConsoleWindow(model, title='HROV console at t = %.1f s' % t)
    try:
        w.show()
        model._notify('alert')
        return w.grab_png(out_png)
    finally:
        for d in w.dialogs.values():
            d.close()
        w.close()
        w.deleteLater()
