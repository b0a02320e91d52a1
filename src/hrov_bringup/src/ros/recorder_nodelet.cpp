// Lossless in-process bag recorder for scenario runs. `rosbag record` in its own process
// drops messages once the simulation runs tens of times faster than real time (its
// subscriber queues overflow); inside the vehicle's nodelet manager the messages arrive by
// pointer, the queues are large, and every message of the configured topics is written.
// The bag time of a message with a top-level std_msgs/Header is its header stamp (the
// simulation time of its data: at rtf 0 the manager's queues may hold a message for seconds
// of simulation time before the recorder sees it); of a tf2_msgs/TFMessage (/tf) the stamp of
// its first transform; of a message without one (std_msgs scalars), of one stamped 0 (latched
// at start-up), its arrival time in simulation time.
//
// Parameters (private; harness_options.h, read by hrov::ParamLoader: unknown keys refused):
// bag (path, required), topics (list of names), queue_size (default 100000), stop_topic
// (default topside/scenario, relative: the bag is closed when the scenario ends),
// compression (none | lz4 | bz2, default lz4: rosbag chunk compression, read transparently by
// rosbag and rosbags).
// Service ~status (hrov_msgs/RecorderStatus): per topic, the messages received so far; whether
// the bag is still open.
//
// Exact ends (issue 16). Under simulated time a message is held until this nodelet's own queue
// has seen a /clock past its time, and a message without a stamp gets the tick of that queue
// (hrov_common/tick_clock.h), not the process clock. When the scenario ends at tick T (the stop
// event, stamped T), what is held from T on is dropped: the messages of tick T were still being
// published when the event arrived, and how many had reached the recorder varied from run to
// run (measured: a campaign world's avoidance time differed by one tick, 212.55 vs 212.50 s).
// Everything before T was published before the simulator advanced to T, so it is queued ahead
// of the stop event and is in the bag in every run.
#include <hrov_msgs/RecorderStatus.h>
#include <hrov_msgs/ScenarioEvent.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>
#include <pluginlib/class_list_macros.hpp>

#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <vector>

#include "harness_options.h"
#include "hrov_common/tick_clock.h"

