// Partition of the forward-looking sonar's horizontal field of view into equal sections
// (thesis section 6.3.1, Fig. 6.6).
//
// Convention (NED/FRD, as the thesis's {B} frame): a bearing is measured from the vehicle's
// heading, positive to starboard (right), in radians. Sections are numbered 1..N from port
// (left) to starboard (right): S1 is the leftmost section, S(N+1)/2 (S5 for N = 9) is centred
// on the current heading and SN is the rightmost. This matches (6.15), whose yaw-rate table
// runs "from S1 (left) to S9 (right)" with negative (port-turning) rates first, because in
// NED a positive yaw rate turns the bow to starboard.
#ifndef HROV_AVOIDANCE_SECTIONS_H
#define HROV_AVOIDANCE_SECTIONS_H

#include <vector>

namespace hrov_avoidance {

class SectionGeometry {
 public:
  // fov_rad: total horizontal field of view (60 deg for the thesis's FLS), count: number of
  // sections (9 in the thesis; must be odd so that one section is centred on the heading).
  // Throws std::invalid_argument on a non-finite or out-of-range argument.
  SectionGeometry(double fov_rad, int count);

  int count() const { return count_; }
  double fovRad() const { return fov_; }
  // 60 deg / 9 = 6.67 deg per section (the thesis rounds it to "6.7 degrees").
  double widthRad() const { return fov_ / count_; }
  int centreSection() const { return (count_ + 1) / 2; }

  // Bounds and centre of section s (1-based); throws std::out_of_range for a bad s.
  double lowerBound(int s) const;
  double upperBound(int s) const;
  double centre(int s) const;

  // True when |bearing| <= fov/2.
  bool inFov(double bearing_rad) const;

  // Section containing the bearing, or 0 when the bearing is outside the field of view.
  // Bearings on a boundary belong to the section on their right (lower bound inclusive);
  // +fov/2 itself belongs to SN.
  int sectionOf(double bearing_rad) const;

  // The section that "contains" the target for the remoteness property. Inside the field of
  // view it is sectionOf(); outside it is the section closest to the target, thesis eq. (6.16):
  // S1 for psi_target < -fov/2, SN for psi_target > +fov/2. The bearing is first wrapped into
  // ]-pi, pi]. (6.16) prints the S1 interval as "]-30, -180[", i.e. -180 deg itself is not
  // covered: ]-180, 180] makes -180 impossible after wrapping, +180 goes to S9.
  int targetSection(double bearing_rad) const;

  // Position of the bearing in continuous "section units" (S1 centre = 1.0, SN centre = N),
  // clamped to [0.5, N + 0.5]; used to break ties between favourable sections.
  double sectionPosition(double bearing_rad) const;

  // Sections overlapped by an obstacle spanning [bearing - extent/2, bearing + extent/2]
  // (clipped to the field of view). extent_rad == 0 means a point obstacle: the section that
  // contains its bearing (none when outside the field of view). Touching a boundary exactly
  // does not count as overlapping the neighbouring section. Returned 1-based, ascending.
  std::vector<int> sectionsCovered(double bearing_rad, double extent_rad) const;

 private:
  void checkSection(int s) const;
  double fov_;
  int count_;
};

// Wraps an angle into ]-pi, pi].
double wrapPi(double angle_rad);

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_SECTIONS_H
