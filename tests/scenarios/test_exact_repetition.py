"""Exact repetition (issue 16): two runs of manual_mode_switch with the same seed, at rtf 0 and
at the same time (so that they compete for the two cores, as under load), give identical
metrics and identical recorded topics, message for message. The scripted operator's mode
requests, joystick and waypoints are what used to differ: it reads its /topside topics from
the per-tick uplink bundles (hrov_bringup/UplinkBundleNodelet).

Measured before the bundles (two concurrent runs, load 14): the runs parted at t = 130.15 s,
the switch to ROV-T, and ended at 458.2 and 453.8 s; 2 of 20 topics were identical.

The second run has every nodelet on the manager's worker pool (shared_thread:=false), the first
the lockstep chain on one shared callback thread (the default, hrov_common/OnSharedThread): the
threads a tick's callbacks run on change nothing of what the run does (issue 18)."""
import os
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'manual_mode_switch'
THREADING = {'a': (), 'b': ('shared_thread:=false',)}


def test_two_concurrent_runs_are_identical(tmp_path):
    results = {}

    def one(key):
        results[key] = regression.run(NAME, str(tmp_path / key), figures=False,
                                      launch_args=THREADING[key])
    threads = [threading.Thread(target=one, args=(k,)) for k in ('a', 'b')]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in ('a', 'b'):
        rc, _m, out = results[k]
        assert rc == 0, 'run %s failed:\n%s' % (k, out[-2000:])
    bad = regression.exact_differences(results['a'][1], results['b'][1], str(tmp_path / 'a' / 'run.bag'),
                                       str(tmp_path / 'b' / 'run.bag'))
    assert not bad, 'two runs with the same seed differ:\n  ' + '\n  '.join(bad)
