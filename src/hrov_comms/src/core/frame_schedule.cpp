// Frame schedule and frame-budget probe of the gateways; see frame_schedule.h.
#include "hrov_comms/frame_schedule.h"

#include <cmath>

namespace hrov_comms {

bool FrameSchedule::due(double now) {
  if (!started_) {
    next_ = std::ceil((now - o_.phase_s) / o_.period_s) * o_.period_s + o_.phase_s;
    if (next_ <= now) next_ += o_.period_s;
    started_ = true;
  }
  if (now + 1e-9 < next_) return false;
  next_ += o_.period_s;
  return true;
}

size_t imageRoom(const Message& frame_without_image, const Schema& schema, Direction tx,
                 const Key& key, const FrameConfig& config, size_t budget_bytes) {
  // A throw-away encoder: the probe must not advance the real sender's sequence number.
  FrameEncoder enc(schema, tx, key, config);
  const EncodedFrame info = enc.encode(frame_without_image);
  const size_t overhead =
      3 /* image length */ + 4 /* codebook id */ + 1 /* kind + padding */ + 3 /* varint growth */;
  const size_t used = info.bytes.size() + overhead;
  return budget_bytes > used ? budget_bytes - used : 0;
}

}  // namespace hrov_comms
