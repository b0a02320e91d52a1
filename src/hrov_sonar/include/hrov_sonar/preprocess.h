// Robustness stages around the section 6.2 detector for real sonar frames (issue 18): range
// gain normalisation and speckle filtering before the power law and the improved Otsu, and a
// minimum persistence of obstacles over consecutive pings after it. Each is off by default in
// DetectorConfig, which then reproduces the thesis pipeline exactly. ROS-free.
//
// Raw image layout (geometry.h): one row per range sample, one column per beam.
#ifndef HROV_SONAR_PREPROCESS_H
#define HROV_SONAR_PREPROCESS_H

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hrov_sonar {

enum class SpeckleFilter { kNone, kMedian, kLee };
const char* toString(SpeckleFilter f);
/// "none", "median" or "lee"; throws std::invalid_argument ("must be one of ...; got 'x'").
SpeckleFilter speckleFilterFromString(const std::string& name);

/// Range-dependent gain normalisation: each row r (one range) is multiplied by
/// g_r = T / max(p_r, 1), clamped to [1 / max_gain, max_gain], where p_r is the row's
/// `percentile`-th grey level over the beams and T the median of the p_r over all rows. It
/// evens out the range-dependent level (time-varied-gain errors, spreading and absorption,
/// a bright near field) so that one global threshold fits every range. CV_8UC1 in and out.
void normalizeRangeGain(const cv::Mat& raw, cv::Mat& out, int percentile, double max_gain);

/// Median filter over window x window pixels (odd window >= 3), cv::medianBlur.
void medianSpeckle(const cv::Mat& raw, cv::Mat& out, int window);

/// Lee filter for multiplicative speckle (J.-S. Lee 1980): over a window x window
/// neighbourhood with mean m and variance v, out = m + k (x - m), k = max(0, 1 - Cu^2 / Ci^2),
/// Ci^2 = v / m^2, Cu = noise_cv (the speckle's coefficient of variation, 1 / sqrt(looks)).
/// Flat speckled areas go to their local mean, edges (Ci >> Cu) are kept. Borders reflect.
void leeSpeckle(const cv::Mat& raw, cv::Mat& out, int window, double noise_cv);

/// Minimum persistence over consecutive pings. A candidate obstacle (pixel set) at ping k gets
/// streak s = 1 + the largest streak of the previous ping within gate_px pixels (a
/// (2 gate + 1)^2 window, which absorbs slow motion between pings in the image); it is kept
/// when s >= min_pings. A ping without a result (failed detection, other image size) resets
/// the memory. min_pings = 1 keeps everything (and needs no memory).
class PersistenceFilter {
 public:
  PersistenceFilter(int min_pings = 1, int gate_px = 3);  ///< throws std::invalid_argument
  /// candidates: pixel lists (row, col) of the candidate obstacles of one ping of a rows x
  /// cols image. Returns, per candidate, whether it persisted.
  std::vector<bool> update(int rows, int cols,
                           const std::vector<std::vector<cv::Point>>& candidates);
  void reset() { streak_.release(); }
  int minPings() const { return min_pings_; }

 private:
  int min_pings_, gate_px_;
  cv::Mat streak_;  ///< CV_8UC1 streak per pixel of the previous ping (empty: none)
  cv::Mat dilated_;
};

}  // namespace hrov_sonar

#endif  // HROV_SONAR_PREPROCESS_H
