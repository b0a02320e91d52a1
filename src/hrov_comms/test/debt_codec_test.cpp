// Tests of the DEBT-style camera codec and its CDF 9/7 wavelet (thesis 4.2.1, 7.2.1).
#include <gtest/gtest.h>

#include <random>

#include "hrov_comms/debt_codec.h"
#include "hrov_comms/debt_wavelet.h"

using namespace hrov_comms::debt;

namespace {
const cv::Mat& camera() {
  static const cv::Mat img = syntheticCameraImage(768, 492, 3);
  return img;
}
}  // namespace

TEST(DebtWavelet, PerfectReconstructionOnDoubles) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-128, 128);
  for (int n : {1, 2, 3, 4, 5, 8, 17}) {
    std::vector<double> x(n), y, tmp;
    for (auto& v : x) v = u(rng);
    y = x;
    forward97(y.data(), n, &tmp);
    inverse97(y.data(), n, &tmp);
    for (int i = 0; i < n; ++i) ASSERT_NEAR(x[i], y[i], 1e-9) << n;
  }
  for (auto [w, h] :
       {std::pair{768, 492}, std::pair{97, 61}, std::pair{33, 2}, std::pair{5, 130}}) {
    std::vector<double> img(static_cast<size_t>(w) * h);
    for (auto& v : img) v = u(rng);
    std::vector<double> c = img;
    const int L = maxLevels(w, h);
    forward97_2d(c.data(), w, h, w, L);
    double diff = 0;
    for (size_t i = 0; i < c.size(); ++i) diff = std::max(diff, std::abs(c[i] - img[i]));
    EXPECT_GT(diff, 1.0);  // it did transform
    inverse97_2d(c.data(), w, h, w, L);
    double err = 0;
    for (size_t i = 0; i < c.size(); ++i) err = std::max(err, std::abs(c[i] - img[i]));
    EXPECT_LT(err, 1e-6) << w << "x" << h << " levels " << L;
  }
  // Energy is (nearly) preserved by the unit-norm band scaling.
  std::vector<double> img(256 * 256), c;
  for (auto& v : img) v = u(rng);
  c = img;
  forward97_2d(c.data(), 256, 256, 256, 4);
  double e0 = 0, e1 = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    e0 += img[i] * img[i];
    e1 += c[i] * c[i];
  }
  EXPECT_NEAR(e1 / e0, 1.0, 0.1);
  EXPECT_THROW(forward97_2d(c.data(), 4, 4, 4, 5), std::invalid_argument);
}

TEST(DebtCodec, ExactByteBudget) {
  for (double ratio : {100.0, 500.0, 1000.0}) {
    EncodeParams p;
    p.budget_bytes = budgetForRatio(768, 492, ratio);
    EncodeStats st;
    const auto bytes = encode(camera(), p, &st);
    EXPECT_EQ(bytes.size(), p.budget_bytes) << ratio;
    EXPECT_FALSE(st.all_planes_coded);
    Header h;
    const cv::Mat d = decode(bytes, &h);
    EXPECT_EQ(h.width, 768);
    EXPECT_EQ(h.height, 492);
    EXPECT_EQ(d.size(), camera().size());
  }
  EXPECT_EQ(budgetForRatio(768, 492, 100), 3778u);
  EXPECT_EQ(budgetForRatio(768, 492, 1000), 377u);
}

TEST(DebtCodec, PsnrIncreasesWithBudget) {
  double last = 0;
  for (size_t b : {150u, 300u, 600u, 1200u, 2400u, 4800u, 9600u}) {
    EncodeParams p;
    p.budget_bytes = b;
    const double q = psnr(camera(), decode(encode(camera(), p)));
    EXPECT_GT(q, last + 0.3) << b;
    last = q;
  }
  EXPECT_GT(last, 35.0);
  // Large budget: all planes fit, near lossless.
  EncodeParams p;
  p.budget_bytes = 2000000;
  EncodeStats st;
  const auto bytes = encode(camera(), p, &st);
  EXPECT_TRUE(st.all_planes_coded);
  EXPECT_LT(bytes.size(), p.budget_bytes);
  EXPECT_GT(psnr(camera(), decode(bytes)), 50.0);
}

