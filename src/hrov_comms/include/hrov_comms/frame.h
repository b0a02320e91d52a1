// Burst frames of the virtual tether (thesis section 4.3, Fig. 4.5) with the additions a
// real acoustic link needs: length, direction, sequence number, schema hash, optional VQ
// codebook id, truncated HMAC-SHA256 tag with a replay window, and CRC-16.
//
// Frame layout (all multi-byte integers big endian):
//   byte 0      bits 7..5 version (=1), bit 4 direction (0 = operator->vehicle),
//               bit 3 codebook id present, bits 2..0 reserved (0)
//   varint      total frame length in bytes (7 bits per byte, MSB = continuation, <= 3 bytes)
//   u32         sequence number
//   u32         schema hash (Schema::hash())
//   [u32]       VQ codebook id (if bit 3)
//   body        bit packed, MSB first:
//                 header bitmask, one bit per group in Table A.1 order (Fig. 4.5)
//                 fields of every present group, in group order (fixed length, sec. 4.3)
//                 for every present group with a payload: length field, then the data
//                 zero padding to a byte boundary
//   tag         first mac_bits/8 bytes of HMAC-SHA256(key, byte 0 .. end of body)
//   u16         CRC-16/CCITT-FALSE of everything before it
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hrov_comms/crypto.h"
#include "hrov_comms/field_codec.h"
#include "hrov_comms/schema.h"

namespace hrov_comms {

constexpr int kFrameVersion = 1;

// Why a received packet was not accepted. kAccepted counts accepted frames.
enum class RejectReason : uint8_t {
  kAccepted = 0,
  kTruncated,             // shorter than its header says / than any frame
  kLengthMismatch,        // longer than its length field says
  kBadCrc,                // CRC-16 mismatch: corrupted on the link
  kBadVersion,            // unknown version or reserved header bits set
  kBadMac,                // HMAC tag mismatch: forged, or a different key
  kWrongDirection,        // a frame of the other direction (e.g. our own echo)
  kSchemaMismatch,        // sender uses a different field schema
  kCodebookMismatch,      // sender uses a different (or unknown) VQ codebook
  kReplayed,              // sequence number already seen or older than the window
  kMalformedBody,         // body does not parse (length fields past the end, bad padding)
  kFieldOutOfRange,       // a field code above its largest value
  kBadPayload,            // payload content invalid (non-ASCII mission file)
  kFragmentMalformed,     // fragment header invalid (index >= count, count < 2, ...)
  kFragmentInconsistent,  // fragment disagrees with earlier fragments of its message
  kFragmentDuplicate,     // fragment already received (ignored)
  kFragmentTimeout,       // message dropped: fragments missing at the timeout
  kFragmentEvicted,       // message dropped: too many messages in reassembly at once
  kCount
};
constexpr size_t kRejectReasonCount = static_cast<size_t>(RejectReason::kCount);
const char* reasonName(RejectReason r);  // snake_case, e.g. "bad_mac"

struct FrameConfig {
  int mac_bits = 32;                    // HMAC-SHA256 tag length: 8..256, multiple of 8
  uint32_t replay_window = 64;          // sliding window size in frames, 1..64 (RFC 4303)
  std::optional<uint32_t> codebook_id;  // VQ codebook id (e.g. hash of the codebook file)
  // Throws std::invalid_argument naming the bad setting.
  void validate() const;
};

// Bytes of a frame without body: byte 0 + varint + seq + hash [+ codebook] + tag + CRC.
size_t frameOverheadBytes(const FrameConfig& c, size_t total_length, bool with_codebook);

// Sliding anti-replay window over 32-bit sequence numbers (RFC 4303 section 3.4.3).
class ReplayWindow {
 public:
  explicit ReplayWindow(uint32_t size = 64);
  bool acceptable(uint32_t seq) const;  // not seen and not older than the window
  void commit(uint32_t seq);            // call only for authenticated, accepted frames
  void reset();
  bool empty() const { return empty_; }
  uint32_t highest() const { return highest_; }

 private:
  uint32_t size_;
  bool empty_ = true;
  uint32_t highest_ = 0;
  uint64_t bitmap_ = 0;  // bit i set: highest_ - i seen
};

struct EncodedFrame {
  std::vector<uint8_t> bytes;
  uint32_t sequence = 0;
  size_t clamped_fields = 0;         // fields clamped into range in this frame
  std::vector<uint64_t> group_bits;  // bits each group used in the body (0 if absent)
  size_t body_bits = 0;              // header bitmask + groups, before padding
};

struct EncoderStats {
  uint64_t frames = 0;
  uint64_t bytes = 0;
  // clamped[g][f]: how often field f of group g was clamped (never wrapped).
  std::vector<std::vector<uint64_t>> clamped;
};

// Encodes Messages of one direction into authenticated frames.
class FrameEncoder {
 public:
  // `schema` must outlive the encoder. Throws std::invalid_argument for a bad config/key.
  FrameEncoder(const Schema& schema, Direction direction, Key key, FrameConfig config = {});

  // Encodes with the next sequence number. Throws std::invalid_argument if the message is
  // of the other direction, a present group has unset fields, or a payload is too long;
  // std::overflow_error when the sequence numbers are exhausted.
  EncodedFrame encode(const Message& msg);
  // After a restart, continue above the last sequence number used (else the receiver's
  // replay window rejects the frames); e.g. persist it or derive it from the clock.
  void setNextSequence(uint32_t seq) {
    next_seq_ = seq;
    exhausted_ = false;
  }
  uint32_t nextSequence() const { return next_seq_; }
  const EncoderStats& stats() const { return stats_; }
  Direction direction() const { return direction_; }

 private:
  const Schema* schema_;
  Direction direction_;
  Key key_;
  FrameConfig config_;
  uint32_t next_seq_ = 0;
  bool exhausted_ = false;
  EncoderStats stats_;
};

struct DecodeResult {
  RejectReason reason = RejectReason::kTruncated;
  std::string detail;                // human-readable explanation
  uint32_t sequence = 0;             // valid once the frame is authenticated
  std::optional<Message> message;    // set iff accepted
  size_t frame_bytes = 0;            // size of the decoded frame (reassembled, overhead included)
  size_t body_bits = 0;              // accepted: header bitmask + groups, before padding
  std::vector<uint64_t> group_bits;  // accepted: bits each group used in the body (0 if absent)
  bool ok() const { return reason == RejectReason::kAccepted; }
};

// Decodes and verifies frames of one direction (the direction this end receives).
// Never throws for any input bytes and never reads outside them.
class FrameDecoder {
 public:
  FrameDecoder(const Schema& schema, Direction direction, Key key, FrameConfig config = {});

  DecodeResult decode(const uint8_t* data, size_t n);
  DecodeResult decode(const std::vector<uint8_t>& f) { return decode(f.data(), f.size()); }
  // Counts per reason (index = static_cast<size_t>(RejectReason)).
  const std::array<uint64_t, kRejectReasonCount>& counts() const { return counts_; }
  uint64_t count(RejectReason r) const { return counts_[static_cast<size_t>(r)]; }
  ReplayWindow& replayWindow() { return window_; }

 private:
  DecodeResult reject(RejectReason r, std::string detail);
  DecodeResult decodeFrame(const uint8_t* p, size_t n);
  const Schema* schema_;
  Direction direction_;
  Key key_;
  FrameConfig config_;
  ReplayWindow window_;
  std::array<uint64_t, kRejectReasonCount> counts_{};
};

}  // namespace hrov_comms
