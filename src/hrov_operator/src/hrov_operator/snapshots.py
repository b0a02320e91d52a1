"""Headless snapshots of the RViz scene (hrov_bringup/rviz/hrov.rviz) from a run's bag.

RViz needs an X server, so runs without one get the same content drawn with matplotlib (Agg):
a top-down view (map frame, ENU: east right, north up, like RViz's TopDownOrtho) or a
perspective 3D view, with the colours of palette.py (the RViz config's). Drawn, as of time t:
the vehicle (navigation estimate /hrov/nav/state, else /sim/ground_truth) with its heading, the
ground-truth trajectory up to t, the mission path (/hrov/control/path), the task target
(/hrov/control/task_status), the support ship (/sim/ship), and every MarkerArray / Marker recorded
on /sim/world_markers, /hrov/tether/marker, /hrov/sonar/detection_markers, /hrov/sonar/octomap_markers
(latest state of each marker at t). Without /sim/world_markers in the bag, the true obstacles
come from the world file when one is given.

    from hrov_operator import snapshots
    snapshots.render('runs/x/run.bag', 130.2, 'runs/x/snapshot_0130.2_top.png', view='top', world=world_dict)
"""
import math
import os

import numpy as np
import yaml

import matplotlib
matplotlib.use('Agg')
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib import patches  # noqa: E402

from . import palette  # noqa: E402

MARKER_TOPICS = ('/sim/world_markers', '/hrov/tether/marker', '/hrov/sonar/detection_markers', '/hrov/sonar/octomap_markers')
MODE_NAMES = {1: 'AUV-UNT', 2: 'ROV-UNT', 3: 'AUV-T', 4: 'ROV-T'}
# Layout of the top view: the axes occupy this fraction of the figure (left, bottom, w, h), and
# both axes have the same metres per pixel, so a world point has a known pixel (pixel_of).
TOP_AXES = (0.09, 0.07, 0.88, 0.86)
DEFAULT_SIZE = (900, 900)
DPI = 100


class SnapshotError(ValueError):
    pass


# ----------------------------------------------------------------------------- data at time t
class Scene:
    """Everything drawn, in map ENU coordinates (x east, y north, z up)."""

    def __init__(self):
        self.t = 0.0
        self.vehicle = None        # (x, y, z, yaw_enu) or None
        self.trajectory = np.zeros((0, 3))
        self.path = np.zeros((0, 3))
        self.target = None         # (x, y, z)
        self.ship = (0.0, 0.0, 0.0)
        self.mode = None
        self.markers = {}          # (topic, ns, id) -> Marker
        self.alert = None          # text of the last alert at or before t
        self.alert_t = None        # its time


def _ned_to_enu(n, e, d):
    return e, n, -d


def load_scene(bag_path, t):
    return load_scenes(bag_path, [t])[0]