TEST(DebtCodec, RoiShiftImprovesRoi) {
  const Roi roi{300, 150, 460, 300};
  EncodeParams p;
  p.budget_bytes = budgetForRatio(768, 492, 500);
  const cv::Mat plain = decode(encode(camera(), p));
  const double base = psnr(camera(), plain, roi);
  double prev = base;
  const double whole_plain = psnr(camera(), plain);
  for (int s : {2, 4, 100}) {
    p.roi = roi;
    p.roi_shift = s;
    EncodeStats st;
    const auto bytes = encode(camera(), p, &st);
    EXPECT_EQ(bytes.size(), p.budget_bytes);
    Header h;
    const cv::Mat d = decode(bytes, &h);
    ASSERT_TRUE(h.roi.has_value());
    EXPECT_EQ(h.roi->x0, 300);
    EXPECT_EQ(h.roi_shift, st.roi_shift_effective);
    const double q = psnr(camera(), d, roi);
    // More shift, better ROI - up to MAXSHIFT (100 here), which may lose a little against a
    // moderate shift because the background around the ROI border gets nothing.
    EXPECT_GT(q, (s == 100 ? base : prev) + 0.5) << "shift " << s;
    prev = q;
    EXPECT_LT(psnr(camera(), d), whole_plain);  // the background pays for it
  }
}

TEST(DebtCodec, TruncatedStreamDecodesAsLowerBudget) {
  EncodeParams p;
  p.budget_bytes = 4000;
  const auto full = encode(camera(), p);
  double last = 1e9;
  for (size_t n : {4000u, 3000u, 1000u, 300u, 40u, 9u}) {
    const std::vector<uint8_t> cut(full.begin(), full.begin() + n);
    const cv::Mat d = decode(cut);
    const double q = psnr(camera(), d);
    EXPECT_LE(q, last) << n;
    last = q;
    // Embedded: the prefix decodes exactly like a stream encoded for that budget.
    EncodeParams pn = p;
    pn.budget_bytes = n;
    if (n >= headerBytes(false) + 6) {
      const cv::Mat e = decode(encode(camera(), pn));
      EXPECT_EQ(cv::countNonZero(e != d), 0) << n;
    }
  }
  EXPECT_THROW(decode(std::vector<uint8_t>(full.begin(), full.begin() + 5)), DebtError);
}

TEST(DebtCodec, CorruptedHeaderRejected) {
  EncodeParams p;
  p.budget_bytes = 800;
  p.roi = Roi{10, 20, 200, 100};
  p.roi_shift = 5;
  const auto good = encode(camera(), p);
  ASSERT_EQ(headerBytes(true), 17u);
  for (size_t i = 0; i < 17; ++i)
    for (int bit = 0; bit < 8; ++bit) {
      auto b = good;
      b[i] ^= static_cast<uint8_t>(1 << bit);
      EXPECT_THROW(decode(b), DebtError) << "byte " << i << " bit " << bit;
    }
  try {
    auto b = good;
    b[0] = 0;
    decode(b);
    FAIL();
  } catch (const DebtError& e) {
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos);
  }
  EXPECT_THROW(decode({}), DebtError);
  // Body corruption cannot be detected (the burst frame's CRC/HMAC does that) but must not crash.
  std::mt19937 rng(4);
  for (int k = 0; k < 50; ++k) {
    auto b = good;
    for (int f = 0; f < 5; ++f) b[17 + rng() % (b.size() - 17)] ^= static_cast<uint8_t>(rng());
    EXPECT_NO_THROW(decode(b));
  }
}

namespace {
EncodeParams budget(size_t b) {
  EncodeParams p;
  p.budget_bytes = b;
  return p;
}
}  // namespace

TEST(DebtCodec, ArbitrarySizesColourAndBadParameters) {
  const cv::Mat small = syntheticCameraImage(33, 17, 1);
  EncodeParams p;
  p.budget_bytes = 200;
  const cv::Mat d = decode(encode(small, p));
  EXPECT_EQ(d.size(), small.size());
  EXPECT_GT(psnr(small, d), 25.0);
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{camera(), camera(), camera()}, colour);
  EXPECT_EQ(encode(colour, budget(3778)), encode(camera(), budget(3778)));
  EXPECT_THROW(encode(camera(), budget(10)), DebtError);
  EncodeParams bad;
  bad.budget_bytes = 1000;
  bad.roi = Roi{700, 0, 800, 10};
  EXPECT_THROW(encode(camera(), bad), DebtError);
  bad.roi = Roi{10, 10, 10, 20};
  EXPECT_THROW(encode(camera(), bad), DebtError);
  bad.roi = Roi{0, 0, 10, 10};
  bad.roi_shift = 101;
  EXPECT_THROW(encode(camera(), bad), DebtError);
  bad.roi_shift = 3;
  bad.levels = 12;
  EXPECT_THROW(encode(camera(), bad), DebtError);
  EXPECT_THROW(encode(cv::Mat(), budget(1000)), DebtError);
  EXPECT_THROW(budgetForRatio(768, 492, 0.5), DebtError);
}
