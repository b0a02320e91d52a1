// Seeded mutation fuzzing of burst frames, shared by fuzz_test and codec_bench.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "hrov_comms/crypto.h"
#include "hrov_comms/field_codec.h"
#include "hrov_comms/fragment.h"
#include "hrov_comms/frame.h"
#include "hrov_comms/message_json.h"
#include "hrov_comms/schema.h"

namespace hrov_comms {
namespace fuzz {

// A random message: every group present with probability 1/2, values drawn inside and
// (sometimes) slightly outside the limits, random payloads.
inline Message randomMessage(const DirectionSchema& ds, std::mt19937_64& rng,
                             size_t max_payload_bytes = 300) {
  Message m(ds);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    if (u(rng) < 0.5) continue;
    const GroupSpec& gs = ds.groups[g];
    for (size_t f = 0; f < gs.fields.size(); ++f) {
      const FieldSpec& fs = gs.fields[f];
      const double span = fs.upper - fs.lower;
      m.set(g, f, fs.lower - 0.05 * span + 1.1 * span * u(rng));
    }
    if (gs.has_payload) {
      const size_t n = static_cast<size_t>(u(rng) * static_cast<double>(max_payload_bytes));
      std::vector<uint8_t> data(n);
      for (auto& b : data) b = static_cast<uint8_t>(rng() & (gs.payload.ascii ? 0x7F : 0xFF));
      uint64_t bits = 8ull * n;
      if (gs.payload.unit == PayloadUnit::kBits && n > 0) bits -= rng() % 8;
      m.setPayload(g, std::move(data), bits);
    }
    m.mark(gs.name);
  }
  return m;
}

enum class Mutation { kBitFlips, kTruncate, kInsert, kDelete, kOverwrite, kFlipAndFixCrc, kCount };

// Applies one random mutation. kFlipAndFixCrc recomputes the CRC, as an attacker would,
// so only the HMAC stands between the forgery and acceptance.
inline std::vector<uint8_t> mutate(const std::vector<uint8_t>& in, std::mt19937_64& rng,
                                   Mutation* which = nullptr) {
  std::vector<uint8_t> f = in;
  const auto kind = static_cast<Mutation>(rng() % static_cast<int>(Mutation::kCount));
  if (which) *which = kind;
  switch (kind) {
    case Mutation::kBitFlips:
    case Mutation::kFlipAndFixCrc: {
      if (f.empty()) break;
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int i = 0; i < flips; ++i)
        f[rng() % f.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
      if (kind == Mutation::kFlipAndFixCrc && f.size() >= 2) {
        const uint16_t c = crc16Ccitt(f.data(), f.size() - 2);
        f[f.size() - 2] = static_cast<uint8_t>(c >> 8);
        f[f.size() - 1] = static_cast<uint8_t>(c & 0xFF);
      }
      break;
    }
    case Mutation::kTruncate:
      f.resize(f.empty() ? 0 : rng() % f.size());
      break;
    case Mutation::kInsert: {
      const size_t pos = f.empty() ? 0 : rng() % (f.size() + 1);
      const size_t n = 1 + rng() % 16;
      std::vector<uint8_t> ins(n);
      for (auto& b : ins) b = static_cast<uint8_t>(rng());
      f.insert(f.begin() + static_cast<std::ptrdiff_t>(pos), ins.begin(), ins.end());
      break;
    }
    case Mutation::kDelete: {
      if (f.empty()) break;
      const size_t pos = rng() % f.size();
      const size_t n = std::min<size_t>(f.size() - pos, 1 + rng() % 16);
      f.erase(f.begin() + static_cast<std::ptrdiff_t>(pos),
              f.begin() + static_cast<std::ptrdiff_t>(pos + n));
      break;
    }
    case Mutation::kOverwrite: {
      if (f.empty()) break;
      const size_t n = 1 + rng() % 8;
      for (size_t i = 0; i < n; ++i) f[rng() % f.size()] = static_cast<uint8_t>(rng());
      break;
    }
    case Mutation::kCount:
      break;
  }
  return f;
}

struct FuzzStats {
  uint64_t frames = 0;
  uint64_t unchanged = 0;          // mutation happened to give back the original bytes
  uint64_t accepted_mutated = 0;   // forgeries accepted: must be 0 (probability ~2^-32 each)
  uint64_t accepted_original = 0;  // sanity: every unmutated frame is accepted
  std::array<uint64_t, kRejectReasonCount> reasons{};
  // Mutated frames re-signed with the key (a buggy or hostile key holder): they reach the
  // body parser, which must reject or return values inside every field's range.
  uint64_t resigned = 0;
  uint64_t resigned_out_of_range = 0;  // accepted with a value outside its limits: must be 0
  std::array<uint64_t, kRejectReasonCount> resigned_reasons{};
};

// Recomputes tag and CRC of a (mutated) frame as a key holder would.
inline void resign(std::vector<uint8_t>* f, const Key& key, size_t tag_bytes = 4) {
  if (f->size() < tag_bytes + 2) return;
  const size_t mac_pos = f->size() - 2 - tag_bytes;
  hmacSha256Truncated(key, f->data(), mac_pos, f->data() + mac_pos, tag_bytes);
  const uint16_t c = crc16Ccitt(f->data(), f->size() - 2);
  (*f)[f->size() - 2] = static_cast<uint8_t>(c >> 8);
  (*f)[f->size() - 1] = static_cast<uint8_t>(c & 0xFF);
}

inline bool valuesInRange(const Message& m) {
  const DirectionSchema& ds = m.schema();
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    if (!m.has(g)) continue;
    const GroupSpec& gs = ds.groups[g];
    for (size_t f = 0; f < gs.fields.size(); ++f) {
      const double v = m.get(g, f);
      if (!(v >= gs.fields[f].lower && v <= gs.fields[f].upper)) return false;
    }
    const GroupValue& gv = m.group(g);
    if (gv.data.size() != (gv.data_bits + 7) / 8) return false;
  }
  return true;
}

