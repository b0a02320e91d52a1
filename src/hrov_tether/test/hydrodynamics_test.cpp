#include "hrov_tether/hydrodynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

using namespace hrov_tether;

namespace {
// dragForceBatch on points given as vectors (packed into its structure of arrays), and the
// pointwise law at the same points: {batch, pointwise}.
std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> batchAndPointwise(
    const std::vector<Eigen::Vector3d>& rx, const std::vector<Eigen::Vector3d>& vr,
    const DragConstants& c) {
  const int n = static_cast<int>(rx.size());
  std::vector<double> in(6 * n), out(3 * n);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) in[d * n + i] = rx[i](d), in[(3 + d) * n + i] = vr[i](d);
  dragForceBatch(n, &in[0], &in[n], &in[2 * n], &in[3 * n], &in[4 * n], &in[5 * n], c, &out[0],
                 &out[n], &out[2 * n]);
  std::vector<Eigen::Vector3d> batch, pointwise;
  for (int i = 0; i < n; ++i) {
    batch.emplace_back(out[i], out[n + i], out[2 * n + i]);
    pointwise.push_back(dragForcePerLength(rx[i], vr[i], c));
  }
  return {batch, pointwise};
}
}  // namespace

TEST(DragCoefficient, BranchesOf511) {
  EXPECT_NEAR(dragCoefficient(100.0), 1.1 + 4.0 / 10.0, 1e-12);
  EXPECT_NEAR(dragCoefficient(10.0), 1.45 + 8.55 / std::pow(10.0, 0.9), 1e-12);
  const double S = -0.077215665 + std::log(8.0 / 0.5);
  EXPECT_NEAR(dragCoefficient(0.5), 8 * M_PI / (0.5 * S) * (1 - 0.87 / (S * S)), 1e-12);
  // Nearly continuous at the branch limits (the fit is; within 3 %).
  EXPECT_NEAR(dragCoefficient(1.0) / dragCoefficient(1.0 + 1e-9), 1.0, 0.03);
  EXPECT_NEAR(dragCoefficient(30.0) / dragCoefficient(30.0 + 1e-9), 1.0, 0.03);
  // The thesis's operating point: 0.2 m/s across a 4 mm cable, nu = 9.1e-7 m^2/s -> Re = 879.
  EXPECT_NEAR(dragCoefficient(0.004 * 0.2 / 9.1e-7), 1.235, 0.001);
  EXPECT_THROW(dragCoefficient(0.0), std::invalid_argument);
}

TEST(LoadingFunctions, LimitsOf58) {
  EXPECT_NEAR(loadingNormal(0.0), 0.0, 1e-12);
  EXPECT_NEAR(loadingNormal(M_PI / 2), 1.0, 1e-12);  // 0.5 + 0.1 + 0.4
  EXPECT_NEAR(loadingTangential(0.0), 0.02008, 1e-12);
  EXPECT_NEAR(loadingTangential(M_PI / 2), 0.0, 1e-4);
}

TEST(RelativeAngle, MatchesAtan2) {
  double worst = 0;
  for (double a = 0.0; a <= M_PI / 2; a += 1e-3)
    worst = std::max(worst, std::abs(relativeAngle(std::sin(a) * 0.3, std::cos(a) * 0.3) - a));
  EXPECT_LT(worst, 5e-8);
  EXPECT_EQ(relativeAngle(0.0, 0.0), 0.0);
}

TEST(DragForce, CrossFlowMagnitudeAndDirection) {
  DragConstants c;
  const Eigen::Vector3d rx(1, 0, 0), vr(0, 0.2, 0);  // flow normal to the cable
  const Eigen::Vector3d f = dragForcePerLength(rx, vr, c);
  const double re = c.diameter * 0.2 / c.kinematic_viscosity;
  const double expect =
      0.5 * c.water_density * dragCoefficient(re) * c.diameter * 0.04 * loadingNormal(M_PI / 2);
  EXPECT_NEAR(f.y(), -expect, 1e-12);
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(expect, 0.101, 0.001);  // ~0.1 N/m: 10 N on 100 m across a 0.2 m/s current
}

TEST(DragForce, OpposesRelativeVelocityAndIsBoundedWhenAligned) {
  DragConstants c;
  for (double ang = 0.0; ang <= M_PI; ang += 0.1) {
    const Eigen::Vector3d rx(std::cos(ang), std::sin(ang), 0.3), vr(0.1, 0.25, -0.05);
    EXPECT_LT(dragForcePerLength(rx, vr, c).dot(vr), 0.0);
  }
  // Flow exactly along the cable: only the tangential part, bounded by the Reynolds floor.
  const Eigen::Vector3d f =
      dragForcePerLength(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0.2, 0), c);
  EXPECT_NEAR(
      f.y(),
      -0.5 * c.water_density * dragCoefficient(c.reynolds_floor) * c.diameter * 0.04 * 0.02008,
      1e-12);
  EXPECT_TRUE(dragForcePerLength(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero(), c).isZero());
}