def load_scenes(bag_path, times):
    """The scenes at each of times (s), in the order given, from one pass over the bag."""
    import copy
    import rosbag
    if not os.path.isfile(bag_path):
        raise SnapshotError('no bag %s' % bag_path)
    order = sorted(range(len(times)), key=lambda i: times[i])
    out = [None] * len(times)
    sc = Scene()
    truth, state = [], {'nav': None}
    topics = ['/sim/ground_truth', '/hrov/nav/state', '/hrov/control/path', '/hrov/control/task_status', '/sim/ship',
              '/hrov/mode', '/hrov/alerts'] + list(MARKER_TOPICS)

    def take(t):
        s = copy.copy(sc)
        s.t = float(t)
        s.markers = dict(sc.markers)
        if truth:
            s.trajectory = np.array([r[:3] for r in truth])
        nav = state['nav']
        if nav is not None:
            x, y, z = _ned_to_enu(nav.north, nav.east, nav.depth)
            s.vehicle = (x, y, z, math.pi / 2 - nav.yaw)     # NED heading -> ENU yaw
        elif truth:
            x, y, z, yaw = truth[-1]
            s.vehicle = (x, y, z, math.pi / 2 - yaw)
        return s

    k = 0
    with rosbag.Bag(bag_path) as bag:
        for topic, m, stamp in bag.read_messages(topics=topics):
            ts = stamp.to_sec()
            while k < len(order) and ts > max(times[order[k]], 1e-9):
                out[order[k]] = take(times[order[k]])
                k += 1
            if k == len(order):
                break
            if topic == '/sim/ground_truth':
                truth.append((m.east, m.north, -m.depth, m.yaw))
            elif topic == '/hrov/nav/state':
                state['nav'] = m
            elif topic == '/hrov/control/path':
                sc.path = np.array([(p.pose.position.x, p.pose.position.y, p.pose.position.z) for p in m.poses]) \
                    if m.poses else np.zeros((0, 3))
            elif topic == '/hrov/control/task_status':
                sc.target = None if m.type == 0 or m.state in (3, 4) else _ned_to_enu(m.target_north, m.target_east,
                                                                                     m.target_depth)
            elif topic == '/sim/ship':
                sc.ship = _ned_to_enu(m.point.x, m.point.y, 0.0) if m.header.frame_id == 'map_ned' else \
                    (m.point.x, m.point.y, 0.0)
            elif topic == '/hrov/mode':
                sc.mode = m.name or MODE_NAMES.get(m.mode)
            elif topic == '/hrov/alerts':
                sc.alert, sc.alert_t = m.text, m.header.stamp.to_sec()
            else:
                _apply_markers(sc.markers, topic, m)
    while k < len(order):
        out[order[k]] = take(times[order[k]])
        k += 1
    return out


def _apply_markers(store, topic, msg):
    ms = msg.markers if hasattr(msg, 'markers') else [msg]
    for mk in ms:
        if mk.action == 3:      # DELETEALL
            for k in [k for k in store if k[0] == topic]:
                del store[k]
        elif mk.action == 2:    # DELETE
            store.pop((topic, mk.ns, mk.id), None)
        else:
            store[(topic, mk.ns, mk.id)] = mk


