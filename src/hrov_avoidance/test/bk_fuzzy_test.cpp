#include "hrov_avoidance/bk_fuzzy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace hrov_avoidance;

namespace {
const std::vector<int> kSafety{4, 4, 4, 2, 1, 2, 4, 4, 2};  // worked example (6.10)
const std::vector<int> kRemoteness{1, 2, 3, 4, 3, 2, 1, 1, 1};

// (6.10) as printed (R^T: first row remoteness, second safety).
const double kRPrinted[2][9] = {{0.018, 0.047, 0.119, 0.269, 0.119, 0.047, 0.018, 0.018, 0.018},
                                {0.731, 0.731, 0.731, 0.953, 0.982, 0.953, 0.731, 0.731, 0.953}};

// (6.11) as printed.
const double kTPrinted[9][9] = {{1, 1, 1, 1, 1, 1, 1, 1, 1},
                                {0.986, 1, 1, 1, 1, 1, 0.986, 0.986, 0.986},
                                {0.950, 0.964, 1, 1, 1, 0.964, 0.950, 0.950, 0.950},
                                {0.764, 0.778, 0.814, 1, 0.925, 0.889, 0.764, 0.764, 0.875},
                                {0.824, 0.853, 0.875, 0.986, 1, 0.950, 0.839, 0.839, 0.935},
                                {0.875, 0.889, 0.889, 1, 1, 1, 0.875, 0.875, 0.986},
                                {1, 1, 1, 1, 1, 1, 1, 1, 1},
                                {1, 1, 1, 1, 1, 1, 1, 1, 1},
                                {0.889, 0.889, 0.889, 1, 1, 1, 0.889, 0.889, 1}};

// (6.14) as printed.
const int kTAlphaPrinted[9][9] = {
    {1, 1, 1, 1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 1, 1, 1, 1, 1}, {0, 0, 1, 1, 1, 0, 0, 0, 0},
    {0, 0, 0, 1, 0, 0, 0, 0, 0}, {0, 0, 0, 1, 1, 0, 0, 0, 0}, {0, 0, 0, 1, 1, 1, 0, 0, 1},
    {1, 1, 1, 1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 1, 1, 1, 1, 1}, {0, 0, 0, 1, 1, 1, 0, 0, 1}};
}  // namespace

TEST(BkFuzzy, MembershipsEq68Eq69) {
  // (6.8) mu_s(x) = 1 - 1/(1+e^(5-x)); (6.9) mu_r(y) = 1/(1+e^(5-y)).
  EXPECT_NEAR(safetyMembership(1), 1.0 - 1.0 / (1.0 + std::exp(4.0)), 1e-15);
  EXPECT_NEAR(safetyMembership(4), 0.7310585786, 1e-9);
  EXPECT_NEAR(safetyMembership(5), 0.5, 1e-15);
  EXPECT_NEAR(remotenessMembership(1), 0.0179862100, 1e-9);
  EXPECT_NEAR(remotenessMembership(5), 0.5, 1e-15);
  // mu_s + mu_r = 1 for equal arguments; safety decreases and remoteness increases.
  for (double v = 0.0; v <= 6.0; v += 0.5)
    EXPECT_NEAR(safetyMembership(v) + remotenessMembership(v), 1.0, 1e-15);
  EXPECT_GT(safetyMembership(1), safetyMembership(2));
  EXPECT_LT(remotenessMembership(1), remotenessMembership(2));
  EXPECT_THROW(safetyMembership(NAN), std::invalid_argument);
  EXPECT_THROW(remotenessMembership(INFINITY), std::invalid_argument);
}

TEST(BkFuzzy, LukasiewiczAndTriangleSubproductEq67) {
  EXPECT_DOUBLE_EQ(lukasiewiczImplication(0.2, 0.9), 1.0);
  EXPECT_DOUBLE_EQ(lukasiewiczImplication(0.9, 0.2), 0.3);
  EXPECT_DOUBLE_EQ(lukasiewiczImplication(0.5, 0.5), 1.0);
  Eigen::MatrixXd a(2, 3), b(3, 1);
  a << 0.9, 0.1, 0.5, 0.2, 0.8, 0.3;
  b << 0.3, 0.6, 0.5;
  const Eigen::MatrixXd t = triangleSubproduct(a, b);
  ASSERT_EQ(t.rows(), 2);
  ASSERT_EQ(t.cols(), 1);
  // Row 0: (min(1, 0.4) + 1 + 1) / 3; row 1: (1 + min(1, 0.8) + 1) / 3.
  EXPECT_NEAR(t(0, 0), 2.4 / 3.0, 1e-15);
  EXPECT_NEAR(t(1, 0), 2.8 / 3.0, 1e-15);
  EXPECT_THROW(triangleSubproduct(a, a), std::invalid_argument);
  EXPECT_THROW(triangleSubproduct(Eigen::MatrixXd(2, 0), Eigen::MatrixXd(0, 2)),
               std::invalid_argument);
}