// Encodes `n_frames` random messages (alternating directions), mutates each and decodes
// the result with a decoder whose replay window is reset each time (so that a forgery
// could not hide behind a replay rejection). Also feeds mutated fragments to a receiver.
inline FuzzStats runMutationFuzz(const Schema& schema, uint64_t seed, uint64_t n_frames) {
  std::mt19937_64 rng(seed);
  const Key key = generateKey();
  FrameConfig cfg;
  cfg.codebook_id = 0x1234abcd;
  FrameEncoder enc[2] = {FrameEncoder(schema, Direction::kOperatorToVehicle, key, cfg),
                         FrameEncoder(schema, Direction::kVehicleToOperator, key, cfg)};
  FrameDecoder dec[2] = {FrameDecoder(schema, Direction::kOperatorToVehicle, key, cfg),
                         FrameDecoder(schema, Direction::kVehicleToOperator, key, cfg)};
  LinkReceiver rx(schema, Direction::kVehicleToOperator, key, cfg);
  Fragmenter frag(Direction::kVehicleToOperator);
  FuzzStats st;
  std::vector<uint8_t> base;
  int d = 0;
  for (uint64_t i = 0; i < n_frames; ++i) {
    // A fresh base frame every 16 mutations keeps the encoder share of the time small.
    if (i % 16 == 0) {
      d = static_cast<int>((i / 16) % 2);
      const Message m = randomMessage(schema.direction(static_cast<Direction>(d)), rng);
      base = enc[d].encode(m).bytes;
      dec[d].replayWindow().reset();
      if (dec[d].decode(base).ok()) ++st.accepted_original;
    }
    const std::vector<uint8_t> mut = mutate(base, rng);
    ++st.frames;
    dec[d].replayWindow().reset();
    const DecodeResult r = dec[d].decode(mut);
    ++st.reasons[static_cast<size_t>(r.reason)];
    if (mut == base) {
      ++st.unchanged;
    } else if (r.ok()) {
      ++st.accepted_mutated;
    }
    // Re-signed variant (body mutations only: keep byte 0 and the length so it parses).
    if (i % 4 == 0) {
      std::vector<uint8_t> rs = base;
      const size_t body_start = 11;
      const size_t body_end = rs.size() - 6;
      if (body_end > body_start) {
        const int flips = 1 + static_cast<int>(rng() % 6);
        for (int k = 0; k < flips; ++k) {
          rs[body_start + rng() % (body_end - body_start)] ^=
              static_cast<uint8_t>(1u << (rng() % 8));
        }
      }
      resign(&rs, key);
      dec[d].replayWindow().reset();
      const DecodeResult rr = dec[d].decode(rs);
      ++st.resigned;
      ++st.resigned_reasons[static_cast<size_t>(rr.reason)];
      if (rr.ok() && !valuesInRange(*rr.message)) ++st.resigned_out_of_range;
    }
    // Every 64th: fragment the frame, mutate one fragment, feed them all.
    if (i % 64 == 0 && d == 1) {
      auto pkts = frag.split(base, 48);
      if (pkts.size() > 1) pkts[rng() % pkts.size()] = mutate(pkts[rng() % pkts.size()], rng);
      rx.decoder().replayWindow().reset();
      for (const auto& p : pkts) {
        auto res = rx.receive(p, static_cast<double>(i));
        if (res && res->ok() && res->message) {
          // Accepted: the content must be exactly what was sent.
          dec[1].replayWindow().reset();
          const DecodeResult ref = dec[1].decode(base);
          if (!ref.ok() || messageToJson(*ref.message) != messageToJson(*res->message)) {
            ++st.accepted_mutated;
          }
        }
      }
    }
  }
  return st;
}

}  // namespace fuzz
}  // namespace hrov_comms
