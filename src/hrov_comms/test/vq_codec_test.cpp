// Tests of the VQ sonar codec (thesis 4.2.2).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/vq_codec.h"

using namespace hrov_comms;
using namespace hrov_comms::vq;

namespace {
const Codebook& shipped() {
  static const Codebook cb = Codebook::load(HROV_COMMS_VQ_CODEBOOK_FILE);
  return cb;
}
const FanMask& mask() {
  static const FanMask m;
  return m;
}
// Paints codeword `idx` into fan tile i.
void paint(cv::Mat* img, int i, const uint8_t* cw) {
  const int x0 = mask().tileX(i) * kTilePx, y0 = mask().tileY(i) * kTilePx;
  for (int r = 0; r < kTilePx; ++r)
    std::memcpy(img->ptr<uint8_t>(y0 + r) + x0 * 3, cw + r * 12, 12);
}
std::string bitsOf(const std::vector<uint8_t>& b, size_t from, int n) {
  BitReader r(b.data(), b.size());
  r.read(static_cast<int>(from));
  std::string s;
  for (int i = 0; i < n; ++i) s += r.read(1) ? '1' : '0';
  return s;
}
}  // namespace

TEST(VqFanMask, ThesisTileCounts) {
  EXPECT_EQ(mask().allTiles(), 18900);  // 600x504 / 16
  EXPECT_EQ(mask().fanTiles(), 8088);   // thesis 4.2.2
  EXPECT_EQ(mask().positionBits(), 13);
  for (int i = 1; i < mask().fanTiles(); ++i) ASSERT_LT(mask().gridTile(i - 1), mask().gridTile(i));
  // Every coded tile's centre pixels lie in the painted fan.
  for (int i = 0; i < mask().fanTiles(); ++i) {
    const int c = mask().tileX(i) * 4 + 1, r = mask().tileY(i) * 4 + 1;
    ASSERT_TRUE(mask().pixelInFan(c, r) && mask().pixelInFan(c + 1, r + 1)) << i;
  }
  EXPECT_THROW(FanMask(FanGeometry{601, 504}), VqError);
}

TEST(VqCodebook, ShippedFile) {
  const Codebook& cb = shipped();
  EXPECT_EQ(cb.size(), 2000);
  EXPECT_EQ(cb.indexBits(), 11);
  EXPECT_EQ(cb.pcaComponents(), 5);
  for (int i = 0; i < cb.size(); ++i) {
    const uint8_t* w = cb.codeword(i);
    ASSERT_GE(*std::max_element(w, w + kTileDim), cb.blackThreshold())
        << "codeword " << i << " is black";
  }
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) {
      double d = 0;
      for (int j = 0; j < kTileDim; ++j) d += double(cb.basis(a)[j]) * cb.basis(b)[j];
      EXPECT_NEAR(d, a == b ? 1.0 : 0.0, 1e-4);
    }
  const auto& h = cb.hash();
  EXPECT_EQ(cb.id(),
            (uint32_t(h[0]) << 24) | (uint32_t(h[1]) << 16) | (uint32_t(h[2]) << 8) | h[3]);
  EXPECT_EQ(cb.hashHex().size(), 64u);
}

TEST(VqCodebook, SaveLoadRoundTripAndCorruption) {
  const Codebook& cb = shipped();
  const std::string path = ::testing::TempDir() + "/vq_cb_roundtrip.bin";
  cb.save(path);
  const Codebook back = Codebook::load(path);
  EXPECT_EQ(back.toBytes(), cb.toBytes());
  EXPECT_EQ(back.id(), cb.id());
  EXPECT_EQ(back.hashHex(), cb.hashHex());
  std::vector<uint8_t> b = cb.toBytes();
  b[1000] ^= 0x10;
  try {
    Codebook::fromBytes(b, "mutated");
    FAIL() << "corrupted codebook accepted";
  } catch (const VqError& e) {
    EXPECT_NE(std::string(e.what()).find("SHA-256"), std::string::npos) << e.what();
  }
  b = cb.toBytes();
  b.resize(b.size() / 2);
  EXPECT_THROW(Codebook::fromBytes(b, "half"), VqError);
  b = cb.toBytes();
  b[0] = 'X';
  EXPECT_THROW(Codebook::fromBytes(b, "magic"), VqError);
  EXPECT_THROW(Codebook::load("/nonexistent/cb.bin"), VqError);
  std::remove(path.c_str());
}

