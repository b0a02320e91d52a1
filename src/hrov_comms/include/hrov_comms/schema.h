// Field schema of the virtual tether: groups and fixed-length fields of thesis Appendix A
// (Table A.1 order, Tables A.2/A.3 limits), loaded from YAML (config/schema.yaml).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_comms {

enum class Direction : uint8_t { kOperatorToVehicle = 0, kVehicleToOperator = 1 };

// "operator_to_vehicle" / "vehicle_to_operator".
const char* directionName(Direction d);
// Inverse of directionName; throws std::invalid_argument naming the bad string.
Direction parseDirection(const std::string& name);

// Thrown for a malformed schema; the message names the YAML key at fault.
class SchemaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FieldSpec {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  double resolution = 1.0;
  bool wrap = false;   // full circle (angle): wrapped into [lower, upper) instead of clamped
  uint64_t steps = 0;  // round((upper - lower) / resolution); codes are 0..steps
  int bits = 1;        // max(1, ceil(log2(steps + 1)))   (thesis section 4.3, Table A.2)
};

enum class PayloadUnit : uint8_t { kBits, kBytes };

struct PayloadSpec {
  PayloadUnit unit = PayloadUnit::kBytes;
  int length_bits = 16;   // width of the length field (in `unit`)
  bool ascii = false;     // bytes must be 7-bit ASCII (mission file, Table A.1)
  bool codebook = false;  // data depends on the VQ codebook -> frame carries its id
  // Largest data size in bits the length field can express.
  uint64_t maxDataBits() const;
};

struct GroupSpec {
  std::string name;
  std::vector<FieldSpec> fields;
  bool has_payload = false;  // variable-length group (image, mission file)
  PayloadSpec payload;

  // Bits of the fixed part: sum of field bits (plus the length field if has_payload).
  int fixedBits() const;
  // Index of a field; throws std::invalid_argument naming group and field if absent.
  size_t fieldIndex(const std::string& field) const;
  // -1 if absent.
  int findField(const std::string& field) const;
};

struct DirectionSchema {
  Direction direction = Direction::kOperatorToVehicle;
  std::vector<GroupSpec> groups;  // Table A.1 order == header bitmask order

  size_t groupIndex(const std::string& group) const;  // throws std::invalid_argument
  int findGroup(const std::string& group) const;      // -1 if absent
  const GroupSpec& group(const std::string& name) const { return groups[groupIndex(name)]; }
};

class Schema {
 public:
  // Parses a YAML schema file / text. Throws SchemaError naming the bad key.
  static Schema loadFile(const std::string& path);
  static Schema fromYaml(const std::string& yaml_text, const std::string& origin = "<string>");

  const DirectionSchema& direction(Direction d) const {
    return d == Direction::kOperatorToVehicle ? op_to_veh_ : veh_to_op_;
  }
  // 32-bit identity of the schema (first 4 bytes of SHA-256 of a canonical text of every
  // group and field, independent of YAML formatting and comments). Sent in every frame.
  uint32_t hash() const { return hash_; }
  int version() const { return version_; }
  // The canonical text hashed by hash().
  const std::string& canonical() const { return canonical_; }

 private:
  DirectionSchema op_to_veh_;
  DirectionSchema veh_to_op_;
  int version_ = 1;
  std::string canonical_;
  uint32_t hash_ = 0;
};

// Where the shipped schema is looked for, first match wins:
//   1. $HROV_COMMS_SCHEMA (a file path),
//   2. <dir of the running executable>/../config/schema.yaml and the source-tree/installed
//      share path compiled in (HROV_COMMS_SHARE_DIR/config/schema.yaml).
// Throws std::runtime_error listing the places tried.
std::string defaultSchemaPath(const std::string& argv0 = "");

}  // namespace hrov_comms
