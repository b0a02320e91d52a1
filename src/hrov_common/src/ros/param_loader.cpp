// hrov::ParamLoader (see the header).
#include "hrov_common/ros/param_loader.h"

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "hrov_common/limits.h"

namespace hrov {
namespace {

std::string typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "a number";
    case XmlRpc::XmlRpcValue::TypeString:
      return "a string";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a group";
    default:
      return "an unsupported value";
  }
}

bool isNumber(const XmlRpc::XmlRpcValue& v) {
  return v.getType() == XmlRpc::XmlRpcValue::TypeInt ||
         v.getType() == XmlRpc::XmlRpcValue::TypeDouble;
}
double toDouble(XmlRpc::XmlRpcValue v) {  // by value: the XmlRpc accessors are not const
  return v.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(v))
                                                     : static_cast<double>(v);
}

void leaves(const XmlRpc::XmlRpcValue& v, const std::string& prefix,
            std::vector<std::string>* out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeStruct && v.size() > 0) {
    for (auto it = v.begin(); it != v.end(); ++it)
      leaves(it->second, prefix.empty() ? it->first : prefix + "/" + it->first, out);
  } else if (!prefix.empty()) {
    out->push_back(prefix);
  }
}

XmlRpc::XmlRpcValue fromYaml(const YAML::Node& n, const std::string& where) {
  XmlRpc::XmlRpcValue v;
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      std::set<std::string> seen;
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        if (!seen.insert(k).second) throw ParamError(where + ": duplicate key '" + k + "'");
        v[k] = fromYaml(kv.second, where + "/" + k);
      }
      return v;  // an empty mapping stays invalid: no parameters
    }
    case YAML::NodeType::Sequence: {
      v.setSize(static_cast<int>(n.size()));
      for (size_t i = 0; i < n.size(); ++i)
        v[static_cast<int>(i)] = fromYaml(n[i], where + "[" + std::to_string(i) + "]");
      return v;
    }
    case YAML::NodeType::Scalar: {
      const std::string s = n.Scalar();
      if (n.Tag() == "!") return XmlRpc::XmlRpcValue(s);  // quoted: a string
      bool b;
      if (YAML::convert<bool>::decode(n, b) && s != "y" && s != "n" && s != "Y" && s != "N")
        return XmlRpc::XmlRpcValue(b);
      try {
        size_t used = 0;
        const long long i = std::stoll(s, &used, 0);
        if (used == s.size() && i >= INT32_MIN && i <= INT32_MAX)
          return XmlRpc::XmlRpcValue(static_cast<int>(i));
      } catch (const std::exception&) {
      }
      double d;
      if (YAML::convert<double>::decode(n, d)) return XmlRpc::XmlRpcValue(d);
      return XmlRpc::XmlRpcValue(s);
    }
    case YAML::NodeType::Null:
      throw ParamError(where + ": empty value");
    default:
      throw ParamError(where + ": unsupported YAML node");
  }
}

}  // namespace

ParamLoader::ParamLoader(const ros::NodeHandle& pnh, std::string owner) : owner_(std::move(owner)) {
  ns_ = pnh.getNamespace() + "/";
  XmlRpc::XmlRpcValue all;
  if (pnh.getParam(pnh.getNamespace(), all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct)
    root_ = all;
}

ParamLoader::ParamLoader(XmlRpc::XmlRpcValue params, std::string owner, std::string ns)
    : root_(std::move(params)), owner_(std::move(owner)), ns_(std::move(ns)) {
  if (root_.getType() != XmlRpc::XmlRpcValue::TypeStruct && root_.valid())
    errors_.push_back(ns_ + ": expected a group of parameters, got " + typeName(root_));
}

const XmlRpc::XmlRpcValue* ParamLoader::find(const std::string& key) const {
  if (root_.getType() != XmlRpc::XmlRpcValue::TypeStruct) return nullptr;
  const XmlRpc::XmlRpcValue* cur = &root_;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (cur->getType() != XmlRpc::XmlRpcValue::TypeStruct || !cur->hasMember(part)) return nullptr;
    cur = &(*const_cast<XmlRpc::XmlRpcValue*>(cur))[part];
  }
  return cur;
}

bool ParamLoader::has(const std::string& key) const { return find(key) != nullptr; }

void ParamLoader::markKnown(const std::string& key) { known_.insert(key); }

bool ParamLoader::isKnown(const std::string& leaf) const {
  for (const auto& k : known_)
    if (leaf == k ||
        (leaf.size() > k.size() && leaf.compare(0, k.size(), k) == 0 && leaf[k.size()] == '/'))
      return true;
  return false;
}

double ParamLoader::number(const std::string& key, double def, double lo, double hi,
                           const std::string& unit, bool lo_open) {
  markKnown(key);
  double v = def;
  if (const auto* x = find(key)) {
    if (!isNumber(*x)) {
      errors_.push_back(name(key) + ": expected a number, got " + typeName(*x));
      return def;
    }
    v = toDouble(*x);
  }
  const std::string e = limits::rangeError(name(key), v, lo, hi, unit, lo_open);
  if (!e.empty()) {
    errors_.push_back(e);
    return def;
  }
  return v;
}

int ParamLoader::integer(const std::string& key, int def, int lo, int hi) {
  markKnown(key);
  int v = def;
  if (const auto* x = find(key)) {
    if (x->getType() != XmlRpc::XmlRpcValue::TypeInt) {
      errors_.push_back(name(key) + ": expected an integer, got " + typeName(*x));
      return def;
    }
    v = static_cast<int>(*const_cast<XmlRpc::XmlRpcValue*>(x));
  }
  if (v < lo || v > hi) {
    errors_.push_back(name(key) + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "]");
    return def;
  }
  return v;
}