TEST(VqCodebook, DeterministicHashAndSearchIsExact) {
  std::mt19937 rng(5);
  std::vector<uint8_t> cw(300 * kTileDim);
  for (auto& v : cw) v = static_cast<uint8_t>(20 + rng() % 200);
  const Codebook a = Codebook::fromCodewords(cw), b = Codebook::fromCodewords(cw);
  EXPECT_EQ(a.id(), b.id());
  cw[7] ^= 1;
  EXPECT_NE(Codebook::fromCodewords(cw).id(), a.id());
  const Codebook& cb = shipped();
  std::normal_distribution<float> nd(0.f, 150.f);
  for (int q = 0; q < 3000; ++q) {
    float t[5];
    for (float& x : t) x = nd(rng);
    if (q % 3 == 0) {  // exactly on a codeword: tie handling
      const float* p = cb.projected(q % cb.size());
      std::copy(p, p + 5, t);
    }
    ASSERT_EQ(cb.nearestProjected(t), cb.nearestProjectedBrute(t)) << q;
  }
}

// The fast search (two-level k-d boxes, partial-distance bounds, hint) must return exactly
// the exhaustive L2 search's index in the projected space, ties to the lower index included.
TEST(VqCodebook, FastSearchEqualsExhaustiveSearch) {
  std::mt19937 rng(17);
  // Sizes around the leaf (8) and group (64) sizes, several k, duplicated codewords (exact
  // ties between different indices).
  for (int k : {1, 2, 3, 5, 8}) {
    for (int n : {2, 7, 9, 63, 64, 65, 128, 130, 300}) {
      std::vector<uint8_t> cw(static_cast<size_t>(n) * kTileDim);
      for (auto& v : cw) v = static_cast<uint8_t>(20 + rng() % 200);
      for (int i = 1; i < n; i += 5)  // every 5th codeword repeats an earlier one
        std::copy(&cw[(i / 2) * kTileDim], &cw[(i / 2) * kTileDim] + kTileDim, &cw[i * kTileDim]);
      const Codebook cb = Codebook::fromCodewords(cw, k);
      for (int i = 0; i < n; ++i) {  // the fast projection of a tile == the stored one, bit for bit
        float t[kTileDim];
        cb.project(cb.codeword(i), t);
        ASSERT_EQ(0, std::memcmp(t, cb.projected(i), sizeof(float) * k))
            << "k " << k << " codeword " << i;
      }
      std::uniform_int_distribution<int> byte(0, 255);
      int prev = -1;
      for (int q = 0; q < 400; ++q) {
        uint8_t tile[kTileDim];
        if (q % 4 == 0) {
          std::copy(cb.codeword(q % n), cb.codeword(q % n) + kTileDim, tile);  // on a codeword
        } else {
          for (auto& v : tile) v = static_cast<uint8_t>(byte(rng));
        }
        float t[kTileDim];
        cb.project(tile, t);
        const int want = cb.nearestProjectedBrute(t);
        ASSERT_EQ(cb.nearest(tile), want) << "k " << k << " n " << n << " q " << q;
        ASSERT_EQ(cb.nearest(tile, prev), want) << "hint " << prev;
        ASSERT_EQ(cb.nearest(tile, static_cast<int>(rng() % n)), want);
        ASSERT_EQ(cb.nearestProjected(t, prev, SearchKernel::kPortable), want)
            << "portable kernels";
        if (Codebook::searchKernelAvailable(SearchKernel::kAvx2)) {
          ASSERT_EQ(cb.nearestProjected(t, prev, SearchKernel::kAvx2), want) << "AVX2 kernels";
        }
        prev = want;
      }
    }
  }
  const Codebook& cb = shipped();
  float bad[5] = {0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0};
  EXPECT_THROW(cb.nearestProjected(bad), VqError);
  EXPECT_THROW(cb.projectedDistance2(bad, cb.size()), VqError);
}

