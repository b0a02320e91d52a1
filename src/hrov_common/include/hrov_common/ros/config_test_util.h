// Helpers for the packages' config_files_test gtests (issue 16: every shipped YAML loaded
// through its nodelet's reader). Header-only, test code only.
#pragma once

#include <dirent.h>

#include <algorithm>
#include <string>
#include <vector>

namespace hrov {
namespace cfgtest {

// The problems of a ParamLoader, one per line (for gtest messages).
inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

// Some entry of v contains a (and b, when given).
inline bool anyContains(const std::vector<std::string>& v, const std::string& a,
                        const std::string& b = "") {
  for (const auto& x : v)
    if (x.find(a) != std::string::npos && x.find(b) != std::string::npos) return true;
  return false;
}

// The *.yaml file names in dir, sorted (empty when dir cannot be read).
inline std::vector<std::string> yamlFilesIn(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (const dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > 5 && n.compare(n.size() - 5, 5, ".yaml") == 0) out.push_back(n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace cfgtest
}  // namespace hrov
