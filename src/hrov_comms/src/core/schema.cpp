#include "hrov_comms/schema.h"
#include "hrov_comms/shipped_file.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/crypto.h"

#ifndef HROV_COMMS_SOURCE_DIR
#define HROV_COMMS_SOURCE_DIR ""
#endif
#ifndef HROV_COMMS_INSTALL_SHARE_DIR
#define HROV_COMMS_INSTALL_SHARE_DIR ""
#endif

namespace hrov_comms {

const char* directionName(Direction d) {
  return d == Direction::kOperatorToVehicle ? "operator_to_vehicle" : "vehicle_to_operator";
}

Direction parseDirection(const std::string& name) {
  if (name == "operator_to_vehicle") return Direction::kOperatorToVehicle;
  if (name == "vehicle_to_operator") return Direction::kVehicleToOperator;
  throw std::invalid_argument("direction '" + name +
                              "' is neither operator_to_vehicle nor vehicle_to_operator");
}

uint64_t PayloadSpec::maxDataBits() const {
  const uint64_t max_len = (uint64_t{1} << length_bits) - 1;
  return unit == PayloadUnit::kBytes ? max_len * 8 : max_len;
}

int GroupSpec::fixedBits() const {
  int b = 0;
  for (const auto& f : fields) b += f.bits;
  if (has_payload) b += payload.length_bits;
  return b;
}

int GroupSpec::findField(const std::string& field) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == field) return static_cast<int>(i);
  return -1;
}

size_t GroupSpec::fieldIndex(const std::string& field) const {
  const int i = findField(field);
  if (i < 0) throw std::invalid_argument("group '" + name + "' has no field '" + field + "'");
  return static_cast<size_t>(i);
}

int DirectionSchema::findGroup(const std::string& g) const {
  for (size_t i = 0; i < groups.size(); ++i)
    if (groups[i].name == g) return static_cast<int>(i);
  return -1;
}

size_t DirectionSchema::groupIndex(const std::string& g) const {
  const int i = findGroup(g);
  if (i < 0) {
    throw std::invalid_argument(std::string(directionName(direction)) + " has no group '" + g +
                                "'");
  }
  return static_cast<size_t>(i);
}

namespace {

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& where) {
  if (!map.IsMap()) throw SchemaError(where + ": expected a mapping");
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) throw SchemaError(where + ": unknown key '" + k + "'");
  }
}

double getDouble(const YAML::Node& map, const std::string& key, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n) throw SchemaError(where + ": missing key '" + key + "'");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw SchemaError(where + "." + key + ": not a number");
  }
  if (!std::isfinite(v)) throw SchemaError(where + "." + key + ": not finite");
  return v;
}

bool getBool(const YAML::Node& map, const std::string& key, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n) return false;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw SchemaError(where + "." + key + ": not a boolean");
  }
}

std::string getName(const YAML::Node& map, const std::string& key, const std::string& where) {
  const YAML::Node n = map[key];
  if (!n || !n.IsScalar()) throw SchemaError(where + ": missing or non-scalar key '" + key + "'");
  const std::string s = n.as<std::string>();
  if (s.empty()) throw SchemaError(where + "." + key + ": empty");
  for (char c : s) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
      throw SchemaError(where + "." + key + ": '" + s + "' is not snake_case [a-z0-9_]");
    }
  }
  return s;
}

FieldSpec parseField(const YAML::Node& n, const std::string& where) {
  checkKeys(n, {"name", "lower", "upper", "resolution", "wrap"}, where);
  FieldSpec f;
  f.name = getName(n, "name", where);
  const std::string w = where + "(" + f.name + ")";
  f.lower = getDouble(n, "lower", w);
  f.upper = getDouble(n, "upper", w);
  f.resolution = getDouble(n, "resolution", w);
  f.wrap = getBool(n, "wrap", w);
  if (f.resolution <= 0) throw SchemaError(w + ".resolution: must be > 0");
  if (f.upper < f.lower) throw SchemaError(w + ".upper: below lower");
  if (f.wrap && f.upper == f.lower) throw SchemaError(w + ".wrap: needs upper > lower");
  const double ratio = (f.upper - f.lower) / f.resolution;
  if (ratio > 4.0e18) throw SchemaError(w + ".resolution: too fine (more than 2^62 steps)");
  const double steps = std::round(ratio);
  // A range that is not a whole number of steps would make `upper` unreachable.
  if (std::fabs(steps - ratio) > 1e-6 * std::max(1.0, steps) && std::fabs(steps - ratio) > 1e-3) {
    throw SchemaError(w + ".resolution: (upper - lower) is not a multiple of the resolution");
  }
  f.steps = static_cast<uint64_t>(steps);
  f.bits = bitsForValues(f.steps + 1);  // Thesis section 4.3 / Table A.2 "Bits Per Message"
  return f;
}

