#include "hrov_avoidance/bk_fuzzy.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hrov_avoidance {

double safetyMembership(double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("safetyMembership: x is not finite");
  return 1.0 - 1.0 / (1.0 + std::exp(5.0 - x));  // Thesis eq. (6.8)
}

double remotenessMembership(double y) {
  if (!std::isfinite(y)) throw std::invalid_argument("remotenessMembership: y is not finite");
  return 1.0 / (1.0 + std::exp(5.0 - y));  // Thesis eq. (6.9)
}

double lukasiewiczImplication(double a, double b) {
  return std::min(1.0, 1.0 - a + b);  // Lukasiewicz implication (section 6.3.1)
}

double roundDecimals(double v, int decimals) {
  if (decimals < 0) return v;
  if (decimals > 15) throw std::invalid_argument("roundDecimals: at most 15 decimals");
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

Eigen::MatrixXd triangleSubproduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.cols() != b.rows() || a.cols() == 0) {
    std::ostringstream os;
    os << "triangleSubproduct: inner dimensions must agree and be non-zero, got " << a.rows() << "x"
       << a.cols() << " and " << b.rows() << "x" << b.cols();
    throw std::invalid_argument(os.str());
  }
  const Eigen::Index n = a.cols();
  Eigen::MatrixXd t(a.rows(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index k = 0; k < b.cols(); ++k) {
      double sum = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) sum += lukasiewiczImplication(a(i, j), b(j, k));
      t(i, k) = sum / static_cast<double>(n);  // Thesis eq. (6.7), mean criterion
    }
  }
  return t;
}

std::vector<int> safetyLevels(const std::vector<bool>& occ) {
  if (occ.empty()) throw std::invalid_argument("safetyLevels: no sections given");
  const std::size_t n = occ.size();
  std::vector<int> x(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    // Table 6.1, read as documented in the header.
    if (occ[i]) {
      x[i] = 4;
      continue;
    }
    const bool left = i > 0 && occ[i - 1];
    const bool right = i + 1 < n && occ[i + 1];
    x[i] = (left && right) ? 3 : (left || right) ? 2 : 1;
  }
  return x;
}

std::vector<int> remotenessLevels(int count, int target_section) {
  if (count < 1) throw std::invalid_argument("remotenessLevels: count must be >= 1");
  if (target_section < 1 || target_section > count) {
    std::ostringstream os;
    os << "remotenessLevels: target section " << target_section << " outside 1.." << count;
    throw std::invalid_argument(os.str());
  }
  std::vector<int> y(count);
  for (int s = 1; s <= count; ++s) {
    const int dist = std::abs(s - target_section);
    y[s - 1] = dist >= 3 ? 1 : 4 - dist;  // Table 6.2, distance bands as documented
  }
  return y;
}

int selectSection(const std::vector<int>& fav, int target_section, double target_position,
                  int count) {
  if (fav.empty()) throw std::invalid_argument("selectSection: no favourable section");
  const double centre = 0.5 * (count + 1);
  int best = fav.front();
  auto key_less = [&](int a, int b) {
    const int da = std::abs(a - target_section), db = std::abs(b - target_section);
    if (da != db) return da < db;
    const double pa = std::fabs(a - target_position), pb = std::fabs(b - target_position);
    if (std::fabs(pa - pb) > 1e-12) return pa < pb;
    const double ca = std::fabs(a - centre), cb = std::fabs(b - centre);
    if (std::fabs(ca - cb) > 1e-12) return ca < cb;
    return a < b;
  };
  for (int s : fav) {
    if (s < 1 || s > count) throw std::invalid_argument("selectSection: section out of range");
    if (key_less(s, best)) best = s;
  }
  return best;
}

namespace {
void checkLevels(const std::vector<int>& v, const char* what) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 1 || v[i] > 4) {
      std::ostringstream os;
      os << "bkFuzzy: " << what << " level of S" << (i + 1) << " is " << v[i]
         << ", must be 1..4 (Tables 6.1/6.2)";
      throw std::invalid_argument(os.str());
    }
  }
}
}  // namespace

BkResult bkFuzzy(const std::vector<int>& safety, const std::vector<int>& remoteness,
                 int target_section, double target_position, int membership_decimals) {
  if (safety.empty() || safety.size() != remoteness.size()) {
    std::ostringstream os;
    os << "bkFuzzy: need one safety and one remoteness level per section, got " << safety.size()
       << " and " << remoteness.size();
    throw std::invalid_argument(os.str());
  }
  checkLevels(safety, "safety");
  checkLevels(remoteness, "remoteness");
  const int n = static_cast<int>(safety.size());
  if (target_section < 1 || target_section > n) {
    std::ostringstream os;
    os << "bkFuzzy: target section " << target_section << " outside 1.." << n;
    throw std::invalid_argument(os.str());
  }
  if (!std::isfinite(target_position))
    throw std::invalid_argument("bkFuzzy: target position is not finite");

  BkResult r;
  r.R.resize(n, 2);  // R = S x P (6.10): columns [remoteness, safety]
  for (int i = 0; i < n; ++i) {
    r.R(i, 0) = roundDecimals(remotenessMembership(remoteness[i]), membership_decimals);  // (6.9)
    r.R(i, 1) = roundDecimals(safetyMembership(safety[i]), membership_decimals);          // (6.8)
  }
  r.T = triangleSubproduct(r.R, r.R.transpose());  // (6.11)

  // Alpha cut, our reading of (6.12) (see bk_fuzzy.h): alpha = max_k min_i T_ik.
  r.alpha = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) r.alpha = std::max(r.alpha, r.T.col(k).minCoeff());
  constexpr double kTol = 1e-12;
  r.T_alpha.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) r.T_alpha(i, k) = r.T(i, k) < r.alpha - kTol ? 0 : 1;  // (6.13)
  for (int k = 0; k < n; ++k)
    if (r.T_alpha.col(k).minCoeff() == 1) r.favourable.push_back(k + 1);
  r.section = selectSection(r.favourable, target_section, target_position, n);
  return r;
}

int defaultTargetSection(const std::vector<int>& remoteness) {
  if (remoteness.empty()) throw std::invalid_argument("defaultTargetSection: no levels");
  std::vector<int> best;
  int top = std::numeric_limits<int>::min();
  for (std::size_t i = 0; i < remoteness.size(); ++i) {
    if (remoteness[i] > top) {
      top = remoteness[i];
      best.assign(1, static_cast<int>(i) + 1);
    } else if (remoteness[i] == top) {
      best.push_back(static_cast<int>(i) + 1);
    }
  }
  const int n = static_cast<int>(remoteness.size());
  const int centre = (n + 1) / 2;
  return selectSection(best, centre, centre, n);
}

}  // namespace hrov_avoidance
