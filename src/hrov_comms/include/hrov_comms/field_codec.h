// Fixed-length field encoding (thesis section 4.3) and the message a frame carries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hrov_comms/schema.h"

namespace hrov_comms {

struct Quantized {
  uint64_t code = 0;     // 0..steps
  bool clamped = false;  // the value was outside [lower, upper] by more than resolution / 2
};

// Maps a value to its code, code = round((v - lower) / resolution) (thesis section 4.3).
// Wrapping fields (angles) are first wrapped into [lower, lower + period); the code of
// `upper` is folded onto 0 (the same angle). Other fields are clamped to [lower, upper]:
// never wrapped into a different value. Throws std::invalid_argument for NaN or +-inf.
Quantized quantize(const FieldSpec& f, double value);
// lower + code * resolution. Throws std::out_of_range if code > steps.
double dequantize(const FieldSpec& f, uint64_t code);
// dequantize(quantize(v)).
double quantizeValue(const FieldSpec& f, double value);
// Decimals needed to print values of this field exactly (from its resolution).
int fieldDecimals(const FieldSpec& f);

// Values of one group: one double per field (schema order) plus the variable data.
struct GroupValue {
  std::vector<double> fields;
  std::vector<bool> set;      // which fields were assigned
  std::vector<uint8_t> data;  // payload bytes, MSB first
  uint64_t data_bits = 0;     // payload length in bits (multiple of 8 for byte payloads)
};

// The content of one frame in one direction: a subset of the direction's groups.
// A present group must have all of its fields set before it is encoded.
class Message {
 public:
  explicit Message(const DirectionSchema& schema);

  const DirectionSchema& schema() const { return *schema_; }
  Direction direction() const { return schema_->direction; }

  // Sets a field (marks the group present). Throws std::invalid_argument for unknown
  // names or a non-finite value (NaN is refused here, before anything is sent).
  Message& set(const std::string& group, const std::string& field, double value);
  Message& set(size_t group, size_t field, double value);
  // Single-field group shortcut: set(group, "value", v).
  Message& setValue(const std::string& group, double value);
  // Variable payload. `bits` defaults to 8 * bytes.size(); must be <= 8 * bytes.size().
  Message& setPayload(const std::string& group, std::vector<uint8_t> bytes, uint64_t bits = ~0ull);
  Message& setPayload(size_t group, std::vector<uint8_t> bytes, uint64_t bits = ~0ull);
  // ASCII text payload (mission file). Throws if a character is not 7-bit ASCII.
  Message& setText(const std::string& group, const std::string& text);
  // Marks a group present without data (for groups whose presence is the message).
  Message& mark(const std::string& group);
  void clear(const std::string& group);

  bool has(const std::string& group) const;
  bool has(size_t group) const { return present_[group]; }
  double get(const std::string& group, const std::string& field) const;
  double get(size_t group, size_t field) const { return values_[group].fields[field]; }
  const GroupValue& group(size_t g) const { return values_[g]; }
  GroupValue& mutableGroup(size_t g) {
    present_[g] = true;
    return values_[g];
  }
  std::string text(const std::string& group) const;  // payload as string
  size_t presentCount() const;

 private:
  const DirectionSchema* schema_;
  std::vector<bool> present_;
  std::vector<GroupValue> values_;
};

}  // namespace hrov_comms