def world_obstacles(world):
    """Primitive shapes of a world file's obstacles (hrov_sim/worlds/README.md), ENU."""
    if world is None:
        return []
    if isinstance(world, str):
        with open(world) as f:
            world = yaml.safe_load(f)
    out = []
    for ob in world.get('obstacles', []) or []:
        col = tuple(ob['color']) if ob.get('color') else palette.mpl(palette.OBSTACLE)
        typ = ob.get('type')
        if typ == 'prism':
            pts = [(e, n) for n, e in ob['points']]
            out.append(('prism', pts, -ob['bottom_depth'], -ob['top_depth'], col, ob.get('name', '')))
        elif typ == 'box':
            n, e, d = ob['center']
            sx, sy, sz = ob['size']
            yaw = math.radians(ob.get('yaw_deg', 0.0))
            # box axes: size[0] along the box's heading (yaw from north), size[1] across
            f = np.array([math.sin(yaw), math.cos(yaw)])
            r = np.array([math.cos(yaw), -math.sin(yaw)])
            c = np.array([e, n])
            pts = [tuple(c + a * f * sx / 2 + b * r * sy / 2) for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
            out.append(('prism', pts, -d - sz / 2, -d + sz / 2, col, ob.get('name', '')))
        elif typ in ('cylinder', 'sphere', 'mesh'):
            if typ == 'mesh':
                n, e, d = ob['position']
                rad, h = float(ob.get('scale', 1.0)), float(ob.get('scale', 1.0))
            else:
                n, e, d = ob['center']
                rad = float(ob['radius'])
                h = float(ob.get('height', 2 * rad))
            out.append(('round', (e, n), rad, -d - h / 2, -d + h / 2, col, ob.get('name', '')))
    return out


# ----------------------------------------------------------------------------- marker geometry
def _quat_rot(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    if x == y == z == w == 0:
        return np.eye(3)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def marker_points(mk):
    """Points of a marker in map ENU (pose applied, map_ned converted); (N, 3)."""
    R = _quat_rot(mk.pose.orientation)
    p0 = np.array([mk.pose.position.x, mk.pose.position.y, mk.pose.position.z])
    pts = np.array([[p.x, p.y, p.z] for p in mk.points]) if mk.points else np.zeros((1, 3))
    world = pts @ R.T + p0
    if mk.header.frame_id.lstrip('/') == 'map_ned':
        world = np.column_stack([world[:, 1], world[:, 0], -world[:, 2]])
    return world


def marker_colours(mk, n):
    if mk.colors and len(mk.colors) == n:
        return [(c.r, c.g, c.b, c.a if c.a > 0 else 1.0) for c in mk.colors]
    c = mk.color
    a = c.a if c.a > 0 else 1.0
    return [(c.r, c.g, c.b, a)] * n


# ----------------------------------------------------------------------------- drawing
def top_extent(scene, obstacles, size, margin=8.0, min_half=15.0):
    """x/y limits of the top view: every drawn thing with a margin, equal metres per pixel."""
    xs, ys = [scene.ship[0]], [scene.ship[1]]
    if scene.vehicle:
        xs.append(scene.vehicle[0])
        ys.append(scene.vehicle[1])
    for arr in (scene.trajectory, scene.path):
        if len(arr):
            xs += [arr[:, 0].min(), arr[:, 0].max()]
            ys += [arr[:, 1].min(), arr[:, 1].max()]
    if scene.target:
        xs.append(scene.target[0])
        ys.append(scene.target[1])
    for ob in obstacles:
        pts = ob[1] if ob[0] == 'prism' else [ob[1]]
        xs += [p[0] for p in pts]
        ys += [p[1] for p in pts]
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    hx, hy = max(min_half, (max(xs) - min(xs)) / 2 + margin), max(min_half, (max(ys) - min(ys)) / 2 + margin)
    aw, ah = TOP_AXES[2] * size[0], TOP_AXES[3] * size[1]
    mpp = max(2 * hx / aw, 2 * hy / ah)
    return cx - mpp * aw / 2, cx + mpp * aw / 2, cy - mpp * ah / 2, cy + mpp * ah / 2


def pixel_of(extent, size, x, y):
    """Pixel (column, row from the top) of map point (x east, y north) in a top view."""
    x0, x1, y0, y1 = extent
    W, H = size
    col = (TOP_AXES[0] + (x - x0) / (x1 - x0) * TOP_AXES[2]) * W
    row = (1.0 - (TOP_AXES[1] + (y - y0) / (y1 - y0) * TOP_AXES[3])) * H
    return col, row


def _draw_vehicle_top(ax, v, length):
    x, y, _, yaw = v
    f = np.array([math.cos(yaw), math.sin(yaw)])
    r = np.array([math.sin(yaw), -math.cos(yaw)])
    c = np.array([x, y])
    tri = [c + f * length * 0.6, c - f * length * 0.4 + r * length * 0.35, c - f * length * 0.4 - r * length * 0.35]
    ax.add_patch(patches.Polygon(tri, closed=True, fc=palette.mpl(palette.VEHICLE), ec='white', lw=0.8, zorder=10,
                                 label='vehicle (nav estimate)'))


def _draw_markers_top(ax, scene):
    for (topic, _ns, _id), mk in sorted(scene.markers.items(), key=lambda kv: kv[0]):
        pts = marker_points(mk)
        cols = marker_colours(mk, len(pts))
        t = mk.type
        if t in (4, 5):     # LINE_STRIP, LINE_LIST
            col = palette.mpl(palette.TETHER) if topic == '/hrov/tether/marker' and mk.color.a == 0 else cols[0]
            if t == 4:
                ax.plot(pts[:, 0], pts[:, 1], color=col, lw=1.6, zorder=6)
            else:
                for a, b in zip(pts[0::2], pts[1::2]):
                    ax.plot([a[0], b[0]], [a[1], b[1]], color=col, lw=1.0, zorder=6)
        elif t in (6, 7, 8):  # CUBE_LIST, SPHERE_LIST, POINTS
            s = max(1.0, (mk.scale.x * 2.0) ** 2)
            ax.scatter(pts[:, 0], pts[:, 1], c=cols, s=s, marker='s' if t == 6 else 'o', lw=0, zorder=5)
        elif t == 11:       # TRIANGLE_LIST
            for k in range(0, len(pts) - 2, 3):
                ax.add_patch(patches.Polygon(pts[k:k + 3, :2], closed=True, fc=cols[k], ec='none', zorder=4))
        elif t in (1, 2, 3, 0, 10):  # CUBE, SPHERE, CYLINDER, ARROW, MESH (footprint)
            c = pts[0]
            if t == 1:
                R = _quat_rot(mk.pose.orientation)
                yaw = math.atan2(R[1, 0], R[0, 0])
                corners = np.array([[a * mk.scale.x / 2, b * mk.scale.y / 2] for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))])
                rot = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
                ax.add_patch(patches.Polygon(corners @ rot.T + c[:2], closed=True, fc=cols[0], ec='none', zorder=4))
            else:
                ax.add_patch(patches.Circle(c[:2], max(0.2, mk.scale.x / 2), fc=cols[0], ec='none', zorder=4))
        elif t == 9 and mk.text:
            ax.text(pts[0][0], pts[0][1], mk.text, color=cols[0][:3], fontsize=7, zorder=7)


