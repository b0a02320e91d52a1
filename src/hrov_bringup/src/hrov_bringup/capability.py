"""The one interface of an analysis capability (core, tether, comms, avoidance, co-control,
faults): what it reads from the bag, which criterion kinds it evaluates and which figures it
draws. analysis.CAPABILITIES lists them explicitly; nothing registers itself at import.

  name        key of its data in RunData.data (run.data[name])
  collector   callable () -> a new collector (bagreader: .topics, .add(topic, msg, bag_time))
              with .finish(run) -> the capability's data, run being the core RunData; None for a
              capability that only needs the core series
  criteria    {kind: fn(run, criterion, ctx) -> {value, bound | expected, pass, detail, ...}}
  figures     callable (run, world, out_dir, ctx) -> [(file name, draw(path))] of the figures
              its data allow ([] when the bag lacks its topics); each draw is independent, so
              analysis.draw_figures may run them in parallel processes
"""


class Capability:
    def __init__(self, name, collector=None, criteria=None, figures=None):
        self.name = name
        self.collector = collector
        self.criteria = dict(criteria or {})
        self.figures = figures

    def __repr__(self):
        return 'Capability(%s: %d criteria%s)' % (self.name, len(self.criteria),
                                                   ', figures' if self.figures else '')
