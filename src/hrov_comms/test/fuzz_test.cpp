// Seeded mutation fuzz (the benchmark codec_bench runs 10^6 frames; this runs 50000).
#include <gtest/gtest.h>

#include "fuzz_common.h"
#include "test_util.h"

using namespace hrov_comms;

TEST(Fuzz, MutatedFramesNeverAcceptedNeverCrash) {
  const uint64_t n = 50000;
  const fuzz::FuzzStats st = fuzz::runMutationFuzz(test::shippedSchema(), 42, n);
  EXPECT_EQ(st.frames, n);
  EXPECT_EQ(st.accepted_original, n / 16);
  EXPECT_EQ(st.accepted_mutated, 0u);
  uint64_t sum = 0;
  for (uint64_t c : st.reasons) sum += c;
  EXPECT_EQ(sum, n);
  // The mutations exercise the main rejection paths.
  for (RejectReason r : {RejectReason::kTruncated, RejectReason::kBadCrc, RejectReason::kBadMac,
                         RejectReason::kLengthMismatch}) {
    EXPECT_GT(st.reasons[static_cast<size_t>(r)], 0u) << reasonName(r);
  }
  // Authenticated garbage reaches the body parser and is rejected or decoded in range.
  EXPECT_EQ(st.resigned, n / 4);
  EXPECT_EQ(st.resigned_out_of_range, 0u);
  EXPECT_GT(st.resigned_reasons[static_cast<size_t>(RejectReason::kMalformedBody)], 0u);
  EXPECT_GT(st.resigned_reasons[static_cast<size_t>(RejectReason::kFieldOutOfRange)], 0u);
  // Only unchanged frames may be accepted.
  EXPECT_EQ(st.reasons[static_cast<size_t>(RejectReason::kAccepted)], st.unchanged);
}

// Random byte strings of every length, including ones that look like frame headers.
TEST(Fuzz, RandomGarbageNeverAccepted) {
  std::mt19937_64 rng(9);
  const Key key = generateKey();
  FrameDecoder dec(test::shippedSchema(), Direction::kVehicleToOperator, key);
  LinkReceiver rx(test::shippedSchema(), Direction::kVehicleToOperator, key);
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> b(rng() % 80);
    for (auto& x : b) x = static_cast<uint8_t>(rng());
    if (!b.empty() && i % 2) b[0] = static_cast<uint8_t>((b[0] & 0x1F) | 0x20);  // version 1
    if (b.size() > 1 && i % 4 == 1) b[1] = static_cast<uint8_t>(b.size());       // right length
    EXPECT_FALSE(dec.decode(b).ok());
    auto r = rx.receive(b, i * 0.01);
    EXPECT_FALSE(r && r->ok());
  }
}
