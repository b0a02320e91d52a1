"""The run report: RUN_DIR/index.html, one page from which a person understands the mission.

    from hrov_operator import report
    report.write_index('runs/manual_mode_switch')

Reads what run_scenario left in the folder: metrics.json (scenario, durations, mode sequence,
criteria with value, bound/expected and pass), every *.png (figures), the timeline images
snapshot_<t>_<view>.png and console_<t>.png (t in seconds, e.g. snapshot_0130.2_top.png), and
logbook.txt. The scenario's description comes from metrics.json ('description') or from
hrov_bringup/scenarios/<scenario>.yaml when that package is found. Links are relative, so the
folder can be moved or served as is.
"""
import collections
import html
import json
import os
import re

TIMELINE_RE = re.compile(r'^(snapshot|console)_(\d+(?:\.\d+)?)(?:_([A-Za-z0-9]+))?\.png$')
LOG_RE = re.compile(r'^\s*(-?\d+(?:\.\d+)?)\s*s\s+(\S+)\s+(.*)$')


class ReportError(ValueError):
    pass


def _esc(x):
    return html.escape(str(x))


def _value(v):
    if isinstance(v, float):
        return '%.4g' % v
    if isinstance(v, list):
        return ', '.join(_value(x) for x in v)
    return str(v)


def _description(metrics):
    if metrics.get('description'):
        return metrics['description']
    name = metrics.get('scenario')
    if not name:
        return ''
    try:
        import rospkg
        import yaml
        p = os.path.join(rospkg.RosPack().get_path('hrov_bringup'), 'scenarios', name + '.yaml')
        with open(p) as f:
            return (yaml.safe_load(f) or {}).get('description', '') or ''
    except Exception:
        return ''


def parse_logbook(path):
    """[(t, category, text)] of a logbook.txt ('   12.30 s  MODE      text')."""
    out = []
    if not os.path.isfile(path):
        return out
    with open(path) as f:
        for line in f:
            m = LOG_RE.match(line.rstrip('\n'))
            if m:
                out.append((float(m.group(1)), m.group(2), m.group(3)))
    return out


def timeline(run_dir):
    """{t: {'console': file, 'top': file, '3d': file, ...}} from the file names, sorted by t."""
    items = collections.defaultdict(dict)
    for f in os.listdir(run_dir):
        m = TIMELINE_RE.match(f)
        if m:
            kind, t, view = m.group(1), float(m.group(2)), m.group(3)
            items[t]['console' if kind == 'console' else (view or 'snapshot')] = f
    return collections.OrderedDict(sorted(items.items()))


