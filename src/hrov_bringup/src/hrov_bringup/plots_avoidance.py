"""Figures of the obstacle-avoidance scenarios (issue 5, thesis Fig. 7.20-7.25), from the bag.

figure_jobs(run, world, out_dir, ctx) lists (when the bag has the avoidance topics; ctx['world_path']
for the true distances)
  avoidance_trajectory.png  2D track (truth) coloured by the avoidance method, the true
                            obstacles (static; moving ones along their track and where they
                            end), the detected centroids and the target
  avoidance_yaw.png         yaw and yaw rate (truth) against the selected references
  avoidance_methods.png     method timeline and the closest distance (detected / true)
"""
import math

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import metrics_avoidance as ma, worlds  # noqa: E402

COLORS = {'none': '#1f77b4', 'bk_fuzzy': '#2ca02c', 'reactive': '#d62728', 'unbounded': '#9467bd',
          'gradual': '#ff7f0e', 'emergency': '#000000', 'vertical_over': '#17becf', 'vertical_under': '#8c564b'}


def _polygon_of(ob, origin=(0.0, 0.0), yaw=0.0):
    """Horizontal outline (north, east) of an obstacle of the world YAML, placed at origin/yaw."""
    c, s = math.cos(yaw), math.sin(yaw)

    def place(pts):
        return [(origin[0] + c * n - s * e, origin[1] + s * n + c * e) for n, e in pts]

    t = ob.get('type')
    if t == 'prism':
        return place([tuple(p) for p in ob['points']])
    ctr = ob.get('center', ob.get('position', [0.0, 0.0, 0.0]))
    if t == 'box':
        L, W = ob['size'][0], ob['size'][1]
        a = math.radians(ob.get('yaw_deg', 0.0))
        ca, sa = math.cos(a), math.sin(a)
        pts = [(ctr[0] + ca * x - sa * y, ctr[1] + sa * x + ca * y)
               for x, y in ((L / 2, W / 2), (L / 2, -W / 2), (-L / 2, -W / 2), (-L / 2, W / 2))]
        return place(pts)
    r = ob.get('radius', 1.0)
    if t == 'mesh':
        sc = ob.get('scale', 1.0)
        r = 2.0 * (max(sc) if isinstance(sc, list) else sc)
    return place([(ctr[0] + r * math.cos(k * math.pi / 12), ctr[1] + r * math.sin(k * math.pi / 12)) for k in range(24)])


def _draw_world(ax, world):
    for ob in world.get('obstacles', []) or []:
        p = np.array(_polygon_of(ob))
        ax.fill(p[:, 1], p[:, 0], color='0.55', alpha=0.8, zorder=1)
        ax.text(p[:, 1].mean(), p[:, 0].mean(), ob.get('name', ''), fontsize=6, ha='center', zorder=5)
    for mo in world.get('moving_obstacles', []) or []:
        wps = np.array(mo['waypoints'], dtype=float)
        ax.plot(wps[:, 1], wps[:, 0], ':', color='0.3', lw=1, zorder=1)
        for k, alpha in ((0, 0.3), (len(wps) - 1, 0.8)):
            if len(wps) > 1:
                j = max(k, 1)
                yaw = math.atan2(wps[j, 1] - wps[j - 1, 1], wps[j, 0] - wps[j - 1, 0])
            else:
                yaw = 0.0
            if mo.get('yaw_mode', 'heading') == 'fixed':
                yaw = 0.0
            yaw += math.radians(mo.get('yaw_deg', 0.0))
            p = np.array(_polygon_of(mo['shape'], origin=(wps[k, 0], wps[k, 1]), yaw=yaw))
            ax.fill(p[:, 1], p[:, 0], color='0.35', alpha=alpha, zorder=1)
        ax.text(wps[-1, 1], wps[-1, 0], mo.get('name', ''), fontsize=6, ha='center', zorder=5)
    for tg in world.get('targets', []) or []:
        ax.plot(tg['east'], tg['north'], '*', color='gold', ms=12, mec='k', zorder=6)
        ax.text(tg['east'] + 2, tg['north'], tg['name'], fontsize=7, zorder=6)


def _method_at(a, t):
    if len(a.status_t) == 0:
        return np.array(['none'] * len(t))
    idx = np.clip(np.searchsorted(a.status_t, t, side='right') - 1, 0, len(a.status_t) - 1)
    out = a.method[idx].astype(object)
    out[t < a.status_t[0]] = 'none'
    return out


