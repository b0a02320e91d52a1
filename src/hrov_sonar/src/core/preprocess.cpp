#include "hrov_sonar/preprocess.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace hrov_sonar {
namespace {

void requireMono8(const cv::Mat& m, const char* who) {
  if (m.empty() || m.type() != CV_8UC1 || m.dims != 2)
    throw std::invalid_argument(std::string(who) +
                                ": image must be a non-empty mono8 (CV_8UC1) image");
}

void requireWindow(int window, const char* who) {
  if (window < 3 || window > 15 || window % 2 == 0)
    throw std::invalid_argument(std::string(who) + ": window must be odd in [3, 15], got " +
                                std::to_string(window));
}

}  // namespace

const char* toString(SpeckleFilter f) {
  switch (f) {
    case SpeckleFilter::kMedian:
      return "median";
    case SpeckleFilter::kLee:
      return "lee";
    case SpeckleFilter::kNone:
    default:
      return "none";
  }
}

SpeckleFilter speckleFilterFromString(const std::string& name) {
  if (name == "none") return SpeckleFilter::kNone;
  if (name == "median") return SpeckleFilter::kMedian;
  if (name == "lee") return SpeckleFilter::kLee;
  throw std::invalid_argument("must be one of none, median, lee; got '" + name + "'");
}

void normalizeRangeGain(const cv::Mat& raw, cv::Mat& out, int percentile, double max_gain) {
  requireMono8(raw, "normalizeRangeGain");
  if (percentile < 1 || percentile > 99)
    throw std::invalid_argument("normalizeRangeGain: percentile must be in [1, 99], got " +
                                std::to_string(percentile));
  if (!std::isfinite(max_gain) || max_gain < 1.0 || max_gain > 100.0)
    throw std::invalid_argument("normalizeRangeGain: max_gain must be in [1, 100], got " +
                                std::to_string(max_gain));
  const int rows = raw.rows, cols = raw.cols;
  // Rank of the percentile within a row: the smallest level whose cumulative count reaches it.
  const int rank = std::max(1, static_cast<int>(std::ceil(percentile / 100.0 * cols)));
  std::vector<int> level(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    std::array<int, 256> h{};
    const std::uint8_t* p = raw.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) ++h[p[c]];
    int acc = 0, v = 0;
    for (; v < 255; ++v) {
      acc += h[static_cast<std::size_t>(v)];
      if (acc >= rank) break;
    }
    level[static_cast<std::size_t>(r)] = v;
  }
  std::vector<int> sorted = level;
  std::nth_element(sorted.begin(), sorted.begin() + rows / 2, sorted.end());
  const double target = std::max(1, sorted[static_cast<std::size_t>(rows / 2)]);
  out.create(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    const double g = std::clamp(target / std::max(1, level[static_cast<std::size_t>(r)]),
                                1.0 / max_gain, max_gain);
    std::array<std::uint8_t, 256> lut;
    for (int i = 0; i < 256; ++i)
      lut[static_cast<std::size_t>(i)] = cv::saturate_cast<std::uint8_t>(i * g);
    const std::uint8_t* p = raw.ptr<std::uint8_t>(r);
    std::uint8_t* q = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) q[c] = lut[p[c]];
  }
}

void medianSpeckle(const cv::Mat& raw, cv::Mat& out, int window) {
  requireMono8(raw, "medianSpeckle");
  requireWindow(window, "medianSpeckle");
  cv::medianBlur(raw, out, window);
}

