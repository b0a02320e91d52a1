"""The console's only contact with ROS: /topside subscriptions into a queue drained by the Qt
thread, and the command publishers. Optional topics (images, link statistics, tether tension,
obstacle distance, mission path) are subscribed when they appear, with the type they are
advertised with (the console reads them by field names, see console_model)."""
import queue

import rospy
import roslib.message

from . import console_model as cm


class RosAdapter:
    def __init__(self, check_period_s=2.0):
        self.queue = queue.Queue()
        self.pubs = {}
        for what, topic in cm.COMMANDS.items():
            if what in cm.COMMAND_TYPES:
                self.pubs[topic] = rospy.Publisher(topic, cm.COMMAND_TYPES[what], queue_size=10)
        self.subs = {}
        for topic, type_name in cm.SUBSCRIPTIONS.items():
            self._subscribe(topic, roslib.message.get_message_class(type_name))
        self._check_optional()
        self._timer = rospy.Timer(rospy.Duration(check_period_s), lambda _e: self._check_optional()) \
            if check_period_s > 0 else None

    def _subscribe(self, topic, cls):
        if cls is None or topic in self.subs:
            return
        self.subs[topic] = rospy.Subscriber(topic, cls, lambda m, t=topic: self.queue.put((t, m)), queue_size=20)

    def _check_optional(self):
        try:
            published = dict(rospy.get_published_topics())
        except Exception as exc:  # master gone: keep what we have
            rospy.logwarn_throttle(10, 'console: cannot list topics: %s' % exc)
            return
        for topic in cm.OPTIONAL:
            if topic in published and topic not in self.subs:
                cls = roslib.message.get_message_class(published[topic])
                if cls is None:
                    rospy.logwarn('console: unknown type %s of %s', published[topic], topic)
                    continue
                rospy.loginfo('console: subscribing to %s (%s)', topic, published[topic])
                self._subscribe(topic, cls)

    def publish(self, topic, msg):
        self.pubs[topic].publish(msg)

    def drain(self, model, limit=1000):
        """Hands the queued messages to the model (call from the Qt thread)."""
        n = 0
        while n < limit:
            try:
                topic, msg = self.queue.get_nowait()
            except queue.Empty:
                break
            model.ingest(topic, msg)
            n += 1
        return n
