"""The parallel part of run_scenario's report: the bag validator as a job of its own, the timeline
snapshots and console screenshots of hrov_operator split into jobs over the times, and a runner
of such jobs in forked processes (the figure closures of analysis.figure_jobs included).
"""
import multiprocessing
import os
import sys
import time


def validate(bag):
    """bag_validator on the run's bag: (report dict, criterion) (runs in its own process)."""
    from hrov_bringup import bag_validator
    try:
        # our recorder writes at header stamps in arrival order: storage order is not time order
        vrep = bag_validator.validate(bag, record_order=False)
        return (vrep.to_dict(), {'value': int(sum(vrep.counts.values())), 'bound': 0, 'pass': vrep.ok,
                                 'detail': vrep.summary()})
    except bag_validator.BagValidationError as exc:
        return None, {'value': None, 'bound': 0, 'pass': False, 'detail': str(exc)}


def _chunks(items, n):
    """items split into at most n runs of consecutive items, as even as possible."""
    n = max(1, min(n, len(items)))
    k, r = divmod(len(items), n)
    out, i = [], 0
    for j in range(n):
        m = k + (1 if j < r else 0)
        out.append(items[i:i + m])
        i += m
    return out


def snapshot_jobs(bag, out, world_path, times, processes):
    """The timeline pictures of hrov_operator.report.snapshot_run (same times and file names:
    snapshot_%06.1f_<view>.png top-down and 3D, console_%06.1f.png) as independent jobs
    [(label, draw())], the times split over the processes: each job reads the bag itself (one
    pass up to its last time) and renders its share."""
    from hrov_operator import snapshots
    jobs = []
    at = [(t, max(t + 0.2, 0.1)) for t in times]   # just after the event, so its effect shows

    def scenes(chunk):
        def draw():
            obstacles = snapshots.world_obstacles(world_path)
            made = []
            for (t, _), scene in zip(chunk, snapshots.load_scenes(bag, [tt for _, tt in chunk])):
                for v in ('top', '3d'):
                    p = os.path.join(out, 'snapshot_%06.1f_%s.png' % (t, v))
                    snapshots.render_scene(scene, p, view=v, obstacles=obstacles)
                    made.append(p)
            return made
        return draw

    def consoles(chunk):
        def draw():
            from hrov_operator import console_snapshot
            return console_snapshot.render_many(bag, [(tt, os.path.join(out, 'console_%06.1f.png' % t))
                                                      for t, tt in chunk])
        return draw

    if at:
        jobs += [('snapshots %.1f-%.1f s' % (c[0][0], c[-1][0]), scenes(c)) for c in _chunks(at, processes)]
        jobs += [('consoles %.1f-%.1f s' % (c[0][0], c[-1][0]), consoles(c)) for c in _chunks(at, max(1, processes // 2))]
    return jobs


def figure_tasks(fig_jobs):
    """analysis.figure_jobs [(path, draw(path))] as tasks [(label, draw())] for run(); a figure
    that fails fails the report (as before), unlike a snapshot."""
    def task(path, fn):
        def draw():
            fn(path)
            return [path]
        return draw
    return [(FIGURE + os.path.basename(p), task(p, fn)) for p, fn in fig_jobs]


FIGURE = 'figure '
_TASKS = []   # the tasks of run(), inherited by its forked workers: closures over the run's data


def _task(i):
    label, draw = _TASKS[i]
    c0, w0 = time.process_time(), time.time()
    try:
        made = draw()
    except Exception as exc:
        if label.startswith(FIGURE):
            raise
        print('run_scenario: report page: %s: %s' % (label, exc), file=sys.stderr)   # the verdict does not
        made = []                                                                     # depend on its pictures
    if os.environ.get('HROV_REPORT_TIMES'):
        print('report task %-40s cpu %6.2f s wall %6.2f s' % (label, time.process_time() - c0, time.time() - w0),
              file=sys.stderr)
    return made


def pool(processes):
    """A pool of forked workers (they inherit the parent's memory: nothing but indices is pickled)."""
    return multiprocessing.get_context('fork').Pool(processes)


def run(tasks, processes):
    """Runs every task [(label, draw())] in processes forked workers (in this process when 1);
    returns the files they wrote, in the tasks' order. HROV_REPORT_TIMES=1 prints each task's
    CPU and wall time."""
    global _TASKS
    _TASKS = list(tasks)
    try:
        if processes > 1 and len(tasks) > 1:
            with pool(min(processes, len(tasks))) as p:
                made = p.map(_task, range(len(tasks)), chunksize=1)
        else:
            made = [_task(i) for i in range(len(tasks))]
    finally:
        _TASKS = []
    return [f for m in made for f in m]
