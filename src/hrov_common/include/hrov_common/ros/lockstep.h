// The lockstep acknowledgement, written once (issue 16). A participant tells the simulator
// (hrov_sim/SimNodelet, /sim/step_ack) that it has processed a tick; the simulator does not
// step past a tick before every participant listed in its `lockstep_participants` has
// acknowledged it. One parameter name for every nodelet: `~lockstep_participant`, the name
// to acknowledge under ("" = not a participant, e.g. on the real vehicle).
#pragma once

#include <hrov_msgs/StepAck.h>
#include <ros/ros.h>

#include <string>

#include "hrov_common/ros/param_loader.h"

namespace hrov {

class LockstepParticipant {
 public:
  // Reads ~lockstep_participant (default_name when absent) and, when it is not empty,
  // advertises the acknowledgement topic (ack_topic, resolved in nh; "/sim/step_ack" by
  // default, the simulator's).
  void init(ros::NodeHandle& nh, ParamLoader& params, const std::string& default_name,
            const std::string& ack_topic = "/sim/step_ack") {
    name_ = params.text("lockstep_participant", default_name);
    if (!name_.empty()) pub_ = nh.advertise<hrov_msgs::StepAck>(ack_topic, 10);
  }
  bool active() const { return !name_.empty(); }
  const std::string& name() const { return name_; }
  // Acknowledges tick (no-op when not a participant). The optional counters are the exact-
  // repetition command counts of hrov_msgs/StepAck.
  void ack(const ros::Time& tick, uint32_t commands_sent = 0,
           uint32_t commands_received = 0) const {
    if (name_.empty()) return;
    hrov_msgs::StepAck a;
    a.header.stamp = tick;
    a.participant = name_;
    a.commands_sent = commands_sent;
    a.commands_received = commands_received;
    pub_.publish(a);
  }

 private:
  std::string name_;
  ros::Publisher pub_;
};

}  // namespace hrov
