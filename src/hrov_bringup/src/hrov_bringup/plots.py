"""The core figures of a run (matplotlib, Agg backend: no display needed) and the drawing helpers
the capabilities' figures share (mode colours and shading, obstacle wireframes). This module
imports no other figure module: plots_tether, plots_comms and plots_avoidance import it.
figure_jobs(run, world, out_dir, ctx) lists the core figures (the capability interface).
"""
import math

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401,E402

MODE_COLOURS = {'AUV-UNT': '#1f77b4', 'ROV-UNT': '#ff7f0e', 'AUV-T': '#2ca02c', 'ROV-T': '#d62728',
                'CO-T': '#9467bd', 'CO-UNT': '#8c564b'}   # co-control (issue 21)


def _mode_spans(run, t_end):
    spans = []
    for i, (t, name, _) in enumerate(run.modes):
        t1 = run.modes[i + 1][0] if i + 1 < len(run.modes) else t_end
        if spans and spans[-1][2] == name:
            spans[-1] = (spans[-1][0], t1, name)
        else:
            spans.append((t, t1, name))
    return spans


def _shade_modes(ax, run, t_end):
    for t0, t1, name in _mode_spans(run, t_end):
        ax.axvspan(t0, t1, color=MODE_COLOURS.get(name, '#999999'), alpha=0.08, lw=0)


def _runs_of(mask, *series):
    """The samples where mask holds, a NaN between runs that are not consecutive: the same lines
    as the full series with NaN outside the mask, with far fewer points for a 3D axes to
    project."""
    idx = np.nonzero(mask)[0]
    breaks = np.nonzero(np.diff(idx) > 1)[0] + 1
    out = []
    for x in series:
        parts = np.split(np.asarray(x, dtype=float)[idx], breaks)
        out.append(np.concatenate([np.append(p, np.nan) for p in parts])[:-1])
    return out


def _obstacle_edges(ob):
    """Wireframe polylines [(N, 3) arrays of north, east, depth] of one world obstacle
    (hrov_sim/worlds/README.md): enough to see the ice and the hulls in a 3D figure."""
    typ = ob.get('type')
    lines = []
    if typ == 'prism':
        pts = np.array(ob.get('points', []), float)
        if len(pts) < 3:
            return lines
        loop = np.vstack([pts, pts[:1]])
        for d in (ob.get('top_depth', 0.0), ob.get('bottom_depth', 0.0)):
            lines.append(np.column_stack([loop, np.full(len(loop), d)]))
        step = max(1, len(pts) // 12)
        for p in pts[::step]:
            lines.append(np.array([[p[0], p[1], ob.get('top_depth', 0.0)], [p[0], p[1], ob.get('bottom_depth', 0.0)]]))
    elif typ == 'box':
        c = np.array(ob.get('center', [0, 0, 0]), float)
        sx, sy, sz = (np.array(ob.get('size', [1, 1, 1]), float) / 2.0)
        yaw = math.radians(ob.get('yaw_deg', 0.0))
        R = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
        corners = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy], [sx, sy]]) @ R.T + c[:2]
        for dz in (-sz, sz):
            lines.append(np.column_stack([corners, np.full(5, c[2] + dz)]))
        for q in corners[:4]:
            lines.append(np.array([[q[0], q[1], c[2] - sz], [q[0], q[1], c[2] + sz]]))
    elif typ in ('sphere', 'cylinder'):
        c = np.array(ob.get('center', [0, 0, 0]), float)
        r = float(ob.get('radius', 1.0))
        a = np.linspace(0, 2 * math.pi, 25)
        if typ == 'sphere':
            for k in (-0.6, 0.0, 0.6):
                rr = r * math.sqrt(1 - k * k)
                lines.append(np.column_stack([c[0] + rr * np.cos(a), c[1] + rr * np.sin(a), np.full(25, c[2] + k * r)]))
            for phi in (0.0, math.pi / 2):
                lines.append(np.column_stack([c[0] + r * np.cos(a) * math.cos(phi), c[1] + r * np.cos(a) * math.sin(phi),
                                              c[2] + r * np.sin(a)]))
        else:
            h = float(ob.get('height', 1.0)) / 2.0
            for dz in (-h, h):
                lines.append(np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a), np.full(25, c[2] + dz)]))
    elif typ == 'mesh':
        c = np.array(ob.get('position', [0, 0, 0]), float)
        lines.append(c[None, :])
    return lines


