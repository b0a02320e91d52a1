// Splitting frames into modem packets and reassembling them (thesis section 4.1: burst
// data is buffered, split into packets and reconstructed at the receiver).
//
// A frame that fits in one packet is sent as is. Otherwise each packet is a fragment:
//   byte 0   bits 7..5 = 0b111 (fragment marker; frames have version 1 there),
//            bit 4 direction, bits 3..0 reserved (0)
//   u16      message id (per sender, wraps)
//   u8       fragment index (0-based)
//   u8       fragment count (2..255)
//   ...      a slice of the frame
// Fragments carry no integrity check of their own: the reassembled frame's CRC and HMAC
// protect the content, so a corrupted or injected fragment can only make a message drop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "hrov_comms/frame.h"

namespace hrov_comms {

constexpr size_t kFragmentHeaderBytes = 5;
constexpr size_t kMaxFragments = 255;
constexpr size_t kBurstPacketBytes = 1024;  // default burst packet size
constexpr size_t kInstantPacketBytes = 64;  // S2C instant message limit (section 4.1)

inline bool isFragment(const uint8_t* p, size_t n) { return n > 0 && (p[0] >> 5) == 7; }

// Splits frames into packets of at most max_packet_bytes.
class Fragmenter {
 public:
  explicit Fragmenter(Direction direction) : direction_(direction) {}
  // Throws std::invalid_argument if max_packet_bytes <= kFragmentHeaderBytes or the frame
  // would need more than kMaxFragments fragments.
  std::vector<std::vector<uint8_t>> split(const std::vector<uint8_t>& frame,
                                          size_t max_packet_bytes);
  void setNextMessageId(uint16_t id) { next_id_ = id; }

 private:
  Direction direction_;
  uint16_t next_id_ = 0;
};

struct ReassemblerConfig {
  double timeout_s = 30.0;  // a message whose fragments are not all in by then is dropped
  size_t max_pending = 8;   // messages in reassembly at once; the oldest is dropped
  size_t max_frame_bytes = 1 << 20;
};

// Collects fragments of one direction. Time is passed in explicitly (seconds, any epoch).
class Reassembler {
 public:
  explicit Reassembler(Direction direction, ReassemblerConfig config = {});

  struct Result {
    std::optional<std::vector<uint8_t>> frame;      // a complete frame (or a whole-frame packet)
    RejectReason reason = RejectReason::kAccepted;  // kAccepted also for "stored, incomplete"
  };
  // Feeds one packet. Non-fragment packets are passed through unchanged.
  Result push(const uint8_t* data, size_t n, double now_s);
  // Drops messages older than the timeout; returns how many were dropped.
  size_t expire(double now_s);

  const std::array<uint64_t, kRejectReasonCount>& counts() const { return counts_; }
  uint64_t count(RejectReason r) const { return counts_[static_cast<size_t>(r)]; }
  size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    uint8_t count = 0;
    double first_s = 0;
    size_t received = 0;
    size_t bytes = 0;
    std::vector<std::vector<uint8_t>> parts;
    std::vector<bool> have;
  };
  Result fail(RejectReason r);
  Direction direction_;
  ReassemblerConfig config_;
  std::map<uint16_t, Pending> pending_;
  std::array<uint64_t, kRejectReasonCount> counts_{};
};

// Sender side of a link end: Message -> frame -> packets.
class LinkSender {
 public:
  LinkSender(const Schema& schema, Direction direction, Key key, FrameConfig config = {});
  // Encodes and splits for a packet size (kBurstPacketBytes or kInstantPacketBytes).
  std::vector<std::vector<uint8_t>> send(const Message& msg, size_t max_packet_bytes,
                                         EncodedFrame* info = nullptr);
  FrameEncoder& encoder() { return encoder_; }
  Fragmenter& fragmenter() { return fragmenter_; }

 private:
  FrameEncoder encoder_;
  Fragmenter fragmenter_;
};

// Receiver side: packets -> reassembly -> verified Message. Never throws on packet input.
class LinkReceiver {
 public:
  // `direction` is the direction of the frames this end receives.
  LinkReceiver(const Schema& schema, Direction direction, Key key, FrameConfig config = {},
               ReassemblerConfig reassembly = {});
  // Returns a DecodeResult when a frame is complete (accepted or rejected) or a fragment
  // was rejected; std::nullopt while a fragmented message is still incomplete.
  std::optional<DecodeResult> receive(const uint8_t* data, size_t n, double now_s);
  std::optional<DecodeResult> receive(const std::vector<uint8_t>& p, double now_s) {
    return receive(p.data(), p.size(), now_s);
  }
  size_t expire(double now_s) { return reassembler_.expire(now_s); }
  // Sum of decoder and reassembler counts per reason.
  std::array<uint64_t, kRejectReasonCount> counts() const;
  uint64_t count(RejectReason r) const { return counts()[static_cast<size_t>(r)]; }
  FrameDecoder& decoder() { return decoder_; }
  Reassembler& reassembler() { return reassembler_; }

 private:
  FrameDecoder decoder_;
  Reassembler reassembler_;
};

}  // namespace hrov_comms
