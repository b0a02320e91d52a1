#include "hrov_comms/frame.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/message_json.h"
#include "test_util.h"

using namespace hrov_comms;
using hrov_comms::test::o2v;
using hrov_comms::test::shippedSchema;
using hrov_comms::test::v2o;

namespace {

const Key& testKey() {
  static const Key k =
      parseKeyHex("00112233445566778899aabbccddeeff0123456789abcdef0011223344556677");
  return k;
}

Message fullOperatorMessage() {
  Message m(o2v());
  m.set("support_ship_position", "latitude", 38.7223)
      .set("support_ship_position", "longitude", -9.1393);
  m.set("joystick_commands", "surge_ref", 0.3).set("joystick_commands", "sway_ref", -0.2);
  m.set("joystick_commands", "heave_ref", 0.05).set("joystick_commands", "yaw_rate_ref", -12.34);
  m.set("joystick_commands", "yaw_ref", 97.5).set("joystick_commands", "depth_ref", 21.0);
  m.set("waypoint_target", "northing", 4300100.25).set("waypoint_target", "easting", 492500.5);
  m.setValue("debt_compression_ratio", 50).setValue("roi_flag", 1).setValue("roi_shift", 20);
  m.set("roi_coordinates", "x0", 100).set("roi_coordinates", "y0", 50);
  m.set("roi_coordinates", "x1", 400).set("roi_coordinates", "y1", 300);
  m.setValue("operational_mode_flag", 3).setValue("sonar_or_camera_flag", 1);
  m.setValue("obstacle_avoidance_flag", 1).setValue("obstacle_emergency_response", 0);
  m.setText("mission_file", "# lawnmower\nLINE 4300000 492000 4300100 492000 0.5\nARC ...\n");
  return m;
}

Message fig45Message(size_t image_bits = 3476) {
  Message m(v2o());
  const double st[] = {4301234.567, 492001.2345, 0.25,    -0.1,   0.0, 3.2,
                       1.5,         -2.25,       123.456, 12.345, 3.21};
  for (size_t f = 0; f < 11; ++f) m.set(0, f, st[f]);
  m.setValue("obstacle_distance", 17.42).setValue("task_flag", 1);
  std::vector<uint8_t> img((image_bits + 7) / 8);
  for (size_t i = 0; i < img.size(); ++i) img[i] = static_cast<uint8_t>(i * 37 + 11);
  m.set("image", "kind", 1).setPayload("image", img, image_bits);
  return m;
}

// Re-signs a tampered frame as a key holder would (to reach checks after the MAC).
void resign(std::vector<uint8_t>* f, size_t tag_bytes = 4) {
  const size_t mac_pos = f->size() - 2 - tag_bytes;
  hmacSha256Truncated(testKey(), f->data(), mac_pos, f->data() + mac_pos, tag_bytes);
  const uint16_t c = crc16Ccitt(f->data(), f->size() - 2);
  (*f)[f->size() - 2] = static_cast<uint8_t>(c >> 8);
  (*f)[f->size() - 1] = static_cast<uint8_t>(c & 0xFF);
}

}  // namespace

TEST(Crc, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc16Ccitt(reinterpret_cast<const uint8_t*>(s), 9), 0x29B1);
}

TEST(Frame, RoundTripAllOperatorGroups) {
  FrameEncoder enc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  const Message m = fullOperatorMessage();
  const EncodedFrame f = enc.encode(m);
  const DecodeResult r = dec.decode(f.bytes);
  ASSERT_TRUE(r.ok()) << reasonName(r.reason) << ": " << r.detail;
  const Message& d = *r.message;
  for (size_t g = 0; g < o2v().groups.size(); ++g) {
    ASSERT_TRUE(d.has(g)) << o2v().groups[g].name;
    for (size_t k = 0; k < o2v().groups[g].fields.size(); ++k) {
      EXPECT_DOUBLE_EQ(d.get(g, k), quantizeValue(o2v().groups[g].fields[k], m.get(g, k)));
    }
  }
  EXPECT_EQ(d.text("mission_file"), m.text("mission_file"));
  EXPECT_EQ(r.sequence, 0u);
  EXPECT_EQ(dec.count(RejectReason::kAccepted), 1u);
}

