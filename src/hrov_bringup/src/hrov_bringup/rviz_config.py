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


# The frame tree a bag must hold for RViz (README "Frames", REP-105 as mavros): (parent, child).
STATIC_EDGES = (('map', 'odom'), ('map', 'map_ned'), ('base_link', 'base_link_frd'))
DYNAMIC_EDGES = (('odom', 'base_link'),)
# What viz_relay makes its topics from.
VIZ_RELAY_SOURCES = {'/viz/trajectory': '/sim/ground_truth', '/viz/target': '/hrov/control/task_status'}


def _frames_of(msg):
    h = getattr(msg, 'header', None)
    if h is not None:
        return [h.frame_id] if h.frame_id else []
    return [m.header.frame_id for m in getattr(msg, 'markers', []) if m.header.frame_id]


def bag_problems(bag_path, rviz_files):
    """What keeps a run's bag from replaying into the given RViz configs (rosbag play --clock
    plus viz_relay, hrov_bringup/launch/view_bag.launch): display topics missing or of another
    type, the tf edges of STATIC_EDGES (/tf_static) and DYNAMIC_EDGES (/tf) missing, frames of
    the displays' messages not connected to the fixed frame by the bag's tf. [] when it does."""
    import rosbag
    problems = []
    with rosbag.Bag(bag_path) as bag:
        info = bag.get_type_and_topic_info().topics
        edges = {'/tf': set(), '/tf_static': set()}
        for topic, msg, _ in bag.read_messages(topics=['/tf', '/tf_static']):
            for t in msg.transforms:
                edges[topic].add((t.header.frame_id, t.child_frame_id))
        for e in STATIC_EDGES:
            if e not in edges['/tf_static']:
                problems.append('/tf_static lacks %s -> %s' % e)
        for e in DYNAMIC_EDGES:
            if e not in edges['/tf']:
                problems.append('/tf lacks %s -> %s' % e)
        adj = {}
        for a, b in edges['/tf'] | edges['/tf_static']:
            adj.setdefault(a, set()).add(b)
            adj.setdefault(b, set()).add(a)

        def connected(a, b):
            seen, todo = {a}, [a]
            while todo:
                for n in adj.get(todo.pop(), ()):
                    if n not in seen:
                        seen.add(n)
                        todo.append(n)
            return b in seen
        for path in rviz_files:
            topics, fixed, frames = requirements(path)
            name = os.path.basename(path)
            for fr in frames:
                if not connected(fixed, fr):
                    problems.append('%s: frame %s not connected to %s by the bag\'s tf' % (name, fr, fixed))
            for display, topic, mtype in topics:
                src = VIZ_RELAY_SOURCES.get(topic)
                if src is not None:
                    if src not in info or info[src].message_count == 0:
                        problems.append('%s: display %r (%s, viz_relay) needs %s, not in the bag' % (name, display, topic, src))
                    continue
                if topic not in info or info[topic].message_count == 0:
                    problems.append('%s: display %r: %s not in the bag' % (name, display, topic))
                    continue
                if info[topic].msg_type != mtype:
                    problems.append('%s: display %r: %s is %s in the bag, the display reads %s' %
                                    (name, display, topic, info[topic].msg_type, mtype))
                    continue
                for _, msg, _ in bag.read_messages(topics=[topic]):
                    for fr in _frames_of(msg):
                        if not connected(fixed, fr):
                            problems.append('%s: display %r: %s frame %s not connected to %s by the bag\'s tf' %
                                            (name, display, topic, fr, fixed))
                    break
    return problems
