#include "hrov_comms/fragment.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hrov_comms {

std::vector<std::vector<uint8_t>> Fragmenter::split(const std::vector<uint8_t>& frame,
                                                    size_t max_packet_bytes) {
  if (max_packet_bytes <= kFragmentHeaderBytes) {
    throw std::invalid_argument("Fragmenter: max_packet_bytes " + std::to_string(max_packet_bytes) +
                                " leaves no room after the " +
                                std::to_string(kFragmentHeaderBytes) + "-byte fragment header");
  }
  std::vector<std::vector<uint8_t>> out;
  if (frame.size() <= max_packet_bytes) {
    out.push_back(frame);
    return out;
  }
  const size_t room = max_packet_bytes - kFragmentHeaderBytes;
  const size_t count = (frame.size() + room - 1) / room;
  if (count > kMaxFragments) {
    throw std::invalid_argument("Fragmenter: frame of " + std::to_string(frame.size()) +
                                " bytes needs " + std::to_string(count) + " fragments of " +
                                std::to_string(max_packet_bytes) + " bytes (max " +
                                std::to_string(kMaxFragments) + ")");
  }
  // Equal-sized slices, so no fragment is a near-empty tail.
  const size_t per = (frame.size() + count - 1) / count;
  const uint16_t id = next_id_++;
  for (size_t i = 0; i < count; ++i) {
    const size_t a = i * per;
    const size_t b = std::min(frame.size(), a + per);
    std::vector<uint8_t> pkt;
    pkt.reserve(kFragmentHeaderBytes + (b - a));
    pkt.push_back(static_cast<uint8_t>(0xE0 | (static_cast<int>(direction_) << 4)));
    pkt.push_back(static_cast<uint8_t>(id >> 8));
    pkt.push_back(static_cast<uint8_t>(id & 0xFF));
    pkt.push_back(static_cast<uint8_t>(i));
    pkt.push_back(static_cast<uint8_t>(count));
    pkt.insert(pkt.end(), frame.begin() + static_cast<std::ptrdiff_t>(a),
               frame.begin() + static_cast<std::ptrdiff_t>(b));
    out.push_back(std::move(pkt));
  }
  return out;
}

Reassembler::Reassembler(Direction direction, ReassemblerConfig config)
    : direction_(direction), config_(config) {
  if (!(config_.timeout_s > 0)) throw std::invalid_argument("Reassembler: timeout_s must be > 0");
  if (config_.max_pending < 1) throw std::invalid_argument("Reassembler: max_pending must be >= 1");
}

Reassembler::Result Reassembler::fail(RejectReason r) {
  ++counts_[static_cast<size_t>(r)];
  Result res;
  res.reason = r;
  return res;
}

size_t Reassembler::expire(double now_s) {
  size_t dropped = 0;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now_s - it->second.first_s > config_.timeout_s) {
      it = pending_.erase(it);
      ++counts_[static_cast<size_t>(RejectReason::kFragmentTimeout)];
      ++dropped;
    } else {
      ++it;
    }
  }
  return dropped;
}

Reassembler::Result Reassembler::push(const uint8_t* p, size_t n, double now_s) {
  expire(now_s);
  Result res;
  if (!isFragment(p, n)) {
    if (p && n)
      res.frame.emplace(p, p + n);
    else
      return fail(RejectReason::kTruncated);
    return res;
  }
  if (n <= kFragmentHeaderBytes) return fail(RejectReason::kFragmentMalformed);
  if (p[0] & 0x0F) return fail(RejectReason::kFragmentMalformed);
  if (static_cast<Direction>((p[0] >> 4) & 1) != direction_)
    return fail(RejectReason::kWrongDirection);
  const uint16_t id = static_cast<uint16_t>((p[1] << 8) | p[2]);
  const uint8_t index = p[3];
  const uint8_t count = p[4];
  if (count < 2 || index >= count) return fail(RejectReason::kFragmentMalformed);
  auto it = pending_.find(id);
  if (it == pending_.end()) {
    if (pending_.size() >= config_.max_pending) {
      auto oldest = pending_.begin();
      for (auto j = pending_.begin(); j != pending_.end(); ++j)
        if (j->second.first_s < oldest->second.first_s) oldest = j;
      pending_.erase(oldest);
      ++counts_[static_cast<size_t>(RejectReason::kFragmentEvicted)];
    }
    Pending pd;
    pd.count = count;
    pd.first_s = now_s;
    pd.parts.resize(count);
    pd.have.assign(count, false);
    it = pending_.emplace(id, std::move(pd)).first;
  }
  Pending& pd = it->second;
  if (pd.count != count) return fail(RejectReason::kFragmentInconsistent);
  if (pd.have[index]) return fail(RejectReason::kFragmentDuplicate);
  const size_t len = n - kFragmentHeaderBytes;
  if (pd.bytes + len > config_.max_frame_bytes) {
    pending_.erase(it);
    return fail(RejectReason::kFragmentMalformed);
  }
  pd.parts[index].assign(p + kFragmentHeaderBytes, p + n);
  pd.have[index] = true;
  pd.bytes += len;
  ++pd.received;
  if (pd.received < pd.count) return res;  // stored, waiting for the rest
  std::vector<uint8_t> frame;
  frame.reserve(pd.bytes);
  for (const auto& part : pd.parts) frame.insert(frame.end(), part.begin(), part.end());
  pending_.erase(it);
  res.frame.emplace(std::move(frame));
  return res;
}

LinkSender::LinkSender(const Schema& schema, Direction direction, Key key, FrameConfig config)
    : encoder_(schema, direction, std::move(key), config), fragmenter_(direction) {}

std::vector<std::vector<uint8_t>> LinkSender::send(const Message& msg, size_t max_packet_bytes,
                                                   EncodedFrame* info) {
  EncodedFrame f = encoder_.encode(msg);
  auto packets = fragmenter_.split(f.bytes, max_packet_bytes);
  if (info) *info = std::move(f);
  return packets;
}

LinkReceiver::LinkReceiver(const Schema& schema, Direction direction, Key key, FrameConfig config,
                           ReassemblerConfig reassembly)
    : decoder_(schema, direction, std::move(key), config), reassembler_(direction, reassembly) {}

std::optional<DecodeResult> LinkReceiver::receive(const uint8_t* p, size_t n, double now_s) {
  Reassembler::Result r = reassembler_.push(p, n, now_s);
  if (r.reason != RejectReason::kAccepted) {
    DecodeResult d;
    d.reason = r.reason;
    d.detail = std::string("fragment rejected: ") + reasonName(r.reason);
    return d;
  }
  if (!r.frame) return std::nullopt;
  return decoder_.decode(r.frame->data(), r.frame->size());
}

std::array<uint64_t, kRejectReasonCount> LinkReceiver::counts() const {
  auto c = decoder_.counts();
  const auto& f = reassembler_.counts();
  for (size_t i = 0; i < kRejectReasonCount; ++i) c[i] += f[i];
  return c;
}

}  // namespace hrov_comms
