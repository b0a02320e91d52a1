"""under_ice (thesis section 7.3.5, Fig. 7.26-7.36), the default demo: every capability at
once. The mode sequence AUV-T -> ROV-T -> AUV-T -> (tension emergency, disconnect) AUV-UNT ->
ROV-UNT -> AUV-UNT, no collision, the emergency at the first tick above 50 N, every acoustic
frame within its budget, camera and sonar images received; metrics against the golden file,
and the figures and report page of the demo are made; its bag replays into every shipped RViz
config (display topics, /tf and /tf_static recorded: hrov_bringup/launch/view_bag.launch)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                'src', 'hrov_bringup', 'src'))
from hrov_bringup import rviz_config  # noqa: E402

NAME = 'under_ice'
FIGURES = ('trajectory_3d.png', 'motion.png', 'thrusters.png', 'tether_shapes_3d.png', 'tether_forces.png',
           'link_payload.png', 'link_images.png', 'avoidance_trajectory.png', 'avoidance_methods.png', 'index.html')


def test_golden(tmp_path):
    out_dir = str(tmp_path / 'run')
    m = regression.run_against_golden(NAME, out_dir)
    # Independent of the golden values.
    fired = m['criteria']['emergency_fired']
    assert abs(fired['fx_N']) > 50.0 and fired['value'] == fired['t_first_above_s'], fired
    assert m['criteria']['min_true_distance_m']['value'] >= 1.0
    missing = [f for f in FIGURES if not os.path.isfile(os.path.join(out_dir, f))]
    assert not missing, 'figures not made: %s' % missing
    problems = rviz_config.bag_problems(os.path.join(out_dir, 'run.bag'), rviz_config.shipped_rviz_files())
    assert not problems, 'the bag does not replay into RViz:\n  ' + '\n  '.join(problems)
