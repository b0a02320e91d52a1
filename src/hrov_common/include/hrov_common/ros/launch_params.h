// The private parameters a launch file gives one node, without a master (roslaunch
// --dump-params), as the struct hrov::ParamLoader reads: for the config_files tests, so that a
// launch file setting a key no reader knows fails a test, not the vehicle at start-up.
// Header-only, for tests (runs a process).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "hrov_common/ros/param_loader.h"

namespace hrov {

// launch: "<package> <file.launch> [arg:=value ...]"; node: its full name ("/ardusub").
// Throws ParamError when roslaunch cannot resolve the file.
inline XmlRpc::XmlRpcValue launchParams(const std::string& launch, const std::string& node) {
  char path[] = "/tmp/hrov_launch_paramsXXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) throw ParamError("launchParams: cannot create a temporary file");
  ::close(fd);
  const std::string cmd = "roslaunch --dump-params " + launch + " > " + path + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::remove(path);
    throw ParamError("launchParams: '" + cmd + "' failed with status " + std::to_string(rc));
  }
  XmlRpc::XmlRpcValue all = ParamLoader::yamlFileToXmlRpc(path);
  std::remove(path);
  XmlRpc::XmlRpcValue out;
  if (all.getType() != XmlRpc::XmlRpcValue::TypeStruct) return out;
  const std::string prefix = node + "/";
  for (auto& kv : all) {
    if (kv.first.compare(0, prefix.size(), prefix) != 0) continue;
    std::stringstream rest(kv.first.substr(prefix.size()));
    std::string part, next;
    XmlRpc::XmlRpcValue* cur = &out;
    std::getline(rest, part, '/');
    while (std::getline(rest, next, '/')) {
      cur = &(*cur)[part];
      part = next;
    }
    (*cur)[part] = kv.second;
  }
  return out;
}

}  // namespace hrov
