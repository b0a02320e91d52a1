// Learned second stage after the section 6.2 detector (issue 18, README "Region classifier"):
// every region the improved Otsu keeps (an obstacle candidate of step 5) gets a feature vector
// (RegionFeatureExtractor) and a score from a small ensemble of regression trees
// (RegionClassifier, gradient boosting: score = bias + sum of one leaf value per tree, a
// log-odds); the region is kept when score >= min_score. The thesis method stays the core: the
// stage only drops regions, never adds or changes one, and is off (no trees) by default.
// ROS-free.
//
// Raw image layout (geometry.h): one row per range sample, one column per beam.
#ifndef HROV_SONAR_REGION_CLASSIFIER_H
#define HROV_SONAR_REGION_CLASSIFIER_H

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hrov_sonar/preprocess.h"

namespace hrov_sonar {

/// The features of a region, in this order (the tree's feature index). Levels are those of
/// the detector's input image (raw, or after the optional gain normalisation / speckle filter),
/// lengths in image pixels.
enum RegionFeature : int {
  kFeatRangeMinFrac = 0,  ///< smallest row / rows (near edge, fraction of the range span)
  kFeatRangeMaxFrac,      ///< largest row / rows (far edge)
  kFeatBearingFrac,       ///< centroid column / cols (0 = first beam, 1 = last)
  kFeatAreaPx,            ///< number of pixels
  kFeatExtentBearingPx,   ///< columns spanned, max_col - min_col + 1
  kFeatPeakLevel,         ///< highest level of the region
  kFeatMeanLevel,         ///< mean level of the region
  kFeatSnrAnnulusDb,      ///< RegionContrastTest annulus SNR, guard 2 px, ring 4 px [dB]
  kFeatSnrRangeRowDb,     ///< RegionContrastTest range-row SNR [dB]
  kFeatBehindDb,          ///< mean level of the 20 samples behind the region's last sample in each
                  ///< of its beams against the mean row median of the 20 rows behind it [dB]
  kFeatWindowStd,     ///< standard deviation of the levels in the bounding box grown by 8 px
                      ///< (clipped to the image), the region's own pixels left out
  kFeatNeighbours50,  ///< other candidates of the frame with centroid within 50 px
  kRegionFeatureCount
};
using RegionFeatures = std::array<double, kRegionFeatureCount>;
/// Short name of a feature ("range_min_frac", ...; the names fit_region_classifier.py uses).
const char* regionFeatureName(int feature);

/// One regression tree, nodes in arrays (index 0 = root). Node i is a leaf when feature[i] < 0
/// (its value is value[i]); otherwise x goes to left[i] when x[feature[i]] <= threshold[i]
/// and to right[i] otherwise. The feature is compared in single precision (cast to float and
/// back), as the fitting library (scikit-learn) stores features. Children have larger indices
/// than their parent (no cycles).
struct RegionTree {
  std::vector<int> feature;
  std::vector<double> threshold;
  std::vector<int> left, right;
  std::vector<double> value;
};

/// Checks a tree ensemble, bias and minimum score; throws std::invalid_argument naming the
/// field (prefix + "region_classifier_trees[k].feature[i]", ...), its value and the bound:
/// at most 500 trees of 1..255 nodes, equal array lengths, feature in [-1, count - 1], a
/// split's children in (i, nodes - 1], finite thresholds, leaf values in [-100, 100], bias in
/// [-100, 100], min_score in [-100, 100].
void validateRegionClassifier(const std::vector<RegionTree>& trees, double bias, double min_score,
                              const std::string& prefix);

/// score(x) = bias + sum over the trees of the value of the leaf x reaches.
class RegionClassifier {
 public:
  RegionClassifier() = default;  ///< no trees: enabled() false
  /// Throws std::invalid_argument (validateRegionClassifier).
  RegionClassifier(std::vector<RegionTree> trees, double bias, double min_score);
  bool enabled() const { return !trees_.empty(); }
  double score(const RegionFeatures& x) const;
  bool keeps(double score) const { return score >= min_score_; }

 private:
  std::vector<RegionTree> trees_;
  double bias_ = 0.0, min_score_ = 0.0;
};

/// Computes RegionFeatures of the candidates of one frame.
class RegionFeatureExtractor {
 public:
  RegionFeatureExtractor();
  /// Per frame: level = CV_8UC1 detector input; foreground = CV_8UC1 image whose pixels >
  /// threshold are the foreground (transformed image and final t, as RegionContrastTest).
  void prepare(const cv::Mat& level, const cv::Mat& foreground, int threshold);
  /// region: pixels and inclusive bounding box (rows r0..r1, cols c0..c1); centroids: those
  /// of every candidate of the frame (x = column, y = row); self: this region's index there.
  RegionFeatures measure(const std::vector<PixelRC>& region, int r0, int r1, int c0, int c1,
                         const std::vector<cv::Point2d>& centroids, std::size_t self);

 private:
  RegionContrastTest annulus_, range_row_;
  cv::Mat level_;
  std::vector<double> row_median_;
  std::vector<int> last_row_;  // scratch: last region row per column of the bounding box
  cv::Mat in_region_;          // scratch: region mask over the grown box
};

}  // namespace hrov_sonar

#endif  // HROV_SONAR_REGION_CLASSIFIER_H