bool ParamLoader::flag(const std::string& key, bool def) {
  markKnown(key);
  const auto* x = find(key);
  if (!x) return def;
  if (x->getType() != XmlRpc::XmlRpcValue::TypeBoolean) {
    errors_.push_back(name(key) + ": expected true or false, got " + typeName(*x));
    return def;
  }
  return static_cast<bool>(*const_cast<XmlRpc::XmlRpcValue*>(x));
}

std::string ParamLoader::text(const std::string& key, const std::string& def) {
  markKnown(key);
  const auto* x = find(key);
  if (!x) return def;
  if (x->getType() != XmlRpc::XmlRpcValue::TypeString) {
    errors_.push_back(name(key) + ": expected a string, got " + typeName(*x));
    return def;
  }
  return static_cast<std::string>(*const_cast<XmlRpc::XmlRpcValue*>(x));
}

std::string ParamLoader::choice(const std::string& key, const std::string& def,
                                const std::vector<std::string>& allowed) {
  const std::string v = text(key, def);
  for (const auto& a : allowed)
    if (v == a) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  errors_.push_back(name(key) + " = '" + v + "' is not one of {" + list + "}");
  return def;
}

std::vector<double> ParamLoader::numbers(const std::string& key, const std::vector<double>& def,
                                         double lo, double hi, size_t min_size, size_t max_size,
                                         const std::string& unit) {
  markKnown(key);
  std::vector<double> out = def;
  if (const auto* x = find(key)) {
    if (x->getType() != XmlRpc::XmlRpcValue::TypeArray) {
      errors_.push_back(name(key) + ": expected a list of numbers, got " + typeName(*x));
      return def;
    }
    out.clear();
    auto& arr = *const_cast<XmlRpc::XmlRpcValue*>(x);
    for (int i = 0; i < arr.size(); ++i) {
      if (!isNumber(arr[i])) {
        errors_.push_back(name(key) + "[" + std::to_string(i) + "]: expected a number, got " +
                          typeName(arr[i]));
        return def;
      }
      out.push_back(toDouble(arr[i]));
    }
  }
  if (out.size() < min_size || out.size() > max_size) {
    errors_.push_back(name(key) + " has " + std::to_string(out.size()) + " elements, expected " +
                      (min_size == max_size
                           ? std::to_string(min_size)
                           : std::to_string(min_size) + " to " + std::to_string(max_size)));
    return def;
  }
  for (size_t i = 0; i < out.size(); ++i) {
    const std::string e =
        limits::rangeError(name(key) + "[" + std::to_string(i) + "]", out[i], lo, hi, unit);
    if (!e.empty()) {
      errors_.push_back(e);
      return def;
    }
  }
  return out;
}

std::vector<std::string> ParamLoader::texts(const std::string& key,
                                            const std::vector<std::string>& def) {
  markKnown(key);
  const auto* x = find(key);
  if (!x) return def;
  if (x->getType() != XmlRpc::XmlRpcValue::TypeArray) {
    errors_.push_back(name(key) + ": expected a list of strings, got " + typeName(*x));
    return def;
  }
  std::vector<std::string> out;
  auto& arr = *const_cast<XmlRpc::XmlRpcValue*>(x);
  for (int i = 0; i < arr.size(); ++i) {
    if (arr[i].getType() != XmlRpc::XmlRpcValue::TypeString) {
      errors_.push_back(name(key) + "[" + std::to_string(i) + "]: expected a string, got " +
                        typeName(arr[i]));
      return def;
    }
    out.push_back(static_cast<std::string>(arr[i]));
  }
  return out;
}

XmlRpc::XmlRpcValue ParamLoader::subtree(const std::string& key) {
  markKnown(key);
  const auto* x = find(key);
  return x ? *x : XmlRpc::XmlRpcValue();
}

void ParamLoader::allow(const std::string& key) { markKnown(key); }

void ParamLoader::fail(const std::string& message) { errors_.push_back(message); }

std::vector<std::string> ParamLoader::problems() const {
  std::vector<std::string> out = errors_;
  std::vector<std::string> all;
  leaves(root_, "", &all);
  std::vector<std::string> unknown;
  for (const auto& l : all)
    if (!isKnown(l)) unknown.push_back(l);
  if (!unknown.empty()) {
    std::vector<std::string> known(known_.begin(), known_.end());
    std::string k;
    for (const auto& s : known) k += (k.empty() ? "" : ", ") + s;
    for (const auto& u : unknown)
      out.push_back("unknown parameter " + name(u) + " (known: " + k + ")");
  }
  return out;
}

void ParamLoader::finish() const {
  const auto p = problems();
  if (p.empty()) return;
  std::ostringstream os;
  os << owner_ << ": " << p.size() << " parameter problem" << (p.size() > 1 ? "s" : "") << ":";
  const size_t shown = std::min<size_t>(p.size(), static_cast<size_t>(limits::kMaxReportedErrors));
  for (size_t i = 0; i < shown; ++i) os << "\n  " << p[i];
  if (shown < p.size()) os << "\n  ... and " << (p.size() - shown) << " more";
  throw ParamError(os.str());
}

XmlRpc::XmlRpcValue ParamLoader::yamlFileToXmlRpc(const std::string& path) {
  std::string text;
  const std::string why = limits::readFileBounded(path, limits::kMaxInputFileBytes, &text);
  if (!why.empty()) throw ParamError(path + " " + why);
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (n.IsNull()) return XmlRpc::XmlRpcValue();  // an empty file: no parameters
  if (!n.IsMap()) throw ParamError(path + ": expected a mapping of parameters at the top level");
  return fromYaml(n, path);
}

}  // namespace hrov
