#include "hrov_tether/ancf.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

using namespace hrov_tether;

TEST(GaussRule, MatchesTableC1AndIsExact) {
  // Table C.1 / thesis_tables.yaml values.
  const GaussRule g3 = GaussRule::make(3), g5 = GaussRule::make(5);
  EXPECT_NEAR(g3.points[2], 0.774596669241483, 1e-14);
  EXPECT_NEAR(g3.weights[1], 0.888888888888889, 1e-14);
  EXPECT_NEAR(g5.points[4], 0.906179845938664, 1e-14);
  EXPECT_NEAR(g5.points[3], 0.538469310105683, 1e-14);
  EXPECT_NEAR(g5.weights[0], 0.236926885056189, 1e-14);
  EXPECT_NEAR(g5.weights[1], 0.478628670499366, 1e-14);
  EXPECT_NEAR(g5.weights[2], 0.568888888888889, 1e-14);
  // Exact for polynomials of degree 2n - 1 (C.1).
  for (int n : {3, 4, 5}) {
    const GaussRule g = GaussRule::make(n);
    for (int deg = 0; deg <= 2 * n - 1; ++deg) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += g.weights[i] * std::pow(g.points[i], deg);
      const double exact = deg % 2 ? 0.0 : 2.0 / (deg + 1);
      EXPECT_NEAR(s, exact, 1e-13) << "n=" << n << " deg=" << deg;
    }
  }
  EXPECT_THROW(GaussRule::make(2), std::invalid_argument);
}

TEST(ShapeFunctions, PartitionOfUnityAndNodalValues) {
  const double l = 16.0;
  for (double xi = 0.0; xi <= 1.0; xi += 0.05) {
    const ShapeValues v = shapeFunctions(xi, l);
    EXPECT_NEAR(v.s(0) + v.s(2), 1.0, 1e-14);  // rigid translation
    EXPECT_NEAR(v.sx(0) + v.sx(2), 0.0, 1e-14);
    // A straight line r = x is reproduced: r_l = 0, r_r = l, slopes 1.
    EXPECT_NEAR(v.s(1) + v.s(2) * l + v.s(3), xi * l, 1e-12);
    EXPECT_NEAR(v.sx(1) + v.sx(2) * l + v.sx(3), 1.0, 1e-12);
    EXPECT_NEAR(v.sxx(1) + v.sxx(2) * l + v.sxx(3), 0.0, 1e-12);
  }
  const ShapeValues a = shapeFunctions(0.0, l), b = shapeFunctions(1.0, l);
  EXPECT_DOUBLE_EQ(a.s(0), 1.0);
  EXPECT_DOUBLE_EQ(a.sx(1), 1.0);
  EXPECT_DOUBLE_EQ(b.s(2), 1.0);
  EXPECT_DOUBLE_EQ(b.sx(3), 1.0);
  // Derivatives against finite differences.
  for (double xi : {0.1, 0.37, 0.8}) {
    const double h = 1e-6;
    const ShapeValues p = shapeFunctions(xi + h, l), m = shapeFunctions(xi - h, l),
                      c = shapeFunctions(xi, l);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR((p.s(i) - m.s(i)) / (2 * h * l), c.sx(i), 1e-7);
      EXPECT_NEAR((p.sx(i) - m.sx(i)) / (2 * h * l), c.sxx(i), 1e-7);
    }
  }
}

TEST(MassMatrix, SymmetricPositiveAndSumsToTotalMass) {
  const double mpl = 1273.0 * 1.2566e-5, l = 100.0 / 6;
  const Matrix4d m = scalarMassMatrix(mpl, ElementQuadrature::make(5, l));
  EXPECT_LT((m - m.transpose()).norm(), 1e-15);
  EXPECT_GT(m.eigenvalues().real().minCoeff(), 0.0);
  // Translational (position-position) part sums to the element mass (5.18).
  EXPECT_NEAR(m(0, 0) + m(0, 2) + m(2, 0) + m(2, 2), mpl * l, 1e-12);
  // Closed form of the cubic Hermite consistent mass: rho A l / 420 * 156.
  EXPECT_NEAR(m(0, 0), mpl * l * 156.0 / 420.0, 1e-12);
  EXPECT_NEAR(m(0, 1), mpl * l * 22.0 * l / 420.0, 1e-12);
}

