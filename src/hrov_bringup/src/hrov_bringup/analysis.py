"""The analysis of a run: one pass over its bag, the scenario's criteria, the figures.

CAPABILITIES is the explicit list of what the analysis knows (capability.Capability: name,
collector, criteria, figures); nothing registers itself at import.

    run = analysis.load('runs/x/run.bag')           # one pass, every capability's collector
    crit = analysis.evaluate(run, scenario, ctx)     # {criterion name: result}
    files = analysis.draw_figures(analysis.figure_jobs(run, world, out_dir, ctx), processes=2)

run is the core RunData (truth, nav, selected, modes, tasks, alerts...) with run.data[name] the
data of each capability that has a collector.
"""
import os

from . import (bagdata, bagreader, metrics, metrics_avoidance, metrics_cocontrol, metrics_comms, metrics_faults,
               metrics_tether, plots, plots_avoidance, plots_comms, plots_tether, report_jobs)
from .capability import Capability

CAPABILITIES = (
    Capability('core', None, metrics.CRITERIA, plots.figure_jobs),
    Capability('tether', metrics_tether.TetherCollector, metrics_tether.CRITERIA, plots_tether.figure_jobs),
    Capability('comms', metrics_comms.CommsCollector, metrics_comms.CRITERIA, plots_comms.figure_jobs),
    Capability('avoidance', metrics_avoidance.AvoidanceCollector, metrics_avoidance.CRITERIA,
               plots_avoidance.figure_jobs),
    Capability('cocontrol', None, metrics_cocontrol.CRITERIA),
    Capability('faults', metrics_faults.FaultCollector, metrics_faults.CRITERIA),
)


class AnalysisError(ValueError):
    pass


def capabilities(*names):
    """The capabilities named, in CAPABILITIES' order; an unknown name is an AnalysisError."""
    known = [c.name for c in CAPABILITIES]
    bad = [n for n in names if n not in known]
    if bad:
        raise AnalysisError('unknown capability %s (one of %s)' % (', '.join(bad), ', '.join(known)))
    return tuple(c for c in CAPABILITIES if c.name in names)


def criteria(capabilities=CAPABILITIES):
    """{kind: function} over the capabilities; a kind declared twice is an error naming both."""
    out, owner = {}, {}
    for cap in capabilities:
        for kind, fn in cap.criteria.items():
            if kind in out:
                raise AnalysisError('criterion kind %r is declared by both %s and %s' % (kind, owner[kind], cap.name))
            out[kind], owner[kind] = fn, cap.name
    return out


def load(bag_path, capabilities=CAPABILITIES, remap=None):
    """Reads the bag once for the core and every capability with a collector: the RunData, with
    run.data[name] = each capability's collected data."""
    core = bagdata.CoreCollector()
    cols = [(cap, cap.collector()) for cap in capabilities if cap.collector is not None]
    counts = bagreader.read(bag_path, [core] + [c for _, c in cols], remap=remap)
    run = bagdata.RunData(bag_path, collector=core, topics=counts)
    for cap, col in cols:
        run.data[cap.name] = col.finish(run)
    return run


def evaluate(run, scenario, ctx, capabilities=CAPABILITIES):
    """{criterion name: result} of the scenario's criteria, in their order. An unknown kind is an
    AnalysisError naming it and the known ones."""
    kinds = criteria(capabilities)
    out = {}
    for c in scenario['criteria']:
        fn = kinds.get(c['kind'])
        if fn is None:
            raise AnalysisError('criterion %r: unknown kind %r (one of %s)' % (c.get('name'), c['kind'],
                                                                             ', '.join(sorted(kinds))))
        out[c['name']] = fn(run, c, ctx)
    return out


def figure_jobs(run, world, out_dir, ctx=None, capabilities=CAPABILITIES):
    """[(path, draw)] of every figure the run's data allow, capability by capability."""
    jobs = []
    for cap in capabilities:
        if cap.figures is not None:
            jobs += [(os.path.join(out_dir, name), fn) for name, fn in cap.figures(run, world, out_dir, ctx or {})]
    return jobs


def draw_figures(jobs, processes=1):
    """Draws every job (path, draw(path)); returns the paths in the jobs' order. processes > 1
    draws them in that many forked processes (report_jobs.run: each figure is independent, the
    workers inherit the run's data, nothing is pickled but an index)."""
    return report_jobs.run(report_jobs.figure_tasks(jobs), processes)
