#pragma once

#include <string>

#include "hrov_comms/schema.h"

namespace hrov_comms {
namespace test {

// The shipped schema (config/schema.yaml), loaded once.
inline const Schema& shippedSchema() {
  static const Schema s = Schema::loadFile(HROV_COMMS_SCHEMA_FILE);
  return s;
}

inline const DirectionSchema& o2v() {
  return shippedSchema().direction(Direction::kOperatorToVehicle);
}
inline const DirectionSchema& v2o() {
  return shippedSchema().direction(Direction::kVehicleToOperator);
}

}  // namespace test
}  // namespace hrov_comms
