"""The campaign's report page, DIR/index.html (issue 20), written by `campaign merge`:

- the summary (success rate against the target, collisions, emergencies, time to goal);
- the worlds' table with the failed worlds first (an error, the goal missed, an emergency or a
  collision), each linked to its run folder, with a thumbnail of the world's top view (hulls
  from the world file, the true track from the row) and its figures;
- histograms of the minimum true distance to a hull and of the time to the goal.

Everything comes from the merged rows and the world files: no bag is read here, so the page of
a 500-world campaign is written in seconds. The figures go to DIR/report/.
"""
import html
import os

import yaml

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def _failed(r):
    return ('error' in r or not r.get('goal_reached') or r.get('emergencies', 0) != 0 or r.get('collision'))


def _thumbnail(row, path):
    fig, ax = plt.subplots(figsize=(2.4, 1.6), dpi=100)
    try:
        with open(row['world_file']) as f:
            world = yaml.safe_load(f) or {}
    except (OSError, KeyError, yaml.YAMLError):
        world = {}
    for o in world.get('obstacles', []) or []:
        pts = o.get('points') or []
        if pts:
            xs = [p[1] for p in pts] + [pts[0][1]]
            ys = [p[0] for p in pts] + [pts[0][0]]
            ax.fill(xs, ys, color='#8a6440', alpha=0.8, lw=0)
    for t in world.get('targets', []) or []:
        ax.plot(t.get('east', 0.0), t.get('north', 0.0), marker='*', color='#d62728', ms=7)
    tr = row.get('track') or []
    if tr:
        ax.plot([p[1] for p in tr], [p[0] for p in tr], color='#1f77b4', lw=1.0)
        ax.plot(tr[0][1], tr[0][0], 'o', color='#1f77b4', ms=3)
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title('world %d' % row['world'], fontsize=7, pad=2)
    fig.tight_layout(pad=0.2)
    fig.savefig(path)
    plt.close(fig)


def _histogram(values, path, xlabel, bound=None):
    fig, ax = plt.subplots(figsize=(4.2, 2.6), dpi=100)
    if values:
        ax.hist(values, bins=min(30, max(5, len(values) // 2)), color='#1f77b4', edgecolor='white')
    else:
        ax.text(0.5, 0.5, 'no values', ha='center', va='center', transform=ax.transAxes)
    if bound is not None:
        ax.axvline(bound, color='#d62728', ls='--', lw=1, label='bound %g' % bound)
        ax.legend(fontsize=7)
    ax.set_xlabel(xlabel)
    ax.set_ylabel('worlds')
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _cell(v, fmt='%s'):
    return '-' if v is None else html.escape(fmt % v)


def write(base, merged, collision_m=1.0):
    """Writes base/index.html (and base/report/*.png) for the merged campaign; returns its path."""
    rdir = os.path.join(base, 'report')
    os.makedirs(rdir, exist_ok=True)
    rows = merged['rows']
    s = merged['summary']
    dist = [r['min_true_distance_m'] for r in rows if r.get('min_true_distance_m') is not None and 'error' not in r]
    times = [r['time_to_goal_s'] for r in rows if r.get('time_to_goal_s') is not None and 'error' not in r]
    _histogram(dist, os.path.join(rdir, 'min_distance.png'), 'minimum true distance to a hull (m)', collision_m)
    _histogram(times, os.path.join(rdir, 'time_to_goal.png'), 'time to the goal (s)')
    order = sorted(rows, key=lambda r: (not _failed(r), r['world']))
    body = []
    for r in order:
        thumb = ''
        if 'world_file' in r:
            name = 'world_%03d.png' % r['world']
            _thumbnail(r, os.path.join(rdir, name))
            thumb = '<img src="report/%s" alt="world %d">' % (name, r['world'])
        run_dir = r.get('run_dir')
        link = '-'
        if run_dir:
            rel = os.path.relpath(run_dir, base)
            target = rel + '/index.html' if os.path.exists(os.path.join(run_dir, 'index.html')) else rel + '/'
            link = '<a href="%s">%s</a>' % (html.escape(target), html.escape(rel))
        if 'error' in r:
            cells = '<td colspan="7" class="err">%s</td>' % html.escape(r['error'].splitlines()[0][:300])
        else:
            cells = ''.join('<td>%s</td>' % c for c in (
                _cell(r.get('ships')), _cell(r.get('min_hull_gap_m'), '%.1f'),
                'yes' if r.get('goal_reached') else '<b>NO</b>', _cell(r.get('emergencies')),
                '<b>YES</b>' if r.get('collision') else 'no', _cell(r.get('min_true_distance_m'), '%.2f'),
                _cell(r.get('time_to_goal_s'), '%.0f')))
        body.append('<tr class="%s"><td>%s</td><td>%d</td><td>%s</td>%s<td>%s</td><td>%s</td></tr>' % (
            'fail' if _failed(r) else 'ok', thumb, r['world'], _cell(r.get('seed')), cells,
            _cell(r.get('wall_s'), '%.0f'), link))
    rate = s.get('success_rate')
    page = '''<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>campaign {scen} seed {seed}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; }} table {{ border-collapse: collapse; }}
td, th {{ border: 1px solid #ccc; padding: 2px 6px; text-align: right; vertical-align: middle; }}
tr.fail td {{ background: #fde8e8; }} td.err {{ text-align: left; color: #a00; }}
.figs img {{ margin-right: 1em; }}
</style></head><body>
<h1>Campaign {scen}, seed {seed}: {worlds} worlds</h1>
<p><b>success {succ}/{gapw} ({ratepct})</b> of the worlds whose passages are all &ge; {req:g} m
(target: {target}: <b>{met}</b>); goal reached {goal}/{runs}; collisions {coll}; emergencies {emer};
failed or missing runs {errs}; minimum true distance {mind} m; time to goal mean {tmean} s, median {tmed} s.</p>
<div class="figs"><img src="report/min_distance.png" alt="minimum distance histogram">
<img src="report/time_to_goal.png" alt="time to goal histogram"></div>
<h2>Worlds (failed first)</h2>
<table><tr><th>top view</th><th>world</th><th>seed</th><th>ships</th><th>gap (m)</th><th>goal</th>
<th>emerg.</th><th>collision</th><th>min d (m)</th><th>t goal (s)</th><th>wall (s)</th><th>run</th></tr>
{rows}
</table></body></html>
'''.format(scen=html.escape(str(merged.get('scenario'))), seed=merged.get('seed'), worlds=merged.get('worlds'),
           succ=s['success'], gapw=s['gap_worlds'], ratepct='%.1f %%' % (100.0 * rate) if rate is not None else '-',
           req=s['required_gap_m'], target=html.escape(s['target']), met='MET' if s['target_met'] else 'NOT MET',
           goal=s['goal_reached'], runs=s['runs'], coll=s['collisions'], emer=s['emergencies'], errs=s['errors'],
           mind=_cell(s['min_true_distance_m'], '%.2f'), tmean=_cell(s['mean_time_to_goal_s']),
           tmed=_cell(s['median_time_to_goal_s']), rows='\n'.join(body))
    path = os.path.join(base, 'index.html')
    with open(path, 'w') as f:
        f.write(page)
    return path
