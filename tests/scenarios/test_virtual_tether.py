"""virtual_tether (thesis section 7.3.2): every command over the emulated acoustic link --
metrics against the golden file, and the same seed twice gives the same metrics within the
regression tolerances."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'virtual_tether'


def test_golden_and_repeatability(tmp_path):
    with open(regression.golden_path(NAME)) as f:
        golden = json.load(f)
    rc1, m1, out1 = regression.run(NAME, str(tmp_path / 'a'))
    assert rc1 == 0, 'scenario failed its criteria:\n' + out1[-2000:]
    bad = regression.compare(m1, golden)
    assert not bad, 'out of tolerance against %s:\n  ' % regression.golden_path(NAME) + '\n  '.join(bad)
    # the link figures need the bag's link statistics; they must all be made
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from hrov_bringup import bagdata, plots_comms
    run = bagdata.RunData(str(tmp_path / 'a' / 'run.bag'))
    figs = plots_comms.all_figures(run, {}, str(tmp_path / 'a'), str(tmp_path / 'a' / 'run.bag'))
    assert [os.path.basename(f) for f in figs] == ['link_payload.png', 'link_image_request.png', 'link_images.png',
                                                  'link_trajectory.png']
    assert all(os.path.getsize(f) > 10000 for f in figs)
    rc2, m2, out2 = regression.run(NAME, str(tmp_path / 'b'))
    assert rc2 == 0, out2[-2000:]
    first = {k: dict(v, value=regression.lookup(m1, k)) for k, v in golden.items()}
    bad = regression.compare(m2, first, label='first run')
    assert not bad, 'two runs with the same seed differ:\n  ' + '\n  '.join(bad)
