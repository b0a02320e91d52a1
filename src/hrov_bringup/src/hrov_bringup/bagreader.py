"""One pass over a run's bag: each message goes to the collectors that registered for its topic.

A collector is any object with
  topics            the bag topics it wants (a tuple of names)
  add(topic, msg, bag_time)   called once per message of those topics, in the bag's order
                    (bag_time: the record time, a rospy.Time)
The reader opens the bag once and asks rosbag for the union of the topics only, so the
messages nobody uses (images, point clouds, markers) are never deserialised. Each collector sees
its own topics in the same relative order as a read of those topics alone would give (rosbag
merges the connections by record time, ties in connection order, whatever the topic filter).

    counts = bagreader.read('run.bag', [core, tether])

remap ({topic in the bag: topic the collectors know, or a list of them}) feeds collectors from
a bag that recorded their topics under other names (tests/rosbag/data holds the avoidance's
output as /regression/live/*); a remapped bag topic is no longer delivered under its own name
unless the list names it.
"""
import collections
import os


class BagReadError(RuntimeError):
    pass


def read(bag_path, collectors, remap=None):
    """Reads bag_path once, dispatching each message to every collector registered for its topic.
    Returns {topic: message count} of every topic in the bag (from the bag's index)."""
    import rosbag
    if not os.path.isfile(bag_path):
        raise BagReadError('no bag %s' % bag_path)
    remap = dict(remap or {})
    back = collections.defaultdict(list)   # name the collectors know -> names in the bag
    for src, dst in remap.items():
        for name in ([dst] if isinstance(dst, str) else list(dst)):
            back[name].append(src)
    routes = collections.defaultdict(list)  # topic in the bag -> [(collector, name it knows)]
    for c in collectors:
        for name in c.topics:
            for src in back.get(name, [] if name in remap else [name]):
                routes[src].append((c, name))
    with rosbag.Bag(bag_path) as bag:
        counts = {k: v.message_count for k, v in bag.get_type_and_topic_info().topics.items()}
        wanted = sorted(t for t in routes if t in counts)
        if wanted:
            for topic, msg, bag_t in bag.read_messages(topics=wanted):
                for c, name in routes[topic]:
                    c.add(name, msg, bag_t)
    return counts