// Fig. 4.5: header 7 bits (6 in the thesis, plus the image bit), state 174, distance 13,
// task flag 1, then the image (1-bit kind + 24-bit length + 3476 bits).
TEST(Frame, Fig45Layout) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  const EncodedFrame f = enc.encode(fig45Message());
  EXPECT_EQ(f.group_bits[0], 174u);
  EXPECT_EQ(f.group_bits[2], 13u);
  EXPECT_EQ(f.group_bits[5], 1u);
  EXPECT_EQ(f.group_bits[6], 1u + 24u + 3476u);
  EXPECT_EQ(f.body_bits, 7u + 174u + 13u + 1u + 1u + 24u + 3476u);
  // Header bitmask right after byte 0, the 2-byte length, seq and hash: 1010011.
  BitReader r(f.bytes.data() + 1 + 2 + 8, 1);
  EXPECT_EQ(r.read(7), 0b1010011u);
  // Overhead: 1 + 2 (length) + 4 + 4 + 4 (tag) + 2 (CRC) bytes.
  EXPECT_EQ(f.bytes.size(), 17 + (f.body_bits + 7) / 8);
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  const DecodeResult d = dec.decode(f.bytes);
  ASSERT_TRUE(d.ok()) << d.detail;
  EXPECT_EQ(d.message->group(6).data, fig45Message().group(6).data);
  EXPECT_EQ(d.message->group(6).data_bits, 3476u);
  EXPECT_FALSE(d.message->has("emergency_request"));
  // The receiver sees the same sizes as the sender (link statistics of both ends).
  EXPECT_EQ(d.frame_bytes, f.bytes.size());
  EXPECT_EQ(d.body_bits, f.body_bits);
  EXPECT_EQ(d.group_bits, f.group_bits);
}

TEST(Frame, DecodedSizesEqualTheEncodedOnes) {
  FrameEncoder enc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  const EncodedFrame f = enc.encode(fullOperatorMessage());
  const DecodeResult r = dec.decode(f.bytes);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.frame_bytes, f.bytes.size());
  EXPECT_EQ(r.body_bits, f.body_bits);
  EXPECT_EQ(r.group_bits, f.group_bits);
  // A rejected frame still reports its size; no body or group sizes.
  std::vector<uint8_t> bad = f.bytes;
  bad[bad.size() / 2] ^= 0x10;
  const DecodeResult b = dec.decode(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.frame_bytes, bad.size());
  EXPECT_EQ(b.body_bits, 0u);
  EXPECT_TRUE(b.group_bits.empty());
}

TEST(Frame, EmptyMessageIsAHeartbeat) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  const EncodedFrame f = enc.encode(Message(v2o()));
  EXPECT_EQ(f.bytes.size(), 17u);  // 1 + 1 + 4 + 4 + 1 body byte + 4 + 2
  const DecodeResult r = dec.decode(f.bytes);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.message->presentCount(), 0u);
}

TEST(Frame, EncoderRefusesIncompleteOrForeignMessages) {
  FrameEncoder enc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  Message m(o2v());
  m.set("joystick_commands", "surge_ref", 0.1);
  EXPECT_THROW(enc.encode(m), std::invalid_argument);
  EXPECT_THROW(enc.encode(Message(v2o())), std::invalid_argument);
  EXPECT_EQ(enc.nextSequence(), 0u);  // nothing sent, nothing consumed
  EXPECT_THROW(FrameEncoder(shippedSchema(), Direction::kOperatorToVehicle, Key{{1, 2, 3}}),
               std::invalid_argument);
  FrameConfig bad;
  bad.mac_bits = 12;
  EXPECT_THROW(FrameEncoder(shippedSchema(), Direction::kOperatorToVehicle, testKey(), bad),
               std::invalid_argument);
}

TEST(Frame, RejectsTruncated) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  const auto f = enc.encode(fig45Message()).bytes;
  for (size_t n : {size_t{0}, size_t{1}, size_t{2}, size_t{10}, f.size() / 2, f.size() - 1}) {
    const DecodeResult r = dec.decode(f.data(), n);
    EXPECT_EQ(r.reason, RejectReason::kTruncated) << n << " " << r.detail;
  }
  EXPECT_EQ(dec.count(RejectReason::kTruncated), 6u);
  EXPECT_EQ(dec.decode(nullptr, 0).reason, RejectReason::kTruncated);
  std::vector<uint8_t> longer = f;
  longer.push_back(0);
  EXPECT_EQ(dec.decode(longer).reason, RejectReason::kLengthMismatch);
}

TEST(Frame, RejectsCorrupted) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  const auto f = enc.encode(fig45Message()).bytes;
  for (size_t byte : {size_t{0}, size_t{5}, size_t{20}, f.size() - 6, f.size() - 1}) {
    auto g = f;
    g[byte] ^= 0x10;
    const DecodeResult r = dec.decode(g);
    EXPECT_EQ(r.reason, RejectReason::kBadCrc) << byte;
  }
  EXPECT_TRUE(dec.decode(f).ok());
}

