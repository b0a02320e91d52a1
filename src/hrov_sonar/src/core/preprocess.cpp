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

}  // namespace hrov_sonar