namespace hrov_bringup {

class RecorderNodelet : public nodelet::Nodelet {
 public:
  ~RecorderNodelet() override { close(); }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    RecorderOptions o;
    try {
      hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_bringup/RecorderNodelet");
      o = readRecorderOptions(p);
      p.finish();
    } catch (const std::exception& e) {
      NODELET_FATAL("recorder: %s", e.what());
      throw std::runtime_error(std::string("hrov_bringup/RecorderNodelet: ") + e.what());
    }
    const std::map<std::string, rosbag::compression::CompressionType> kinds{
        {"none", rosbag::compression::Uncompressed},
        {"lz4", rosbag::compression::LZ4},
        {"bz2", rosbag::compression::BZ2}};
    const std::string& path = o.bag;
    try {
      bag_.setCompression(kinds.at(o.compression));
      bag_.open(path + ".active", rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      NODELET_FATAL("recorder: cannot open %s: %s", path.c_str(), e.what());
      throw;
    }
    // Bag topics by their resolved names (a relative stop_topic is compared with the listed ones).
    std::vector<std::string> topics;
    for (const std::string& t : o.topics) topics.push_back(nh.resolveName(t));
    const std::string stop_topic = o.stop_topic.empty() ? "" : nh.resolveName(o.stop_topic);
    const int queue = o.queue_size;
    path_ = path;
    stop_topic_ = stop_topic;  // before the subscriptions: write() reads it
    topics_ = topics;
    received_.assign(topics.size(), 0);
    for (size_t i = 0; i < topics.size(); ++i)
      subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
          topics[i], queue,
          [this, i](const ros::MessageEvent<topic_tools::ShapeShifter const>& ev) {
            write(i, ev);
          }));
    if (!stop_topic.empty())
      stop_sub_ = nh.subscribe(stop_topic, 10, &RecorderNodelet::onStop, this);
    status_srv_ =
        getPrivateNodeHandle().advertiseService("status", &RecorderNodelet::onStatus, this);
    // Same queue as the topics: a tick's messages are ahead of the next /clock in it.
    tick_.start(nh, [this](const ros::Time& t) {
      std::lock_guard<std::mutex> lk(mu_);
      flush(t, false);
    });
    NODELET_INFO("recorder: %zu topics -> %s", topics.size(), path.c_str());
  }

  // Whether a message definition's first serialised field is "Header header" (constants,
  // comments and blank lines are not serialised).
  static bool startsWithHeader(const std::string& definition) {
    std::istringstream in(definition);
    std::string line;
    while (std::getline(in, line)) {
      const size_t p = line.find_first_not_of(" \t");
      if (p == std::string::npos || line[p] == '#') continue;
      if (line.find('=') != std::string::npos) continue;  // a constant
      std::istringstream f(line.substr(p));
      std::string type, name;
      f >> type >> name;
      return (type == "Header" || type == "std_msgs/Header") && name == "header";
    }
    return false;
  }

  // Where a topic's messages carry their stamp: a top-level Header (seq uint32, then the stamp),
  // or a tf2_msgs/TFMessage, whose first transform's header follows the array length (uint32).
  // /tf has no top-level header; stored at its arrival tick, 2 of 7 999 /tf messages of a
  // tether_emergency run were a tick apart from run to run (the same content).
  enum class StampAt { kNone, kHeader, kFirstTransform };

  // The stamp of a serialised message (little endian secs, nsecs); zero when it has none.
  ros::Time stampOf(const std::string& topic, const topic_tools::ShapeShifter& msg) {
    auto it = stamp_at_.find(topic);
    if (it == stamp_at_.end()) {
      StampAt at = StampAt::kNone;
      if (startsWithHeader(msg.getMessageDefinition()))
        at = StampAt::kHeader;
      else if (msg.getDataType() == "tf2_msgs/TFMessage")
        at = StampAt::kFirstTransform;
      it = stamp_at_.emplace(topic, at).first;
    }
    const size_t offset = it->second == StampAt::kHeader ? 4 : 8;
    if (it->second == StampAt::kNone || msg.size() < offset + 8) return ros::Time();
    buffer_.resize(msg.size());
    ros::serialization::OStream out(buffer_.data(), static_cast<uint32_t>(buffer_.size()));
    msg.write(out);
    if (it->second == StampAt::kFirstTransform) {
      uint32_t n = 0;
      std::memcpy(&n, buffer_.data(), 4);
      if (n == 0) return ros::Time();
    }
    uint32_t sec = 0, nsec = 0;
    std::memcpy(&sec, buffer_.data() + offset, 4);
    std::memcpy(&nsec, buffer_.data() + offset + 4, 4);
    if (nsec >= 1000000000u) return ros::Time();
    return ros::Time(sec, nsec);
  }

  // A message of topics_[index].
  void write(size_t index, const ros::MessageEvent<topic_tools::ShapeShifter const>& ev) {
    std::lock_guard<std::mutex> lk(mu_);
    if (!open_) return;
    ++received_[index];
    const std::string& topic = topics_[index];
    if (topic == stop_topic_) return;  // the stop event: onStop writes it, once
    ros::Time t = stampOf(topic, *ev.getConstMessage());
    if (t.isZero()) t = tick_.now();
    if (t.isZero()) t = ros::Time(0, 1);  // rosbag refuses time 0
    if (!tick_.seen()) {
      bag_.write(topic, t, ev.getConstMessage(), ev.getConnectionHeaderPtr());
      return;
    }
    held_.push_back(Held{topic, t, ev.getConstMessage(), ev.getConnectionHeaderPtr()});
  }

  // Writes the held messages stamped before `until` (all of them with `all`), in arrival order
  // (mu_ held).
  void flush(const ros::Time& until, bool all) {
    std::vector<Held> keep;
    for (Held& h : held_) {
      if (all || h.t < until)
        bag_.write(h.topic, h.t, h.msg, h.header);
      else
        keep.push_back(std::move(h));
    }
    held_.swap(keep);
  }

  void onStop(const hrov_msgs::ScenarioEvent::ConstPtr& e) {
    // Keep the event itself, then close.
    {
      std::lock_guard<std::mutex> lk(mu_);
      // At its header stamp, as write() does (the operator's simulation time): this manager's
      // clock may still be a few ticks behind when the event arrives.
      ros::Time t = e->header.stamp.isZero() ? ros::Time::now() : e->header.stamp;
      if (t.isZero()) t = ros::Time(0, 1);
      if (open_) {
        flush(t, false);  // before T: in the bag; from T on: dropped (see the header)
        const size_t dropped = held_.size();
        held_.clear();
        if (dropped)
          NODELET_INFO("recorder: %zu messages of the last tick (t >= %.2f) left out", dropped,
                       t.toSec());
        bag_.write(stop_topic_, t, *e);
      }
    }
    close();
  }

  bool onStatus(hrov_msgs::RecorderStatus::Request&, hrov_msgs::RecorderStatus::Response& r) {
    std::lock_guard<std::mutex> lk(mu_);
    r.bag = path_;
    r.open = open_;
    r.topics = topics_;
    r.received = received_;
    r.held = held_.size();
    return true;
  }

  void close() {
    std::lock_guard<std::mutex> lk(mu_);
    if (!open_) return;
    flush(ros::Time(), true);  // no stop event (shut down): everything held
    open_ = false;
    bag_.close();
    std::rename((path_ + ".active").c_str(), path_.c_str());
    NODELET_INFO("recorder: closed %s", path_.c_str());
  }

  struct Held {
    std::string topic;
    ros::Time t;
    topic_tools::ShapeShifter::ConstPtr msg;
    boost::shared_ptr<ros::M_string> header;
  };
  std::vector<Held> held_;  // not yet past a /clock of this queue
  hrov::TickClock tick_;    // the tick this queue is at
  rosbag::Bag bag_;
  std::string path_, stop_topic_;
  std::vector<std::string> topics_;
  std::vector<uint64_t> received_;  // per topic of topics_
  bool open_ = true;
  std::mutex mu_;
  std::map<std::string, StampAt> stamp_at_;  // per topic
  std::vector<uint8_t> buffer_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber stop_sub_;
  ros::ServiceServer status_srv_;
};

}  // namespace hrov_bringup

PLUGINLIB_EXPORT_CLASS(hrov_bringup::RecorderNodelet, nodelet::Nodelet)