def _render_top(fig, scene, obstacles, size):
    ext = top_extent(scene, obstacles, size)
    ax = fig.add_axes(TOP_AXES)
    ax.set_facecolor(palette.mpl(palette.BACKGROUND))
    ax.set_xlim(ext[0], ext[1])
    ax.set_ylim(ext[2], ext[3])
    span = ext[1] - ext[0]
    step = 10.0 if span < 200 else 50.0
    ax.set_xticks(np.arange(math.ceil(ext[0] / step) * step, ext[1], step))
    ax.set_yticks(np.arange(math.ceil(ext[2] / step) * step, ext[3], step))
    ax.grid(color=palette.mpl(palette.GRID), alpha=0.5, lw=0.5)
    ax.set_xlabel('east / map x (m)')
    ax.set_ylabel('north / map y (m)')
    if not any(k[0] == '/sim/world_markers' for k in scene.markers):
        for ob in obstacles:
            if ob[0] == 'prism':
                ax.add_patch(patches.Polygon(ob[1], closed=True, fc=ob[4], ec='none', alpha=0.85, zorder=3))
                label_at = np.mean(np.array(ob[1]), axis=0)
            else:
                ax.add_patch(patches.Circle(ob[1], ob[2], fc=ob[5], ec='none', alpha=0.85, zorder=3))
                label_at = ob[1]
            ax.text(label_at[0], label_at[1], ob[-1], color='white', fontsize=6, zorder=8, ha='center')
    _draw_markers_top(ax, scene)
    if len(scene.path):
        ax.plot(scene.path[:, 0], scene.path[:, 1], color=palette.mpl(palette.PATH), lw=2, ls='--', zorder=7,
                label='mission path')
    if len(scene.trajectory):
        ax.plot(scene.trajectory[:, 0], scene.trajectory[:, 1], color=palette.mpl(palette.TRAJECTORY), lw=1.4, zorder=8,
                label='trajectory (truth)')
    if scene.target:
        ax.scatter([scene.target[0]], [scene.target[1]], marker='x', s=80, color=palette.mpl(palette.TARGET), lw=2,
                   zorder=9, label='target')
    ax.scatter([scene.ship[0]], [scene.ship[1]], marker='^', s=90, color=palette.mpl(palette.SHIP), zorder=9,
               label='support ship')
    if scene.vehicle:
        _draw_vehicle_top(ax, scene.vehicle, max(1.5, span / 40.0))
    ax.legend(loc='upper left', fontsize=7, framealpha=0.7)
    return ext