// Every kernel set of the fast search (portable SSE2/scalar, AVX2 where the CPU has it) gives the
// exhaustive search's index on many queries: uniform-noise tiles (the worst case, far from every
// codeword), random points of the projected space, points exactly on codewords of a codebook with
// duplicated codewords (exact distance ties between different indices: the lower index must
// win), and with no hint, the previous answer or a random codeword as hint.
TEST(VqCodebook, EveryKernelEqualsExhaustiveSearchOnNoiseAndTies) {
  std::vector<SearchKernel> kernels = {SearchKernel::kAuto, SearchKernel::kPortable};
  if (Codebook::searchKernelAvailable(SearchKernel::kAvx2)) {
    kernels.push_back(SearchKernel::kAvx2);
  } else {
    EXPECT_THROW(shipped().nearestProjected(shipped().projected(0), -1, SearchKernel::kAvx2),
                 VqError);
  }
  std::mt19937 rng(23);
  // The shipped codebook plus a copy whose codewords 1000.. repeat codewords 0.. (ties).
  std::vector<uint8_t> dup(shipped().codeword(0), shipped().codeword(0) + 2000 * kTileDim);
  for (int i = 1000; i < 2000; ++i)
    std::copy(shipped().codeword(i - 1000), shipped().codeword(i - 1000) + kTileDim,
              &dup[i * kTileDim]);
  const Codebook dupcb = Codebook::fromCodewords(dup);
  int ties = 0;
  for (const Codebook* cb : {&shipped(), &dupcb}) {
    std::uniform_int_distribution<int> byte(8, 255), any(0, cb->size() - 1);
    std::normal_distribution<float> nd(0.f, 300.f);
    int prev = -1;
    for (int q = 0; q < 6000; ++q) {
      float t[kTileDim];
      if (q % 3 == 0) {  // a noise tile
        uint8_t tile[kTileDim];
        for (auto& v : tile) v = static_cast<uint8_t>(byte(rng));
        cb->project(tile, t);
      } else if (q % 3 == 1) {  // a random point
        for (int j = 0; j < 5; ++j) t[j] = nd(rng);
      } else {  // exactly on a codeword (in dupcb, two indices at distance 0)
        const float* p = cb->projected(any(rng));
        std::copy(p, p + 5, t);
      }
      const int want = cb->nearestProjectedBrute(t);
      ASSERT_GE(want, 0);
      if (cb == &dupcb && q % 3 == 2) {
        ASSERT_LT(want, 1000) << "a duplicated codeword's lower index wins";
        ++ties;
      }
      for (SearchKernel k : kernels) {
        ASSERT_EQ(cb->nearestProjected(t, -1, k), want)
            << "q " << q << " kernel " << static_cast<int>(k);
        ASSERT_EQ(cb->nearestProjected(t, prev, k), want) << "q " << q << " hint " << prev;
        ASSERT_EQ(cb->nearestProjected(t, want + 1000 < cb->size() ? want + 1000 : any(rng), k),
                  want)
            << q;
      }
      prev = want;
    }
  }
  EXPECT_GT(ties, 1500);
}

// Worst-case images (every fan tile non-black): the encoder's indices are the exhaustive ones.
TEST(VqCodec, WorstCaseIndicesEqualExhaustiveSearch) {
  const VqCodec codec(shipped(), mask());
  cv::Mat bright = syntheticSonarImage(7);
  bright += cv::Scalar(40, 40, 40);
  cv::Mat noise(504, 600, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::UNIFORM, 8, 256);
  for (const cv::Mat* img : {&bright, &noise}) {
    const VqEncoded e = codec.encode(*img);
    ASSERT_EQ(e.fan_tiles.size(), 8088u);
    uint8_t tile[kTileDim];
    float t[kTileDim];
    for (size_t j = 0; j < e.fan_tiles.size(); ++j) {
      extractTile(*img, mask(), e.fan_tiles[j], tile);
      shipped().project(tile, t);
      ASSERT_EQ(e.indices[j], shipped().nearestProjectedBrute(t)) << j;
    }
  }
}

TEST(VqCodebook, TrainingIsDeterministicAndNonBlack) {
  std::vector<uint8_t> tiles;
  for (int s = 0; s < 3; ++s) collectTiles(syntheticSonarImage(100 + s), mask(), 8, &tiles);
  ASSERT_GT(tiles.size() / kTileDim, 300u);
  const auto a = trainCodewords(tiles, 64, 3, 5, 8, 4000);
  const auto b = trainCodewords(tiles, 64, 3, 5, 8, 4000);
  EXPECT_EQ(a, b);
  for (int i = 0; i < 64; ++i) EXPECT_GE(*std::max_element(&a[i * 48], &a[i * 48] + 48), 8);
  EXPECT_THROW(trainCodewords(std::vector<uint8_t>(48 * 10, 50), 64, 1, 2, 8, 0), VqError);
}

