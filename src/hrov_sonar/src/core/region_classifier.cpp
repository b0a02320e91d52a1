#include "hrov_sonar/region_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace hrov_sonar {

namespace {

constexpr int kMaxTrees = 500;
constexpr int kMaxNodes = 255;
constexpr double kMaxMagnitude = 100.0;
constexpr int kBehindSamples = 20;         // samples behind the region in each beam (kFeatBehindDb)
constexpr int kWindowPad = 8;              // bounding box growth of kFeatWindowStd [px]
constexpr double kNeighbourRadius = 50.0;  // kFeatNeighbours50 [px]

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& field, double value, const std::string& bound) {
  throw std::invalid_argument(field + " must be " + bound + ", got " + num(value));
}

double db(double a, double b) { return 10.0 * std::log10(std::max(a, 1.0) / std::max(b, 1.0)); }

}  // namespace

const char* regionFeatureName(int feature) {
  static const char* const kNames[kRegionFeatureCount] = {
      "range_min_frac",    "range_max_frac", "bearing_frac", "area_px",
      "extent_bearing_px", "peak_level",     "mean_level",   "snr_annulus_db",
      "snr_range_row_db",  "behind_db",      "window_std",   "neighbours_50px"};
  if (feature < 0 || feature >= kRegionFeatureCount) return "unknown";
  return kNames[feature];
}

void validateRegionClassifier(const std::vector<RegionTree>& trees, double bias, double min_score,
                              const std::string& prefix) {
  const std::string f = prefix + "region_classifier_trees";
  if (trees.size() > static_cast<std::size_t>(kMaxTrees))
    fail(f + " (number of trees)", static_cast<double>(trees.size()), "<= 500");
  for (std::size_t k = 0; k < trees.size(); ++k) {
    const RegionTree& t = trees[k];
    const std::string tk = f + "[" + std::to_string(k) + "].";
    const std::size_t n = t.feature.size();
    if (n < 1 || n > static_cast<std::size_t>(kMaxNodes))
      fail(tk + "feature (number of nodes)", static_cast<double>(n), "in [1, 255]");
    const char* names[4] = {"threshold", "left", "right", "value"};
    const std::size_t sizes[4] = {t.threshold.size(), t.left.size(), t.right.size(),
                                  t.value.size()};
    for (int j = 0; j < 4; ++j)
      if (sizes[j] != n)
        fail(tk + names[j] + " (length)", static_cast<double>(sizes[j]),
             "the length of feature (" + std::to_string(n) + ")");
    for (std::size_t i = 0; i < n; ++i) {
      const std::string at = "[" + std::to_string(i) + "]";
      if (t.feature[i] < -1 || t.feature[i] >= kRegionFeatureCount)
        fail(tk + "feature" + at, t.feature[i],
             "in [-1, " + std::to_string(kRegionFeatureCount - 1) + "] (-1 = leaf)");
      if (t.feature[i] < 0) {
        if (!std::isfinite(t.value[i]) || std::abs(t.value[i]) > kMaxMagnitude)
          fail(tk + "value" + at, t.value[i], "finite in [-100, 100]");
        continue;
      }
      if (!std::isfinite(t.threshold[i])) fail(tk + "threshold" + at, t.threshold[i], "finite");
      const std::string children =
          "in [" + std::to_string(i + 1) + ", " + std::to_string(n - 1) + "] (after its parent)";
      if (t.left[i] <= static_cast<int>(i) || t.left[i] >= static_cast<int>(n))
        fail(tk + "left" + at, t.left[i], children);
      if (t.right[i] <= static_cast<int>(i) || t.right[i] >= static_cast<int>(n))
        fail(tk + "right" + at, t.right[i], children);
    }
  }
  if (!std::isfinite(bias) || std::abs(bias) > kMaxMagnitude)
    fail(prefix + "region_classifier_bias", bias, "finite in [-100, 100]");
  if (!std::isfinite(min_score) || std::abs(min_score) > kMaxMagnitude)
    fail(prefix + "region_classifier_min_score", min_score, "finite in [-100, 100]");
}

RegionClassifier::RegionClassifier(std::vector<RegionTree> trees, double bias, double min_score)
    : trees_(std::move(trees)), bias_(bias), min_score_(min_score) {
  validateRegionClassifier(trees_, bias_, min_score_, "RegionClassifier.");
}

double RegionClassifier::score(const RegionFeatures& x) const {
  double s = bias_;
  for (const RegionTree& t : trees_) {
    std::size_t i = 0;
    while (t.feature[i] >= 0) {
      // Single precision, as scikit-learn's trees see their input (children follow parents,
      // so the walk ends at a leaf).
      const double v =
          static_cast<double>(static_cast<float>(x[static_cast<std::size_t>(t.feature[i])]));
      i = static_cast<std::size_t>(v <= t.threshold[i] ? t.left[i] : t.right[i]);
    }
    s += t.value[i];
  }
  return s;
}

