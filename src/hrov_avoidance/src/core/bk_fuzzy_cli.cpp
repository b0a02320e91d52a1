#include "hrov_avoidance/bk_fuzzy_cli.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hrov_avoidance/bk_fuzzy.h"
#include "hrov_avoidance/params.h"
#include "hrov_avoidance/yaw_rate_laws.h"

namespace hrov_avoidance {

namespace {

const char* kUsage =
    "usage: bk_fuzzy --safety x1,...,x9 --remoteness y1,...,y9 [--target-section N] [--exact]\n"
    "                [--json]\n"
    "\n"
    "Runs the BK-product fuzzy relation method of thesis section 6.3.1 on one level per\n"
    "section S1 (left/port) .. S9 (right/starboard):\n"
    "  --safety          Table 6.1 levels x: 1 very safe, 2 safe, 3 risky, 4 very risky\n"
    "  --remoteness      Table 6.2 levels y: 1 very far, 2 far, 3 close, 4 very close\n"
    "  --target-section  section containing the target (tie-break); default: the section\n"
    "                    with the highest remoteness level (nearest the centre if several)\n"
    "  --exact           exact memberships (default: rounded to 3 decimals as in (6.10),\n"
    "                    which reproduces the thesis's alpha = 0.986)\n"
    "  --json            one JSON object {R, T, alpha, section, yaw_rate_deg_s}; R has one\n"
    "                    row per section [mu_r(y), mu_s(x)] (the thesis prints R^T, 6.10)\n"
    "Prints R (6.10), T = R <| R^T (6.11), alpha (6.12, read as max_k min_i T_ik),\n"
    "T_alpha (6.13), the chosen section (1-based) and its yaw-rate reference (6.15).\n"
    "Exit status: 0 success, 2 bad arguments.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<int> parseList(const std::string& opt, const std::string& text) {
  std::vector<int> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    int x = 0;
    try {
      x = std::stoi(item, &used);
    } catch (const std::exception&) {
      throw UsageError(opt + ": '" + item + "' is not an integer");
    }
    if (used != item.size()) throw UsageError(opt + ": '" + item + "' is not an integer");
    v.push_back(x);
  }
  if (!text.empty() && text.back() == ',') throw UsageError(opt + ": trailing comma");
  return v;
}

template <typename M>
void printMatrix(std::ostream& os, const M& m, bool json) {
  if (json) os << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (json) {
      os << (i ? "," : "") << "[";
      for (Eigen::Index k = 0; k < m.cols(); ++k) os << (k ? "," : "") << m(i, k);
      os << "]";
    } else {
      os << "  S" << (i + 1);
      for (Eigen::Index k = 0; k < m.cols(); ++k) os << "  " << std::setw(5) << m(i, k);
      os << "\n";
    }
  }
  if (json) os << "]";
}

}  // namespace

int runBkFuzzyCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  std::vector<int> safety, remoteness;
  int target_section = 0;
  bool json = false, exact = false, have_s = false, have_r = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw UsageError(a + " needs a value");
        return argv[++i];
      };
      if (a == "--help" || a == "-h") {
        out << kUsage;
        return 0;
      } else if (a == "--exact") {
        exact = true;
      } else if (a == "--json") {
        json = true;
      } else if (a == "--safety") {
        safety = parseList(a, value());
        have_s = true;
      } else if (a == "--remoteness") {
        remoteness = parseList(a, value());
        have_r = true;
      } else if (a == "--target-section") {
        const auto v = parseList(a, value());
        if (v.size() != 1) throw UsageError("--target-section takes one integer");
        target_section = v[0];
      } else {
        throw UsageError("unknown argument '" + a + "'");
      }
    }
    if (!have_s || !have_r) throw UsageError("--safety and --remoteness are required");
    const AvoidanceParams p;
    const std::size_t n = static_cast<std::size_t>(p.sections);
    if (safety.size() != n || remoteness.size() != n) {
      std::ostringstream os;
      os << "need " << n << " comma-separated levels for each of --safety and --remoteness, got "
         << safety.size() << " and " << remoteness.size();
      throw UsageError(os.str());
    }
    BkResult r;
    try {
      const int target = target_section == 0 ? defaultTargetSection(remoteness) : target_section;
      r = bkFuzzy(safety, remoteness, target, target, exact ? -1 : p.bk_membership_decimals);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    const double rate = sectionYawRateDegS(r.section, p.bk_yaw_rate_deg_s);
    if (json) {
      std::ostringstream os;
      os << std::setprecision(12);
      os << "{\"R\":";
      printMatrix(os, r.R, true);
      os << ",\"T\":";
      printMatrix(os, r.T, true);
      os << ",\"alpha\":" << r.alpha << ",\"section\":" << r.section
         << ",\"yaw_rate_deg_s\":" << rate << "}\n";
      out << os.str();
    } else {
      std::ostringstream os;
      os << std::fixed << std::setprecision(3);
      os << "R = S x P (6.10), rows S1..S9, columns [mu_r remoteness, mu_s safety]:\n";
      printMatrix(os, r.R, false);
      os << "T = R <| R^T (6.11):\n";
      printMatrix(os, r.T, false);
      os << "alpha (6.12) = " << r.alpha << "  (" << std::setprecision(6) << r.alpha << ")\n";
      os << "T_alpha (6.13):\n";
      printMatrix(os, r.T_alpha, false);
      os << "favourable sections:";
      for (int s : r.favourable) os << " S" << s;
      os << "\nchosen section: S" << r.section << "\n";
      os << std::setprecision(1) << "yaw_rate_deg_s (6.15): " << rate << "\n";
      out << os.str();
    }
    return 0;
  } catch (const UsageError& e) {
    err << "bk_fuzzy: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
}

}  // namespace hrov_avoidance
