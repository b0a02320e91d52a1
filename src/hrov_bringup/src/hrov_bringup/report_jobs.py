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
    [(label, draw())]. The scenes at every time come from one pass over the bag, here (the
    forked workers inherit them); each job renders one time's two views. The console
    screenshots are one job (one pass over the bag, the console model fed as it goes), or
    processes // 2 jobs over consecutive shares of the times when more processes are given."""
    from hrov_operator import snapshots
    at = [(t, max(t + 0.2, 0.1)) for t in times]   # just after the event, so its effect shows
    if not at:
        return []
    scenes = snapshots.load_scenes(bag, [tt for _, tt in at])
    obstacles = snapshots.world_obstacles(world_path)

    def views(t, scene):
        def draw():
            made = []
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

    jobs = [('consoles %.1f-%.1f s' % (c[0][0], c[-1][0]), consoles(c)) for c in _chunks(at, max(1, processes // 2))]
    return jobs + [('snapshots %.1f s' % t, views(t, sc)) for (t, _), sc in zip(at, scenes)]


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


def _indexed_task(i):
    """(i, _task(i)): the results of imap_unordered come in the order the tasks finish."""
    return i, _task(i)


def pool(processes):
    """A pool of forked workers (they inherit the parent's memory: nothing but indices is pickled)."""
    return multiprocessing.get_context('fork').Pool(processes)


class Drawing:
    """Tasks started by start(): wait() returns the files written, in the tasks' order. A task
    that raises (a figure) raises from wait() as soon as it has failed: the tasks still running
    are not waited for, the pool is terminated and its workers reaped."""

    def __init__(self, tasks, processes):
        self.tasks, self.processes = list(tasks), processes
        self._pool = self._results = None
        if processes > 1 and len(self.tasks) > 1:
            global _TASKS
            _TASKS = self.tasks      # the workers are forked now and inherit it
            self._pool = pool(min(processes, len(self.tasks)))
            self._results = self._pool.imap_unordered(_indexed_task, range(len(self.tasks)), chunksize=1)

    def wait(self):
        global _TASKS
        if self._pool is None:
            try:
                _TASKS = self.tasks
                made = [_task(i) for i in range(len(self.tasks))]
            finally:
                _TASKS = []
            return [f for m in made for f in m]
        done = {}
        try:
            for i, m in self._results:     # raises the first failure when it arrives
                done[i] = m
        except BaseException:
            self._pool.terminate()         # the others are not waited for
            raise
        else:
            self._pool.close()
        finally:
            self._pool.join()
            _TASKS = []
        return [f for i in range(len(self.tasks)) for f in done[i]]


def start(tasks, processes):
    """Starts every task [(label, draw())] in processes forked workers now (in this process at
    wait() when processes is 1); HROV_REPORT_TIMES=1 prints each task's CPU and wall time."""
    return Drawing(tasks, processes)


def run(tasks, processes):
    """start(tasks, processes).wait(): the files written, in the tasks' order."""
    return start(tasks, processes).wait()