TEST(Frame, RejectsForged) {
  FrameEncoder enc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  auto f = enc.encode(fullOperatorMessage()).bytes;
  // A stranger changes a joystick bit and fixes the CRC (no key): the tag does not match.
  f[15] ^= 0x04;
  const uint16_t c = crc16Ccitt(f.data(), f.size() - 2);
  f[f.size() - 2] = static_cast<uint8_t>(c >> 8);
  f[f.size() - 1] = static_cast<uint8_t>(c);
  EXPECT_EQ(dec.decode(f).reason, RejectReason::kBadMac);
  // A stranger with a modem and the protocol but another key.
  FrameEncoder stranger(shippedSchema(), Direction::kOperatorToVehicle, generateKey());
  const DecodeResult r = dec.decode(stranger.encode(fullOperatorMessage()).bytes);
  EXPECT_EQ(r.reason, RejectReason::kBadMac);
  EXPECT_NE(r.detail.find("HMAC"), std::string::npos);
  EXPECT_EQ(dec.count(RejectReason::kBadMac), 2u);
  // Longer tags work end to end.
  FrameConfig c64;
  c64.mac_bits = 64;
  FrameEncoder e64(shippedSchema(), Direction::kOperatorToVehicle, testKey(), c64);
  FrameDecoder d64(shippedSchema(), Direction::kOperatorToVehicle, testKey(), c64);
  EXPECT_TRUE(d64.decode(e64.encode(fullOperatorMessage()).bytes).ok());
  EXPECT_FALSE(dec.decode(e64.encode(fullOperatorMessage()).bytes).ok());
}

