#include "hrov_comms/frame.h"

#include <cstring>
#include <stdexcept>

#include "hrov_comms/bit_io.h"

namespace hrov_comms {

const char* reasonName(RejectReason r) {
  switch (r) {
    case RejectReason::kAccepted:
      return "accepted";
    case RejectReason::kTruncated:
      return "truncated";
    case RejectReason::kLengthMismatch:
      return "length_mismatch";
    case RejectReason::kBadCrc:
      return "bad_crc";
    case RejectReason::kBadVersion:
      return "bad_version";
    case RejectReason::kBadMac:
      return "bad_mac";
    case RejectReason::kWrongDirection:
      return "wrong_direction";
    case RejectReason::kSchemaMismatch:
      return "schema_mismatch";
    case RejectReason::kCodebookMismatch:
      return "codebook_mismatch";
    case RejectReason::kReplayed:
      return "replayed";
    case RejectReason::kMalformedBody:
      return "malformed_body";
    case RejectReason::kFieldOutOfRange:
      return "field_out_of_range";
    case RejectReason::kBadPayload:
      return "bad_payload";
    case RejectReason::kFragmentMalformed:
      return "fragment_malformed";
    case RejectReason::kFragmentInconsistent:
      return "fragment_inconsistent";
    case RejectReason::kFragmentDuplicate:
      return "fragment_duplicate";
    case RejectReason::kFragmentTimeout:
      return "fragment_timeout";
    case RejectReason::kFragmentEvicted:
      return "fragment_evicted";
    case RejectReason::kCount:
      break;
  }
  return "unknown";
}

void FrameConfig::validate() const {
  if (mac_bits < 8 || mac_bits > 256 || mac_bits % 8) {
    throw std::invalid_argument("mac_bits " + std::to_string(mac_bits) +
                                ": must be a multiple of 8 in 8..256");
  }
  if (replay_window < 1 || replay_window > 64) {
    throw std::invalid_argument("replay_window " + std::to_string(replay_window) +
                                ": must be in 1..64");
  }
}

namespace {

constexpr size_t kMaxVarintBytes = 3;
constexpr size_t kMaxFrameBytes = (size_t{1} << 21) - 1;

size_t varintLen(size_t v) { return v < 128 ? 1 : v < 16384 ? 2 : 3; }

void putVarint(std::vector<uint8_t>* out, size_t v) {
  const size_t n = varintLen(v);
  for (size_t i = n; i-- > 0;) {
    uint8_t b = static_cast<uint8_t>((v >> (7 * i)) & 0x7F);
    if (i) b |= 0x80;
    out->push_back(b);
  }
}

void putU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<uint8_t>(v >> s));
}

uint32_t getU32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

size_t fixedHeaderBytes(bool cb) { return 1 + 4 + 4 + (cb ? 4 : 0); }  // without varint

}  // namespace

size_t frameOverheadBytes(const FrameConfig& c, size_t total_length, bool with_codebook) {
  return fixedHeaderBytes(with_codebook) + varintLen(total_length) + c.mac_bits / 8 + 2;
}

// ---------------------------------------------------------------------------------------
ReplayWindow::ReplayWindow(uint32_t size) : size_(size) {
  if (size < 1 || size > 64) throw std::invalid_argument("ReplayWindow: size must be 1..64");
}

bool ReplayWindow::acceptable(uint32_t seq) const {
  if (empty_ || seq > highest_) return true;
  const uint32_t age = highest_ - seq;
  if (age >= size_) return false;  // too old to tell: reject (RFC 4303)
  return !((bitmap_ >> age) & 1u);
}

void ReplayWindow::commit(uint32_t seq) {
  if (empty_) {
    empty_ = false;
    highest_ = seq;
    bitmap_ = 1;
    return;
  }
  if (seq > highest_) {
    const uint32_t shift = seq - highest_;
    bitmap_ = shift >= 64 ? 0 : (bitmap_ << shift);
    bitmap_ |= 1;
    highest_ = seq;
  } else {
    const uint32_t age = highest_ - seq;
    if (age < 64) bitmap_ |= uint64_t{1} << age;
  }
}

void ReplayWindow::reset() {
  empty_ = true;
  highest_ = 0;
  bitmap_ = 0;
}

// ---------------------------------------------------------------------------------------
FrameEncoder::FrameEncoder(const Schema& schema, Direction direction, Key key, FrameConfig config)
    : schema_(&schema), direction_(direction), key_(std::move(key)), config_(config) {
  config_.validate();
  if (key_.bytes.size() < kMinKeyBytes) throw std::invalid_argument("FrameEncoder: key too short");
  const DirectionSchema& ds = schema.direction(direction);
  stats_.clamped.resize(ds.groups.size());
  for (size_t g = 0; g < ds.groups.size(); ++g)
    stats_.clamped[g].assign(ds.groups[g].fields.size(), 0);
}

