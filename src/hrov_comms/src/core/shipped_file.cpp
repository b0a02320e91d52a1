#include "hrov_comms/shipped_file.h"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace hrov_comms {

std::string findShippedConfig(const std::string& name, const char* env_var, const char* option) {
  auto exists = [](const std::string& p) { return !p.empty() && ::access(p.c_str(), R_OK) == 0; };
  if (const char* env = std::getenv(env_var); env && *env) {
    if (exists(env)) return env;
    throw std::runtime_error(std::string(env_var) + "=" + env + " is not readable");
  }
  std::vector<std::string> tried;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = 0;
    std::string dir(exe);
    dir = dir.substr(0, dir.rfind('/'));
    // installed: <prefix>/lib/hrov_comms/TOOL -> <prefix>/share/hrov_comms/config
    tried.push_back(dir + "/../../share/hrov_comms/config/" + name);
    tried.push_back(dir + "/../config/" + name);
  }
  tried.push_back(std::string(HROV_COMMS_INSTALL_SHARE_DIR) + "/config/" + name);
  tried.push_back(std::string(HROV_COMMS_SOURCE_DIR) + "/config/" + name);
  for (const auto& p : tried)
    if (exists(p)) return p;
  std::string msg =
      "shipped " + name + " not found; set " + env_var + " or pass " + option + ". Tried:";
  for (const auto& p : tried) msg += " " + p;
  throw std::runtime_error(msg);
}

}  // namespace hrov_comms
