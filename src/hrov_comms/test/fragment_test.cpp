#include "hrov_comms/fragment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "test_util.h"

using namespace hrov_comms;
using hrov_comms::test::o2v;
using hrov_comms::test::shippedSchema;
using hrov_comms::test::v2o;

namespace {
Message imageMessage(size_t bytes, uint8_t seed = 1) {
  Message m(v2o());
  std::vector<uint8_t> img(bytes);
  for (size_t i = 0; i < bytes; ++i) img[i] = static_cast<uint8_t>(i * 13 + seed);
  m.set("image", "kind", 0).setPayload("image", img);
  m.setValue("obstacle_distance", 5.5);
  return m;
}
}  // namespace

TEST(Fragment, SplitsToPacketSizeAndReassemblesOutOfOrder) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key);
  EncodedFrame info;
  auto pkts = tx.send(imageMessage(3000), kBurstPacketBytes, &info);
  ASSERT_EQ(pkts.size(), 3u);
  size_t total = 0;
  for (const auto& p : pkts) {
    EXPECT_LE(p.size(), kBurstPacketBytes);
    EXPECT_TRUE(isFragment(p.data(), p.size()));
    total += p.size() - kFragmentHeaderBytes;
  }
  EXPECT_EQ(total, info.bytes.size());
  std::swap(pkts[0], pkts[2]);
  EXPECT_FALSE(rx.receive(pkts[0], 0.0));
  EXPECT_FALSE(rx.receive(pkts[1], 0.5));
  auto r = rx.receive(pkts[2], 1.0);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->ok()) << r->detail;
  EXPECT_EQ(r->message->group(v2o().groupIndex("image")).data, imageMessage(3000).group(6).data);
  EXPECT_EQ(rx.reassembler().pending(), 0u);
  EXPECT_EQ(r->frame_bytes, info.bytes.size());  // the whole frame, not the last fragment
  EXPECT_EQ(r->group_bits, info.group_bits);
}

TEST(Fragment, SmallFrameIsSentWhole) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kOperatorToVehicle, key);
  LinkReceiver rx(shippedSchema(), Direction::kOperatorToVehicle, key);
  Message m(o2v());
  m.setValue("obstacle_emergency_response", 1);
  auto pkts = tx.send(m, kInstantPacketBytes);
  ASSERT_EQ(pkts.size(), 1u);
  EXPECT_FALSE(isFragment(pkts[0].data(), pkts[0].size()));
  auto r = rx.receive(pkts[0], 0.0);
  ASSERT_TRUE(r && r->ok());
}

TEST(Fragment, InstantMessageSizeLimit) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key);
  auto pkts = tx.send(imageMessage(500), kInstantPacketBytes);
  EXPECT_EQ(pkts.size(), 9u);  // ~521 bytes / 59 payload bytes per packet
  std::optional<DecodeResult> r;
  for (const auto& p : pkts) {
    EXPECT_LE(p.size(), kInstantPacketBytes);
    r = rx.receive(p, 0.0);
  }
  ASSERT_TRUE(r && r->ok());
  EXPECT_THROW(tx.send(imageMessage(20000), kInstantPacketBytes),
               std::invalid_argument);  // > 255 fragments
  EXPECT_THROW(tx.send(imageMessage(10), kFragmentHeaderBytes), std::invalid_argument);
}

TEST(Fragment, LostFragmentDropsMessageAfterTimeout) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  ReassemblerConfig rc;
  rc.timeout_s = 10.0;
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key, {}, rc);
  auto pkts = tx.send(imageMessage(2500, 1), kBurstPacketBytes);
  ASSERT_EQ(pkts.size(), 3u);
  EXPECT_FALSE(rx.receive(pkts[0], 0.0));
  EXPECT_FALSE(rx.receive(pkts[2], 1.0));  // pkts[1] lost
  EXPECT_EQ(rx.reassembler().pending(), 1u);
  EXPECT_EQ(rx.expire(5.0), 0u);
  // The next message still gets through, and the lost one is dropped at the timeout.
  auto next = tx.send(imageMessage(2500, 2), kBurstPacketBytes);
  std::optional<DecodeResult> r;
  for (const auto& p : next) r = rx.receive(p, 6.0);
  ASSERT_TRUE(r && r->ok());
  EXPECT_EQ(rx.expire(10.5), 1u);
  EXPECT_EQ(rx.count(RejectReason::kFragmentTimeout), 1u);
  EXPECT_EQ(rx.reassembler().pending(), 0u);
  // The late fragment starts a new (never complete) message rather than corrupting one.
  EXPECT_FALSE(rx.receive(pkts[1], 11.0));
  EXPECT_EQ(rx.expire(30.0), 1u);
  EXPECT_EQ(rx.count(RejectReason::kFragmentTimeout), 2u);
}

