// JSON form of messages, {GROUP: {FIELD: value}}, and the schema bit report.
// Uses a small built-in JSON parser (objects, arrays, strings, numbers, true/false/null).
//   fixed fields:          {"hrov_state": {"northing": 4300000.0, ...}}
//   single-field groups:   {"obstacle_distance": {"value": 12.5}}
//   ASCII payload:         {"mission_file": {"text": "..."}}
//   bit payload:           {"image": {"kind": 0, "hex": "a5f0", "bits": 13}}  (bits optional,
//                          default 4 * hex digits)
#pragma once

#include <string>

#include "hrov_comms/field_codec.h"
#include "hrov_comms/schema.h"

namespace hrov_comms {

// Throws std::invalid_argument naming the JSON path at fault (e.g. "hrov_state.yaw: ...").
Message messageFromJson(const DirectionSchema& schema, const std::string& json);
// Values printed with the decimals of each field's resolution.
std::string messageToJson(const Message& msg, bool pretty = true);
// {"operator_to_vehicle": {"groups": {NAME: BITS}, "fields": {NAME: {FIELD: BITS}},
//   "variable_groups": [NAME...], "header_bits": N}, "vehicle_to_operator": {...},
//  "schema_hash": "xxxxxxxx"}. For a variable group BITS counts its fixed part (fields and
// length field) only.
std::string reportJson(const Schema& schema);
// Human-readable table of the same numbers.
std::string reportText(const Schema& schema);

}  // namespace hrov_comms
