#include "hrov_comms/field_codec.h"

#include <cmath>
#include <stdexcept>

namespace hrov_comms {

Quantized quantize(const FieldSpec& f, double v) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument("field '" + f.name + "': value " + std::to_string(v) +
                                " is not finite (NaN/inf refused)");
  }
  Quantized q;
  if (f.wrap) {
    const double period = f.upper - f.lower;
    double w = std::fmod(v - f.lower, period);
    if (w < 0) w += period;
    // Thesis section 4.3: code = round((value - lower) / resolution); a full circle's
    // last code equals code 0 (e.g. yaw 180 deg == -180 deg).
    uint64_t code = static_cast<uint64_t>(std::llround(w / f.resolution));
    if (code >= f.steps) code = 0;
    q.code = code;
    return q;
  }
  const double half = 0.5 * f.resolution;
  if (v < f.lower - half || v > f.upper + half) q.clamped = true;
  const double r = std::round((v - f.lower) / f.resolution);
  if (r <= 0)
    q.code = 0;
  else if (r >= static_cast<double>(f.steps))
    q.code = f.steps;
  else
    q.code = static_cast<uint64_t>(r);
  return q;
}

double dequantize(const FieldSpec& f, uint64_t code) {
  if (code > f.steps) {
    throw std::out_of_range("field '" + f.name + "': code " + std::to_string(code) +
                            " above the largest code " + std::to_string(f.steps));
  }
  if (code == f.steps) return f.upper;  // exact end point despite rounding of lower + n*res
  return f.lower + static_cast<double>(code) * f.resolution;
}

double quantizeValue(const FieldSpec& f, double v) { return dequantize(f, quantize(f, v).code); }

int fieldDecimals(const FieldSpec& f) {
  int d = 0;
  double r = f.resolution;
  while (d < 12 && std::fabs(r - std::round(r)) > 1e-9 * std::max(1.0, r)) {
    r *= 10;
    ++d;
  }
  // lower may need more decimals than the resolution (e.g. lower 0.5, resolution 1)
  double l = std::fabs(f.lower) * std::pow(10.0, d);
  while (d < 12 && std::fabs(l - std::round(l)) > 1e-6) {
    l *= 10;
    ++d;
  }
  return d;
}

Message::Message(const DirectionSchema& schema)
    : schema_(&schema), present_(schema.groups.size(), false), values_(schema.groups.size()) {
  for (size_t g = 0; g < schema.groups.size(); ++g) {
    values_[g].fields.assign(schema.groups[g].fields.size(), 0.0);
    values_[g].set.assign(schema.groups[g].fields.size(), false);
  }
}

Message& Message::set(size_t g, size_t f, double v) {
  if (g >= values_.size()) throw std::invalid_argument("Message::set: group index out of range");
  const GroupSpec& gs = schema_->groups[g];
  if (f >= gs.fields.size()) {
    throw std::invalid_argument("Message::set: field index out of range in group '" + gs.name +
                                "'");
  }
  if (!std::isfinite(v)) {
    throw std::invalid_argument(gs.name + "." + gs.fields[f].name + ": value " + std::to_string(v) +
                                " is not finite (NaN/inf refused)");
  }
  present_[g] = true;
  values_[g].fields[f] = v;
  values_[g].set[f] = true;
  return *this;
}

Message& Message::set(const std::string& group, const std::string& field, double v) {
  const size_t g = schema_->groupIndex(group);
  return set(g, schema_->groups[g].fieldIndex(field), v);
}

Message& Message::setValue(const std::string& group, double v) { return set(group, "value", v); }

Message& Message::setPayload(size_t g, std::vector<uint8_t> bytes, uint64_t bits) {
  if (g >= values_.size())
    throw std::invalid_argument("Message::setPayload: group index out of range");
  const GroupSpec& gs = schema_->groups[g];
  if (!gs.has_payload) throw std::invalid_argument("group '" + gs.name + "' has no payload");
  if (bits == ~0ull) bits = 8ull * bytes.size();
  if (bits > 8ull * bytes.size()) {
    throw std::invalid_argument(gs.name + ": payload bits " + std::to_string(bits) + " exceed " +
                                std::to_string(bytes.size()) + " bytes");
  }
  if (gs.payload.unit == PayloadUnit::kBytes && bits % 8) {
    throw std::invalid_argument(gs.name +
                                ": payload is counted in bytes, bits must be a multiple of 8");
  }
  if (bits > gs.payload.maxDataBits()) {
    throw std::invalid_argument(gs.name + ": payload of " + std::to_string(bits) +
                                " bits exceeds the length field (" +
                                std::to_string(gs.payload.maxDataBits()) + " bits max)");
  }
  bytes.resize((bits + 7) / 8);
  if (bits % 8) bytes.back() &= static_cast<uint8_t>(0xFF << (8 - bits % 8));
  if (gs.payload.ascii) {
    for (size_t i = 0; i < bytes.size(); ++i) {
      if (bytes[i] > 127) {
        throw std::invalid_argument(gs.name + ": byte " + std::to_string(i) + " (" +
                                    std::to_string(bytes[i]) + ") is not 7-bit ASCII");
      }
    }
  }
  present_[g] = true;
  values_[g].data = std::move(bytes);
  values_[g].data_bits = bits;
  return *this;
}

Message& Message::setPayload(const std::string& group, std::vector<uint8_t> bytes, uint64_t bits) {
  return setPayload(schema_->groupIndex(group), std::move(bytes), bits);
}

Message& Message::setText(const std::string& group, const std::string& text) {
  return setPayload(group, std::vector<uint8_t>(text.begin(), text.end()));
}

Message& Message::mark(const std::string& group) {
  present_[schema_->groupIndex(group)] = true;
  return *this;
}

void Message::clear(const std::string& group) {
  const size_t g = schema_->groupIndex(group);
  present_[g] = false;
  values_[g].set.assign(values_[g].set.size(), false);
  values_[g].data.clear();
  values_[g].data_bits = 0;
}

bool Message::has(const std::string& group) const { return present_[schema_->groupIndex(group)]; }

double Message::get(const std::string& group, const std::string& field) const {
  const size_t g = schema_->groupIndex(group);
  const size_t f = schema_->groups[g].fieldIndex(field);
  if (!present_[g] || !values_[g].set[f]) {
    throw std::invalid_argument(group + "." + field + ": not set in this message");
  }
  return values_[g].fields[f];
}

std::string Message::text(const std::string& group) const {
  const GroupValue& v = values_[schema_->groupIndex(group)];
  return std::string(v.data.begin(), v.data.end());
}

size_t Message::presentCount() const {
  size_t n = 0;
  for (bool p : present_) n += p;
  return n;
}

}  // namespace hrov_comms