TEST(DragForce, BatchMatchesThePointwiseLaw) {
  // dragForceBatch (the vectorised form used by the cable) against dragForcePerLength, on random
  // slopes/velocities plus the special cases: at rest, flow along and across the cable, and
  // normal speeds on both sides of Re_n = 30 with the floor below 30 (exact second pass).
  std::srand(7);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  std::vector<Eigen::Vector3d> rx, vr;
  for (int i = 0; i < 200; ++i) {
    rx.emplace_back(rnd(), rnd(), rnd());
    const double scale = std::pow(10.0, -4.0 + 4.0 * (i % 9) / 8.0);  // 1e-4 .. 1 m/s
    vr.emplace_back(scale * rnd(), scale * rnd(), scale * rnd());
  }
  rx.emplace_back(0, 1, 0);
  vr.emplace_back(0, 0, 0);  // at rest
  rx.emplace_back(0, 1, 0);
  vr.emplace_back(0, 0.3, 0);  // along
  rx.emplace_back(0, 1.01, 0);
  vr.emplace_back(0.2, 0, 0);  // across, stretched
  rx.emplace_back(1, 0, 0);
  vr.emplace_back(0.1, 6.0e-3, 0);  // Re_n = 26
  rx.emplace_back(1, 0, 0);
  vr.emplace_back(0.1, 7.5e-3, 0);  // Re_n = 33
  for (double floor : {30.0, 1.0, 1e-6}) {
    DragConstants c;
    c.reynolds_floor = floor;
    const auto [batch, pointwise] = batchAndPointwise(rx, vr, c);
    for (size_t i = 0; i < rx.size(); ++i) {
      const Eigen::Vector3d& ref = pointwise[i];
      const Eigen::Vector3d& got = batch[i];
      EXPECT_LE((got - ref).norm(), 1e-12 * ref.norm() + 1e-300)
          << "point " << i << " floor " << floor;
    }
  }
}

TEST(ConstantCoefficientDrag, IsMoorDynsFormulaOnAPoint) {
  // MoorDyn v2 (Line::getStateDeriv, per unit length, water velocity relative to the cable
  // v = U - r_dot = -V_R): normal 1/2 rho_w Cd d |v_n| v_n, tangential 1/2 rho_w CdAx pi d
  // |v_t| v_t. Point: cable along east, stretched 2 %, V_R = (0.3, 0.4, -0.12) m/s, so
  // V_R,t = (0, 0.4, 0), V_R,n = (0.3, 0, -0.12), |V_R,n| = sqrt(0.1044).
  DragConstants c;
  c.law = DragLaw::kConstantCoefficients;
  c.cd_normal = 1.2;
  c.cd_axial = 0.02;
  const Eigen::Vector3d rx(0.0, 1.02, 0.0), vr(0.3, 0.4, -0.12);
  const double h = 0.5 * 1023.0 * 0.004;  // 1/2 rho_w d
  const double vn = std::sqrt(0.3 * 0.3 + 0.12 * 0.12);
  const Eigen::Vector3d expect(-h * 1.2 * vn * 0.3, -h * 0.02 * M_PI * 0.4 * 0.4,
                               -h * 1.2 * vn * -0.12);
  const Eigen::Vector3d f = dragForcePerLength(rx, vr, c);
  EXPECT_LE((f - expect).norm(), 1e-15) << f.transpose() << " vs " << expect.transpose();
  EXPECT_NEAR(expect.x(), -0.2380, 1e-4);  // magnitudes by hand: 2.046 * 1.2 * 0.3231 * 0.3
  EXPECT_NEAR(expect.y(), -0.0206, 1e-4);  // 2.046 * 0.02 * pi * 0.16
  // The thesis's law at the same point is a different force (the switch is read).
  DragConstants thesis;
  EXPECT_GT((dragForcePerLength(rx, vr, thesis) - f).norm(), 0.01);
  // Flow along the cable: only the tangential part; at rest: zero.
  const Eigen::Vector3d along =
      dragForcePerLength(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0.2, 0), c);
  EXPECT_NEAR(along.y(), -h * 0.02 * M_PI * 0.04, 1e-15);
  EXPECT_NEAR(along.x(), 0.0, 1e-15);
  EXPECT_TRUE(dragForcePerLength(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero(), c).isZero());
}

TEST(ConstantCoefficientDrag, BatchMatchesThePointwiseLaw) {
  std::srand(11);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  const int n = 120;
  DragConstants c;
  c.law = DragLaw::kConstantCoefficients;
  c.cd_normal = 1.017;
  c.cd_axial = 0.0112;
  std::vector<Eigen::Vector3d> rx, vr;
  for (int i = 0; i < n; ++i) {
    rx.emplace_back(rnd(), rnd(), rnd());
    vr.emplace_back(i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(rnd(), rnd(), rnd()));
  }
  const auto [batch, pointwise] = batchAndPointwise(rx, vr, c);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& ref = pointwise[i];
    const Eigen::Vector3d& got = batch[i];
    EXPECT_LE((got - ref).norm(), 1e-13 * ref.norm() + 1e-300) << "point " << i;
    EXPECT_LE(got.dot(vr[i]), 0.0) << "point " << i;  // opposes the relative velocity
  }
}