def _render_3d(fig, scene, obstacles):
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.94), projection='3d', computed_zorder=False)
    ax.set_proj_type('persp')
    bg = palette.mpl(palette.BACKGROUND)
    ax.set_facecolor(bg)
    for a in (ax.xaxis, ax.yaxis, ax.zaxis):
        a.set_pane_color(bg + (1.0,))
        a.label.set_color('white')
        a._axinfo['grid']['color'] = palette.mpl(palette.GRID, 0.4)
    ax.tick_params(colors='white', labelsize=7)
    if not any(k[0] == '/sim/world_markers' for k in scene.markers):
        for ob in obstacles:
            if ob[0] == 'prism':
                pts, zb, zt, col = ob[1], ob[2], ob[3], ob[4]
                faces = [[(x, y, zt) for x, y in pts], [(x, y, zb) for x, y in pts]]
                for i in range(len(pts)):
                    a, b = pts[i], pts[(i + 1) % len(pts)]
                    faces.append([(a[0], a[1], zb), (b[0], b[1], zb), (b[0], b[1], zt), (a[0], a[1], zt)])
                ax.add_collection3d(Poly3DCollection(faces, facecolor=col, edgecolor='none', alpha=0.8))
            else:
                (x, y), r, zb, zt, col = ob[1], ob[2], ob[3], ob[4], ob[5]
                u = np.linspace(0, 2 * math.pi, 16)
                zz = np.array([zb, zt])
                ax.plot_surface(x + r * np.cos(u)[None, :] + 0 * zz[:, None], y + r * np.sin(u)[None, :] + 0 * zz[:, None],
                                zz[:, None] + 0 * u[None, :], color=col, alpha=0.8, lw=0)
    for (topic, _ns, _id), mk in sorted(scene.markers.items(), key=lambda kv: kv[0]):
        pts = marker_points(mk)
        cols = marker_colours(mk, len(pts))
        if mk.type in (4, 5):
            col = palette.mpl(palette.TETHER) if topic == '/hrov/tether/marker' and mk.color.a == 0 else cols[0]
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=col, lw=1.6)
        elif mk.type in (6, 7, 8):
            ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=cols, s=max(1.0, (mk.scale.x * 2) ** 2), marker='s', depthshade=False)
        elif mk.type == 11:
            tris = [pts[k:k + 3] for k in range(0, len(pts) - 2, 3)]
            ax.add_collection3d(Poly3DCollection(tris, facecolor=[cols[k] for k in range(0, len(pts) - 2, 3)], edgecolor='none'))
        elif mk.type in (0, 1, 2, 3, 10):
            ax.scatter([pts[0][0]], [pts[0][1]], [pts[0][2]], color=cols[0], s=max(4.0, (mk.scale.x * 6) ** 2), marker='s')
    if len(scene.path):
        ax.plot(scene.path[:, 0], scene.path[:, 1], scene.path[:, 2], color=palette.mpl(palette.PATH), lw=2, ls='--',
                label='mission path')
    if len(scene.trajectory):
        tr = scene.trajectory
        ax.plot(tr[:, 0], tr[:, 1], tr[:, 2], color=palette.mpl(palette.TRAJECTORY), lw=1.4, label='trajectory (truth)')
    if scene.target:
        ax.scatter(*[[c] for c in scene.target], marker='x', s=80, color=palette.mpl(palette.TARGET), label='target')
    ax.scatter([scene.ship[0]], [scene.ship[1]], [0.0], marker='^', s=90, color=palette.mpl(palette.SHIP),
               label='support ship')
    if scene.vehicle:
        x, y, z, yaw = scene.vehicle
        ax.scatter([x], [y], [z], s=60, color=palette.mpl(palette.VEHICLE), label='vehicle (nav estimate)',
                   depthshade=False, zorder=20, edgecolors='white')
        ax.quiver([x], [y], [z], [math.cos(yaw)], [math.sin(yaw)], [0.0], length=4.0, color=palette.mpl(palette.VEHICLE),
                  zorder=20)
    # equal-ish box around everything drawn
    xs = [scene.ship[0]] + ([scene.vehicle[0]] if scene.vehicle else [])
    ys = [scene.ship[1]] + ([scene.vehicle[1]] if scene.vehicle else [])
    zs = [0.0] + ([scene.vehicle[2]] if scene.vehicle else [])
    for arr in (scene.trajectory, scene.path):
        if len(arr):
            xs += list(arr[:, 0])
            ys += list(arr[:, 1])
            zs += list(arr[:, 2])
    for ob in obstacles:
        for p in (ob[1] if ob[0] == 'prism' else [ob[1]]):
            xs.append(p[0])
            ys.append(p[1])
        zs += [ob[2] if ob[0] == 'prism' else ob[3]]
    half = max(10.0, (max(xs) - min(xs)) / 2, (max(ys) - min(ys)) / 2) + 3
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    zlo = min(zs) - 1.0
    ax.set_zlim(zlo, 1.0)
    ax.set_box_aspect((1, 1, max(0.2, min(1.0, (1.0 - zlo) / (2 * half)))))   # metric proportions
    if len(scene.trajectory):
        tr = scene.trajectory   # shadow of the trajectory on the floor of the box: depth cue
        ax.plot(tr[:, 0], tr[:, 1], np.full(len(tr), zlo), color=palette.mpl(palette.TRAJECTORY, 0.35), lw=1.0)
    if scene.vehicle:
        ax.plot([scene.vehicle[0]] * 2, [scene.vehicle[1]] * 2, [zlo, scene.vehicle[2]],
                color=palette.mpl(palette.VEHICLE, 0.6), lw=0.8, ls=':')
    ax.view_init(elev=30, azim=-60)
    ax.set_xlabel('east (m)')
    ax.set_ylabel('north (m)')
    ax.set_zlabel('up (m)')
    leg = ax.legend(loc='upper left', fontsize=7, framealpha=0.7)
    leg.get_frame().set_facecolor('white')


