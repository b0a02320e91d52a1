// Sonar obstacle detection: thesis section 6.2 (Fig. 6.4) as implemented with scikit-image
// in section 7.1.3, re-implemented in C++ with a one-pass threshold search.
//
// Pipeline on a raw mono8 sonar image (one column per beam, see geometry.h):
//  1. power-law transform, eq. (6.3) y = c x^r on [0, 1]-scaled grey levels, computed as
//     skimage.exposure.adjust_gamma(image, gamma=r, gain=c) does for uint8 images
//     (256-entry table, truncated to uint8). Defaults r = 1.3, c = 0.1 (see below).
//  2. Otsu threshold of the transformed image with skimage.filters.threshold_otsu semantics
//     for integer images (one bin per grey level between the image minimum and maximum;
//     the returned level t means foreground = image > t).
//  3. improved Otsu (Fig. 6.4): while N20 (number of 8-connected regions of image > t with
//     fewer than 20 px) exceeds 30, move t to the next populated grey level; the search is
//     bounded (max_threshold_steps, and it fails when the foreground becomes empty).
//  4. connected components of image > t with full (8-neighbour) connectivity, which is
//     skimage.measure.label's default for 2-D images (connectivity = ndim = 2).
//  5. obstacles = regions with area > 10 px (section 6.2.3): centroid (row, col), area,
//     bearing of the centroid column, left/right eq. (6.6), and the distance eq. (6.5) read
//     at the region's near edge on the centroid bearing (the first echo of the facing
//     surface; the centroid row itself lies behind it, inside a hull: README "Obstacle
//     position"); the centroid-row distance is kept as centroid_distance_m.
//
// Power-law constants: section 7.1.3 says adjust_gamma() was called "with c = 1.3 and
// r = 0.1", i.e. y = 1.3 x^0.1. Read literally that saturates every pixel above
// (1/1.3)^10 = 7.3 % of full scale, so obstacles, seabed specks and much of the noise end at
// grey level 255 and the N20 walk has nowhere to go. The positional call
// adjust_gamma(image, 1.3, 0.1) means gamma = 1.3, gain = 0.1, which darkens the background
// and separates obstacles from specks; we take that reading (measured on synthetic frames,
// see README.md). Both constants stay configurable.
//
// The N20 walk does not relabel the image for every candidate threshold: pixels above the
// Otsu level are added in descending grey-level order into a union-find forest, keeping the
// number of components smaller than 20 px up to date, so one pass yields N20(t) for every
// t >= Otsu (N20Counter below). The low levels, where the walk only needs N20 > 30, are
// settled first by lower bounds (isolated pixels; an early-exit bounded flood-fill search
// for frames without isolated pixels such as coarse speckle), so the worst case costs about
// what a typical frame does.
#ifndef HROV_SONAR_DETECTION_H
#define HROV_SONAR_DETECTION_H

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "hrov_sonar/geometry.h"
#include "hrov_sonar/preprocess.h"
#include "hrov_sonar/region_classifier.h"

namespace hrov_sonar {

/// Detector parameters (thesis_tables.yaml section_6_2_detection).
struct DetectorConfig {
  double power_law_exponent = 1.3;  ///< r in eq. (6.3) (skimage "gamma")
  double power_law_gain = 0.1;      ///< c in eq. (6.3) (skimage "gain")
  int n20_area_px = 20;             ///< regions with area < this count in N20
  int n20_max_count = 30;           ///< walk on while N20 > this
  int min_obstacle_area_px = 10;    ///< obstacles have area > this (strictly)
  int max_threshold_steps = 255;    ///< bound on the number of N20 walk steps
  /// Work cap of the early-exit N20 search (N20Counter::setProofBudget), pixel visits per
  /// image pixel; 0 = exact one-pass counts only. Speed only: the result is the same.
  double n20_search_budget = 1.0;
  bool keep_obstacle_pixels = true;  ///< fill Obstacle::pixels (needed by the OctoMap)

