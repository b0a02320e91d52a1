"""virtual_tether (thesis section 7.3.2): every command over the emulated acoustic link --
metrics against the golden file, the link figures made from the first run's bag, and the same
seed twice gives the same metrics within the regression tolerances."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'virtual_tether'


def test_golden_and_repeatability(tmp_path):
    def link_figures(m):
        # the link figures need the bag's link statistics; they must all be made
        from hrov_bringup import bagdata, plots_comms
        first = tmp_path / 'a'
        run = bagdata.RunData(str(first / 'run.bag'))
        figs = plots_comms.all_figures(run, {}, str(first), str(first / 'run.bag'))
        assert [os.path.basename(f) for f in figs] == ['link_payload.png', 'link_image_request.png',
                                                      'link_images.png', 'link_trajectory.png']
        assert all(os.path.getsize(f) > 10000 for f in figs)
    regression.run_twice_against_golden(NAME, tmp_path, check=link_figures)
