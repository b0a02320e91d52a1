// One validating parameter loader for every nodelet (issue 16: "one parameter loader that
// validates and refuses unknown keys"). ROS layer (needs xmlrpcpp, no running master for the
// XmlRpc/YAML constructors, so the shipped configuration files can be loaded by gtests).
//
// Usage, in a nodelet's onInit():
//   hrov::ParamLoader p(getPrivateNodeHandle(), "hrov_fsm/FsmNodelet");
//   rate_ = p.number("rate_hz", 20.0, 0.1, 1000.0, "Hz");
//   name_ = p.text("vehicle_name", "hrov");
//   p.finish();   // throws hrov::ParamError naming every bad value and every unknown key
//
// Every read marks its key as known. finish() refuses any parameter under the private
// namespace that nothing read (a typo such as `rate_hzz` is an error, not a silent default),
// and reports each bad value with the field, its value and its bound (hrov::limits::rangeError).
// Nested keys are read as "group/key"; subtree("group") hands a whole group to a validator of
// its own (the tether, sonar and avoidance method files) and marks it known.
#pragma once

#include <xmlrpcpp/XmlRpcValue.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ros {
class NodeHandle;
}

namespace hrov {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamLoader {
 public:
  // All parameters under pnh's (private) namespace, read once from the parameter server.
  ParamLoader(const ros::NodeHandle& pnh, std::string owner);
  // From a struct of parameters (a YAML file read by yamlFileToXmlRpc, or a test's own).
  // ns is used in messages only ("~" by default).
  ParamLoader(XmlRpc::XmlRpcValue params, std::string owner, std::string ns = "~");

  // Scalars. A missing key gives the default (which is checked too); a present key of the
  // wrong type, or outside [lo, hi] ((lo, hi] with lo_open), is an error.
  double number(const std::string& key, double def, double lo, double hi,
                const std::string& unit = "", bool lo_open = false);
  int integer(const std::string& key, int def, int lo, int hi);
  bool flag(const std::string& key, bool def);
  std::string text(const std::string& key, const std::string& def);
  // A string from a fixed set.
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  // Lists. Sizes outside [min_size, max_size] and elements outside [lo, hi] are errors.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def, double lo,
                              double hi, size_t min_size = 0, size_t max_size = 1000000,
                              const std::string& unit = "");
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& def);

  bool has(const std::string& key) const;
  // The raw value of a group (or leaf) for a validator of its own; marks everything under it
  // known. An absent key gives an invalid XmlRpcValue.
  XmlRpc::XmlRpcValue subtree(const std::string& key);
  // Marks a key (or group) as known without reading it: a parameter that a launch file sets
  // for another reader (e.g. a nodelet manager's own settings).
  void allow(const std::string& key);
  // Records an error found by the caller's own cross-field checks ("a must be < b").
  void fail(const std::string& message);

  // Throws ParamError listing every error and every unknown key, or returns.
  void finish() const;
  // The errors so far plus the unknown keys (what finish() would throw), for tests.
  std::vector<std::string> problems() const;
  const std::string& owner() const { return owner_; }

  // Parses a YAML file (a mapping) into an XmlRpc struct: maps, sequences, bool, int, double,
  // string scalars. Duplicate keys and files over limits::kMaxInputFileBytes are refused.
  // Throws ParamError naming the file and the problem.
  static XmlRpc::XmlRpcValue yamlFileToXmlRpc(const std::string& path);

 private:
  const XmlRpc::XmlRpcValue* find(const std::string& key) const;
  std::string name(const std::string& key) const { return ns_ + key; }
  void markKnown(const std::string& key);
  bool isKnown(const std::string& leaf) const;

  XmlRpc::XmlRpcValue root_;
  std::string owner_, ns_;
  std::set<std::string> known_;
  std::vector<std::string> errors_;
};

}  // namespace hrov