GroupSpec parseGroup(const YAML::Node& n, const std::string& where) {
  checkKeys(n, {"group", "fields", "payload"}, where);
  GroupSpec g;
  g.name = getName(n, "group", where);
  const std::string w = where + "(" + g.name + ")";
  if (const YAML::Node fs = n["fields"]) {
    if (!fs.IsSequence()) throw SchemaError(w + ".fields: expected a list");
    std::set<std::string> seen;
    for (size_t i = 0; i < fs.size(); ++i) {
      FieldSpec f = parseField(fs[i], w + ".fields[" + std::to_string(i) + "]");
      if (!seen.insert(f.name).second)
        throw SchemaError(w + ".fields: duplicate field '" + f.name + "'");
      g.fields.push_back(f);
    }
  }
  if (const YAML::Node p = n["payload"]) {
    const std::string pw = w + ".payload";
    checkKeys(p, {"unit", "length_bits", "ascii", "codebook"}, pw);
    g.has_payload = true;
    const YAML::Node u = p["unit"];
    if (!u) throw SchemaError(pw + ": missing key 'unit'");
    const std::string us = u.as<std::string>();
    if (us == "bits")
      g.payload.unit = PayloadUnit::kBits;
    else if (us == "bytes")
      g.payload.unit = PayloadUnit::kBytes;
    else
      throw SchemaError(pw + ".unit: '" + us + "' is neither bits nor bytes");
    const double lb = getDouble(p, "length_bits", pw);
    if (lb != std::floor(lb) || lb < 1 || lb > 32)
      throw SchemaError(pw + ".length_bits: integer 1..32 required");
    g.payload.length_bits = static_cast<int>(lb);
    g.payload.ascii = getBool(p, "ascii", pw);
    g.payload.codebook = getBool(p, "codebook", pw);
    if (g.payload.ascii && g.payload.unit != PayloadUnit::kBytes) {
      throw SchemaError(pw + ".ascii: requires unit bytes");
    }
  }
  if (g.fields.empty() && !g.has_payload) throw SchemaError(w + ": needs 'fields' or 'payload'");
  return g;
}

DirectionSchema parseDirectionNode(const YAML::Node& root, Direction d) {
  const std::string key = directionName(d);
  const YAML::Node n = root[key];
  if (!n) throw SchemaError("missing key '" + key + "'");
  if (!n.IsSequence() || n.size() == 0)
    throw SchemaError(key + ": expected a non-empty list of groups");
  if (n.size() > 64) throw SchemaError(key + ": more than 64 groups");
  DirectionSchema ds;
  ds.direction = d;
  std::set<std::string> seen;
  for (size_t i = 0; i < n.size(); ++i) {
    GroupSpec g = parseGroup(n[i], key + "[" + std::to_string(i) + "]");
    if (!seen.insert(g.name).second) throw SchemaError(key + ": duplicate group '" + g.name + "'");
    ds.groups.push_back(g);
  }
  return ds;
}

std::string canonicalText(const DirectionSchema& ds) {
  std::ostringstream o;
  char buf[128];
  o << directionName(ds.direction) << "\n";
  for (const auto& g : ds.groups) {
    o << " group " << g.name << "\n";
    for (const auto& f : g.fields) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %d", f.lower, f.upper, f.resolution,
                    f.wrap ? 1 : 0);
      o << "  field " << f.name << " " << buf << "\n";
    }
    if (g.has_payload) {
      o << "  payload " << (g.payload.unit == PayloadUnit::kBits ? "bits" : "bytes") << " "
        << g.payload.length_bits << " " << g.payload.ascii << " " << g.payload.codebook << "\n";
    }
  }
  return o.str();
}

}  // namespace

Schema Schema::fromYaml(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SchemaError("schema " + origin + ": YAML syntax error: " + e.what());
  }
  Schema s;
  try {
    checkKeys(root, {"schema_version", "operator_to_vehicle", "vehicle_to_operator"}, "top level");
    const double v = getDouble(root, "schema_version", "top level");
    if (v != 1) throw SchemaError("schema_version: only version 1 is supported");
    s.version_ = 1;
    s.op_to_veh_ = parseDirectionNode(root, Direction::kOperatorToVehicle);
    s.veh_to_op_ = parseDirectionNode(root, Direction::kVehicleToOperator);
  } catch (const SchemaError& e) {
    throw SchemaError("schema " + origin + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw SchemaError("schema " + origin + ": " + e.what());
  }
  s.canonical_ =
      "hrov_comms schema v1\n" + canonicalText(s.op_to_veh_) + canonicalText(s.veh_to_op_);
  const auto h = sha256(reinterpret_cast<const uint8_t*>(s.canonical_.data()), s.canonical_.size());
  s.hash_ = (uint32_t{h[0]} << 24) | (uint32_t{h[1]} << 16) | (uint32_t{h[2]} << 8) | h[3];
  return s;
}

Schema Schema::loadFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw SchemaError("schema " + path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  return fromYaml(ss.str(), path);
}

std::string defaultSchemaPath(const std::string& /*argv0*/) {
  return findShippedConfig("schema.yaml", "HROV_COMMS_SCHEMA", "--schema");
}

}  // namespace hrov_comms