def write_index(run_dir, title=None):
    """Writes run_dir/index.html and returns its path. Raises ReportError when run_dir is not a
    folder or metrics.json is unreadable; a missing metrics.json gives a page saying so."""
    if not os.path.isdir(run_dir):
        raise ReportError('no run folder %s' % run_dir)
    mpath = os.path.join(run_dir, 'metrics.json')
    metrics = {}
    if os.path.isfile(mpath):
        try:
            with open(mpath) as f:
                metrics = json.load(f)
        except ValueError as exc:
            raise ReportError('%s is not valid JSON: %s' % (mpath, exc))
    log = parse_logbook(os.path.join(run_dir, 'logbook.txt'))
    tl = timeline(run_dir)
    tl_files = {f for d in tl.values() for f in d.values()}
    figures = sorted(f for f in os.listdir(run_dir) if f.lower().endswith('.png') and f not in tl_files)
    name = metrics.get('scenario', os.path.basename(os.path.abspath(run_dir)))
    passed = metrics.get('passed')
    h = []
    w = h.append
    w('<!DOCTYPE html><html><head><meta charset="utf-8"><title>%s</title>' % _esc(title or 'HROV run: %s' % name))
    w('<style>body{font-family:sans-serif;max-width:1300px;margin:auto;padding:1em;color:#222}'
      'table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left;vertical-align:top}'
      '.pass{color:#1b7d1b;font-weight:bold}.fail{color:#c62828;font-weight:bold}'
      'img{max-width:100%;border:1px solid #ccc}.ev{margin:1.2em 0;padding:.6em;border-left:4px solid #1f77b4;background:#f6f8fa}'
      '.row{display:flex;gap:8px;flex-wrap:wrap}.row figure{margin:0;flex:1 1 380px}pre{background:#f6f8fa;padding:.6em}'
      '</style></head><body>')
    w('<h1>%s</h1>' % _esc(title or 'HROV run: %s' % name))
    verdict = '' if passed is None else ('<span class="pass">PASSED</span>' if passed else '<span class="fail">FAILED</span>')
    w('<p>%s</p>' % verdict)
    desc = _description(metrics)
    if desc:
        w('<h2>Scenario</h2><p>%s</p>' % _esc(desc))
    if metrics:
        w('<table>')
        for k, label in (('scenario', 'scenario'), ('world', 'world'), ('seed', 'seed'),
                         ('sim_duration_s', 'simulated time (s)'), ('wall_duration_s', 'wall time (s)'),
                         ('real_time_factor', 'real-time factor')):
            if k in metrics:
                w('<tr><th>%s</th><td>%s</td></tr>' % (_esc(label), _esc(_value(metrics[k]))))
        if metrics.get('mode_sequence'):
            w('<tr><th>mode sequence</th><td>%s</td></tr>' % ' &rarr; '.join(_esc(m) for m in metrics['mode_sequence']))
        op = metrics.get('operator') or {}
        if op:
            w('<tr><th>operator script</th><td>%s: %s</td></tr>' % (_esc(op.get('status', '?')), _esc(op.get('detail', ''))))
        w('</table>')
    else:
        w('<p class="fail">no metrics.json in this folder</p>')
    crit = metrics.get('criteria') or {}
    if crit:
        w('<h2>Success criteria</h2><table><tr><th>criterion</th><th>value</th><th>bound / expected</th>'
          '<th>result</th><th>detail</th></tr>')
        for k, c in crit.items():
            lim = c.get('bound', c.get('expected', ''))
            ok = bool(c.get('pass'))
            det = c.get('detail', '')
            if isinstance(det, list):
                det = '; '.join(', '.join('%s %s' % (a, _value(b)) for a, b in d.items()) if isinstance(d, dict) else str(d)
                                for d in det)
            w('<tr><td>%s</td><td>%s</td><td>%s</td><td class="%s">%s</td><td>%s</td></tr>' % (
                _esc(k), _esc(_value(c.get('value'))), _esc(_value(lim)), 'pass' if ok else 'fail',
                'pass' if ok else 'FAIL', _esc(det)))
        w('</table>')
    if tl:
        w('<h2>Timeline</h2><p>Snapshots of the scene (top-down and 3D, RViz colours) and of the operator console '
          'at the mode changes and alerts, in time order, with the logbook entries since the previous one.</p>')
        prev = -1e18
        for t, files in tl.items():
            events = [e for e in log if prev < e[0] <= t + 0.5]
            prev = t + 0.5
            w('<div class="ev"><h3>t = %.1f s</h3>' % t)
            if events:
                w('<ul>%s</ul>' % ''.join('<li>%.2f s <b>%s</b> %s</li>' % (e[0], _esc(e[1]), _esc(e[2])) for e in events))
            w('<div class="row">')
            for key in ['top', '3d'] + sorted(k for k in files if k not in ('top', '3d', 'console')) + ['console']:
                if key in files:
                    f = files[key]
                    w('<figure><a href="%s"><img src="%s" alt="%s"></a><figcaption>%s</figcaption></figure>' % (
                        _esc(f), _esc(f), _esc(f), _esc(f)))
            w('</div></div>')
    if figures:
        w('<h2>Figures</h2>')
        for f in figures:
            w('<figure><a href="%s"><img src="%s" alt="%s"></a><figcaption>%s</figcaption></figure>' % (
                _esc(f), _esc(f), _esc(f), _esc(f)))
    w('<h2>Logbook</h2>')
    lp = os.path.join(run_dir, 'logbook.txt')
    if os.path.isfile(lp):
        with open(lp) as f:
            w('<pre>%s</pre>' % _esc(f.read()))
    else:
        w('<p>no logbook.txt</p>')
    others = [f for f in ('run.bag', 'metrics.json', 'logbook.txt', 'launch.log') if os.path.isfile(os.path.join(run_dir, f))]
    if others:
        w('<h2>Files</h2><ul>%s</ul>' % ''.join('<li><a href="%s">%s</a></li>' % (_esc(f), _esc(f)) for f in others))
    w('</body></html>')
    out = os.path.join(run_dir, 'index.html')
    with open(out, 'w') as f:
        f.write('\n'.join(h))
    return out


def snapshot_run(run_dir, world=None, bag=None, views=('top', '3d'), console=True, extra_times=()):
    """Snapshots (and console screenshots) at every mode change and alert of the run's bag, plus
    extra_times; returns the files written. File names: snapshot_%06.1f_<view>.png, console_%06.1f.png."""
    from . import snapshots
    bag = bag or os.path.join(run_dir, 'run.bag')
    times = sorted({round(t, 1) for t, _k, _x in snapshots.event_times(bag)} | {round(t, 1) for t in extra_times})
    made = []
    # One pass over the bag for every snapshot (a long run's bag is 100 MB and more).
    scenes = snapshots.load_scenes(bag, [max(t + 0.2, 0.1) for t in times]) if views else [None] * len(times)
    obstacles = snapshots.world_obstacles(world)
    for t, scene in zip(times, scenes):
        tt = max(t + 0.2, 0.1)   # just after the event, so its effect shows
        for v in views:
            p = os.path.join(run_dir, 'snapshot_%06.1f_%s.png' % (t, v))
            snapshots.render_scene(scene, p, view=v, obstacles=obstacles)
            made.append(p)
    if console and times:
        from . import console_snapshot
        made += console_snapshot.render_many(
            bag, [(max(t + 0.2, 0.1), os.path.join(run_dir, 'console_%06.1f.png' % t)) for t in times])
    return made