TEST(VqCodec, RoundTripTilesAreTheChosenCodewords) {
  const VqCodec codec(shipped(), mask());
  for (uint64_t seed : {11u, 12u, 13u}) {
    const cv::Mat img = syntheticSonarImage(seed);
    const VqEncoded e = codec.encode(img);
    ASSERT_FALSE(e.fan_tiles.empty());
    EXPECT_EQ(e.bytes.size(), (e.bits + 7) / 8);
    const VqDecoded d = codec.decode(e.bytes, e.bits);
    EXPECT_EQ(d.fan_tiles, e.fan_tiles);
    EXPECT_EQ(d.indices, e.indices);
    cv::Mat sent(img.rows, img.cols, CV_8U, cv::Scalar(0));
    uint8_t tile[kTileDim], dt[kTileDim];
    for (size_t j = 0; j < e.fan_tiles.size(); ++j) {
      const int i = e.fan_tiles[j];
      extractTile(img, mask(), i, tile);
      ASSERT_GE(*std::max_element(tile, tile + 48), shipped().blackThreshold());
      ASSERT_EQ(e.indices[j], shipped().nearest(tile));
      extractTile(d.image, mask(), i, dt);
      ASSERT_EQ(0, std::memcmp(dt, shipped().codeword(e.indices[j]), kTileDim));
      sent(cv::Rect(mask().tileX(i) * 4, mask().tileY(i) * 4, 4, 4)).setTo(1);
    }
    // Black everywhere else (outside the fan and for unsent tiles).
    for (int r = 0; r < img.rows; ++r)
      for (int c = 0; c < img.cols; ++c)
        if (!sent.at<uint8_t>(r, c)) {
          ASSERT_EQ(d.image.at<cv::Vec3b>(r, c), cv::Vec3b(0, 0, 0));
        }
    // Unsent fan tiles are black in the source.
    size_t j = 0;
    for (int i = 0; i < mask().fanTiles(); ++i) {
      if (j < e.fan_tiles.size() && e.fan_tiles[j] == i) {
        ++j;
        continue;
      }
      extractTile(img, mask(), i, tile);
      ASSERT_LT(*std::max_element(tile, tile + 48), shipped().blackThreshold());
    }
  }
}

TEST(VqCodec, AllBlackSendsZeroIndicesOnly) {
  const VqCodec codec(shipped(), mask());
  cv::Mat img(504, 600, CV_8UC3, cv::Scalar(0, 0, 0));
  img.setTo(cv::Scalar(7, 7, 7));  // below the threshold 8: still black
  const VqEncoded e = codec.encode(img);
  EXPECT_EQ(e.bits, 26u);
  EXPECT_TRUE(e.indices.empty());
  EXPECT_EQ(e.bytes, std::vector<uint8_t>(4, 0));
  const VqDecoded d = codec.decode(e.bytes);
  EXPECT_TRUE(d.fan_tiles.empty());
  EXPECT_EQ(cv::countNonZero(d.image.reshape(1)), 0);
  // A single tile at fan index 0 also has first = last = 0 but is not all black.
  paint(&img, 0, shipped().codeword(3));
  const VqEncoded one = codec.encode(img);
  ASSERT_EQ(one.fan_tiles, std::vector<int>{0});
  EXPECT_EQ(one.bits, 26u + 8 + 1 + 11);
  EXPECT_EQ(codec.decode(one.bytes, one.bits).fan_tiles, std::vector<int>{0});
  EXPECT_EQ(codec.decode(one.bytes).fan_tiles, std::vector<int>{0});
}