def trajectory(run, a, world, path, max_range_m=45.0):
    fig, ax = plt.subplots(figsize=(8, 8))
    _draw_world(ax, world)
    det = [x for x in a.detections if x[5] <= max_range_m]
    if det:
        d = np.array([x[1:3] for x in det])
        ax.scatter(d[:, 1], d[:, 0], s=2, c='tab:cyan', alpha=0.4,
                   label='detected centroids (<= %.0f m, used by avoidance)' % max_range_m, zorder=2)
    tr = run.truth
    meth = _method_at(a, tr.t)
    for name, col in COLORS.items():
        m = meth == name
        if m.any():
            ax.scatter(tr.east[m], tr.north[m], s=3, c=col, label=name, zorder=3)
    ax.plot(tr.east[:1], tr.north[:1], 'ko', ms=5, zorder=4)
    ax.set_xlabel('east (m)')
    ax.set_ylabel('north (m)')
    ax.set_aspect('equal', adjustable='datalim')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, markerscale=3, loc='best')
    ax.set_title('Trajectory, avoidance method and obstacles (true: grey; detected: cyan)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def yaw(run, a, path):
    fig, axs = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    tr, s = run.truth, run.selected
    axs[0].plot(tr.t, np.degrees(tr.yaw), '.', ms=1, label='yaw (truth)')
    if len(s.t):
        m = s.yaw_valid > 0.5
        axs[0].plot(s.t[m], np.degrees(s.yaw[m]), '.', ms=1, label='yaw reference (selected)')
    axs[0].set_ylabel('yaw (deg)')
    axs[0].legend(fontsize=7)
    axs[1].plot(tr.t, np.degrees(tr.r), lw=0.8, label='yaw rate (truth)')
    if len(s.t):
        m = s.yaw_rate_valid > 0.5
        axs[1].plot(s.t[m], np.degrees(s.yaw_rate[m]), '.', ms=1.5, label='yaw-rate reference (selected)')
    axs[1].set_ylabel('yaw rate (deg/s)')
    axs[1].set_xlabel('simulation time (s)')
    axs[1].legend(fontsize=7)
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle('Yaw and yaw rate against the references')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def methods(run, a, path, true_dist=None):
    fig, axs = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True, gridspec_kw={'height_ratios': [1, 2]})
    names = list(COLORS)
    if len(a.status_t):
        lvl = np.array([names.index(m) if m in names else 0 for m in a.method])
        for i, n in enumerate(names):
            mk = lvl == i
            axs[0].scatter(a.status_t[mk], lvl[mk], s=2, c=COLORS[n])
    axs[0].set_yticks(range(len(names)))
    axs[0].set_yticklabels(names, fontsize=7)
    axs[0].set_title('Avoidance method')
    if len(a.status_t):
        cd = np.where(np.isfinite(a.closest), a.closest, np.nan)
        axs[1].plot(a.status_t, cd, '.', ms=1.5, label='closest detected obstacle (sonar)')
    if true_dist is not None:
        axs[1].plot(run.truth.t, true_dist, lw=1, label='true distance to the closest surface')
    for y, lab in ((40, 'BK decision 40 m'), (20, 'reactive 20 m'), (10, 'emergency 10 m')):
        axs[1].axhline(y, color='0.5', ls='--', lw=0.7)
        axs[1].text(0, y + 0.5, lab, fontsize=6, color='0.4')
    axs[1].set_ylim(0, 65)
    axs[1].set_ylabel('distance (m)')
    axs[1].set_xlabel('simulation time (s)')
    axs[1].legend(fontsize=7)
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def figure_jobs(run, world, out_dir, ctx=None):
    """The avoidance figures, [(file name, draw(path))]; [] without avoidance status and
    detections. The true distances (world_distance, along the ground truth) are the ones the
    criterion min_obstacle_distance computed, when it ran on the same world file."""
    a = ma.avoidance_data(run)
    if len(a.status_t) == 0 and not a.detections:
        return []
    world_path = (ctx or {}).get('world_path')
    true_dist = None
    if world_path:
        try:
            true_dist, _ = a.true_distances(worlds.resolve_world(world_path), run.truth)
        except (RuntimeError, OSError, worlds.WorldNotFound):
            true_dist = None
    return [('avoidance_trajectory.png', lambda p: trajectory(run, a, world, p)),
            ('avoidance_yaw.png', lambda p: yaw(run, a, p)),
            ('avoidance_methods.png', lambda p: methods(run, a, p, true_dist))]