EncodedFrame FrameEncoder::encode(const Message& msg) {
  const DirectionSchema& ds = schema_->direction(direction_);
  if (msg.direction() != direction_) {
    throw std::invalid_argument(std::string("FrameEncoder(") + directionName(direction_) +
                                "): message is " + directionName(msg.direction()));
  }
  if (&msg.schema() != &ds) {  // another Schema object: must at least have the same shape
    bool same = msg.schema().groups.size() == ds.groups.size();
    for (size_t g = 0; same && g < ds.groups.size(); ++g) {
      same = msg.schema().groups[g].fields.size() == ds.groups[g].fields.size() &&
             msg.schema().groups[g].has_payload == ds.groups[g].has_payload;
    }
    if (!same) throw std::invalid_argument("FrameEncoder: message built on a different schema");
  }
  if (exhausted_) throw std::overflow_error("FrameEncoder: sequence numbers exhausted; re-key");

  EncodedFrame out;
  out.group_bits.assign(ds.groups.size(), 0);
  BitWriter body;
  // Header bitmask: one bit per group, Table A.1 order (thesis section 4.3, Fig. 4.5).
  bool with_codebook = false;
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    body.write(msg.has(g) ? 1 : 0, 1);
    if (msg.has(g) && ds.groups[g].has_payload && ds.groups[g].payload.codebook &&
        config_.codebook_id) {
      with_codebook = true;
    }
  }
  // Fixed-length fields of the present groups (section 4.3).
  std::vector<std::vector<bool>> clamped_now(ds.groups.size());
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    if (!msg.has(g)) continue;
    const GroupSpec& gs = ds.groups[g];
    const GroupValue& gv = msg.group(g);
    clamped_now[g].assign(gs.fields.size(), false);
    const size_t start = body.bitCount();
    for (size_t f = 0; f < gs.fields.size(); ++f) {
      if (!gv.set[f]) {
        throw std::invalid_argument("group '" + gs.name + "' is present but field '" +
                                    gs.fields[f].name + "' is not set");
      }
      const Quantized q = quantize(gs.fields[f], gv.fields[f]);
      clamped_now[g][f] = q.clamped;
      body.write(q.code, gs.fields[f].bits);
    }
    out.group_bits[g] = body.bitCount() - start;
  }
  // Variable parts after all fixed-length groups: length field then data.
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    if (!msg.has(g) || !ds.groups[g].has_payload) continue;
    const PayloadSpec& p = ds.groups[g].payload;
    const GroupValue& gv = msg.group(g);
    if (gv.data_bits > p.maxDataBits()) {
      throw std::invalid_argument(ds.groups[g].name + ": payload too long for its length field");
    }
    const size_t start = body.bitCount();
    const uint64_t len = p.unit == PayloadUnit::kBytes ? gv.data_bits / 8 : gv.data_bits;
    body.write(len, p.length_bits);
    body.writeBits(gv.data.data(), gv.data_bits);
    out.group_bits[g] += body.bitCount() - start;
  }
  out.body_bits = body.bitCount();
  body.alignToByte();
  const std::vector<uint8_t>& b = body.bytes();

  const size_t tag_bytes = static_cast<size_t>(config_.mac_bits / 8);
  const size_t without_varint = fixedHeaderBytes(with_codebook) + b.size() + tag_bytes + 2;
  size_t total = without_varint + 1;
  while (varintLen(total) != total - without_varint) ++total;  // self-inclusive length
  if (total > kMaxFrameBytes) {
    throw std::invalid_argument("FrameEncoder: frame of " + std::to_string(total) +
                                " bytes exceeds the maximum " + std::to_string(kMaxFrameBytes));
  }
  std::vector<uint8_t>& f = out.bytes;
  f.reserve(total);
  f.push_back(static_cast<uint8_t>((kFrameVersion << 5) | (static_cast<int>(direction_) << 4) |
                                   (with_codebook ? 8 : 0)));
  putVarint(&f, total);
  putU32(&f, next_seq_);
  putU32(&f, schema_->hash());
  if (with_codebook) putU32(&f, *config_.codebook_id);
  f.insert(f.end(), b.begin(), b.end());
  const size_t mac_pos = f.size();
  f.resize(mac_pos + tag_bytes);
  hmacSha256Truncated(key_, f.data(), mac_pos, f.data() + mac_pos, tag_bytes);
  const uint16_t crc = crc16Ccitt(f.data(), f.size());
  f.push_back(static_cast<uint8_t>(crc >> 8));
  f.push_back(static_cast<uint8_t>(crc & 0xFF));

  // Commit statistics only once the frame is complete.
  out.sequence = next_seq_;
  if (next_seq_ == UINT32_MAX)
    exhausted_ = true;
  else
    ++next_seq_;
  for (size_t g = 0; g < clamped_now.size(); ++g)
    for (size_t k = 0; k < clamped_now[g].size(); ++k)
      if (clamped_now[g][k]) {
        ++stats_.clamped[g][k];
        ++out.clamped_fields;
      }
  ++stats_.frames;
  stats_.bytes += f.size();
  return out;
}

