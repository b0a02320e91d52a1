"""What an RViz config (.rviz, YAML) needs from a run: the topics its displays read, with the
message type each display class reads, and the frames it names. Used by the conventions
rostest (test/conventions_test.py: the topics are published in a live run) and the under_ice
regression (tests/scenarios/test_under_ice.py: the run's bag holds them, so it replays into
RViz)."""
import glob
import os

import yaml

# What each RViz display class reads (rviz 1.14's default plugins).
DISPLAY_TYPES = {
    'rviz/Odometry': 'nav_msgs/Odometry',
    'rviz/Path': 'nav_msgs/Path',
    'rviz/Marker': 'visualization_msgs/Marker',
    'rviz/MarkerArray': 'visualization_msgs/MarkerArray',
    'rviz/PointStamped': 'geometry_msgs/PointStamped',
    'rviz/PointCloud2': 'sensor_msgs/PointCloud2',
    'rviz/Image': 'sensor_msgs/Image',
    'rviz/Pose': 'geometry_msgs/PoseStamped',
}
# Display classes that read no topic.
TOPICLESS = ('rviz/Grid', 'rviz/Axes', 'rviz/TF', 'rviz/Group')
# Topics made on the viewing side by hrov_operator's viz_relay (started next to RViz by
# sim.launch gui:=true and view_bag.launch) from recorded topics.
VIZ_RELAY_TOPICS = ('/viz/trajectory', '/viz/target')


class RvizConfigError(ValueError):
    pass


def shipped_rviz_files():
    """Every .rviz file of the workspace's hrov_* packages."""
    import rospkg
    rp = rospkg.RosPack()
    files = []
    for pkg in sorted(p for p in rp.list() if p.startswith('hrov_')):
        files += glob.glob(os.path.join(rp.get_path(pkg), '**', '*.rviz'), recursive=True)
    return sorted(set(files))


def _displays(tree):
    for d in tree or []:
        yield d
        if d.get('Class') == 'rviz/Group':
            yield from _displays(d.get('Displays'))


def requirements(path):
    """([(display name, topic, type)], fixed frame, [other frames]) of an RViz config, enabled
    displays or not (the user may turn one on). RvizConfigError on a display class not in
    DISPLAY_TYPES / TOPICLESS, so that a new display cannot go unchecked."""
    with open(path) as f:
        cfg = yaml.safe_load(f)
    vm = cfg['Visualization Manager']
    topics, frames, fixed = [], [], vm['Global Options']['Fixed Frame']
    for d in _displays(vm.get('Displays')):
        cls = d.get('Class')
        if cls in TOPICLESS:
            if cls == 'rviz/Axes' and d.get('Reference Frame', '<Fixed Frame>') != '<Fixed Frame>':
                frames.append(d['Reference Frame'])
            continue
        if cls not in DISPLAY_TYPES:
            raise RvizConfigError('%s: display %r has class %r, unknown to hrov_bringup.rviz_config (add its type)' %
                                  (path, d.get('Name'), cls))
        topic = d.get('Marker Topic', d.get('Topic'))
        if not topic:
            raise RvizConfigError('%s: display %r (%s) has no topic' % (path, d.get('Name'), cls))
        topics.append((d.get('Name'), topic, DISPLAY_TYPES[cls]))
    for view in [vm['Views']['Current']] + list(vm['Views'].get('Saved') or []):
        tf = view.get('Target Frame', '<Fixed Frame>')
        if tf != '<Fixed Frame>':
            frames.append(tf)
    return topics, fixed, sorted(set(frames))
