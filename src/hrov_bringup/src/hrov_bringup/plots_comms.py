"""Figures of the acoustic virtual tether (issue 6, thesis Fig. 7.8-7.12), from a run's bag.

  link_payload.png      payload per frame over time, one panel per direction, bars split by
                        group (Fig. 7.11 operator -> vehicle, Fig. 7.12 vehicle -> operator),
                        with each frame's budget and the frames lost or rejected
  link_image_request.png  the operator's image request over time (source, compression ratio
                        1:R, ROI flag, ROI shift) and the bits of the images received
  link_images.png       decoded images received by the topside at a few moments (decoded with
                        the hrov_comms vq_codec / debt_codec tools, as the console does)
  link_trajectory.png   top-down trajectory by mode with where each image was received

figure_jobs(run, world, out_dir, ctx) lists them (when the bag has link statistics);
all_figures(run, world, out_dir) draws them now and returns their paths.
"""
import os
import subprocess
import tempfile

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import metrics_comms as mc  # noqa: E402
from .plots import MODE_COLOURS, _shade_modes  # noqa: E402

GROUP_CLASSES = (  # (label, colour, groups)
    ('state', '#1f77b4', {'hrov_state', 'vehicle_mode', 'task_state'}),
    ('image', '#2ca02c', {'image'}),
    ('mission file', '#9467bd', {'mission_file'}),
    ('joystick', '#ff7f0e', {'joystick_commands', 'joystick_valid'}),
    ('waypoint', '#8c564b', {'waypoint_target', 'waypoint_params'}),
    ('image request', '#17becf', {'debt_compression_ratio', 'roi_flag', 'roi_shift', 'roi_coordinates',
                                  'sonar_or_camera_flag'}),
)
OTHER = ('other', '#7f7f7f')


def _classify(group):
    for label, col, groups in GROUP_CLASSES:
        if group in groups:
            return label
    return OTHER[0]


