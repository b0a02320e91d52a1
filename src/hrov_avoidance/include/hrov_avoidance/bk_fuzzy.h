// BK-products of fuzzy relation method (thesis section 6.3.1, eqs. (6.7)-(6.15),
// Tables 6.1-6.2).
#ifndef HROV_AVOIDANCE_BK_FUZZY_H
#define HROV_AVOIDANCE_BK_FUZZY_H

#include <Eigen/Core>
#include <vector>

namespace hrov_avoidance {

// Thesis eq. (6.8): membership of the safety property, mu_s(x) = 1 - 1 / (1 + e^(5 - x)).
double safetyMembership(double x);
// Thesis eq. (6.9): membership of the remoteness property, mu_r(y) = 1 / (1 + e^(5 - y)).
double remotenessMembership(double y);
// Lukasiewicz implication used with (6.7): a -> b = min(1, 1 - a + b).
double lukasiewiczImplication(double a, double b);
// Thesis eq. (6.7): triangle subproduct with the mean criterion,
//   (A <| B)_ik = 1/N sum_j (A_ij -> B_jk),  N = A.cols() = B.rows().
// Throws std::invalid_argument when the inner dimensions differ or are zero.
Eigen::MatrixXd triangleSubproduct(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// Table 6.1 (safety property, x = 1..4) from which sections contain an obstacle.
// How we read "adjacent" and "between" (the thesis gives no further definition): the worked
// example (6.10) has obstacles in S1-S3 and S7-S8 and prints safety 4,4,4,2,1,2,4,4,2, so
//   4 (very risky): the section contains an obstacle;
//   3 (risky):      both immediate neighbours contain an obstacle (a one-section gap);
//   2 (safe):       exactly one immediate neighbour contains an obstacle (S4, S6, S9 above);
//   1 (very safe):  no immediate neighbour contains an obstacle (S5 above: obstacles on both
//                   sides further away do NOT make it "between the obstacles").
// The field-of-view edges are not obstacles.
std::vector<int> safetyLevels(const std::vector<bool>& contains_obstacle);

// Table 6.2 (remoteness property, y = 1..4). The thesis does not define the distance bands;
// we use the angular distance, in sections, from the section that contains the target:
// 0 -> 4 (very close), 1 -> 3 (close), 2 -> 2 (far), >= 3 -> 1 (very far). With the target in
// S4 this gives 1,2,3,4,3,2,1,1,1, the remoteness of the worked example (6.10).
// target_section is 1-based; throws std::invalid_argument if outside 1..count.
std::vector<int> remotenessLevels(int count, int target_section);

struct BkResult {
  // R = S x P, (6.10): one row per section, columns [mu_r(y), mu_s(x)]. (The thesis prints
  // R^T: its first printed row is remoteness, the second safety.)
  Eigen::MatrixXd R;
  // T = R <| R^T, (6.11): count x count.
  Eigen::MatrixXd T;
  // Alpha cut. How we read (6.12): printed as alpha = max_i min_k T_ik, which is 1 for the
  // worked example (rows 1, 7 and 8 of (6.11) are all ones) and would make every entry < 1
  // fail the cut. The printed alpha = 0.986 and T_alpha (6.14) are reproduced by
  //   alpha = max_k min_i T_ik
  // (the best worst-case entry of a column), so that the favourable sections -- the
  // non-zero columns of T_alpha, i.e. those whose every entry passes the cut -- are the
  // columns attaining that maximum. That is what we implement.
  double alpha = 0.0;
  // (6.13): 1 where T_ik >= alpha (with a 1e-12 tolerance), else 0.
  Eigen::MatrixXi T_alpha;
  // Columns of T_alpha that are all ones (1-based, ascending).
  std::vector<int> favourable;
  // The chosen section (1-based): "the nearest section to the target among the non-zero
  // columns" (text after (6.14)); ties broken as documented at selectSection().
  int section = 0;
};

// Chooses among favourable sections the one nearest the target section. Ties (equal section
// distance on both sides of the target) go to the section nearer target_position (the
// target's continuous position in section units, see SectionGeometry::sectionPosition),
// then to the one nearer the centre section (less turning), then to the lower index.
// Throws std::invalid_argument if favourable is empty.
int selectSection(const std::vector<int>& favourable, int target_section, double target_position,
                  int count);

// Memberships are rounded to this many decimals before the relation is built, as the thesis
// does: (6.10) tabulates R with three decimals and (6.11)/(6.12) are computed from those
// values. With exact memberships the worked example gives alpha = 0.98528 (printed with three
// decimals: 0.985); with three-decimal memberships alpha = 0.9855 -> 0.986 as printed.
// The chosen section is S4 either way. A negative value keeps the exact memberships.
constexpr int kThesisMembershipDecimals = 3;

// Rounds v to the given number of decimals (negative: v unchanged).
double roundDecimals(double v, int decimals);

// Full BK pipeline (6.8)-(6.14) from safety and remoteness levels (each 1..4, one per section).
// target_section (1-based) is the section containing the target; target_position its
// continuous position (pass target_section when unknown). Throws std::invalid_argument on
// mismatched sizes, a level outside 1..4 or a bad target section.
BkResult bkFuzzy(const std::vector<int>& safety, const std::vector<int>& remoteness,
                 int target_section, double target_position,
                 int membership_decimals = kThesisMembershipDecimals);

// The target section implied by remoteness levels alone (used by the bk_fuzzy tool): the
// section of highest level ("very close" to the goal), the one nearest the centre section
// among equal ones. Throws std::invalid_argument on an empty list.
int defaultTargetSection(const std::vector<int>& remoteness);

}  // namespace hrov_avoidance

#endif  // HROV_AVOIDANCE_BK_FUZZY_H