def render(bag_path, t, out_png, view='top', world=None, size=DEFAULT_SIZE):
    """Draws the scene at time t (s) of the run in bag_path into out_png (size pixels).
    view: 'top' (top-down, north up) or '3d' (perspective). world: a world file path or its
    parsed dict, for the true obstacles when the bag has no /sim/world_markers.
    Returns {'path': out_png, 'extent': (x0, x1, y0, y1) of the top view or None, 'scene': Scene}."""
    if view not in ('top', '3d'):
        raise SnapshotError("view must be 'top' or '3d', got %r" % (view,))
    scene = load_scene(bag_path, t)
    return render_scene(scene, out_png, view, world_obstacles(world), size)


def render_scene(scene, out_png, view='top', obstacles=(), size=DEFAULT_SIZE):
    fig = Figure(figsize=(size[0] / DPI, size[1] / DPI), dpi=DPI)
    FigureCanvasAgg(fig)
    fig.patch.set_facecolor('white' if view == 'top' else palette.mpl(palette.BACKGROUND))
    ext = None
    if view == 'top':
        ext = _render_top(fig, scene, obstacles, size)
    else:
        _render_3d(fig, scene, obstacles)
    title = 't = %.1f s' % scene.t
    if scene.mode:
        title += '   mode %s' % scene.mode
    if scene.vehicle:
        title += '   N %.1f E %.1f depth %.1f m' % (scene.vehicle[1], scene.vehicle[0], -scene.vehicle[2])
    if scene.alert and scene.t - scene.alert_t <= 30.0:
        title += '\nALERT at %.1f s: %s' % (scene.alert_t, scene.alert)
    fig.suptitle(title, fontsize=10, y=0.985, color='black' if view == 'top' else 'white')
    fig.savefig(out_png, dpi=DPI)
    return {'path': out_png, 'extent': ext, 'scene': scene}


def event_times(bag_path):
    """Times worth a snapshot: every mode change and every alert in the bag, sorted, with the
    kind: [(t, 'mode'|'alert', text)]."""
    import rosbag
    out, last_mode = [], None
    with rosbag.Bag(bag_path) as bag:
        for topic, m, stamp in bag.read_messages(topics=['/hrov/mode', '/hrov/alerts']):
            t = m.header.stamp.to_sec() if m.header.stamp.to_sec() > 0 else stamp.to_sec()
            if topic == '/hrov/mode':
                if m.name != last_mode:
                    out.append((t, 'mode', m.name))
                    last_mode = m.name
            else:
                out.append((t, 'alert', m.text))
    return sorted(out)
