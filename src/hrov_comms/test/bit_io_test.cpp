#include "hrov_comms/bit_io.h"

#include <gtest/gtest.h>

#include <random>

using namespace hrov_comms;

TEST(BitIo, RoundTripRandomWidths) {
  std::mt19937_64 rng(7);
  std::vector<std::pair<uint64_t, int>> items;
  BitWriter w;
  for (int i = 0; i < 2000; ++i) {
    const int n = static_cast<int>(rng() % 65);
    const uint64_t v = n == 64 ? rng() : (n == 0 ? 0 : rng() & ((uint64_t{1} << n) - 1));
    w.write(v, n);
    items.emplace_back(v, n);
  }
  const size_t bits = w.bitCount();
  const std::vector<uint8_t> bytes = w.take();
  ASSERT_EQ(bytes.size(), (bits + 7) / 8);
  BitReader r(bytes.data(), bytes.size());
  for (const auto& [v, n] : items) ASSERT_EQ(r.read(n), v) << n;
  EXPECT_LT(r.remaining(), 8u);
}

TEST(BitIo, MsbFirstLayout) {
  BitWriter w;
  w.write(0b101, 3);
  w.write(0b11111, 5);
  w.write(1, 1);
  ASSERT_EQ(w.bytes().size(), 2u);
  EXPECT_EQ(w.bytes()[0], 0b10111111);
  EXPECT_EQ(w.bytes()[1], 0b10000000);
}

TEST(BitIo, RefusesValueWiderThanField) {
  BitWriter w;
  EXPECT_THROW(w.write(8, 3), std::invalid_argument);
  EXPECT_THROW(w.write(0, 65), std::invalid_argument);
}

TEST(BitIo, ReaderNeverPassesEnd) {
  const uint8_t d[2] = {0xAB, 0xCD};
  BitReader r(d, 2);
  EXPECT_EQ(r.read(12), 0xABCu);
  EXPECT_THROW(r.read(5), BitOverrun);
  EXPECT_EQ(r.read(4), 0xDu);
  EXPECT_THROW(r.read(1), BitOverrun);
  std::vector<uint8_t> out;
  BitReader r2(d, 2);
  EXPECT_THROW(r2.readBits(17, &out), BitOverrun);
}

TEST(BitIo, UnalignedBitStrings) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int lead = static_cast<int>(rng() % 8);
    const size_t nbits = rng() % 100;
    std::vector<uint8_t> data((nbits + 7) / 8);
    for (auto& b : data) b = static_cast<uint8_t>(rng());
    if (nbits % 8) data.back() &= static_cast<uint8_t>(0xFF << (8 - nbits % 8));
    BitWriter w;
    w.write(0, lead);
    w.writeBits(data.data(), nbits);
    w.write(1, 1);
    BitReader r(w.bytes().data(), w.bytes().size());
    r.read(lead);
    std::vector<uint8_t> back;
    r.readBits(nbits, &back);
    EXPECT_EQ(back, data);
    EXPECT_EQ(r.read(1), 1u);
  }
}

TEST(BitIo, BitsForValues) {
  EXPECT_EQ(bitsForValues(1), 1);  // max(1, ...): a single value still takes a bit
  EXPECT_EQ(bitsForValues(2), 1);
  EXPECT_EQ(bitsForValues(3), 2);
  EXPECT_EQ(bitsForValues(101), 7);
  EXPECT_EQ(bitsForValues(18000001), 25);
  EXPECT_EQ(bitsForValues(36000001), 26);
}