def link_payload(run, d, path):
    """Fig. 7.11 / 7.12: bits of each frame sent, by group class, per direction."""
    t_end = float(run.truth.t[-1]) if len(run.truth.t) else 1.0
    fig, axs = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    labels = [g[0] for g in GROUP_CLASSES] + [OTHER[0]]
    colours = dict([(g[0], g[1]) for g in GROUP_CLASSES] + [OTHER])
    for ax, dr, title in ((axs[0], mc.O2V, 'operator -> vehicle (Fig. 7.11)'),
                          (axs[1], mc.V2O, 'vehicle -> operator (Fig. 7.12)')):
        sent = [f for f in d.events(mc.SENT, dr)]
        _shade_modes(ax, run, t_end)
        if not sent:
            ax.text(0.5, 0.5, 'no frames', transform=ax.transAxes, ha='center')
            continue
        t = np.array([f[0] for f in sent])
        width = max(0.6, 0.25 * float(np.median(np.diff(t)))) if len(t) > 1 else 1.0
        bottom = np.zeros(len(sent))
        for lab in labels:
            h = np.array([sum(b for g, b in zip(f[8], f[9]) if _classify(g) == lab) for f in sent], dtype=float)
            if h.any():
                ax.bar(t, h, width=width, bottom=bottom, color=colours[lab], label=lab, lw=0)
                bottom += h
        ax.plot(t, [8 * f[6] for f in sent], 'k.', ms=3, label='frame bits (overhead incl.)')
        budgets = np.array([8 * f[7] for f in sent], dtype=float)
        top = 8 * max(f[6] for f in sent)
        if budgets.min() <= 3 * top:   # the budget line only where it does not squash the bars
            ax.step(t, budgets, 'r--', lw=0.8, where='post', label='budget')
        ax.set_ylim(0, 1.15 * max(top, budgets.min() if budgets.min() <= 3 * top else top))
        lost = [f[0] for f in d.events(mc.FAILED, dr)]
        rej = [f[0] for f in d.events(mc.REJECTED, dr)]
        if lost:
            ax.plot(lost, np.zeros(len(lost)), 'rx', ms=7, label='not delivered')
        if rej:
            ax.plot(rej, np.zeros(len(rej)), 'm+', ms=7, label='rejected')
        ax.set_ylabel('bits per frame')
        ax.set_title('%s: %d frames, median %.0f B, max %d B, budget %d-%d B' % (
            title, len(sent), np.median([f[6] for f in sent]), max(f[6] for f in sent), min(f[7] for f in sent),
            max(f[7] for f in sent)), fontsize=10)
        ax.legend(fontsize=7, ncol=5, loc='upper right')
        ax.grid(alpha=0.3)
    axs[1].set_xlabel('simulation time (s)')
    fig.suptitle('Acoustic link payload per frame and group')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def link_image_request(run, d, path, default_source=0, default_ratio=500.0):
    """Compression ratio and ROI flag over time (the operator's request) and the images received."""
    t_end = float(run.truth.t[-1]) if len(run.truth.t) else 1.0
    req = d.requests
    fig, axs = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    for ax in axs:
        _shade_modes(ax, run, t_end)
    ts = [0.0] + [r[0] for r in req] + [t_end]
    src = [default_source] + [r[1] for r in req]
    ratio = [default_ratio] + [r[2] for r in req]
    roi = [0] + [1 if r[3] else 0 for r in req]
    shift = [0] + [r[4] for r in req]
    axs[0].step(ts, src + src[-1:], where='post', color='k', label='requested source (0 sonar, 1 camera)')
    axs[0].step(ts, roi + roi[-1:], where='post', color='tab:red', label='ROI flag')
    axs[0].set_ylim(-0.2, 1.4)
    axs[0].legend(fontsize=7, loc='upper right')
    axs[0].set_title('operator image request%s' % ('' if req else ' (none sent: gateway default)'), fontsize=10)
    axs[1].step(ts, ratio + ratio[-1:], where='post', color='tab:blue', label='compression ratio 1:R')
    axs[1].step(ts, shift + shift[-1:], where='post', color='tab:orange', label='ROI shift')
    axs[1].legend(fontsize=7, loc='upper right')
    axs[1].set_ylabel('R / shift')
    for kind, col, lab in ((0, 'tab:green', 'sonar (VQ)'), (1, 'tab:purple', 'camera (DEBT)')):
        ims = [i for i in d.images if i[1] == kind]
        if ims:
            axs[2].plot([i[0] for i in ims], [i[2] / 8.0 for i in ims], 'o', color=col, ms=3, label=lab)
    axs[2].set_ylabel('image bytes received')
    if d.images:
        axs[2].legend(fontsize=7, loc='upper right')
    else:
        axs[2].text(0.5, 0.5, 'no image received', transform=axs[2].transAxes, ha='center')
    axs[2].set_xlabel('simulation time (s)')
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


_TOOLS = {}


def _tool(name):
    """The hrov_comms executable `name` (found once: rosrun would run catkin_find per image)."""
    if name not in _TOOLS:
        try:
            out = subprocess.run(['catkin_find', '--without-underlays', '--libexec', 'hrov_comms'],
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True).stdout
        except OSError:
            out = ''
        found = [os.path.join(d, name) for d in out.split() if os.access(os.path.join(d, name), os.X_OK)]
        _TOOLS[name] = found[0] if found else None
    if _TOOLS[name] is None:
        raise OSError('hrov_comms/%s not found (catkin_find --libexec hrov_comms; build first)' % name)
    return _TOOLS[name]


def decode_image(kind, bits, data, workdir):
    """Decodes one received image with the hrov_comms tools; returns an RGB/gray array or None."""
    src = os.path.join(workdir, 'img.bin')
    dst = os.path.join(workdir, 'img.png')
    with open(src, 'wb') as f:
        f.write(data)
    if os.path.exists(dst):
        os.remove(dst)
    try:
        cmd = ([_tool('vq_codec'), 'decode', src, dst, '--bits', str(bits)] if kind == 0 else
               [_tool('debt_codec'), 'decode', src, dst])
    except OSError:
        return None
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if p.returncode != 0 or not os.path.exists(dst):
        return None
    return plt.imread(dst)