void leeSpeckle(const cv::Mat& raw, cv::Mat& out, int window, double noise_cv) {
  requireMono8(raw, "leeSpeckle");
  requireWindow(window, "leeSpeckle");
  if (!std::isfinite(noise_cv) || noise_cv <= 0.0 || noise_cv > 2.0)
    throw std::invalid_argument("leeSpeckle: noise_cv must be in (0, 2], got " +
                                std::to_string(noise_cv));
  cv::Mat x, m, m2;
  raw.convertTo(x, CV_32F);
  const cv::Size k(window, window);
  cv::boxFilter(x, m, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(x.mul(x), m2, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  const float cu2 = static_cast<float>(noise_cv * noise_cv);
  out.create(raw.rows, raw.cols, CV_8UC1);
  for (int r = 0; r < raw.rows; ++r) {
    const float* px = x.ptr<float>(r);
    const float* pm = m.ptr<float>(r);
    const float* pm2 = m2.ptr<float>(r);
    std::uint8_t* q = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < raw.cols; ++c) {
      const float mean = pm[c], var = std::max(0.0f, pm2[c] - mean * mean);
      // Ci^2 = var / mean^2; k = 1 - Cu^2 / Ci^2 = 1 - Cu^2 mean^2 / var (0 where var = 0).
      const float kk = var > 0.0f ? std::max(0.0f, 1.0f - cu2 * mean * mean / var) : 0.0f;
      q[c] = cv::saturate_cast<std::uint8_t>(mean + kk * (px[c] - mean));
    }
  }
}

PersistenceFilter::PersistenceFilter(int min_pings, int gate_px)
    : min_pings_(min_pings), gate_px_(gate_px) {
  if (min_pings < 1 || min_pings > 50)
    throw std::invalid_argument("PersistenceFilter: min_pings must be in [1, 50], got " +
                                std::to_string(min_pings));
  if (gate_px < 0 || gate_px > 50)
    throw std::invalid_argument("PersistenceFilter: gate_px must be in [0, 50], got " +
                                std::to_string(gate_px));
}

std::vector<bool> PersistenceFilter::update(int rows, int cols,
                                            const std::vector<std::vector<cv::Point>>& candidates) {
  std::vector<bool> keep(candidates.size(), true);
  if (min_pings_ <= 1) return keep;
  const bool have_prev = !streak_.empty() && streak_.rows == rows && streak_.cols == cols;
  if (have_prev) {
    if (gate_px_ > 0)
      cv::dilate(
          streak_, dilated_,
          cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * gate_px_ + 1, 2 * gate_px_ + 1)));
    else
      streak_.copyTo(dilated_);
  }
  cv::Mat next = cv::Mat::zeros(rows, cols, CV_8UC1);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    int prev = 0;
    if (have_prev)
      for (const cv::Point& p : candidates[i])
        prev = std::max(prev, static_cast<int>(dilated_.at<std::uint8_t>(p)));
    const int s = std::min(prev + 1, min_pings_);  // capped: only ">= min_pings" matters
    for (const cv::Point& p : candidates[i])
      next.at<std::uint8_t>(p) = static_cast<std::uint8_t>(s);
    keep[i] = s >= min_pings_;
  }
  streak_ = next;
  return keep;
}

// ---------------------------------------------------------------------------------------
// Region contrast test (issue 18)

const char* toString(RegionBackground b) {
  switch (b) {
    case RegionBackground::kAnnulus:
      return "annulus";
    case RegionBackground::kRangeRow:
      return "range_row";
    case RegionBackground::kNone:
      break;
  }
  return "none";
}

RegionBackground regionBackgroundFromString(const std::string& name) {
  if (name == "none") return RegionBackground::kNone;
  if (name == "annulus") return RegionBackground::kAnnulus;
  if (name == "range_row") return RegionBackground::kRangeRow;
  throw std::invalid_argument("must be one of none, annulus, range_row; got '" + name + "'");
}

RegionContrastTest::RegionContrastTest(RegionBackground background, int guard_px, int ring_px,
                                       double min_snr_db, int min_peak_level)
    : background_(background),
      guard_(guard_px),
      ring_(ring_px),
      min_snr_db_(min_snr_db),
      min_peak_level_(min_peak_level) {
  if (background != RegionBackground::kNone && background != RegionBackground::kAnnulus &&
      background != RegionBackground::kRangeRow)
    throw std::invalid_argument(
        "RegionContrastTest: background must be none, annulus or range_row");
  if (guard_px < 0 || guard_px > 20)
    throw std::invalid_argument("RegionContrastTest: guard_px must be in [0, 20], got " +
                                std::to_string(guard_px));
  if (ring_px < 1 || ring_px > 30)
    throw std::invalid_argument("RegionContrastTest: ring_px must be in [1, 30], got " +
                                std::to_string(ring_px));
  if (!std::isfinite(min_snr_db) || min_snr_db < -20.0 || min_snr_db > 40.0)
    throw std::invalid_argument("RegionContrastTest: min_snr_db must be finite in [-20, 40], got " +
                                std::to_string(min_snr_db));
  if (min_peak_level < 0 || min_peak_level > 255)
    throw std::invalid_argument("RegionContrastTest: min_peak_level must be in [0, 255], got " +
                                std::to_string(min_peak_level));
}