// ---------------------------------------------------------------------------------------
FrameDecoder::FrameDecoder(const Schema& schema, Direction direction, Key key, FrameConfig config)
    : schema_(&schema),
      direction_(direction),
      key_(std::move(key)),
      config_(config),
      window_(config.replay_window) {
  config_.validate();
  if (key_.bytes.size() < kMinKeyBytes) throw std::invalid_argument("FrameDecoder: key too short");
}

DecodeResult FrameDecoder::reject(RejectReason r, std::string detail) {
  ++counts_[static_cast<size_t>(r)];
  DecodeResult d;
  d.reason = r;
  d.detail = std::move(detail);
  return d;
}

DecodeResult FrameDecoder::decode(const uint8_t* p, size_t n) {
  DecodeResult d = decodeFrame(p, n);
  d.frame_bytes = n;
  return d;
}

DecodeResult FrameDecoder::decodeFrame(const uint8_t* p, size_t n) {
  try {
    if (n < 2 || p == nullptr)
      return reject(RejectReason::kTruncated, "frame of " + std::to_string(n) + " bytes");
    // Length first: a short frame is "truncated", not merely "corrupted".
    size_t total = 0, vlen = 0;
    for (;;) {
      if (1 + vlen >= n) return reject(RejectReason::kTruncated, "length field cut off");
      const uint8_t b = p[1 + vlen];
      if (vlen == 0 && b == 0x80)
        return reject(RejectReason::kMalformedBody, "non-minimal length field");
      total = (total << 7) | (b & 0x7F);
      ++vlen;
      if (!(b & 0x80)) break;
      if (vlen == kMaxVarintBytes)
        return reject(RejectReason::kMalformedBody, "length field longer than 3 bytes");
    }
    const bool with_cb = (p[0] >> 3) & 1;
    const size_t tag_bytes = static_cast<size_t>(config_.mac_bits / 8);
    const size_t min_total = fixedHeaderBytes(with_cb) + vlen + tag_bytes + 2;
    if (n < total) {
      return reject(RejectReason::kTruncated,
                    "got " + std::to_string(n) + " of " + std::to_string(total) + " bytes");
    }
    if (total < min_total) {
      // Either corrupted or truncated; the CRC cannot be located, call it what it looks like.
      if (n < min_total) return reject(RejectReason::kTruncated, "shorter than a frame header");
      return reject(RejectReason::kMalformedBody,
                    "length field " + std::to_string(total) + " below the header size");
    }
    if (n > total) {
      return reject(
          RejectReason::kLengthMismatch,
          std::to_string(n - total) + " bytes beyond the frame length " + std::to_string(total));
    }
    const uint16_t crc = static_cast<uint16_t>((p[n - 2] << 8) | p[n - 1]);
    if (crc16Ccitt(p, n - 2) != crc) return reject(RejectReason::kBadCrc, "CRC-16 mismatch");
    const int version = p[0] >> 5;
    if (version != kFrameVersion)
      return reject(RejectReason::kBadVersion, "version " + std::to_string(version));
    if (p[0] & 0x07) return reject(RejectReason::kBadVersion, "reserved header bits set");
    // Authenticate before trusting any field (a stranger's frames all end here).
    const size_t mac_pos = n - 2 - tag_bytes;
    uint8_t tag[32];
    hmacSha256Truncated(key_, p, mac_pos, tag, tag_bytes);
    if (!constantTimeEqual(tag, p + mac_pos, tag_bytes)) {
      return reject(RejectReason::kBadMac,
                    "HMAC-SHA256 tag mismatch (forged frame or different key)");
    }
    const Direction dir = static_cast<Direction>((p[0] >> 4) & 1);
    if (dir != direction_) {
      return reject(RejectReason::kWrongDirection, std::string("frame is ") + directionName(dir) +
                                                       ", expected " + directionName(direction_));
    }
    size_t off = 1 + vlen;
    const uint32_t seq = getU32(p + off);
    off += 4;
    const uint32_t hash = getU32(p + off);
    off += 4;
    if (hash != schema_->hash()) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "frame schema hash %08x, ours %08x", hash, schema_->hash());
      return reject(RejectReason::kSchemaMismatch, buf);
    }
    if (with_cb) {
      const uint32_t cb = getU32(p + off);
      off += 4;
      if (!config_.codebook_id || *config_.codebook_id != cb) {
        char buf[96];
        if (config_.codebook_id)
          std::snprintf(buf, sizeof buf, "frame codebook %08x, ours %08x", cb,
                        *config_.codebook_id);
        else
          std::snprintf(buf, sizeof buf, "frame codebook %08x, we have none", cb);
        return reject(RejectReason::kCodebookMismatch, buf);
      }
    }
    if (!window_.acceptable(seq)) {
      return reject(RejectReason::kReplayed,
                    "sequence " + std::to_string(seq) +
                        " already seen or older than the window (highest " +
                        std::to_string(window_.highest()) + ")");
    }

    // Body.
    const DirectionSchema& ds = schema_->direction(direction_);
    BitReader r(p + off, mac_pos - off);
    Message msg(ds);
    std::vector<bool> present(ds.groups.size());
    std::vector<uint64_t> group_bits(ds.groups.size(), 0);
    for (size_t g = 0; g < ds.groups.size(); ++g) present[g] = r.read(1) != 0;
    for (size_t g = 0; g < ds.groups.size(); ++g) {
      if (!present[g]) continue;
      const GroupSpec& gs = ds.groups[g];
      GroupValue& gv = msg.mutableGroup(g);
      const size_t start = r.position();
      for (size_t f = 0; f < gs.fields.size(); ++f) {
        const uint64_t code = r.read(gs.fields[f].bits);
        if (code > gs.fields[f].steps) {
          return reject(RejectReason::kFieldOutOfRange,
                        gs.name + "." + gs.fields[f].name + ": code " + std::to_string(code) +
                            " > " + std::to_string(gs.fields[f].steps));
        }
        gv.fields[f] = dequantize(gs.fields[f], code);
        gv.set[f] = true;
      }
      group_bits[g] = r.position() - start;
    }
    for (size_t g = 0; g < ds.groups.size(); ++g) {
      if (!present[g] || !ds.groups[g].has_payload) continue;
      const GroupSpec& gs = ds.groups[g];
      const size_t start = r.position();
      const uint64_t len = r.read(gs.payload.length_bits);
      const uint64_t bits = gs.payload.unit == PayloadUnit::kBytes ? len * 8 : len;
      if (bits > r.remaining()) {
        return reject(RejectReason::kMalformedBody, gs.name + ": payload of " +
                                                        std::to_string(bits) + " bits, " +
                                                        std::to_string(r.remaining()) + " left");
      }
      GroupValue& gv = msg.mutableGroup(g);
      r.readBits(bits, &gv.data);
      gv.data_bits = bits;
      group_bits[g] += r.position() - start;
      if (gs.payload.ascii) {
        for (size_t i = 0; i < gv.data.size(); ++i) {
          if (gv.data[i] > 127) {
            return reject(RejectReason::kBadPayload,
                          gs.name + ": byte " + std::to_string(i) + " is not ASCII");
          }
        }
      }
    }
    const size_t body_bits = r.position();
    if (r.remaining() >= 8) {
      return reject(RejectReason::kMalformedBody,
                    std::to_string(r.remaining()) + " unused bits after the body");
    }
    if (r.remaining() > 0 && r.read(static_cast<int>(r.remaining())) != 0) {
      return reject(RejectReason::kMalformedBody, "non-zero padding");
    }
    window_.commit(seq);
    ++counts_[static_cast<size_t>(RejectReason::kAccepted)];
    DecodeResult d;
    d.reason = RejectReason::kAccepted;
    d.sequence = seq;
    d.message.emplace(std::move(msg));
    d.body_bits = body_bits;
    d.group_bits = std::move(group_bits);
    return d;
  } catch (const BitOverrun& e) {
    return reject(RejectReason::kMalformedBody, std::string("body ends early: ") + e.what());
  } catch (const std::exception& e) {  // e.g. bad_alloc: still a rejection, never a crash
    return reject(RejectReason::kMalformedBody, std::string("decode error: ") + e.what());
  }
}

}  // namespace hrov_comms