def draw_obstacles_3d(ax, world, colour='#7f9fbf', label=True):
    """Draws every obstacle of the world as a wireframe (east, north, -depth axes)."""
    for ob in (world or {}).get('obstacles', []) or []:
        col = ob.get('color')
        col = tuple(min(1.0, max(0.0, float(v) * 0.75)) for v in col[:3]) if isinstance(col, list) and len(col) >= 3 else colour
        for ln in _obstacle_edges(ob):
            if len(ln) == 1:
                ax.scatter([ln[0, 1]], [ln[0, 0]], [-ln[0, 2]], marker='o', color=col, s=60, alpha=0.7)
            else:
                ax.plot(ln[:, 1], ln[:, 0], -ln[:, 2], color=col, lw=0.6, alpha=0.8)
        if label and ob.get('type') == 'prism':
            pts = np.array(ob.get('points', [[0, 0]]), float)
            ax.text(pts[:, 1].mean(), pts[:, 0].mean(), -ob.get('top_depth', 0.0), ' ' + ob.get('name', ''), fontsize=7)


def trajectory_3d(run, world, path):
    """Fig. 7.6: 3D trajectory coloured by mode, with the mission path and the obstacles."""
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(111, projection='3d')
    tr = run.truth
    modes = run.mode_at(tr.t)
    for name, col in MODE_COLOURS.items():
        m = modes == name
        if m.any():
            e, n, d = _runs_of(m, tr.east, tr.north, -tr.depth)
            ax.plot(e, n, d, color=col, lw=1.6, label=name)
    for p in run.path[-1:]:
        p = np.array(p)
        ax.plot(p[:, 1], p[:, 0], -p[:, 2], 'k--', lw=0.8, label='mission path')
    for (t, name, typ, st, tn, te, td, *_r) in run.tasks:
        if typ == 1:
            ax.scatter([te], [tn], [-td], marker='x', color='k', s=30)
    draw_obstacles_3d(ax, world)
    ax.scatter([run.ship[1]], [run.ship[0]], [0], marker='^', color='navy', s=60, label='support ship')
    ax.set_xlabel('east (m)')
    ax.set_ylabel('north (m)')
    ax.set_zlabel('-depth (m)')
    ax.set_title('3D trajectory (ground truth) by operational mode')
    ax.legend(loc='upper left', fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def motion(run, path):
    """Fig. 7.7: motion parameters against their references, modes shaded."""
    tr, s = run.truth, run.selected
    t_end = tr.t[-1] if len(tr.t) else 1.0
    fig, axs = plt.subplots(5, 1, figsize=(10, 11), sharex=True)
    rows = [('u', 'surge', 'surge u (m/s)', 1.0), ('v', 'sway', 'sway v (m/s)', 1.0),
            ('yaw', 'yaw', 'yaw (deg)', 180 / math.pi), ('r', 'yaw_rate', 'yaw rate (deg/s)', 180 / math.pi),
            ('depth', 'depth', 'depth (m)', 1.0)]
    for ax, (fld, ref, label, k) in zip(axs, rows):
        _shade_modes(ax, run, t_end)
        ax.plot(tr.t, tr[fld] * k, 'b', lw=1.0, label='vehicle (truth)')
        if len(s.t):
            ok = s[ref + '_valid'] > 0.5
            ax.plot(s.t, np.where(ok, s[ref] * k, np.nan), 'r--', lw=1.0, label='reference')
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axs[4].invert_yaxis()
    axs[0].legend(loc='upper right', fontsize=8)
    axs[-1].set_xlabel('simulation time (s)')
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.3) for c in MODE_COLOURS.values()]
    axs[0].legend(handles + axs[0].get_legend_handles_labels()[0], list(MODE_COLOURS) + ['vehicle (truth)', 'reference'],
                  loc='upper right', fontsize=7, ncol=3)
    fig.suptitle('Motion parameters and references')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def thrusters(run, path):
    """Thruster RPM commands (Fig. 7.19b / 7.31)."""
    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    c = run.cmd
    if len(c):
        for i in range(1, min(c.shape[1], 9)):
            (axs[0] if i <= 4 else axs[1]).plot(c[:, 0], c[:, i], lw=0.8, label='T%d' % i)
    axs[0].set_ylabel('horizontal (RPM)')
    axs[1].set_ylabel('vertical (RPM)')
    for ax in axs:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=4)
    axs[1].set_xlabel('simulation time (s)')
    fig.suptitle('Thruster RPM commands')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def figure_jobs(run, world, out_dir, ctx=None):
    """The core figures: [(file name, draw(path))]."""
    return [('trajectory_3d.png', lambda p: trajectory_3d(run, world, p)),
            ('motion.png', lambda p: motion(run, p)),
            ('thrusters.png', lambda p: thrusters(run, p))]