std::vector<double> rangeRowMedians(const cv::Mat& level) {
  requireMono8(level, "rangeRowMedians");
  std::vector<double> med(static_cast<std::size_t>(level.rows), 0.0);
  const int half = level.cols / 2;
  for (int r = 0; r < level.rows; ++r) {
    std::array<int, 256> h{};
    const std::uint8_t* row = level.ptr<std::uint8_t>(r);
    for (int c = 0; c < level.cols; ++c) ++h[row[c]];
    int acc = 0, v = 0;
    while ((acc += h[static_cast<std::size_t>(v)]) <= half) ++v;
    med[static_cast<std::size_t>(r)] = v;
  }
  return med;
}
void RegionContrastTest::prepare(const cv::Mat& level, const cv::Mat& foreground, int threshold) {
  requireMono8(level, "RegionContrastTest::prepare");
  requireMono8(foreground, "RegionContrastTest::prepare");
  if (level.size() != foreground.size())
    throw std::invalid_argument("RegionContrastTest::prepare: level and foreground sizes differ");
  level_ = level;
  foreground_ = foreground;
  threshold_ = threshold;
  if (background_ != RegionBackground::kRangeRow) return;
  row_median_ = rangeRowMedians(level);
}

RegionContrast RegionContrastTest::measure(const std::vector<PixelRC>& region, int r0, int r1,
                                           int c0, int c1) {
  RegionContrast m;
  if (region.empty() || level_.empty()) return m;
  std::int64_t sum = 0;
  for (const PixelRC& p : region) {
    const int v = level_.at<std::uint8_t>(p.row, p.col);
    sum += v;
    m.echo_peak = std::max(m.echo_peak, v);
  }
  m.echo_mean = static_cast<double>(sum) / static_cast<double>(region.size());
  m.background = m.echo_mean;
  if (background_ == RegionBackground::kRangeRow) {
    double b = 0.0;
    for (int r = r0; r <= r1; ++r) b += row_median_[static_cast<std::size_t>(r)];
    m.background = b / static_cast<double>(r1 - r0 + 1);
  } else if (background_ == RegionBackground::kAnnulus) {
    // Window around the region's box, clipped to the image; ring = (guard, guard + ring].
    const int pad = guard_ + ring_;
    const int y0 = std::max(0, r0 - pad), y1 = std::min(level_.rows - 1, r1 + pad);
    const int x0 = std::max(0, c0 - pad), x1 = std::min(level_.cols - 1, c1 + pad);
    mask_.create(y1 - y0 + 1, x1 - x0 + 1, CV_8UC1);
    mask_.setTo(0);
    for (const PixelRC& p : region) mask_.at<std::uint8_t>(p.row - y0, p.col - x0) = 255;
    if (guard_ > 0)
      cv::dilate(mask_, inner_, cv::Mat::ones(2 * guard_ + 1, 2 * guard_ + 1, CV_8UC1));
    else
      mask_.copyTo(inner_);
    cv::dilate(mask_, outer_, cv::Mat::ones(2 * pad + 1, 2 * pad + 1, CV_8UC1));
    std::int64_t bsum = 0, n = 0;
    for (int y = 0; y < mask_.rows; ++y) {
      const std::uint8_t* in = inner_.ptr<std::uint8_t>(y);
      const std::uint8_t* out = outer_.ptr<std::uint8_t>(y);
      const std::uint8_t* lv = level_.ptr<std::uint8_t>(y + y0) + x0;
      const std::uint8_t* fg = foreground_.ptr<std::uint8_t>(y + y0) + x0;
      for (int x = 0; x < mask_.cols; ++x) {
        if (!out[x] || in[x] || fg[x] > threshold_) continue;
        bsum += lv[x];
        ++n;
      }
    }
    if (n > 0) m.background = static_cast<double>(bsum) / static_cast<double>(n);
  }
  m.snr_db = 10.0 * std::log10(std::max(m.echo_mean, 1.0) / std::max(m.background, 1.0));
  return m;
}

}  // namespace hrov_sonar