TEST(Fragment, DuplicatesInconsistentAndMalformedFragments) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key);
  auto pkts = tx.send(imageMessage(2500), kBurstPacketBytes);
  EXPECT_FALSE(rx.receive(pkts[0], 0.0));
  auto dup = rx.receive(pkts[0], 0.0);
  ASSERT_TRUE(dup);
  EXPECT_EQ(dup->reason, RejectReason::kFragmentDuplicate);
  auto bad = pkts[1];
  bad[4] = 7;  // count changed
  EXPECT_EQ(rx.receive(bad, 0.0)->reason, RejectReason::kFragmentInconsistent);
  bad = pkts[1];
  bad[3] = 9;  // index >= count
  EXPECT_EQ(rx.receive(bad, 0.0)->reason, RejectReason::kFragmentMalformed);
  EXPECT_EQ(rx.receive(pkts[1].data(), 4, 0.0)->reason, RejectReason::kFragmentMalformed);
  bad = pkts[1];
  bad[0] ^= 0x10;  // other direction
  EXPECT_EQ(rx.receive(bad, 0.0)->reason, RejectReason::kWrongDirection);
  // A corrupted payload byte: reassembled, then refused by the CRC.
  bad = pkts[1];
  bad[100] ^= 1;
  EXPECT_FALSE(rx.receive(bad, 0.0));
  auto r = rx.receive(pkts[2], 0.0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason, RejectReason::kBadCrc);
}

TEST(Fragment, TooManyPendingEvictsOldest) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  ReassemblerConfig rc;
  rc.max_pending = 2;
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key, {}, rc);
  std::vector<std::vector<std::vector<uint8_t>>> msgs;
  for (int i = 0; i < 3; ++i)
    msgs.push_back(tx.send(imageMessage(2000, static_cast<uint8_t>(i)), 1024));
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(rx.receive(msgs[i][0], i));
  EXPECT_EQ(rx.count(RejectReason::kFragmentEvicted), 1u);
  EXPECT_EQ(rx.reassembler().pending(), 2u);
  // Message 0 was evicted; message 2 completes.
  for (size_t k = 1; k < msgs[2].size(); ++k) {
    auto r = rx.receive(msgs[2][k], 3.0);
    if (k + 1 == msgs[2].size()) {
      ASSERT_TRUE(r && r->ok());
    }
  }
}

TEST(Fragment, RandomLossAndShuffleSeeded) {
  const Key key = generateKey();
  LinkSender tx(shippedSchema(), Direction::kVehicleToOperator, key);
  ReassemblerConfig rc;
  rc.timeout_s = 5.0;
  LinkReceiver rx(shippedSchema(), Direction::kVehicleToOperator, key, {}, rc);
  std::mt19937_64 rng(5);
  int sent_complete = 0, accepted = 0;
  for (int i = 0; i < 200; ++i) {
    auto pkts = tx.send(imageMessage(300 + rng() % 3000, static_cast<uint8_t>(i)), 256);
    std::shuffle(pkts.begin(), pkts.end(), rng);
    bool all = true;
    for (const auto& p : pkts) {
      if (rng() % 20 == 0) {
        all = false;
        continue;
      }
      auto r = rx.receive(p, i * 3.0);
      if (r && r->ok()) ++accepted;
      if (r && !r->ok()) ADD_FAILURE() << reasonName(r->reason);
    }
    sent_complete += all;
  }
  rx.expire(1e9);
  EXPECT_EQ(accepted, sent_complete);
  EXPECT_EQ(rx.count(RejectReason::kFragmentTimeout), static_cast<uint64_t>(200 - sent_complete));
}
