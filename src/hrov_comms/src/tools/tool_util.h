// Small helpers shared by the image codec tools.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hrov_common/limits.h"

namespace hrov_comms {
namespace tools {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Image and codebook files: refused above 64 MiB without reading them all.
inline std::vector<uint8_t> readFile(const std::string& path) {
  std::string bytes;
  const std::string e =
      hrov::limits::readFileBounded(path, hrov::limits::kMaxBulkFileBytes, &bytes);
  if (!e.empty()) throw std::runtime_error(path + " " + e);
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

inline void writeFile(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!f) throw std::runtime_error("error writing " + path);
}

inline double nowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline long parseInt(const std::string& s, const std::string& what, long lo, long hi) {
  size_t pos = 0;
  long v;
  try {
    v = std::stol(s, &pos);
  } catch (...) {
    throw UsageError(what + ": '" + s + "' is not an integer");
  }
  if (pos != s.size()) throw UsageError(what + ": '" + s + "' is not an integer");
  if (v < lo || v > hi)
    throw UsageError(what + ": " + s + " outside " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  return v;
}

inline double parseDouble(const std::string& s, const std::string& what) {
  size_t pos = 0;
  double v;
  try {
    v = std::stod(s, &pos);
  } catch (...) {
    throw UsageError(what + ": '" + s + "' is not a number");
  }
  if (pos != s.size()) throw UsageError(what + ": '" + s + "' is not a number");
  return v;
}

// Splits argv into positionals and --options (each option takes one value unless in `flags`).
struct Args {
  std::vector<std::string> pos;
  std::vector<std::pair<std::string, std::string>> opt;
  Args(int argc, char** argv, int first, const std::vector<std::string>& with_value,
       const std::vector<std::string>& flags = {}) {
    for (int i = first; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.rfind("--", 0) == 0) {
        if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
          opt.emplace_back(a, "");
        } else if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
          if (i + 1 >= argc) throw UsageError(a + " needs a value");
          opt.emplace_back(a, argv[++i]);
        } else {
          throw UsageError("unknown option " + a);
        }
      } else {
        pos.push_back(a);
      }
    }
  }
  bool has(const std::string& k) const {
    for (const auto& o : opt)
      if (o.first == k) return true;
    return false;
  }
  std::string get(const std::string& k, const std::string& def = "") const {
    std::string v = def;
    for (const auto& o : opt)
      if (o.first == k) v = o.second;
    return v;
  }
};

}  // namespace tools
}  // namespace hrov_comms
