"""Figures of the tether scenarios (thesis Fig. 7.14-7.19), from a run's bag (matplotlib, Agg).

figure_jobs(run, world, out_dir, ctx) lists, when the bag has the tether topics:
  tether_shapes_3d.png   vehicle trajectory by mode with the cable shape at moments along the path
                         (Fig. 7.14 / 7.18b)
  tether_forces.png      cable force on the vehicle in {B}: Fx, Fy, Fz, and |F| (Fig. 7.15-7.16),
                         with the +-50 N emergency threshold and the alert / disconnection times
  tether_emergency.png   |F| and Fx, horizontal thruster RPM commands, surge u (Fig. 7.19)
  tether_force_estimate.png  the sensorless estimate (issue 15) with its 2-sigma band against the
                         cable force (also without a cable, against 0: false alarms)
compare(run_t, run_free, out_path) makes Fig. 7.17: trajectories, cross-track and along-track
errors with and without the cable (used by `rosrun hrov_tether tether_effect_compare`).
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401,E402

from . import metrics_tether, plots  # noqa: E402


def _events(run, td):
    ev = []
    al = td.tether_alerts()
    if al:
        ev.append((al[0][0], 'tether alert', 'r'))
    off = np.nonzero(td.state.connected < 0.5)[0]
    if len(off):
        ev.append((td.state.t[off[0]], 'disconnected', 'k'))
    return ev


def _save(fig, path, title):
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _mark(ax, events):
    for t, label, col in events:
        ax.axvline(t, color=col, ls=':', lw=1.0)


def shapes_3d(run, td, path, n_shapes=10, world=None):
    fig = plt.figure(figsize=(10, 7.5))
    ax = fig.add_subplot(111, projection='3d')
    tr = run.truth
    modes = run.mode_at(tr.t)
    for name, col in plots.MODE_COLOURS.items():
        m = modes == name
        if m.any():
            e, n, d = plots._runs_of(m, tr.east, tr.north, -tr.depth)
            ax.plot(e, n, d, color=col, lw=1.8, label='vehicle, %s' % name)
    for p in run.path[-1:]:
        p = np.array(p)
        ax.plot(p[:, 1], p[:, 0], -p[:, 2], 'k--', lw=0.7, label='mission path')
    shapes = td.shapes
    if shapes:
        conn_t = td.state.t[td.state.connected > 0.5]
        t_last_conn = conn_t[-1] if len(conn_t) else -1
        pick = [s for s in shapes if s[0] <= t_last_conn] or shapes
        idx = np.unique(np.linspace(0, len(pick) - 1, min(n_shapes, len(pick))).astype(int))
        cmap = plt.get_cmap('viridis')
        for k, i in enumerate(idx):
            t, pts = pick[i]
            ax.plot(pts[:, 1], pts[:, 0], -pts[:, 2], color=cmap(k / max(1, len(idx) - 1)), lw=1.0,
                    label='cable t = %.0f s' % t)
    ax.scatter([run.ship[1]], [run.ship[0]], [0], marker='^', color='navy', s=60, label='support ship')
    ax.set_xlabel('east (m)')
    ax.set_ylabel('north (m)')
    ax.set_zlabel('-depth (m)')
    if world:
        plots.draw_obstacles_3d(ax, world, label=False)
    ax.set_title('Vehicle path and tether cable shapes (ground truth)')
    ax.legend(loc='upper left', fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def forces(run, td, path, threshold=50.0):
    s = td.state
    ev = _events(run, td)
    fig, axs = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    t_end = s.t[-1] if len(s.t) else 1.0
    for ax in axs:
        plots._shade_modes(ax, run, t_end)
        _mark(ax, ev)
        ax.grid(alpha=0.3)
    axs[0].plot(s.t, s.fx, label='$F_x$ (surge)')
    axs[0].plot(s.t, s.fy, label='$F_y$ (sway)')
    axs[0].plot(s.t, s.fz, label='$F_z$ (heave)')
    axs[0].axhline(threshold, color='r', lw=0.8, ls='--', label='emergency threshold')
    axs[0].axhline(-threshold, color='r', lw=0.8, ls='--')
    axs[0].set_ylabel('cable force in {B} (N)')
    axs[0].legend(fontsize=8, ncol=4)
    axs[1].plot(s.t, s.tension, 'k', lw=1.0, label='|F|')
    axs[1].set_ylabel('|F| at the vehicle (N)')
    axs[1].set_xlabel('simulation time (s)')
    for t, label, col in ev:
        axs[1].annotate('%s\nt = %.1f s' % (label, t), (t, max(s.tension) * 0.8 if len(s.t) else 1), fontsize=7,
                        color=col)
    fig.suptitle('Tether forces at the terminal node (Fig. 7.15-7.16)')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def emergency(run, td, path):
    s = td.state
    ev = _events(run, td)
    fig, axs = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    t_end = s.t[-1] if len(s.t) else 1.0
    for ax in axs:
        plots._shade_modes(ax, run, t_end)
        _mark(ax, ev)
        ax.grid(alpha=0.3)
    axs[0].plot(s.t, s.fx, label='$F_x$')
    axs[0].plot(s.t, s.tension, 'k', lw=0.8, label='|F|')
    axs[0].axhline(-50, color='r', ls='--', lw=0.8)
    axs[0].axhline(50, color='r', ls='--', lw=0.8, label='+-50 N')
    axs[0].set_ylabel('cable force (N)')
    axs[0].legend(fontsize=8)
    c = run.cmd
    if len(c):
        for i in range(1, 5):
            axs[1].plot(c[:, 0], c[:, i], lw=0.8, label='T%d' % i)
    axs[1].set_ylabel('horizontal thrusters (RPM)')
    axs[1].legend(fontsize=7, ncol=4)
    tr = run.truth
    axs[2].plot(tr.t, tr.u, 'b', lw=1.0, label='u (truth)')
    sel = run.selected
    if len(sel.t):
        ok = sel['surge_valid'] > 0.5
        axs[2].plot(sel.t, np.where(ok, sel.surge, np.nan), 'r--', lw=0.8, label='reference')
    axs[2].set_ylabel('surge (m/s)')
    axs[2].set_xlabel('simulation time (s)')
    axs[2].legend(fontsize=8)
    _save(fig, path, 'Tether emergency: force, thruster commands, surge (Fig. 7.19)')


def force_estimate(run, td, path, threshold=50.0):
    """Sensorless estimate (issue 15) against the cable force: Fx with its 2-sigma band, Fy, and the
    error of Fx."""
    e = td.estimate
    ref = td.reference_at(e.t)
    fig, axs = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    ev = _events(run, td) if td.has_tether else []
    for ax in axs:
        plots._shade_modes(ax, run, e.t[-1])
        _mark(ax, ev)
        ax.grid(alpha=0.3)
    sig = np.sqrt(np.maximum(e.var_fx, 0.0))
    axs[0].fill_between(e.t, e.fx - 2 * sig, e.fx + 2 * sig, color='C1', alpha=0.3, lw=0, label='estimate +-2 sigma')
    axs[0].plot(e.t, e.fx, 'C1', lw=0.8, label='$F_x$ estimated')
    axs[0].plot(e.t, ref[:, 0], 'k', lw=1.0, label='$F_x$ cable (ANCF)' if td.has_tether else 'no cable: 0')
    axs[0].axhline(-threshold, color='r', ls='--', lw=0.8)
    axs[0].axhline(threshold, color='r', ls='--', lw=0.8, label='+-%.0f N' % threshold)
    axs[0].set_ylabel('surge force (N)')
    axs[0].legend(fontsize=8)
    axs[1].plot(e.t, e.fy, 'C1', lw=0.8, label='$F_y$ estimated')
    axs[1].plot(e.t, ref[:, 1], 'k', lw=1.0, label='$F_y$ cable' if td.has_tether else 'no cable: 0')
    axs[1].set_ylabel('sway force (N)')
    axs[1].legend(fontsize=8)
    axs[2].plot(e.t, e.fx - ref[:, 0], 'C3', lw=0.8, label='$F_x$ error')
    axs[2].fill_between(e.t, -2 * sig, 2 * sig, color='C1', alpha=0.3, lw=0, label='+-2 sigma')
    axs[2].set_ylim(-30, 30)
    axs[2].set(ylabel='error (N)', xlabel='simulation time (s)')
    axs[2].legend(fontsize=8)
    _save(fig, path, 'Sensorless tether force: EKF estimate from thrust, model and navigation vs the cable')


def figure_jobs(run, world, out_dir, ctx=None):
    """The tether figures of one run, [(file name, draw(path))]; [] when the bag has no tether
    state and no force estimate."""
    td = metrics_tether.tether_data(run)
    todo = []
    if td.has_tether:
        todo += [('tether_shapes_3d.png', lambda p: shapes_3d(run, td, p, world=world)),
                 ('tether_forces.png', lambda p: forces(run, td, p)),
                 ('tether_emergency.png', lambda p: emergency(run, td, p))]
    if td.has_estimate:
        todo.append(('tether_force_estimate.png', lambda p: force_estimate(run, td, p)))
    return todo


def figures(run, world, out_dir):
    """Draws the tether figures of one run now; returns their paths."""
    made = []
    for name, fn in figure_jobs(run, world, out_dir):
        p = os.path.join(out_dir, name)
        fn(p)
        made.append(p)
    return made


def _path_errors(run):
    """(t, cross-track, along-track) of the path task, from /hrov/control/task_status."""
    rows = [(t, xt, at) for (t, name, typ, st, tn, te, td, dist, xt, at) in run.tasks if typ == 2 and st == 1]
    if not rows:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    a = np.array(rows, dtype=float)
    return a[:, 0] - a[0, 0], a[:, 1], a[:, 2]


def compare(run_t, run_free, out_path, labels=('with cable', 'without cable')):
    """Fig. 7.17: path and tracking errors with and without the cable. Returns summary numbers."""
    fig = plt.figure(figsize=(11, 8))
    ax0 = fig.add_subplot(2, 2, (1, 3))
    summary = {}
    for run, lab, col in ((run_t, labels[0], 'tab:green'), (run_free, labels[1], 'tab:blue')):
        ax0.plot(run.truth.east, run.truth.north, color=col, lw=1.2, label=lab)
    for p in run_t.path[-1:]:
        p = np.array(p)
        ax0.plot(p[:, 1], p[:, 0], 'k--', lw=0.7, label='mission path')
    ax0.plot([run_t.ship[1]], [run_t.ship[0]], '^', color='navy', label='support ship')
    ax0.set_xlabel('east (m)')
    ax0.set_ylabel('north (m)')
    ax0.set_aspect('equal', 'datalim')
    ax0.legend(fontsize=8)
    ax0.grid(alpha=0.3)
    ax1 = fig.add_subplot(2, 2, 2)
    ax2 = fig.add_subplot(2, 2, 4, sharex=ax1)
    for run, lab, col in ((run_t, labels[0], 'tab:green'), (run_free, labels[1], 'tab:blue')):
        t, xt, at = _path_errors(run)
        ax1.plot(t, xt, color=col, lw=0.9, label=lab)
        ax2.plot(t, at, color=col, lw=0.9, label=lab)
        if len(t):
            summary[lab] = {'cross_track_rms_m': float(np.sqrt(np.mean(xt ** 2))),
                            'cross_track_max_m': float(np.max(np.abs(xt))),
                            'along_track_rms_m': float(np.sqrt(np.mean(at ** 2))),
                            'path_duration_s': float(t[-1])}
    ax1.set_ylabel('cross-track error (m)')
    ax2.set_ylabel('along-track error (m)')
    ax2.set_xlabel('time since the path started (s)')
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle('Path following with and without the tether cable (Fig. 7.17)')
    fig.tight_layout()
    fig.savefig(out_path, dpi=100)
    plt.close(fig)
    return summary