RegionFeatureExtractor::RegionFeatureExtractor()
    : annulus_(RegionBackground::kAnnulus, 2, 4, 0.0, 0),
      range_row_(RegionBackground::kRangeRow, 2, 4, 0.0, 0) {}

void RegionFeatureExtractor::prepare(const cv::Mat& level, const cv::Mat& foreground,
                                     int threshold) {
  annulus_.prepare(level, foreground, threshold);  // checks the types and sizes
  range_row_.prepare(level, foreground, threshold);
  level_ = level;
  row_median_ = rangeRowMedians(level);  // as RegionContrastTest's range-row background
}

RegionFeatures RegionFeatureExtractor::measure(const std::vector<PixelRC>& region, int r0, int r1,
                                               int c0, int c1,
                                               const std::vector<cv::Point2d>& centroids,
                                               std::size_t self) {
  RegionFeatures x{};
  if (region.empty() || level_.empty() || self >= centroids.size()) return x;
  const int rows = level_.rows, cols = level_.cols;
  const cv::Point2d me = centroids[self];
  x[kFeatRangeMinFrac] = static_cast<double>(r0) / rows;
  x[kFeatRangeMaxFrac] = static_cast<double>(r1) / rows;
  x[kFeatBearingFrac] = me.x / cols;
  x[kFeatAreaPx] = static_cast<double>(region.size());
  x[kFeatExtentBearingPx] = c1 - c0 + 1;
  const RegionContrast a = annulus_.measure(region, r0, r1, c0, c1);
  x[kFeatPeakLevel] = a.echo_peak;
  x[kFeatMeanLevel] = a.echo_mean;
  x[kFeatSnrAnnulusDb] = a.snr_db;
  x[kFeatSnrRangeRowDb] = range_row_.measure(region, r0, r1, c0, c1).snr_db;

  // Behind: the kBehindSamples samples after the last region row of each beam it covers,
  // against the mean row median of the kBehindSamples rows after its far edge.
  last_row_.assign(static_cast<std::size_t>(c1 - c0 + 1), -1);
  for (const PixelRC& p : region) {
    int& l = last_row_[static_cast<std::size_t>(p.col - c0)];
    l = std::max(l, p.row);
  }
  std::int64_t bsum = 0, bn = 0;
  for (int c = c0; c <= c1; ++c) {
    const int l = last_row_[static_cast<std::size_t>(c - c0)];
    if (l < 0) continue;
    for (int r = l + 1; r <= std::min(rows - 1, l + kBehindSamples); ++r, ++bn)
      bsum += level_.at<std::uint8_t>(r, c);
  }
  double ref = 0.0;
  int nref = 0;
  for (int r = r1 + 1; r <= std::min(rows - 1, r1 + kBehindSamples); ++r, ++nref)
    ref += row_median_[static_cast<std::size_t>(r)];
  x[kFeatBehindDb] = (bn > 0 && nref > 0)
                         ? db(static_cast<double>(bsum) / static_cast<double>(bn), ref / nref)
                         : 0.0;

  // Texture: the levels of the bounding box grown by kWindowPad, the region left out.
  const int a0 = std::max(0, r0 - kWindowPad), a1 = std::min(rows - 1, r1 + kWindowPad);
  const int b0 = std::max(0, c0 - kWindowPad), b1 = std::min(cols - 1, c1 + kWindowPad);
  in_region_.create(a1 - a0 + 1, b1 - b0 + 1, CV_8UC1);
  in_region_.setTo(0);
  for (const PixelRC& p : region) in_region_.at<std::uint8_t>(p.row - a0, p.col - b0) = 1;
  double s = 0.0, s2 = 0.0;
  std::int64_t n = 0;
  for (int r = a0; r <= a1; ++r) {
    const std::uint8_t* lv = level_.ptr<std::uint8_t>(r);
    const std::uint8_t* in = in_region_.ptr<std::uint8_t>(r - a0);
    for (int c = b0; c <= b1; ++c) {
      if (in[c - b0]) continue;
      const double v = lv[c];
      s += v;
      s2 += v * v;
      ++n;
    }
  }
  if (n > 0) {
    const double m = s / static_cast<double>(n);
    x[kFeatWindowStd] = std::sqrt(std::max(0.0, s2 / static_cast<double>(n) - m * m));
  }

  int near = 0;
  for (std::size_t k = 0; k < centroids.size(); ++k)
    if (k != self && std::hypot(centroids[k].x - me.x, centroids[k].y - me.y) < kNeighbourRadius)
      ++near;
  x[kFeatNeighbours50] = near;
  return x;
}

}  // namespace hrov_sonar
