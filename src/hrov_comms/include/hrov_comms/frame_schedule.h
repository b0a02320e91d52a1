// The burst-frame schedule of a gateway and the frame-budget probe (ROS-free).
//
// Section 4.3 / 7.3.2 of the thesis: each end sends one burst frame every period_s, at phase_s
// within the period (vehicle 0 s, topside half a period later so that the half-duplex channel
// is free), and a frame must fit in budget_bytes.
#pragma once

#include <cstddef>

#include "hrov_comms/frame.h"
#include "hrov_comms/schema.h"

namespace hrov_comms {

struct ScheduleOptions {
  double period_s = 3.0;
  double phase_s = 0.0;
  size_t budget_bytes = 1000;
};

class FrameSchedule {
 public:
  FrameSchedule() = default;
  explicit FrameSchedule(const ScheduleOptions& o) : o_(o) {}
  const ScheduleOptions& options() const { return o_; }
  // True once per period, at the first call at or after each frame time. The first frame time
  // is the first phase_s + k period_s strictly after the first call.
  bool due(double now);

 private:
  ScheduleOptions o_;
  double next_ = 0;
  bool started_ = false;
};

// Bytes a frame may add for its image: the budget minus the encoded size of the frame without
// the image and the image group's own overhead (3 bytes of length, 4 of codebook id, 1 of kind
// and padding, 3 of varint growth). 0 when nothing is left.
size_t imageRoom(const Message& frame_without_image, const Schema& schema, Direction tx,
                 const Key& key, const FrameConfig& config, size_t budget_bytes);

}  // namespace hrov_comms
