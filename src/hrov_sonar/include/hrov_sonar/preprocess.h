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

/// Pixel of the raw image (row = range sample, col = beam).
struct PixelRC {
  int row;
  int col;
};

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

/// Background of the region contrast test (RegionContrastTest).
enum class RegionBackground { kNone, kAnnulus, kRangeRow };
const char* toString(RegionBackground b);
/// "none", "annulus" or "range_row"; throws std::invalid_argument ("must be one of ...").
RegionBackground regionBackgroundFromString(const std::string& name);

/// What RegionContrastTest measured on one region (levels of the detector's input image,
/// i.e. the raw frame after the optional gain normalisation / speckle filter, before eq. (6.3)).
struct RegionContrast {
  double echo_mean = 0.0;   ///< mean level of the region's pixels
  int echo_peak = 0;        ///< highest level of the region
  double background = 0.0;  ///< background level (annulus mean or range-row median)
  double snr_db = 0.0;      ///< 10 log10(echo_mean / max(background, 1))
};

/// Median level of every range row of a CV_8UC1 image over all its beams (the (cols / 2)-th
/// smallest level of the row): the range-row background of RegionContrastTest and a feature
/// of the region classifier.
std::vector<double> rangeRowMedians(const cv::Mat& level);

/// Local-contrast (CFAR-style) test of a candidate region after the section 6.2 threshold
/// (issue 18). A global threshold keeps every pixel brighter than t, also bright floor texture
/// inside a bright area; an object's echo stands out from its own surroundings. Background:
///  - kAnnulus: mean level of the pixels at Chebyshev distance (guard, guard + ring] from the
///    region (a square-window dilation), leaving out every foreground pixel (transformed > t,
///    the echoes of this and other regions) and the pixels outside the image; with no such
///    pixel the background is the region's own mean (SNR 0 dB);
///  - kRangeRow: mean over the region's rows [min_row, max_row] of each row's median level
///    over all beams (the level of that range, as a range-bin CFAR).
/// A region passes when snr_db >= min_snr_db and echo_peak >= min_peak_level.
class RegionContrastTest {
 public:
  /// Throws std::invalid_argument naming the bad value (guard [0, 20], ring [1, 30] px,
  /// min_snr_db finite in [-20, 40], min_peak_level [0, 255]).
  RegionContrastTest(RegionBackground background = RegionBackground::kNone, int guard_px = 2,
                     int ring_px = 4, double min_snr_db = 0.0, int min_peak_level = 0);
  /// Per frame, before measure(): level = CV_8UC1 detector input; foreground = CV_8UC1 image
  /// whose pixels > threshold are the foreground (the power-law output and the final t).
  void prepare(const cv::Mat& level, const cv::Mat& foreground, int threshold);
  /// region: its pixels and inclusive bounding box (rows r0..r1, cols c0..c1).
  RegionContrast measure(const std::vector<PixelRC>& region, int r0, int r1, int c0, int c1);
  bool passes(const RegionContrast& m) const {
    return m.snr_db >= min_snr_db_ && m.echo_peak >= min_peak_level_;
  }
  RegionBackground background() const { return background_; }

 private:
  RegionBackground background_;
  int guard_, ring_;
  double min_snr_db_;
  int min_peak_level_;
  cv::Mat level_, foreground_;  // headers of the frame's images (not copies)
  int threshold_ = 0;
  std::vector<double> row_median_;
  cv::Mat mask_, inner_, outer_;  // scratch of the annulus
};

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