TEST(Frame, RejectsReplayed) {
  FrameEncoder enc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  Message m(o2v());
  m.setValue("operational_mode_flag", 2);
  std::vector<std::vector<uint8_t>> frames;
  for (int i = 0; i < 100; ++i) frames.push_back(enc.encode(m).bytes);
  EXPECT_TRUE(dec.decode(frames[5]).ok());
  EXPECT_EQ(dec.decode(frames[5]).reason, RejectReason::kReplayed);
  // Reordered within the window: accepted once each.
  EXPECT_TRUE(dec.decode(frames[3]).ok());
  EXPECT_TRUE(dec.decode(frames[4]).ok());
  EXPECT_EQ(dec.decode(frames[3]).reason, RejectReason::kReplayed);
  EXPECT_TRUE(dec.decode(frames[90]).ok());
  // Older than the 64-frame window: refused, even if never seen.
  EXPECT_EQ(dec.decode(frames[20]).reason, RejectReason::kReplayed);
  EXPECT_TRUE(dec.decode(frames[30]).ok());  // 60 behind: inside the window
  EXPECT_EQ(dec.count(RejectReason::kReplayed), 3u);
  // A sender restarted at 0 is refused until it continues above the last number.
  FrameEncoder restarted(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  EXPECT_EQ(dec.decode(restarted.encode(m).bytes).reason, RejectReason::kReplayed);
  restarted.setNextSequence(91);
  EXPECT_TRUE(dec.decode(restarted.encode(m).bytes).ok());
}

TEST(ReplayWindow, SlidesLikeRfc4303) {
  ReplayWindow w(4);
  EXPECT_TRUE(w.acceptable(10));
  w.commit(10);
  EXPECT_FALSE(w.acceptable(10));
  EXPECT_TRUE(w.acceptable(9));
  EXPECT_TRUE(w.acceptable(7));
  EXPECT_FALSE(w.acceptable(6));  // age 4 >= window 4
  w.commit(200);
  EXPECT_FALSE(w.acceptable(10));
  EXPECT_TRUE(w.acceptable(199));
  EXPECT_THROW(ReplayWindow(0), std::invalid_argument);
  EXPECT_THROW(ReplayWindow(65), std::invalid_argument);
}

TEST(Frame, RejectsWrongDirection) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder vehicle_rx(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  const DecodeResult r = vehicle_rx.decode(enc.encode(fig45Message()).bytes);  // own echo
  EXPECT_EQ(r.reason, RejectReason::kWrongDirection);
  EXPECT_EQ(vehicle_rx.count(RejectReason::kWrongDirection), 1u);
}

TEST(Frame, RejectsSchemaAndCodebookMismatch) {
  const Schema& s = shippedSchema();
  Schema other = Schema::fromYaml(R"(schema_version: 1
operator_to_vehicle:
  - group: a
    fields: [{name: value, lower: 0, upper: 1, resolution: 1}]
vehicle_to_operator:
  - group: b
    fields: [{name: value, lower: 0, upper: 1, resolution: 1}]
)");
  ASSERT_NE(other.hash(), s.hash());
  FrameEncoder enc_other(other, Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(s, Direction::kVehicleToOperator, testKey());
  Message mo(other.direction(Direction::kVehicleToOperator));
  mo.setValue("b", 1);
  EXPECT_EQ(dec.decode(enc_other.encode(mo).bytes).reason, RejectReason::kSchemaMismatch);

  FrameConfig cb1, cb2;
  cb1.codebook_id = 0xC0DEB00C;
  cb2.codebook_id = 0xC0DEB00D;
  FrameEncoder enc(s, Direction::kVehicleToOperator, testKey(), cb1);
  FrameDecoder same(s, Direction::kVehicleToOperator, testKey(), cb1);
  FrameDecoder diff(s, Direction::kVehicleToOperator, testKey(), cb2);
  FrameDecoder none(s, Direction::kVehicleToOperator, testKey());
  const auto f = enc.encode(fig45Message()).bytes;
  EXPECT_TRUE(same.decode(f).ok());
  EXPECT_EQ(diff.decode(f).reason, RejectReason::kCodebookMismatch);
  EXPECT_EQ(none.decode(f).reason, RejectReason::kCodebookMismatch);
  // Without an image the codebook id is not sent, and the frame decodes anywhere.
  Message no_img(v2o());
  no_img.setValue("task_flag", 1);
  EXPECT_TRUE(diff.decode(enc.encode(no_img).bytes).ok());
}

TEST(Frame, RejectsAuthenticatedButInvalidBodies) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  Message m(v2o());
  m.setValue("emergency_request", 1);  // one value -> code 0 in 1 bit
  auto f = enc.encode(m).bytes;
  ASSERT_EQ(f.size(), 17u);
  f[10] |= 0x01;  // bitmask 0100000, field bit at index 7 -> code 1 > steps 0
  resign(&f);
  const DecodeResult r = dec.decode(f);
  EXPECT_EQ(r.reason, RejectReason::kFieldOutOfRange);
  EXPECT_NE(r.detail.find("emergency_request"), std::string::npos) << r.detail;

  auto g = enc.encode(m).bytes;
  g[10] |= 0x20;  // claims obstacle_distance present: body ends early
  resign(&g);
  EXPECT_EQ(dec.decode(g).reason, RejectReason::kMalformedBody);

  Message t(v2o());
  t.setValue("task_flag", 1);  // bitmask 0000010 + 1 bit -> 8 bits, no padding
  auto h = enc.encode(t).bytes;
  h[10] = 0x00;  // nothing present, but the remaining bit... all zero -> accepted padding
  resign(&h);
  EXPECT_TRUE(dec.decode(h).ok());
  Message e(v2o());
  e.setValue("mode_transition_confirmation", 0);  // 0000100 + 1 bit
  auto k = enc.encode(e).bytes;
  k[10] = 0x01;  // nothing present and a non-zero padding bit
  resign(&k);
  EXPECT_EQ(dec.decode(k).reason, RejectReason::kMalformedBody);

  // Non-ASCII mission file, signed by a (buggy) key holder.
  FrameEncoder oenc(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  FrameDecoder odec(shippedSchema(), Direction::kOperatorToVehicle, testKey());
  Message mf(o2v());
  mf.setText("mission_file", "AB");
  auto p = oenc.encode(mf).bytes;
  // body bits: 0-11 mask, 12-27 length, 28-35 'A', 36-43 'B' (MSB of 'B' = bit 36).
  ASSERT_EQ(p.size(), 22u);
  p[10 + 4] |= 0x08;
  resign(&p);
  const DecodeResult pr = odec.decode(p);
  EXPECT_EQ(pr.reason, RejectReason::kBadPayload) << pr.detail;
}

TEST(Frame, SequenceNumbersIncrease) {
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, testKey());
  FrameDecoder dec(shippedSchema(), Direction::kVehicleToOperator, testKey());
  enc.setNextSequence(UINT32_MAX - 1);
  EXPECT_EQ(dec.decode(enc.encode(Message(v2o())).bytes).sequence, UINT32_MAX - 1);
  EXPECT_EQ(dec.decode(enc.encode(Message(v2o())).bytes).sequence, UINT32_MAX);
  EXPECT_THROW(enc.encode(Message(v2o())), std::overflow_error);
  EXPECT_EQ(enc.stats().frames, 2u);
}

TEST(Frame, ReasonNamesAreDistinct) {
  std::set<std::string> names;
  for (size_t i = 0; i < kRejectReasonCount; ++i)
    names.insert(reasonName(static_cast<RejectReason>(i)));
  EXPECT_EQ(names.size(), kRejectReasonCount);
}