namespace {
Matrix34d randomElement(std::mt19937& rng, double l) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Matrix34d E;
  E.col(0) << u(rng), u(rng), u(rng);
  E.col(1) << 1.0 + u(rng), u(rng), u(rng);
  E.col(2) << l + u(rng), u(rng) * 3, u(rng) * 3;
  E.col(3) << 1.0 + u(rng), u(rng), u(rng);
  return E;
}
}  // namespace

TEST(ElasticForce, GradientOfStrainEnergyMatchesFiniteDifferences) {
  std::mt19937 rng(42);
  const double l = 100.0 / 6;
  const auto q5 = ElementQuadrature::make(5, l), q3 = ElementQuadrature::make(3, l);
  const double EA = 0.16e9 * 1.2566e-5, EI = 0.16e9 * 6e-9;
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix34d E = randomElement(rng, l);
    for (int part = 0; part < 2; ++part) {  // axial only, bending only
      const double ea = part == 0 ? EA : 0.0, ei = part == 1 ? EI : 0.0;
      Matrix34d Q = Matrix34d::Zero();
      addElasticForce(E, nullptr, ea, ei, 0.0, q5, q3, &Q);
      for (int i = 0; i < 12; ++i) {
        Matrix34d Ep = E, Em = E;
        const double h = 1e-6;
        Ep(i) += h;
        Em(i) -= h;
        const double fd =
            (elasticEnergy(Ep, ea, ei, q5, q3) - elasticEnergy(Em, ea, ei, q5, q3)) / (2 * h);
        EXPECT_NEAR(Q(i), fd, 1e-6 * (1.0 + std::abs(fd)))
            << "trial " << trial << " part " << part << " coord " << i;
      }
    }
  }
}

TEST(ElasticForce, StraightUnstretchedBeamIsForceFree) {
  const double l = 10.0;
  const auto q5 = ElementQuadrature::make(5, l), q3 = ElementQuadrature::make(3, l);
  Matrix34d E;
  const Eigen::Vector3d t = Eigen::Vector3d(1, 2, -0.5).normalized();
  E << Eigen::Vector3d(1, 2, 3), t, Eigen::Vector3d(1, 2, 3) + l * t, t;
  Matrix34d Q = Matrix34d::Zero();
  addElasticForce(E, nullptr, 2000.0, 1.0, 0.0, q5, q3, &Q);
  EXPECT_LT(Q.norm(), 1e-9);  // round-off on EA = 2000 N
  EXPECT_NEAR(elasticEnergy(E, 2000.0, 1.0, q5, q3), 0.0, 1e-15);
}

TEST(Curvature, CircleArc) {
  // Hermite interpolation of a 30 degree arc of a circle of radius R: curvature close to 1/R
  // (the cubic is not an exact circle; the error shrinks with the arc angle).
  const double R = 5.0, th = M_PI / 6, l = R * th;
  Matrix34d E;
  E << Eigen::Vector3d(R, 0, 0), Eigen::Vector3d(0, 1, 0),
      Eigen::Vector3d(R * std::cos(th), R * std::sin(th), 0),
      Eigen::Vector3d(-std::sin(th), std::cos(th), 0);
  for (double xi : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const ShapeValues v = shapeFunctions(xi, l);
    EXPECT_NEAR(curvature(E * v.sx, E * v.sxx), 1.0 / R, 0.03 / R) << xi;
  }
  EXPECT_NEAR(curvature(Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 1, 0)), 2.0 / 8.0,
              1e-15);  // |a x b| / |a|^3
}