TEST(BkFuzzy, SafetyLevelsTable61) {
  // Worked example: obstacles in S1-S3 and S7-S8 give 4,4,4,2,1,2,4,4,2.
  const std::vector<bool> occ{true, true, true, false, false, false, true, true, false};
  EXPECT_EQ(safetyLevels(occ), kSafety);
  // A one-section gap is "between the obstacles" (x = 3).
  EXPECT_EQ(safetyLevels({true, false, true, false, false, false, false, false, false}),
            std::vector<int>({4, 3, 4, 2, 1, 1, 1, 1, 1}));
  EXPECT_EQ(safetyLevels(std::vector<bool>(9, false)), std::vector<int>(9, 1));
  EXPECT_EQ(safetyLevels(std::vector<bool>(9, true)), std::vector<int>(9, 4));
  EXPECT_THROW(safetyLevels({}), std::invalid_argument);
}

TEST(BkFuzzy, RemotenessLevelsTable62) {
  EXPECT_EQ(remotenessLevels(9, 4), kRemoteness);  // target in S4 -> (6.10)
  EXPECT_EQ(remotenessLevels(9, 1), std::vector<int>({4, 3, 2, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(remotenessLevels(9, 9), std::vector<int>({1, 1, 1, 1, 1, 1, 2, 3, 4}));
  EXPECT_THROW(remotenessLevels(9, 0), std::invalid_argument);
  EXPECT_THROW(remotenessLevels(9, 10), std::invalid_argument);
}

TEST(BkFuzzy, WorkedExampleR) {
  const BkResult r = bkFuzzy(kSafety, kRemoteness, 4, 4.0);
  ASSERT_EQ(r.R.rows(), 9);
  ASSERT_EQ(r.R.cols(), 2);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(r.R(i, 0), kRPrinted[0][i], 1e-12) << "S" << i + 1;
    EXPECT_NEAR(r.R(i, 1), kRPrinted[1][i], 1e-12) << "S" << i + 1;
  }
  // Exact memberships agree with the printed three decimals.
  const BkResult e = bkFuzzy(kSafety, kRemoteness, 4, 4.0, -1);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(e.R(i, 0), kRPrinted[0][i], 5e-4);
    EXPECT_NEAR(e.R(i, 1), kRPrinted[1][i], 5e-4);
  }
}

TEST(BkFuzzy, WorkedExampleT) {
  const BkResult r = bkFuzzy(kSafety, kRemoteness, 4, 4.0);
  ASSERT_EQ(r.T.rows(), 9);
  ASSERT_EQ(r.T.cols(), 9);
  for (int i = 0; i < 9; ++i) {
    for (int k = 0; k < 9; ++k) {
      const bool typo = (i == 4 && (k == 1 || k == 6 || k == 7));
      if (typo) continue;
      // Printed with three decimals (0.9855 printed 0.986: half a unit, +1e-12).
      EXPECT_NEAR(r.T(i, k), kTPrinted[i][k], 5e-4 + 1e-12) << "T(" << i + 1 << "," << k + 1 << ")";
    }
  }
  // Three printed entries of row S5 are inconsistent with (6.7): columns S1, S7 and S8 of R are
  // identical, so T(5,7) = T(5,8) = T(5,1) = 0.824 (printed 0.839), and T(5,2) = 0.8385 (printed
  // 0.853). We check the consistent values.
  EXPECT_NEAR(r.T(4, 6), r.T(4, 0), 1e-15);
  EXPECT_NEAR(r.T(4, 7), r.T(4, 0), 1e-15);
  EXPECT_NEAR(r.T(4, 0), 0.824, 1e-12);
  EXPECT_NEAR(r.T(4, 1), 0.8385, 1e-12);
}

TEST(BkFuzzy, WorkedExampleAlphaAndSection) {
  const BkResult r = bkFuzzy(kSafety, kRemoteness, 4, 4.0);
  EXPECT_NEAR(r.alpha, 0.9855, 1e-12);
  EXPECT_EQ(std::round(r.alpha * 1000.0) / 1000.0, 0.986);  // printed alpha
  for (int i = 0; i < 9; ++i)
    for (int k = 0; k < 9; ++k)
      EXPECT_EQ(r.T_alpha(i, k), kTAlphaPrinted[i][k])
          << "T_alpha(" << i + 1 << "," << k + 1 << ")";
  EXPECT_EQ(r.favourable, std::vector<int>({4}));
  EXPECT_EQ(r.section, 4);

  // Exact memberships: alpha = 0.98528 (0.985), same decision.
  const BkResult e = bkFuzzy(kSafety, kRemoteness, 4, 4.0, -1);
  EXPECT_NEAR(e.alpha, 0.98528, 1e-5);
  EXPECT_EQ(e.section, 4);
  EXPECT_EQ(e.favourable, std::vector<int>({4}));
}

TEST(BkFuzzy, Eq612AsPrintedGivesOne) {
  // Documents why we do not use (6.12) literally: max_i min_k T_ik = 1 for the example.
  const BkResult r = bkFuzzy(kSafety, kRemoteness, 4, 4.0);
  double literal = 0.0;
  for (int i = 0; i < 9; ++i) literal = std::max(literal, r.T.row(i).minCoeff());
  EXPECT_DOUBLE_EQ(literal, 1.0);
  EXPECT_LT(r.alpha, literal);
}

TEST(BkFuzzy, FreeFieldChoosesTargetSection) {
  for (int target = 1; target <= 9; ++target) {
    const BkResult r = bkFuzzy(std::vector<int>(9, 1), remotenessLevels(9, target), target, target);
    EXPECT_EQ(r.section, target);
  }
}

TEST(BkFuzzy, AvoidsBlockedTargetSection) {
  // Obstacle in S5 (target dead ahead): the chosen section must be a free one.
  const std::vector<bool> occ{false, false, false, false, true, false, false, false, false};
  const BkResult r = bkFuzzy(safetyLevels(occ), remotenessLevels(9, 5), 5, 5.0);
  EXPECT_NE(r.section, 5);
  EXPECT_FALSE(occ[r.section - 1]);
}

TEST(BkFuzzy, TieBreaks) {
  // Equal distance from the target section: nearer the continuous target position wins,
  // then nearer the centre section, then the lower index.
  EXPECT_EQ(selectSection({3, 5}, 4, 4.3, 9), 5);
  EXPECT_EQ(selectSection({3, 5}, 4, 3.8, 9), 3);
  EXPECT_EQ(selectSection({6, 8}, 7, 7.0, 9), 6);  // 6 nearer S5
  EXPECT_EQ(selectSection({4, 6}, 5, 5.0, 9), 4);  // full tie: lower index
  EXPECT_EQ(selectSection({1, 2, 9}, 8, 8.0, 9), 9);
  EXPECT_THROW(selectSection({}, 4, 4.0, 9), std::invalid_argument);
  EXPECT_THROW(selectSection({0}, 4, 4.0, 9), std::invalid_argument);
}

TEST(BkFuzzy, DefaultTargetSection) {
  EXPECT_EQ(defaultTargetSection(kRemoteness), 4);
  EXPECT_EQ(defaultTargetSection(std::vector<int>(9, 1)), 5);
  EXPECT_EQ(defaultTargetSection({4, 1, 1, 1, 1, 1, 1, 1, 4}), 1);
  EXPECT_THROW(defaultTargetSection({}), std::invalid_argument);
}

TEST(BkFuzzy, BadInput) {
  EXPECT_THROW(bkFuzzy({4, 4}, kRemoteness, 1, 1), std::invalid_argument);
  EXPECT_THROW(bkFuzzy({}, {}, 1, 1), std::invalid_argument);
  std::vector<int> bad = kSafety;
  bad[2] = 5;
  EXPECT_THROW(bkFuzzy(bad, kRemoteness, 4, 4), std::invalid_argument);
  bad[2] = 0;
  EXPECT_THROW(bkFuzzy(kSafety, bad, 4, 4), std::invalid_argument);
  EXPECT_THROW(bkFuzzy(kSafety, kRemoteness, 10, 4), std::invalid_argument);
  EXPECT_THROW(bkFuzzy(kSafety, kRemoteness, 4, NAN), std::invalid_argument);
  EXPECT_THROW(bkFuzzy(kSafety, kRemoteness, 4, 4, 16), std::invalid_argument);
}
