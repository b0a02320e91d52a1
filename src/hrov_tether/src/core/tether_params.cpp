#include "hrov_tether/tether_params.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hrov_tether {

namespace {
void positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    std::ostringstream os;
    os << "TetherParams: " << name << " must be a finite number > 0, got " << v;
    throw ParameterError(os.str());
  }
}
void nonNegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream os;
    os << "TetherParams: " << name << " must be a finite number >= 0, got " << v;
    throw ParameterError(os.str());
  }
}
}  // namespace

void TetherParams::validate() const {
  positive(length_m, "length_m");
  positive(diameter_m, "diameter_m");
  positive(density_kg_m3, "density_kg_m3");
  positive(youngs_modulus_Pa, "youngs_modulus_Pa");
  positive(area_m2, "area_m2");
  positive(area_moment_m4, "area_moment_m4");
  if (elements < 1 || elements > 1000)
    throw ParameterError("TetherParams: elements must be in [1, 1000], got " + std::to_string(elements));
  if (!std::isfinite(element_grading) || element_grading < 1.0 || element_grading > 100.0)
    throw ParameterError("TetherParams: element_grading must be in [1, 100] (longest / shortest element), got " +
                         std::to_string(element_grading));
  if (!std::isfinite(sag_refinement) || sag_refinement < 1.0 || sag_refinement > 100.0)
    throw ParameterError("TetherParams: sag_refinement must be in [1, 100] (leg / central element length), got " +
                         std::to_string(sag_refinement));
  positive(water_density_kg_m3, "water_density_kg_m3");
  nonNegative(gravity_m_s2, "gravity_m_s2");
  if (!inflow_m_s.allFinite()) throw ParameterError("TetherParams: inflow_m_s must be finite");
  positive(kinematic_viscosity_m2_s, "kinematic_viscosity_m2_s");
  if (kinematic_viscosity_m2_s > 1e-4)
    throw ParameterError(
        "TetherParams: kinematic_viscosity_m2_s = " + std::to_string(kinematic_viscosity_m2_s) +
        " is not a water viscosity in m^2/s (sea water: 9.1e-7; the thesis's 0.0091 is in cm^2/s)");
  nonNegative(added_mass_coefficient, "added_mass_coefficient");
  positive(dt_s, "dt_s");
  if (dt_s > 0.1) throw ParameterError("TetherParams: dt_s = " + std::to_string(dt_s) + " s is far above the explicit stability limit (use ~1e-3)");
  if (!attachment_body_m.allFinite()) throw ParameterError("TetherParams: attachment_body_m must be finite");
  if (!ship_slope.allFinite() || std::abs(ship_slope.norm() - 1.0) > 1e-6)
    throw ParameterError("TetherParams: ship_slope must be a unit vector (5.22)");
  positive(reynolds_floor, "reynolds_floor");
  if (mass_refresh_steps < 1)
    throw ParameterError("TetherParams: mass_refresh_steps must be >= 1, got " + std::to_string(mass_refresh_steps));
  nonNegative(axial_damping_s, "axial_damping_s");
  nonNegative(relaxation_damping_1_s, "relaxation_damping_1_s");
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
    rel[k] = sag ? (level == 0 ? 1.0 : element_grading * std::pow(q, level - 1)) : std::pow(q, level);
    sum += rel[k];
  }
  for (double& r : rel) r *= length_m / sum;
  return rel;
}

}  // namespace hrov_tether