TEST(VqCodec, BitstreamLayout) {
  const VqCodec codec(shipped(), mask());
  cv::Mat img(504, 600, CV_8UC3, cv::Scalar(0, 0, 0));
  const std::vector<int> tiles = {5, 6, 7, 20, 100, 101, 102};
  for (size_t j = 0; j < tiles.size(); ++j)
    paint(&img, tiles[j], shipped().codeword(static_cast<int>(100 * j + 1)));
  const VqEncoded e = codec.encode(img);
  ASSERT_EQ(e.fan_tiles, tiles);
  ASSERT_EQ(e.clusters, 3);
  // clusters c = last - first: 2, 0, 2 -> 2 bits; gaps = next first - previous last: 13, 80 -> 7
  // bits
  EXPECT_EQ(e.cluster_bits, 2);
  EXPECT_EQ(e.gap_bits, 7);
  EXPECT_EQ(e.bits, 13u + 13 + 4 + 4 + 2 + 7 + 2 + 7 + 2 + 7 * 11);
  BitReader r(e.bytes.data(), e.bytes.size());
  EXPECT_EQ(r.read(13), 5u);
  EXPECT_EQ(r.read(13), 102u);
  EXPECT_EQ(r.read(4), 2u);
  EXPECT_EQ(r.read(4), 7u);
  EXPECT_EQ(r.read(2), 2u);
  EXPECT_EQ(r.read(7), 13u);
  EXPECT_EQ(r.read(2), 0u);
  EXPECT_EQ(r.read(7), 80u);
  EXPECT_EQ(r.read(2), 2u);
  for (size_t j = 0; j < tiles.size(); ++j) {
    const uint64_t idx = r.read(11);
    EXPECT_EQ(idx, static_cast<uint64_t>(e.indices[j]));
    EXPECT_EQ(0, std::memcmp(shipped().codeword(static_cast<int>(idx)),
                             shipped().codeword(static_cast<int>(100 * j + 1)), 48));
  }
}

TEST(VqCodec, ThesisFigure44Prefix) {
  // Fig. 4.4: first 4598, last 5749, first cluster 4598..4618 (c = 20), gap 30 to 4648,
  // second cluster 4648..4657 (c = 9); a later gap of 40 makes the gap width 6 bits.
  std::vector<int> t;
  auto run = [&](int a, int b) {
    for (int i = a; i <= b; ++i) t.push_back(i);
  };
  run(4598, 4618);
  run(4648, 4657);
  int last = 4657;
  bool wide = false;
  while (last + 30 + 9 < 5749) {
    const int gap = wide ? 30 : 40;
    wide = true;
    run(last + gap, last + gap + 9);
    last += gap + 9;
  }
  run(5740, 5749);
  cv::Mat img(504, 600, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i : t) paint(&img, i, shipped().codeword(1));
  const VqEncoded e = VqCodec(shipped(), mask()).encode(img);
  ASSERT_EQ(e.fan_tiles, t);
  EXPECT_EQ(bitsOf(e.bytes, 0, 13), "1000111110110");   // 4598, as printed
  EXPECT_EQ(bitsOf(e.bytes, 13, 13), "1011001110101");  // 5749, as printed
  EXPECT_EQ(bitsOf(e.bytes, 26, 4), "0101");            // figure prints 1001; text: 5 bits
  EXPECT_EQ(bitsOf(e.bytes, 30, 4), "0110");            // figure prints 1010; text: 6 bits
  EXPECT_EQ(bitsOf(e.bytes, 34, 5), "10100");           // 20, as printed
  EXPECT_EQ(bitsOf(e.bytes, 39, 6), "011110");          // 30, as printed
  EXPECT_EQ(bitsOf(e.bytes, 45, 5), "01001");           // 9, as printed
}

TEST(VqCodec, BadStreamsGiveCleanErrors) {
  const VqCodec codec(shipped(), mask());
  const VqEncoded e = codec.encode(syntheticSonarImage(21));
  ASSERT_GT(e.bytes.size(), 50u);
  for (size_t n = 0; n < e.bytes.size(); ++n) {
    std::vector<uint8_t> cut(e.bytes.begin(), e.bytes.begin() + n);
    EXPECT_THROW(codec.decode(cut), VqError) << n;
  }
  EXPECT_THROW(codec.decode(e.bytes, e.bytes.size() * 8 + 1), VqError);
  std::mt19937 rng(9);
  int rejected = 0;
  for (int k = 0; k < 2000; ++k) {
    std::vector<uint8_t> b = e.bytes;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f)
      b[rng() % 8] ^= static_cast<uint8_t>(1u << (rng() % 8));  // header region
    try {
      codec.decode(b);
    } catch (const VqError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 1000);
  // An index above the codebook size.
  BitWriter w;
  w.write(3, 13);
  w.write(3, 13);
  w.write(1, 4);
  w.write(1, 4);
  w.write(0, 1);
  w.write(2047, 11);
  try {
    codec.decode(w.bytes(), w.bitCount());
    FAIL();
  } catch (const VqError& err) {
    EXPECT_NE(std::string(err.what()).find("codebook index 2047"), std::string::npos) << err.what();
  }
  EXPECT_THROW(codec.encode(cv::Mat(10, 10, CV_8UC3)), VqError);
  EXPECT_THROW(codec.encode(cv::Mat(504, 600, CV_8UC1)), VqError);
}
