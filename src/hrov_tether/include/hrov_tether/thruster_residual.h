// A weakened thruster found without RPM feedback (issue 19): the residual between the motion
// the chapter 2 model predicts for the commanded thrust and the navigation. ROS-free, header-only.
//
// The residual is the disturbance wrench d of VehicleForceObserver (vehicle_force_observer.h):
// M nu_dot = tau(commanded RPM through the thruster lag and curve, eq. 2.22) - n(nu) + d, in
// surge, sway and yaw (the rows a horizontal thruster acts on; heave is left out). A thruster i
// that gives only (1 - a) of the thrust the model assumes adds d = -a b_i f_i, with b_i its column
// of the configuration matrix (eq. 2.21) and f_i its modelled force. Everything else the model
// leaves out adds to d as well: an unmeasured current (its drag changes with the speed over
// ground), the tether, model error. Over a sliding window the monitor fits, by weighted least
// squares (weights 1/sigma^2 per DOF, so newtons and newton-metres compare), every tested
// thruster's loss at once plus a constant c (what stays constant over the window: a steady
// current, a steady pull):
//   d_k = -sum_i a_i b_i f_i,k + c
// The joint fit matters: the thrusters' forces move together (they all follow the surge command),
// so a fit of one thruster at a time gives every thruster some loss (measured: 0.3-0.5 on the
// healthy ones next to 0.6 on the weakened one); the joint fit gives the others about 0. A
// common-mode disturbance (a pull that grows as the vehicle pushes against it, a drag the model
// under-estimates) fits as all a_i alike, which is not one thruster. Thruster i is suspected at an
// evaluation when a_i is the largest and within [min_loss, max_loss], every other |a_j| is at
// most max_other_loss, a_i is at least min_z of its standard error (white-noise formula, a
// relative measure: d is correlated from sample to sample), the fit explains at least
// min_explained of the window's residual variance about its mean, and the normal equations are
// well conditioned (min_condition); it is flagged after hold_s of consecutive suspicion.
// The constant c is what makes it need excitation: while the forces do not vary over the window
// (a straight leg at a steady speed) a weakened thruster cannot be told from a steady current, and
// nothing is flagged (min_excitation_n: the RMS variation of f_i over the window; the surge-only
// variation of a straight leg leaves one combination of the four unknown, a turn resolves it).
// Thresholds are ours (the thesis has none); measured in README "What the stack does when
// things break".
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_tether {

struct ThrusterResidualParams {
  double window_s = 20.0;      // s, (1, 600]
  double eval_period_s = 0.5;  // s, (0, window_s]
  double min_loss = 0.3;       // fraction of the thrust lost, [0.05, 1)
  double max_loss = 1.3;       // (min_loss, 3]: above, the fit is not a thruster's
  double min_excitation_n =
      1.0;                     // N, RMS variation of the thruster's force over the window, (0, 1e3]
  double min_explained = 0.5;  // of the window's residual variance, (0, 1]
  double max_other_loss = 0.15;  // the other thrusters' |a_j|, [0, min_loss]
  double min_z = 5.0;            // a_i over its standard error, [0, 1e3]
  double min_condition = 1e-3;   // smallest / largest eigenvalue of the normal equations, (0, 1)
  double hold_s = 2.0;           // s, [0, window_s]
  Eigen::Vector3d sigma{2.0, 2.0, 0.5};  // N, N, N m: weights of surge, sway, yaw, (0, 1e3]

  // Empty when valid, else the first bad field with its value and bound.
  std::string check() const {
    auto bad = [](const char* k, double v, const char* bound) {
      return std::string(k) + " = " + std::to_string(v) + " outside " + bound;
    };
    if (!(window_s > 1 && window_s <= 600)) return bad("window_s", window_s, "(1, 600] s");
    if (!(eval_period_s > 0 && eval_period_s <= window_s))
      return bad("eval_period_s", eval_period_s, "(0, window_s] s");
    if (!(min_loss >= 0.05 && min_loss < 1)) return bad("min_loss", min_loss, "[0.05, 1)");
    if (!(max_loss > min_loss && max_loss <= 3)) return bad("max_loss", max_loss, "(min_loss, 3]");
    if (!(min_excitation_n > 0 && min_excitation_n <= 1e3))
      return bad("min_excitation_n", min_excitation_n, "(0, 1000] N");
    if (!(min_explained > 0 && min_explained <= 1))
      return bad("min_explained", min_explained, "(0, 1]");
    if (!(max_other_loss >= 0 && max_other_loss <= min_loss))
      return bad("max_other_loss", max_other_loss, "[0, min_loss]");
    if (!(min_z >= 0 && min_z <= 1e3)) return bad("min_z", min_z, "[0, 1000]");
    if (!(min_condition > 0 && min_condition < 1))
      return bad("min_condition", min_condition, "(0, 1)");
    if (!(hold_s >= 0 && hold_s <= window_s)) return bad("hold_s", hold_s, "[0, window_s] s");
    for (int k = 0; k < 3; ++k)
      if (!(sigma(k) > 0 && sigma(k) <= 1e3)) return bad("sigma", sigma(k), "(0, 1000]");
    return "";
  }
};

class ThrusterResidualMonitor {
 public:
  // columns: the 6 x n configuration matrix (eq. 2.21; rows X, Y, Z, K, M, N). Only thrusters with
  // a surge, sway or yaw component are tested. Throws std::invalid_argument naming a bad field.
  ThrusterResidualMonitor(const Eigen::MatrixXd& columns, const ThrusterResidualParams& p) : p_(p) {
    const std::string e = p.check();
    if (!e.empty()) throw std::invalid_argument("thruster residual: " + e);
    if (columns.rows() != 6 || columns.cols() < 1)
      throw std::invalid_argument("thruster residual: need a 6 x n matrix");
    b_.resize(3, columns.cols());
    b_.row(0) = columns.row(0);
    b_.row(1) = columns.row(1);
    b_.row(2) = columns.row(5);
    for (int i = 0; i < b_.cols(); ++i) tested_.push_back(b_.col(i).norm() > 1e-6);
    flagged_.assign(static_cast<size_t>(b_.cols()), false);
    loss_.assign(static_cast<size_t>(b_.cols()), std::numeric_limits<double>::quiet_NaN());
    excitation_.assign(static_cast<size_t>(b_.cols()), 0.0);
  }

  size_t size() const { return static_cast<size_t>(b_.cols()); }
  bool tested(size_t i) const { return tested_.at(i); }
  bool flagged(size_t i) const { return flagged_.at(i); }
  // The last fit of a (fraction of the thrust lost) of thruster i; NaN before the first.
  double loss(size_t i) const { return loss_.at(i); }
  double explained() const { return explained_; }  // of the best thruster at the last evaluation
  double zScore() const { return ratio_; }         // its loss over its standard error
  int suspect() const { return suspect_; }         // -1: none at the last evaluation
  int best() const { return best_; }               // the best-fitting thruster, whatever the tests
  double excitation(size_t i) const { return excitation_.at(i); }  // RMS variation of its force, N

  // One sample: the disturbance estimate d = [X, Y, Z, N] and each thruster's modelled force (N)
  // over the same interval. Returns the thrusters flagged by this call (each once).
  std::vector<size_t> update(double t, const Eigen::Vector4d& d, const Eigen::VectorXd& force) {
    if (force.size() != b_.cols())
      throw std::invalid_argument("thruster residual: force vector of the wrong size");
    if (!d.allFinite() || !force.allFinite() || !std::isfinite(t)) return {};
    if (!samples_.empty() && t <= samples_.back().t)
      samples_.clear();  // time went back: start again
    samples_.push_back({t, Eigen::Vector3d(d(0), d(1), d(3)), force});
    while (samples_.front().t < t - p_.window_s) samples_.pop_front();
    if (t - samples_.front().t < 0.9 * p_.window_s || t < next_eval_) return {};
    next_eval_ = t + p_.eval_period_s;
    return evaluate(t);
  }

 private:
  struct Sample {
    double t;
    Eigen::Vector3d d;  // X, Y, N
    Eigen::VectorXd f;
  };

  std::vector<size_t> evaluate(double t) {
    const size_t n = samples_.size();
    const int m = static_cast<int>(b_.cols());
    const Eigen::Vector3d w = p_.sigma.cwiseInverse().cwiseAbs2();
    Eigen::Vector3d dm = Eigen::Vector3d::Zero();
    Eigen::VectorXd fm = Eigen::VectorXd::Zero(m);
    for (const Sample& s : samples_) {
      dm += s.d;
      fm += s.f;
    }
    dm /= static_cast<double>(n);
    fm /= static_cast<double>(n);
    // Tested thrusters only; about the window means (which absorb c).
    std::vector<int> idx;
    for (int i = 0; i < m; ++i)
      if (tested_[static_cast<size_t>(i)]) idx.push_back(i);
    const int q = static_cast<int>(idx.size());
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(q, q);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(q), fvar = Eigen::VectorXd::Zero(m);
    Eigen::MatrixXd R(3, q);
    double sdd = 0;
    for (const Sample& s : samples_) {
      const Eigen::Vector3d dd = s.d - dm;
      const Eigen::VectorXd df = s.f - fm;
      for (int j = 0; j < q; ++j)
        R.col(j) = b_.col(idx[static_cast<size_t>(j)]) * df(idx[static_cast<size_t>(j)]);
      const Eigen::MatrixXd WR = w.asDiagonal() * R;
      N += R.transpose() * WR;
      g += WR.transpose() * dd;
      sdd += dd.dot(w.cwiseProduct(dd));
      fvar += df.cwiseAbs2();
    }
    for (int i = 0; i < m; ++i)
      excitation_[static_cast<size_t>(i)] = std::sqrt(fvar(i) / static_cast<double>(n));
    best_ = -1;
    explained_ = 0;
    ratio_ = 0;
    bool ok = q > 0;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(q), se = Eigen::VectorXd::Zero(q);
    if (ok) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(N);
      const double lmax = es.eigenvalues().maxCoeff(), lmin = es.eigenvalues().minCoeff();
      ok = lmax > 0 && lmin / lmax >= p_.min_condition;
      if (ok) {
        const Eigen::MatrixXd Ninv = es.eigenvectors() *
                                     es.eigenvalues().cwiseInverse().asDiagonal() *
                                     es.eigenvectors().transpose();
        a = -Ninv * g;
        const double ssr = std::max(0.0, sdd - g.dot(Ninv * g));
        explained_ = sdd > 0 ? 1.0 - ssr / sdd : 0.0;
        const double dof = std::max(1.0, 3.0 * static_cast<double>(n) - q);
        se = (ssr / dof * Ninv.diagonal()).cwiseSqrt();
        for (int j = 0; j < q; ++j) loss_[static_cast<size_t>(idx[static_cast<size_t>(j)])] = a(j);
      }
    }
    int best = -1;
    if (ok) {
      int jb = 0;
      for (int j = 1; j < q; ++j)
        if (a(j) > a(jb)) jb = j;
      best = idx[static_cast<size_t>(jb)];
      best_ = best;
      double other = 0;
      for (int j = 0; j < q; ++j)
        if (j != jb) other = std::max(other, std::abs(a(j)));
      ratio_ = se(jb) > 0 ? a(jb) / se(jb) : 0.0;
      ok = a(jb) >= p_.min_loss && a(jb) <= p_.max_loss && other <= p_.max_other_loss &&
           ratio_ >= p_.min_z && explained_ >= p_.min_explained &&
           excitation_[static_cast<size_t>(best)] >= p_.min_excitation_n;
    }
    const int now = ok ? best : -1;
    if (now != suspect_) since_ = t;
    suspect_ = now;
    std::vector<size_t> out;
    if (suspect_ >= 0 && t - since_ >= p_.hold_s - 1e-9 &&
        !flagged_[static_cast<size_t>(suspect_)]) {
      flagged_[static_cast<size_t>(suspect_)] = true;
      out.push_back(static_cast<size_t>(suspect_));
    }
    return out;
  }

  ThrusterResidualParams p_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> b_;
  std::vector<bool> tested_, flagged_;
  std::vector<double> loss_, excitation_;
  std::deque<Sample> samples_;
  double next_eval_ = -std::numeric_limits<double>::infinity();
  double explained_ = 0, ratio_ = 0, since_ = 0;
  int suspect_ = -1, best_ = -1;
};

}  // namespace hrov_tether