  /// Robust options for real sonar (issue 18, preprocess.h). All off by default: the
  /// pipeline is then the thesis's (steps 1-5 above) exactly. Order when on: range gain
  /// normalisation, speckle filter, then steps 1-5, then the region contrast test (step 6,
  /// RegionContrastTest), then the region classifier (step 7, RegionClassifier), then the
  /// persistence filter.
  bool range_gain_normalization = false;  ///< per range row, see normalizeRangeGain()
  int range_gain_percentile = 50;         ///< row level = this percentile over the beams, [1, 99]
  double range_gain_max = 8.0;            ///< gain clamp [1 / max, max], [1, 100]
  SpeckleFilter speckle_filter = SpeckleFilter::kNone;  ///< none, median or Lee
  int speckle_window_px = 3;  ///< odd window of the speckle filter, [3, 15]
  double lee_noise_cv = 0.5;  ///< Lee: speckle coefficient of variation, (0, 2]
  int min_persistence_pings =
      1;  ///< report obstacles seen in this many consecutive pings, [1, 50]; 1 = off
  int persistence_gate_px = 3;  ///< matching radius between consecutive pings, [0, 50] px
  /// Region contrast test after step 5 (RegionContrastTest, preprocess.h); kNone = off.
  RegionBackground region_contrast = RegionBackground::kNone;
  double region_min_snr_db = 1.5;  ///< keep a region with mean / background >= this, [-20, 40] dB
  int region_min_peak_level = 0;   ///< and with a peak level >= this, [0, 255]; 0 = no bound
  int region_guard_px = 2;         ///< annulus: gap between region and ring, [0, 20] px
  int region_ring_px = 4;          ///< annulus: ring width, [1, 30] px
  /// Learned region classifier after the contrast test (step 7, RegionClassifier in
  /// region_classifier.h; README "Region classifier"): no trees = off (the thesis pipeline).
  std::vector<RegionTree> region_classifier_trees;
  double region_classifier_bias = 0.0;       ///< score offset (log-odds), [-100, 100]
  double region_classifier_min_score = 0.0;  ///< keep a region with score >= this, [-100, 100]
  /// Fill Obstacle::region_features of every candidate (tools: fit_region_classifier.py via
  /// detect_sequence --features); not a config-file key. Drops nothing.
  bool compute_region_features = false;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

enum class DetectionStatus {
  kOk = 0,                ///< threshold found (there may still be zero obstacles)
  kEmptyImage,            ///< image has no pixels
  kInvalidType,           ///< not a single-channel 8-bit image
  kUniformImage,          ///< every pixel has the same transformed grey level
  kThresholdSearchFailed  ///< N20 stayed > max before the foreground vanished / step bound
};

/// Short name of a status ("ok", "empty_image", ...).
const char* toString(DetectionStatus status);

enum class Side { kLeft, kRight };
const char* toString(Side side);

struct Obstacle {
  double centroid_row = 0.0;                               ///< mean row of the region's pixels
  double centroid_col = 0.0;                               ///< mean column
  int area_px = 0;                                         ///< number of pixels
  int min_row = 0, max_row = 0, min_col = 0, max_col = 0;  ///< bounding box (inclusive)
  /// Range of the obstacle, eq. (6.5) applied to near_row: the near edge of the region at
  /// the centroid bearing (see README "Obstacle position"). The echo's first sample in a
  /// beam is the facing surface; the region extends behind it (slant ranges of the
  /// elevation fan, both faces of a bow), which puts the centroid inside the hull.
  double distance_m = 0.0;
  double centroid_distance_m = 0.0;  ///< eq. (6.5) of the centroid row (literal thesis value)
  int near_col = 0;          ///< centroid column rounded (always inside the region's columns)
  int near_row = 0;          ///< smallest row of the region in column near_col
  double bearing_rad = 0.0;  ///< azimuth of the centroid column
  Side side = Side::kLeft;   ///< eq. (6.6)
  bool has_world_position = false;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< eq. (6.4), set by localize()
  std::vector<PixelRC> pixels;  ///< region pixels (if DetectorConfig::keep_obstacle_pixels)
  /// RegionFeatures (region_classifier.h order) if DetectorConfig::compute_region_features.
  std::vector<double> region_features;
  double region_score = 0.0;  ///< RegionClassifier score (0 when the classifier is off)
};

struct DetectionResult {
  DetectionStatus status = DetectionStatus::kEmptyImage;
  std::string message;      ///< human-readable explanation when status != kOk
  int rows = 0, cols = 0;   ///< image size
  int otsu_threshold = -1;  ///< Otsu level of the transformed image (-1 if not computed)
  int threshold = -1;       ///< final level t (foreground = transformed > t)
  int n20 = 0;              ///< N20 at the final threshold (see n20_is_lower_bound)
  /// True only if the search failed at a threshold whose N20 was not built because a lower
  /// bound already exceeded the limit (N20Counter::lowerBound): n20 is then that bound.
  bool n20_is_lower_bound = false;
  int threshold_steps = 0;          ///< how many times the walk moved the threshold
  int n20_exact_from = -1;          ///< lowest level whose N20 was counted exactly (N20Counter)
  int n20_proven_levels = 0;        ///< levels settled by the early-exit search
  int num_regions = 0;              ///< regions of transformed > threshold (any size)
  int persistence_rejected = 0;     ///< obstacles dropped by the persistence filter this ping
  int contrast_rejected = 0;        ///< regions > min area dropped by the region contrast test
  int classifier_rejected = 0;      ///< regions dropped by the region classifier (step 7)
  std::vector<Obstacle> obstacles;  ///< sorted by increasing distance_m