def _pick_images(ims, count):
    """Indices of up to count images spread over the run; with both kinds received, half of
    each kind (sonar VQ and camera DEBT), so the figure shows both codecs."""
    kinds = sorted({im[1] for im in ims})
    if len(kinds) < 2:
        return sorted(set(np.linspace(0, len(ims) - 1, min(count, len(ims))).round().astype(int)))
    pick = []
    for j, k in enumerate(kinds):
        idx = [i for i, im in enumerate(ims) if im[1] == k]
        n = count // len(kinds) + (1 if j < count % len(kinds) else 0)
        pick += [idx[i] for i in sorted(set(np.linspace(0, len(idx) - 1, min(n, len(idx))).round().astype(int)))]
    return sorted(pick)


def link_images(run, d, path, count=4):
    ims = d.images
    fig = plt.figure(figsize=(4 * max(1, min(count, len(ims))), 4))
    if not ims:
        fig.text(0.5, 0.5, 'no image received over the acoustic link', ha='center')
    else:
        pick = _pick_images(ims, count)
        with tempfile.TemporaryDirectory() as wd:
            for j, i in enumerate(pick):
                t, kind, bits, seq, ratio, roi, data = ims[i]
                ax = fig.add_subplot(1, len(pick), j + 1)
                img = decode_image(kind, bits, data, wd)
                mode = run.mode_at(np.array([t]))[0]
                if img is None:
                    ax.text(0.5, 0.5, 'does not decode', ha='center', transform=ax.transAxes)
                else:
                    ax.imshow(img, cmap='gray' if img.ndim == 2 else None)
                what = 'sonar VQ' if kind == 0 else 'camera DEBT 1:%d%s' % (ratio, ' ROI' if roi else '')
                ax.set_title('t = %.0f s (%s)\n%s, %d bits' % (t, mode, what, bits), fontsize=9)
                ax.axis('off')
    fig.suptitle('Images received over the acoustic link')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def link_trajectory(run, d, world, path):
    fig, ax = plt.subplots(figsize=(7, 7))
    tr = run.truth
    modes = run.mode_at(tr.t)
    for name, col in MODE_COLOURS.items():
        m = modes == name
        if m.any():
            ax.plot(np.where(m, tr.east, np.nan), np.where(m, tr.north, np.nan), color=col, lw=1.5, label=name)
    if run.path:
        p = np.array(max(run.path, key=len))   # the mission's path (a waypoint's has 2 points)
        ax.plot(p[:, 1], p[:, 0], 'k--', lw=0.7, label='mission path')
    for ob in (world or {}).get('obstacles', []) or []:
        if ob.get('type') == 'prism':
            pts = np.array(ob['points'] + ob['points'][:1])
            ax.fill(pts[:, 1], pts[:, 0], color='#8c6d4f', alpha=0.5)
        elif 'center' in ob:
            ax.plot(ob['center'][1], ob['center'][0], 's', color='#8c6d4f', ms=5)
    if d.images and len(tr.t):
        ti = np.array([i[0] for i in d.images])
        ax.plot(np.interp(ti, tr.t, tr.east), np.interp(ti, tr.t, tr.north), 'g.', ms=5, label='image received')
    ax.plot(run.ship[1], run.ship[0], '^', color='navy', ms=10, label='support ship')
    ax.set_xlabel('east (m)')
    ax.set_ylabel('north (m)')
    ax.set_aspect('equal')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title('Virtual tether: trajectory (truth) by mode')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def figure_jobs(run, world, out_dir, ctx=None):
    """The virtual-tether figures, [(file name, draw(path))]; [] without link statistics."""
    d = mc.data(run)
    if not d.frames:
        return []
    return [('link_payload.png', lambda p: link_payload(run, d, p)),
            ('link_image_request.png', lambda p: link_image_request(run, d, p)),
            ('link_images.png', lambda p: link_images(run, d, p)),
            ('link_trajectory.png', lambda p: link_trajectory(run, d, world, p))]


def all_figures(run, world, out_dir, bag_path=None):
    """Draws the virtual-tether figures now; returns their paths (bag_path: unused, the data
    come from run)."""
    made = []
    for name, fn in figure_jobs(run, world, out_dir):
        p = os.path.join(out_dir, name)
        fn(p)
        made.append(p)
    return made
