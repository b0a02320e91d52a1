#include "hrov_tether/tether_params.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <utility>

namespace hrov_tether {

namespace {
// Physical bounds (ours, checked at the edge: a file, a CLI, a test): the message names the
// field, the value and the bound.
[[noreturn]] void refuse(const char* name, double v, const std::string& bound) {
  std::ostringstream os;
  os << "TetherParams: " << name << " = " << v << " is outside " << bound;
  throw ParameterError(os.str());
}
// lo < v <= hi (lo_open) or lo <= v <= hi, finite.
void inRange(double v, const char* name, double lo, double hi, bool lo_open, const char* unit) {
  std::ostringstream b;
  b << (lo_open ? "(" : "[") << lo << ", " << hi << "] " << unit;
  if (!std::isfinite(v) || v > hi || (lo_open ? !(v > lo) : !(v >= lo))) refuse(name, v, b.str());
}
void vectorBound(const Eigen::Vector3d& v, const char* name, double max_norm, const char* unit) {
  if (!v.allFinite() || v.norm() > max_norm) {
    std::ostringstream os;
    os << "TetherParams: " << name << " = [" << v.x() << ", " << v.y() << ", " << v.z()
       << "] must be finite with |" << name << "| <= " << max_norm << " " << unit;
    throw ParameterError(os.str());
  }
}
}  // namespace

void TetherParams::validate() const {
  // Cable (Table 5.1 gives one cable; the bounds admit any real tether, not nonsense).
  inRange(length_m, "length_m", 0.0, 20000.0, true, "m");
  inRange(diameter_m, "diameter_m", 0.0, 0.5, true, "m");
  inRange(density_kg_m3, "density_kg_m3", 0.0, 25000.0, true, "kg/m^3");
  inRange(youngs_modulus_Pa, "youngs_modulus_Pa", 0.0, 1e12, true, "Pa");
  inRange(area_m2, "area_m2", 0.0, 0.2, true, "m^2");
  inRange(area_moment_m4, "area_moment_m4", 0.0, 1e-2, true, "m^4");
  if (!(axialStiffness() > 0.0) || !std::isfinite(axialStiffness()))
    refuse("EA (youngs_modulus_Pa * area_m2)", axialStiffness(), "(0, inf) N");
  inRange(breaking_strain, "breaking_strain", 0.0, 1.0, true,
          "(relative elongation at which the cable breaks)");
  if (elements < 1 || elements > 1000)
    throw ParameterError("TetherParams: elements must be in [1, 1000], got " +
                         std::to_string(elements));
  if (!std::isfinite(element_grading) || element_grading < 1.0 || element_grading > 100.0)
    throw ParameterError(
        "TetherParams: element_grading must be in [1, 100] (longest / shortest element), got " +
        std::to_string(element_grading));
  if (!std::isfinite(sag_refinement) || sag_refinement < 1.0 || sag_refinement > 100.0)
    throw ParameterError(
        "TetherParams: sag_refinement must be in [1, 100] (leg / central element length), got " +
        std::to_string(sag_refinement));
  if (adaptive_reference_elements < 2 || adaptive_reference_elements > 200)
    throw ParameterError("TetherParams: adaptive_reference_elements must be in [2, 200], got " +
                         std::to_string(adaptive_reference_elements));
  inRange(adaptive_turn_share, "adaptive_turn_share", 0.0, 0.95, false,
          "(share of the nodes placed by the cable's turning)");
  inRange(adaptive_check_period_s, "adaptive_check_period_s", 0.0, 3600.0, false,
          "s (0 = no run-time remesh)");
  inRange(adaptive_remesh_ratio, "adaptive_remesh_ratio", 1.0, 100.0, true, "");
  inRange(adaptive_max_node_move_m, "adaptive_max_node_move_m", 0.0, length_m, true, "m");
  // The shortest adaptive element cannot exceed the mean one (checked only when it is used).
  if (adaptive_mesh)
    inRange(adaptive_min_element_m, "adaptive_min_element_m", 0.0, length_m / elements, true,
            "m (at most length_m / elements with adaptive_mesh)");
  else
    inRange(adaptive_min_element_m, "adaptive_min_element_m", 0.0, length_m, true, "m");
  inRange(water_density_kg_m3, "water_density_kg_m3", 900.0, 1300.0, false, "kg/m^3");
  inRange(gravity_m_s2, "gravity_m_s2", 0.0, 30.0, false, "m/s^2");
  vectorBound(inflow_m_s, "inflow_m_s", 10.0, "m/s");
  inRange(kinematic_viscosity_m2_s, "kinematic_viscosity_m2_s", 0.0, 1e-4, true,
          "m^2/s (sea water: 9.1e-7; the thesis's 0.0091 is in cm^2/s)");
  inRange(added_mass_coefficient, "added_mass_coefficient", 0.0, 10.0, false, "");
  inRange(dt_s, "dt_s", 0.0, 0.1, true, "s (the explicit RK2 needs ~1e-3)");
  vectorBound(attachment_body_m, "attachment_body_m", 10.0, "m");
  if (!ship_slope.allFinite() || std::abs(ship_slope.norm() - 1.0) > 1e-6)
    throw ParameterError("TetherParams: ship_slope must be a unit vector (5.22)");
  inRange(reynolds_floor, "reynolds_floor", 0.0, 1e4, true, "");
  inRange(cd_normal, "cd_normal", 0.0, 10.0, false,
          "(MoorDyn's Cd, drag_law constant_coefficients)");
  inRange(cd_axial, "cd_axial", 0.0, 10.0, false,
          "(MoorDyn's CdAx, drag_law constant_coefficients)");
  if (mass_refresh_steps < 1 || mass_refresh_steps > 100000)
    throw ParameterError("TetherParams: mass_refresh_steps must be in [1, 100000], got " +
                         std::to_string(mass_refresh_steps));
  inRange(axial_damping_s, "axial_damping_s", 0.0, 1.0, false, "s");
  inRange(relaxation_damping_1_s, "relaxation_damping_1_s", 0.0, 100.0, false, "1/s");
}

namespace {
// The value whose name is `word` among `names`; false (out unchanged) when none is.
template <typename E>
bool parseName(const std::string& word, std::initializer_list<std::pair<const char*, E>> names,
               E* out) {
  for (const auto& [name, value] : names)
    if (word == name) {
      *out = value;
      return true;
    }
  return false;
}
}  // namespace

bool parseEndCondition(const std::string& word, EndCondition* out) {
  return parseName(word, {{"pinned", EndCondition::kPinned}, {"clamped", EndCondition::kClamped}},
                   out);
}

bool parseAxialStrain(const std::string& word, AxialStrain* out) {
  return parseName(
      word, {{"engineering", AxialStrain::kEngineering}, {"green", AxialStrain::kGreen}}, out);
}

bool parseDragLaw(const std::string& word, DragLaw* out) {
  return parseName(
      word,
      {{"thesis", DragLaw::kThesis}, {"constant_coefficients", DragLaw::kConstantCoefficients}},
      out);
}

const char* toString(DragLaw d) {
  return d == DragLaw::kThesis ? "thesis" : "constant_coefficients";
}

const char* toString(EndCondition c) { return c == EndCondition::kPinned ? "pinned" : "clamped"; }
const char* toString(AxialStrain a) {
  return a == AxialStrain::kEngineering ? "engineering" : "green";
}

std::vector<double> TetherParams::elementLengths() const {
  // Element k (from the ship end) is at level min(k, n-1-k) of m = ceil(n/2) levels (0 = end).
  const int n = elements;
  const int m = (n + 1) / 2;
  std::vector<double> rel(n);
  const bool sag = sag_refinement > 1.0 && m >= 3;
  // sag: level 0 = 1, levels 1..m-1 from element_grading down to element_grading/sag_refinement
  // geometrically (tether_params.h). Otherwise: l_level = q^level, q = grading^(1/(m-1)).
  const double q = sag ? std::pow(sag_refinement, -1.0 / (m - 2))
                       : (m > 1 ? std::pow(element_grading, 1.0 / (m - 1)) : 1.0);
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const int level = std::min(k, n - 1 - k);
    rel[k] =
        sag ? (level == 0 ? 1.0 : element_grading * std::pow(q, level - 1)) : std::pow(q, level);
    sum += rel[k];
  }
  for (double& r : rel) r *= length_m / sum;
  return rel;
}

}  // namespace hrov_tether