  bool ok() const { return status == DetectionStatus::kOk; }
  /// Minimum obstacle distance (section 6.2.3: shown to the operator); +inf if none.
  double closestDistance() const;
};

/// skimage.exposure.adjust_gamma lookup table for uint8: floor(min(255 gain (i/255)^gamma,
/// 255)), eq. (6.3). Throws std::invalid_argument for negative / non-finite parameters.
std::array<std::uint8_t, 256> powerLawLut(double exponent, double gain);

/// Applies eq. (6.3) to a CV_8UC1 image (throws std::invalid_argument otherwise).
cv::Mat applyPowerLaw(const cv::Mat& raw, double exponent, double gain);

/// skimage.filters.threshold_otsu for an integer image given by its 256-bin histogram:
/// bins span [min level, max level], returns the level t maximising the between-class
/// variance of {<= t} and {> t}; returns the level itself when only one level is populated;
/// -1 for an empty histogram.
int otsuThreshold(const std::array<std::int64_t, 256>& histogram);

/// One-pass N20 counts. After compute(image, t_min), count(t) is the number of 8-connected
/// components of {image > t} with fewer than small_area_px pixels, for every t in
/// [exactFrom(), 255] (count(255) = 0). Reuses its buffers between calls; not thread-safe.
///
/// With prune_above >= 0 the low thresholds where N20 is already known to exceed
/// prune_above are not built: exactFrom() is then the lowest t >= t_min for which neither
/// lower bound below exceeds prune_above. The improved-Otsu walk only needs to know that
/// N20 > 30 there, and those low levels hold most of the pixels. Two lower bounds:
///  - isolatedCount(t): one-pixel components (a vectorised local pass, all t at once);
///  - an early-exit search (worst case, e.g. coarse speckle without isolated pixels): from
///    the lowest level up, scan {image > t} in raster order, grow each component by a flood
///    fill that stops at small_area_px pixels, and stop the level as soon as more than
///    prune_above small components are found. Its total work is capped (proofBudget()
///    pixel visits, default one per image pixel): beyond the cap the exact pass takes over.
/// lowerBound(t) = max of both, <= N20(t).
class N20Counter {
 public:
  explicit N20Counter(int small_area_px = 20) : small_area_(small_area_px) {}
  /// image: CV_8UC1 (throws std::invalid_argument otherwise). t_min in [-1, 255].
  void compute(const cv::Mat& image, int t_min, int prune_above = -1);
  /// Exact N20(t), t in [exactFrom(), 255]; throws std::out_of_range otherwise.
  int count(int t) const;
  /// Isolated (one-pixel) components of {image > t}, t in [tMin(), 255]; <= count(t).
  int isolatedCount(int t) const;
  /// Proven lower bound of N20(t), t in [tMin(), 255]: count(t) at t >= exactFrom(), else
  /// the larger of isolatedCount(t) and the early-exit search's count.
  int lowerBound(int t) const;
  /// N20(t) > limit, for any t >= tMin() (true below exactFrom() when pruning with
  /// prune_above <= limit).
  bool exceeds(int t, int limit) const;
  int tMin() const { return t_min_; }
  int exactFrom() const { return exact_from_; }
  /// Levels settled by the early-exit search in the last compute(), and its pixel visits.
  int provenLevels() const { return proven_levels_; }
  std::int64_t proofWork() const { return proof_work_; }
  /// Cap on the early-exit search's pixel visits per compute(): factor x image pixels
  /// (default 1; 0 disables the search). Throws std::invalid_argument if negative.
  void setProofBudget(double factor);
  double proofBudget() const { return proof_budget_; }

 private:
  friend class ObstacleDetector;
  // hist: histogram of image if already known (saves one pass), else nullptr.
  void computeImpl(const cv::Mat& image, int t_min, const std::array<std::int64_t, 256>* hist,
                   int prune_above);
  std::int32_t find(std::int32_t i);
  // Early-exit search at level t (see the class comment): true if more than `limit` small
  // components of {padded_ > t} were found; *found = the number found, *work += visits.
  bool proveExceeds(int t, int limit, std::int64_t budget, int* found, std::int64_t* work);
  int small_area_;
  double proof_budget_ = 1.0;
  int proven_levels_ = 0;
  std::int64_t proof_work_ = 0;
  std::vector<std::uint8_t> chunk_max_;  // max of each 32-px run of a row (proof search)
  std::vector<std::uint32_t> mark_;      // proof search marks (epoch-stamped)
  std::uint32_t epoch_ = 0;
  std::vector<std::int32_t> fill_;  // proof search flood-fill scratch
  int t_min_ = 255;
  int exact_from_ = 255;
  int rows_ = 0, cols_ = 0, stride_ = 0;       // the forest lives on a grid padded by 1 px
  std::array<int, 257> counts_{};              // counts_[t + 1] for t in [-1, 255]
  std::array<int, 257> lower_{};               // isolated-pixel counts, same indexing
  std::array<int, 257> proven_{};              // early-exit search counts (0 where not run)
  cv::Mat padded_;                             // image with a 1-px zero border
  std::vector<std::uint8_t> nbr_max_, flags_;  // per-row scratch of the isolated-pixel pass
  // Per padded pixel: 0 = not in the foreground, < 0 = root of a tree of -value pixels,
  // > 0 = parent index. Index 0 is a border pixel and never in the foreground.
  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> order_;              // foreground padded indices, descending grey level
  std::array<std::int32_t, 257> level_start_{};  // order_ offset of each level's bucket
};

/// The detector. Holds work buffers reused between frames: use one instance per thread.
class ObstacleDetector {
 public:
  /// Throws std::invalid_argument if the configuration is invalid.
  explicit ObstacleDetector(const DetectorConfig& config = DetectorConfig());

  const DetectorConfig& config() const { return config_; }

  /// Runs steps 1-5 on a raw image (with the robust options of DetectorConfig when set).
  /// max_range_m is R of eq. (6.5), fov_rad the horizontal field of view. Never throws on bad
  /// images: the status says what was wrong. With min_persistence_pings > 1 the result
  /// depends on the previous calls (consecutive pings); a bad frame resets that memory.
  DetectionResult detect(const cv::Mat& raw, double max_range_m = 60.0,
                         double fov_rad = 60.0 * 3.14159265358979323846 / 180.0);

  /// Fills Obstacle::position_ned of every obstacle, eq. (6.4), from the vehicle pose at the
  /// ping time and the sonar mount.
  static void localize(DetectionResult& result, const VehiclePose& vehicle,
                       const SonarMount& mount);

  /// Forgets the previous pings (persistence filter): call between unrelated sequences.
  void resetPersistence() { persistence_.reset(); }

 private:
  DetectionResult detectFrame(const cv::Mat& raw, double max_range_m, double fov_rad);
  DetectorConfig config_;
  PersistenceFilter persistence_;
  RegionContrastTest contrast_;
  RegionFeatureExtractor features_;
  RegionClassifier classifier_;
  cv::Mat gain_normalized_, despeckled_;
  std::array<std::uint8_t, 256> lut_;
  cv::Mat transformed_;
  N20Counter counter_;
  std::vector<std::int32_t> label_;  // per foreground pixel root -> region index
};

}  // namespace hrov_sonar

#endif  // HROV_SONAR_DETECTION_H
