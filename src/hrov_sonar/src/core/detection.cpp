#include "hrov_sonar/detection.h"

#include <algorithm>

#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>

namespace hrov_sonar {

namespace {

// The 8 neighbours of a pixel as a ring: UL, U, UR, R, DR, D, DL, L. Two active neighbours
// that touch each other (ring neighbours, or two edge neighbours such as U and R) are
// already in the same component, so one union per group of touching active neighbours is
// enough. kRingGroups[mask] lists one representative ring position per group.
struct RingGroups {
  std::uint8_t n = 0;
  std::uint8_t rep[4] = {0, 0, 0, 0};
};

std::array<RingGroups, 256> makeRingGroups() {
  std::array<RingGroups, 256> table{};
  auto touching = [](int a, int b) {
    const int d = (a - b + 8) % 8;
    if (d == 1 || d == 7) return true;                          // ring neighbours
    return (d == 2 || d == 6) && (a % 2 == 1) && (b % 2 == 1);  // two edge neighbours
  };
  for (int mask = 0; mask < 256; ++mask) {
    int seen = 0;
    RingGroups g;
    for (int i = 0; i < 8; ++i) {
      if (!(mask & (1 << i)) || (seen & (1 << i))) continue;
      g.rep[g.n++] = static_cast<std::uint8_t>(i);
      int stack[8], top = 0;
      stack[top++] = i;
      seen |= 1 << i;
      while (top > 0) {
        const int a = stack[--top];
        for (int b = 0; b < 8; ++b) {
          if ((mask & (1 << b)) && !(seen & (1 << b)) && touching(a, b)) {
            seen |= 1 << b;
            stack[top++] = b;
          }
        }
      }
    }
    table[static_cast<std::size_t>(mask)] = g;
  }
  return table;
}

const std::array<RingGroups, 256>& ringGroups() {
  static const std::array<RingGroups, 256> table = makeRingGroups();
  return table;
}

std::string describeType(const cv::Mat& m) {
  std::ostringstream os;
  os << "depth " << m.depth() << " (CV_8U is " << CV_8U << "), " << m.channels() << " channel(s)";
  return os.str();
}

}  // namespace

namespace {
std::string n20Text(const N20Counter& c, int t) {
  if (t >= c.exactFrom()) return std::to_string(c.count(t));
  return "at least " + std::to_string(c.lowerBound(t));
}
}  // namespace

void DetectorConfig::validate() const {
  if (!std::isfinite(power_law_exponent) || power_law_exponent < 0.0)
    throw std::invalid_argument("DetectorConfig.power_law_exponent must be finite and >= 0, got " +
                                std::to_string(power_law_exponent));
  if (!std::isfinite(power_law_gain) || power_law_gain <= 0.0)
    throw std::invalid_argument("DetectorConfig.power_law_gain must be finite and > 0, got " +
                                std::to_string(power_law_gain));
  if (n20_area_px < 1)
    throw std::invalid_argument("DetectorConfig.n20_area_px must be >= 1, got " +
                                std::to_string(n20_area_px));
  if (n20_max_count < 0)
    throw std::invalid_argument("DetectorConfig.n20_max_count must be >= 0, got " +
                                std::to_string(n20_max_count));
  if (min_obstacle_area_px < 0)
    throw std::invalid_argument("DetectorConfig.min_obstacle_area_px must be >= 0, got " +
                                std::to_string(min_obstacle_area_px));
  if (!std::isfinite(n20_search_budget) || n20_search_budget < 0.0)
    throw std::invalid_argument("DetectorConfig.n20_search_budget must be finite and >= 0, got " +
                                std::to_string(n20_search_budget));
  if (max_threshold_steps < 0)
    throw std::invalid_argument("DetectorConfig.max_threshold_steps must be >= 0, got " +
                                std::to_string(max_threshold_steps));
  if (range_gain_percentile < 1 || range_gain_percentile > 99)
    throw std::invalid_argument("DetectorConfig.range_gain_percentile must be in [1, 99], got " +
                                std::to_string(range_gain_percentile));
  if (!std::isfinite(range_gain_max) || range_gain_max < 1.0 || range_gain_max > 100.0)
    throw std::invalid_argument("DetectorConfig.range_gain_max must be in [1, 100], got " +
                                std::to_string(range_gain_max));
  if (speckle_filter != SpeckleFilter::kNone && speckle_filter != SpeckleFilter::kMedian &&
      speckle_filter != SpeckleFilter::kLee)
    throw std::invalid_argument("DetectorConfig.speckle_filter must be none, median or lee");
  if (speckle_window_px < 3 || speckle_window_px > 15 || speckle_window_px % 2 == 0)
    throw std::invalid_argument("DetectorConfig.speckle_window_px must be odd in [3, 15], got " +
                                std::to_string(speckle_window_px));
  if (!std::isfinite(lee_noise_cv) || lee_noise_cv <= 0.0 || lee_noise_cv > 2.0)
    throw std::invalid_argument("DetectorConfig.lee_noise_cv must be in (0, 2], got " +
                                std::to_string(lee_noise_cv));
  if (min_persistence_pings < 1 || min_persistence_pings > 50)
    throw std::invalid_argument("DetectorConfig.min_persistence_pings must be in [1, 50], got " +
                                std::to_string(min_persistence_pings));
  if (persistence_gate_px < 0 || persistence_gate_px > 50)
    throw std::invalid_argument("DetectorConfig.persistence_gate_px must be in [0, 50], got " +
                                std::to_string(persistence_gate_px));
  if (region_contrast != RegionBackground::kNone && region_contrast != RegionBackground::kAnnulus &&
      region_contrast != RegionBackground::kRangeRow)
    throw std::invalid_argument(
        "DetectorConfig.region_contrast must be none, annulus or range_row");
  if (!std::isfinite(region_min_snr_db) || region_min_snr_db < -20.0 || region_min_snr_db > 40.0)
    throw std::invalid_argument("DetectorConfig.region_min_snr_db must be in [-20, 40] dB, got " +
                                std::to_string(region_min_snr_db));
  if (region_min_peak_level < 0 || region_min_peak_level > 255)
    throw std::invalid_argument("DetectorConfig.region_min_peak_level must be in [0, 255], got " +
                                std::to_string(region_min_peak_level));
  if (region_guard_px < 0 || region_guard_px > 20)
    throw std::invalid_argument("DetectorConfig.region_guard_px must be in [0, 20], got " +
                                std::to_string(region_guard_px));
  if (region_ring_px < 1 || region_ring_px > 30)
    throw std::invalid_argument("DetectorConfig.region_ring_px must be in [1, 30], got " +
                                std::to_string(region_ring_px));
  validateRegionClassifier(region_classifier_trees, region_classifier_bias,
                           region_classifier_min_score, "DetectorConfig.");
}

const char* toString(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kOk:
      return "ok";
    case DetectionStatus::kEmptyImage:
      return "empty_image";
    case DetectionStatus::kInvalidType:
      return "invalid_type";
    case DetectionStatus::kUniformImage:
      return "uniform_image";
    case DetectionStatus::kThresholdSearchFailed:
      return "threshold_search_failed";
  }
  return "unknown";
}

const char* toString(Side side) { return side == Side::kLeft ? "left" : "right"; }

double DetectionResult::closestDistance() const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : obstacles) best = std::min(best, o.distance_m);
  return best;
}

std::array<std::uint8_t, 256> powerLawLut(double exponent, double gain) {
  if (!std::isfinite(exponent) || exponent < 0.0)
    throw std::invalid_argument("power-law exponent must be finite and >= 0, got " +
                                std::to_string(exponent));
  if (!std::isfinite(gain) || gain < 0.0)
    throw std::invalid_argument("power-law gain must be finite and >= 0, got " +
                                std::to_string(gain));
  // Eq. (6.3) y = c x^r on [0,1]-scaled levels. Same arithmetic as skimage 0.19
  // _adjust_gamma_u8: lut = 255 * gain * linspace(0, 1, 256) ** gamma, clipped at 255 and
  // truncated by astype(uint8). linspace gives i * (1/255) and exactly 1 for the last entry.
  std::array<std::uint8_t, 256> lut{};
  const double k = 255.0 * gain;
  const double step = 1.0 / 255.0;
  for (int i = 0; i < 256; ++i) {
    const double x = (i == 255) ? 1.0 : i * step;
    const double y = std::min(k * std::pow(x, exponent), 255.0);
    lut[i] = static_cast<std::uint8_t>(y);
  }
  return lut;
}

cv::Mat applyPowerLaw(const cv::Mat& raw, double exponent, double gain) {
  if (raw.type() != CV_8UC1)
    throw std::invalid_argument("applyPowerLaw: expected a mono8 (CV_8UC1) image, got " +
                                describeType(raw));
  const auto lut = powerLawLut(exponent, gain);
  cv::Mat lut_mat(1, 256, CV_8UC1, const_cast<std::uint8_t*>(lut.data()));
  cv::Mat out;
  cv::LUT(raw, lut_mat, out);
  return out;
}

int otsuThreshold(const std::array<std::int64_t, 256>& hist) {
  int lo = 0;
  while (lo < 256 && hist[lo] == 0) ++lo;
  if (lo == 256) return -1;
  int hi = 255;
  while (hist[hi] == 0) --hi;
  if (lo == hi) return lo;  // threshold_otsu returns the value of a uniform image
  // skimage.filters.threshold_otsu on an integer image: bins are the integer levels
  // lo..hi (histogram(source_range='image')). Same operation order as numpy so that ties
  // resolve identically (argmax takes the first maximum).
  const int n = hi - lo + 1;
  std::vector<std::int64_t> w1(n), w2(n), s1(n), s2(n);
  std::int64_t a = 0, b = 0;
  for (int i = 0; i < n; ++i) {
    a += hist[lo + i];
    b += hist[lo + i] * (lo + i);
    w1[i] = a;
    s1[i] = b;
  }
  a = 0;
  b = 0;
  for (int i = n - 1; i >= 0; --i) {
    a += hist[lo + i];
    b += hist[lo + i] * (lo + i);
    w2[i] = a;
    s2[i] = b;
  }
  int best = 0;
  double best_var = -1.0;
  for (int i = 0; i < n - 1; ++i) {
    const double m1 = static_cast<double>(s1[i]) / static_cast<double>(w1[i]);
    const double m2 = static_cast<double>(s2[i + 1]) / static_cast<double>(w2[i + 1]);
    const double d = m1 - m2;
    const double v = static_cast<double>(w1[i] * w2[i + 1]) * (d * d);
    if (v > best_var) {
      best_var = v;
      best = i;
    }
  }
  return lo + best;
}

// ---------------------------------------------------------------------------------------
// N20Counter

namespace {

// Root of i's tree with path halving; roots hold a negative size.
inline std::int32_t findRoot(std::int32_t* parent, std::int32_t i) {
  while (parent[i] > 0) {
    const std::int32_t up = parent[i];
    if (parent[up] > 0) parent[i] = parent[up];
    i = up;
  }
  return i;
}

// 256-bin histogram of a CV_8UC1 image, four interleaved partial histograms to avoid the
// store-to-load stall of incrementing the same bin repeatedly (dark water is all zeros).
void histogram8u(const cv::Mat& image, std::array<std::int64_t, 256>& hist) {
  std::array<std::array<std::uint32_t, 256>, 4> part{};
  for (int r = 0; r < image.rows; ++r) {
    const std::uint8_t* row = image.ptr<std::uint8_t>(r);
    int c = 0;
    for (; c + 4 <= image.cols; c += 4) {
      ++part[0][row[c]];
      ++part[1][row[c + 1]];
      ++part[2][row[c + 2]];
      ++part[3][row[c + 3]];
    }
    for (; c < image.cols; ++c) ++part[0][row[c]];
  }
  for (int i = 0; i < 256; ++i)
    hist[i] = static_cast<std::int64_t>(part[0][i]) + part[1][i] + part[2][i] + part[3][i];
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the isolated-pixel pass reads 8 flag bytes as a little-endian word"
#endif

// Largest value of a row (vectorises to pmaxub).
inline int rowMax(const std::uint8_t* row, int n) {
  std::uint8_t m = 0;
  for (int c = 0; c < n; ++c) m = std::max(m, row[c]);
  return m;
}

}  // namespace

std::int32_t N20Counter::find(std::int32_t i) { return findRoot(parent_.data(), i); }

void N20Counter::compute(const cv::Mat& image, int t_min, int prune_above) {
  computeImpl(image, t_min, nullptr, prune_above);
}

void N20Counter::computeImpl(const cv::Mat& image, int t_min,
                             const std::array<std::int64_t, 256>* known_hist, int prune_above) {
  if (image.type() != CV_8UC1 || image.dims != 2)
    throw std::invalid_argument("N20Counter: expected a mono8 (CV_8UC1) image, got " +
                                describeType(image));
  if (t_min < -1 || t_min > 255)
    throw std::invalid_argument("N20Counter: t_min must be in [-1, 255], got " +
                                std::to_string(t_min));
  const int rows = image.rows, cols = image.cols;
  const std::int64_t padded = static_cast<std::int64_t>(rows + 2) * (cols + 2);
  if (padded > std::numeric_limits<std::int32_t>::max() / 2)
    throw std::invalid_argument("N20Counter: image too large");
  const int stride = cols + 2;

  // Reset the state of the previous call: only the pixels it touched.
  if (static_cast<std::int64_t>(parent_.size()) != padded || rows != rows_ || cols != cols_) {
    parent_.assign(static_cast<std::size_t>(padded), 0);
  } else {
    for (std::int32_t p : order_) parent_[static_cast<std::size_t>(p)] = 0;
  }
  rows_ = rows;
  cols_ = cols;
  stride_ = stride;
  t_min_ = t_min;
  exact_from_ = t_min;
  counts_.fill(0);
  lower_.fill(0);

  std::array<std::int64_t, 256> hist{};
  if (known_hist != nullptr) {
    hist = *known_hist;
  } else {
    histogram8u(image, hist);
  }
  cv::copyMakeBorder(image, padded_, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));

  // Isolated foreground pixels: p is a one-pixel component of {image > t} exactly for
  // max(8 neighbours) <= t < value(p). Their count is a lower bound of N20(t) that costs a
  // local (vectorised) look at each pixel; counted as interval starts / ends over t.
  std::array<std::int32_t, 257> iso_start{}, iso_end{};
  if (prune_above >= 0) {
    nbr_max_.resize(static_cast<std::size_t>(cols) + 8);
    flags_.resize(static_cast<std::size_t>(cols) + 8);
    std::uint8_t* m = nbr_max_.data();
    std::uint8_t* flag = flags_.data();
    const int tm = t_min;
    for (int r = 0; r < rows; ++r) {
      const std::uint8_t* row = padded_.ptr<std::uint8_t>(r + 1) + 1;
      if (rowMax(row, cols) <= tm) continue;
      const std::uint8_t* up = row - stride;
      const std::uint8_t* dn = row + stride;
      for (int c = 0; c < cols; ++c) {
        std::uint8_t a = std::max(up[c - 1], up[c]);
        a = std::max(a, up[c + 1]);
        a = std::max(a, row[c - 1]);
        a = std::max(a, row[c + 1]);
        a = std::max(a, dn[c - 1]);
        a = std::max(a, dn[c]);
        a = std::max(a, dn[c + 1]);
        m[c] = a;
      }
      for (int c = 0; c < cols; ++c)
        flag[c] = static_cast<std::uint8_t>((row[c] > m[c]) & (row[c] > tm));
      for (int c = cols; c < cols + 8; ++c) flag[c] = 0;
      for (int c = 0; c < cols; c += 8) {
        std::uint64_t word;
        std::memcpy(&word, flag + c, sizeof(word));
        if (word == 0) continue;
        // Gather the 0/1 bytes into 8 bits (byte i -> bit 7 - i; all partial products
        // land on distinct bits, so no carries), then visit the set bits only.
        unsigned bits = static_cast<unsigned>((word * 0x8040201008040201ULL) >> 56);
        while (bits != 0) {
          const int j = c + 7 - __builtin_ctz(bits);
          bits &= bits - 1;
          // isolated for t in [max(m, t_min), v - 1]
          ++iso_start[std::max<int>(m[j], tm) + 1];
          ++iso_end[row[j] + 1];
        }
      }
    }
  }
  {
    std::int32_t iso = 0;
    for (int t = t_min; t <= 255; ++t) {
      iso += iso_start[t + 1] - iso_end[t + 1];
      lower_[t + 1] = iso;
    }
  }
  proven_.fill(0);
  proven_levels_ = 0;
  proof_work_ = 0;
  if (prune_above >= 0) {
    // N20(t) >= isolated(t) > prune_above for t < exact_from_: these levels, which hold most
    // of the foreground pixels, need not be built.
    while (exact_from_ < 255 && lower_[exact_from_ + 1] > prune_above) ++exact_from_;
  }
  if (prune_above >= 0 && proof_budget_ > 0.0 && small_area_ > 1 && exact_from_ >= 0) {
    // Worst case: a frame without isolated pixels (e.g. coarse speckle) leaves most pixels
    // above exact_from_. The early-exit search proves N20 > prune_above level by level from
    // the bottom, cheaply while small components are plentiful; it stops at the first level
    // it cannot prove (or when its work cap is spent) and the exact pass starts there.
    std::int64_t above = 0;
    for (int level = exact_from_ + 1; level < 256; ++level) above += hist[level];
    const std::int64_t npx = static_cast<std::int64_t>(rows) * cols;
    if (above > std::max<std::int64_t>(4096, npx / 64)) {
      const int nch = (cols + 31) / 32;
      chunk_max_.resize(static_cast<std::size_t>(rows) * nch);
      for (int r = 0; r < rows; ++r) {
        const std::uint8_t* row = image.ptr<std::uint8_t>(r);
        std::uint8_t* cm = chunk_max_.data() + static_cast<std::size_t>(r) * nch;
        for (int ch = 0; ch < nch; ++ch) {
          const int c0 = ch * 32;
          cm[ch] = static_cast<std::uint8_t>(rowMax(row + c0, std::min(cols, c0 + 32) - c0));
        }
      }
      const auto budget = static_cast<std::int64_t>(proof_budget_ * static_cast<double>(npx));
      int t = exact_from_;
      while (t < 255) {
        int next = t + 1;  // {image > u} is the same set for u in [t, next - 1]
        while (next < 255 && hist[next] == 0) ++next;
        if (lower_[t + 1] <= prune_above) {
          int found = 0;
          if (!proveExceeds(t, prune_above, budget, &found, &proof_work_)) break;
          for (int u = t; u < next; ++u) proven_[u + 1] = found;
          ++proven_levels_;
        }
        t = next;
      }
      exact_from_ = t;
    }
  }

  // Bucket the pixels above exact_from_ by descending grey level.
  const int t0 = exact_from_;
  std::int32_t total = 0;
  for (int level = 255; level >= 0; --level) {
    level_start_[level] = total;
    if (level > t0) total += static_cast<std::int32_t>(hist[level]);
  }
  level_start_[256] = 0;
  order_.resize(static_cast<std::size_t>(total));
  if (total > 0) {
    std::array<std::int32_t, 256> fill{};
    for (int level = 0; level < 256; ++level) fill[level] = level_start_[level];
    std::int32_t* out = order_.data();
    for (int r = 0; r < rows; ++r) {
      const std::uint8_t* row = padded_.ptr<std::uint8_t>(r + 1) + 1;
      if (rowMax(row, cols) <= t0) continue;
      const std::int32_t base = (r + 1) * stride + 1;
      for (int c = 0; c < cols; ++c) {
        const int v = row[c];
        if (v > t0) out[fill[v]++] = base + c;
      }
    }
  }

  // Lower the threshold one level at a time: once all pixels of value `level` are in, the
  // forest holds the 8-connected components of {image > level - 1}.
  const std::int32_t ring[8] = {-stride - 1, -stride, -stride + 1, 1,
                                stride + 1,  stride,  stride - 1,  -1};
  const auto& groups = ringGroups();
  const std::int32_t s = small_area_;
  std::int32_t* parent = parent_.data();
  int small = 0;
  counts_[255 + 1] = 0;
  std::size_t k = 0;
  for (int level = 255; level > exact_from_; --level) {
    const std::size_t end = k + static_cast<std::size_t>(hist[level]);
    for (; k < end; ++k) {
      const std::int32_t p = order_[k];
      unsigned mask = 0;
      for (int j = 0; j < 8; ++j) mask |= static_cast<unsigned>(parent[p + ring[j]] != 0) << j;
      parent[p] = -1;
      if (1 < s) ++small;
      const RingGroups& g = groups[mask];
      std::int32_t rp = p;  // root of p's tree
      for (int j = 0; j < g.n; ++j) {
        const std::int32_t rq = findRoot(parent, p + ring[g.rep[j]]);
        if (rq == rp) continue;
        const std::int32_t sa = -parent[rp], sb = -parent[rq];
        const std::int32_t merged = sa + sb;
        small += (merged < s) - (sa < s) - (sb < s);
        if (sa >= sb) {
          parent[rq] = rp;
          parent[rp] = -merged;
        } else {
          parent[rp] = rq;
          parent[rq] = -merged;
          rp = rq;
        }
      }
    }
    counts_[level - 1 + 1] = small;
  }
}

bool N20Counter::proveExceeds(int t, int limit, std::int64_t budget, int* found,
                              std::int64_t* work) {
  const int rows = rows_, cols = cols_, stride = stride_;
  const std::size_t padded = static_cast<std::size_t>(rows + 2) * static_cast<std::size_t>(stride);
  if (mark_.size() != padded || epoch_ >= 0xFFFFFFF0u) {
    mark_.assign(padded, 0);
    epoch_ = 0;
  }
  epoch_ += 2;
  const std::uint32_t kVisited = epoch_, kLarge = epoch_ + 1;  // older stamps = unvisited
  const std::int32_t s = small_area_;
  fill_.resize(static_cast<std::size_t>(s));
  std::int32_t* fill = fill_.data();
  std::uint32_t* mark = mark_.data();
  const std::uint8_t* img = padded_.ptr<std::uint8_t>(0);  // continuous (copyMakeBorder)
  const std::int32_t ring[8] = {-stride - 1, -stride, -stride + 1, 1,
                                stride + 1,  stride,  stride - 1,  -1};
  const int nch = (cols + 31) / 32;
  const auto tv = static_cast<std::uint8_t>(t);
  *found = 0;
  for (int r = 0; r < rows; ++r) {
    const std::uint8_t* cm = chunk_max_.data() + static_cast<std::size_t>(r) * nch;
    const std::int32_t base = (r + 1) * stride + 1;
    *work += nch;
    if (*work > budget) return false;
    for (int ch = 0; ch < nch; ++ch) {
      if (cm[ch] <= tv) continue;
      const int c1 = std::min(cols, ch * 32 + 32);
      for (int c = ch * 32; c < c1; ++c) {
        const std::int32_t p = base + c;
        if (img[p] <= tv) continue;
        ++*work;
        if (mark[p] == kVisited || mark[p] == kLarge) continue;
        // Flood fill of p's component, stopped once it reaches s pixels (not small) or
        // touches a component already known to be large.
        std::int32_t n = 0;
        fill[n++] = p;
        mark[p] = kVisited;
        bool large = false;
        for (std::int32_t q = 0; q < n && !large; ++q) {
          const std::int32_t x = fill[q];
          for (int j = 0; j < 8; ++j) {
            const std::int32_t u = x + ring[j];
            if (img[u] <= tv) continue;
            const std::uint32_t mu = mark[u];
            if (mu == kVisited) continue;  // already in this fill
            if (mu == kLarge || n + 1 >= s) {
              large = true;
              break;
            }
            mark[u] = kVisited;
            fill[n++] = u;
          }
        }
        *work += n;
        if (large) {
          for (std::int32_t q = 0; q < n; ++q) mark[fill[q]] = kLarge;
        } else if (++*found > limit) {
          return true;
        }
        if (*work > budget) return false;
      }
    }
  }
  return false;  // the whole level was scanned: *found is then N20(t) exactly (<= limit)
}

int N20Counter::count(int t) const {
  if (t < exact_from_ || t > 255)
    throw std::out_of_range("N20Counter::count: threshold " + std::to_string(t) +
                            " outside the computed range [" + std::to_string(exact_from_) +
                            ", 255]");
  return counts_[t + 1];
}

int N20Counter::isolatedCount(int t) const {
  if (t < t_min_ || t > 255)
    throw std::out_of_range("N20Counter::isolatedCount: threshold " + std::to_string(t) +
                            " outside [" + std::to_string(t_min_) + ", 255]");
  return lower_[t + 1];
}

int N20Counter::lowerBound(int t) const {
  if (t >= exact_from_) return count(t);
  return std::max(isolatedCount(t), proven_[t + 1]);
}

void N20Counter::setProofBudget(double factor) {
  if (!std::isfinite(factor) || factor < 0.0)
    throw std::invalid_argument("N20Counter::setProofBudget: factor must be finite and >= 0, got " +
                                std::to_string(factor));
  proof_budget_ = factor;
}

bool N20Counter::exceeds(int t, int limit) const {
  if (t < exact_from_) {
    if (lowerBound(t) > limit) return true;  // N20 >= lower bound
    throw std::logic_error("N20Counter::exceeds: N20(" + std::to_string(t) +
                           ") was pruned with a bound below the limit " + std::to_string(limit));
  }
  return count(t) > limit;
}

// ---------------------------------------------------------------------------------------
// ObstacleDetector

ObstacleDetector::ObstacleDetector(const DetectorConfig& config)
    : config_(config), counter_(config.n20_area_px) {
  config_.validate();
  persistence_ = PersistenceFilter(config_.min_persistence_pings, config_.persistence_gate_px);
  contrast_ =
      RegionContrastTest(config_.region_contrast, config_.region_guard_px, config_.region_ring_px,
                         config_.region_min_snr_db, config_.region_min_peak_level);
  classifier_ = RegionClassifier(config_.region_classifier_trees, config_.region_classifier_bias,
                                 config_.region_classifier_min_score);
  counter_.setProofBudget(config_.n20_search_budget);
  lut_ = powerLawLut(config_.power_law_exponent, config_.power_law_gain);
}

DetectionResult ObstacleDetector::detect(const cv::Mat& raw, double max_range_m, double fov_rad) {
  DetectionResult res = detectFrame(raw, max_range_m, fov_rad);
  if (config_.min_persistence_pings <= 1) return res;
  // Minimum persistence over consecutive pings (issue 18; preprocess.h).
  if (!res.ok()) {
    persistence_.reset();
    return res;
  }
  std::vector<std::vector<cv::Point>> candidates(res.obstacles.size());
  for (std::size_t i = 0; i < res.obstacles.size(); ++i) {
    candidates[i].reserve(res.obstacles[i].pixels.size());
    for (const PixelRC& p : res.obstacles[i].pixels) candidates[i].emplace_back(p.col, p.row);
  }
  const std::vector<bool> keep = persistence_.update(res.rows, res.cols, candidates);
  std::vector<Obstacle> kept;
  for (std::size_t i = 0; i < res.obstacles.size(); ++i) {
    if (!keep[i]) continue;
    kept.push_back(std::move(res.obstacles[i]));
    if (!config_.keep_obstacle_pixels) kept.back().pixels.clear();
  }
  res.persistence_rejected = static_cast<int>(res.obstacles.size() - kept.size());
  res.obstacles = std::move(kept);
  return res;
}

DetectionResult ObstacleDetector::detectFrame(const cv::Mat& raw, double max_range_m,
                                              double fov_rad) {
  DetectionResult res;
  if (raw.empty() || raw.rows <= 0 || raw.cols <= 0) {
    res.status = DetectionStatus::kEmptyImage;
    res.message = "sonar image is empty (0 pixels)";
    return res;
  }
  res.rows = raw.rows;
  res.cols = raw.cols;
  if (raw.type() != CV_8UC1 || raw.dims != 2) {
    res.status = DetectionStatus::kInvalidType;
    res.message = "sonar image must be mono8 (CV_8UC1, 2-D), got " + describeType(raw);
    return res;
  }
  SonarImageGeometry geom;
  geom.width = raw.cols;
  geom.height = raw.rows;
  geom.max_range_m = max_range_m;
  geom.fov_rad = fov_rad;
  try {
    geom.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("ObstacleDetector::detect: ") + e.what());
  }

  // 0. Robust options (issue 18), before the thesis pipeline; off by default.
  const cv::Mat* input = &raw;
  if (config_.range_gain_normalization) {
    normalizeRangeGain(*input, gain_normalized_, config_.range_gain_percentile,
                       config_.range_gain_max);
    input = &gain_normalized_;
  }
  if (config_.speckle_filter == SpeckleFilter::kMedian) {
    medianSpeckle(*input, despeckled_, config_.speckle_window_px);
    input = &despeckled_;
  } else if (config_.speckle_filter == SpeckleFilter::kLee) {
    leeSpeckle(*input, despeckled_, config_.speckle_window_px, config_.lee_noise_cv);
    input = &despeckled_;
  }

  // 1. Power-law transform, eq. (6.3), and the histogram of the result.
  cv::LUT(*input, cv::Mat(1, 256, CV_8UC1, lut_.data()), transformed_);
  std::array<std::int64_t, 256> hist{};
  histogram8u(transformed_, hist);

  // 2. Otsu threshold (skimage.filters.threshold_otsu semantics).
  const int otsu = otsuThreshold(hist);
  res.otsu_threshold = otsu;
  res.threshold = otsu;
  int top = 255;
  while (hist[top] == 0) --top;
  if (otsu == top) {
    res.status = DetectionStatus::kUniformImage;
    res.message = "all pixels have the same transformed grey level " + std::to_string(top) +
                  ": nothing to segment";
    return res;
  }

  // 3. Improved Otsu (Fig. 6.4), N20 counts for every t >= otsu from one pass.
  counter_.computeImpl(transformed_, otsu, &hist, config_.n20_max_count);
  int t = otsu;
  int steps = 0;
  bool failed = false;
  while (counter_.exceeds(t, config_.n20_max_count)) {
    if (steps >= config_.max_threshold_steps) {
      failed = true;
      res.message = "N20 = " + n20Text(counter_, t) + " > " +
                    std::to_string(config_.n20_max_count) + " after the maximum of " +
                    std::to_string(config_.max_threshold_steps) + " threshold steps";
      break;
    }
    int next = t + 1;
    while (next <= top && hist[next] == 0) ++next;  // next populated grey level
    t = next;  // next <= top always: hist[top] > 0 and t < top here (count(top) == 0)
    ++steps;
  }
  res.threshold = t;
  res.n20_is_lower_bound = t < counter_.exactFrom();
  res.n20 = counter_.lowerBound(t);
  res.threshold_steps = steps;
  res.n20_exact_from = counter_.exactFrom();
  res.n20_proven_levels = counter_.provenLevels();
  if (!failed && t >= top) {
    failed = true;
    res.message = "N20 stayed above " + std::to_string(config_.n20_max_count) +
                  " until the foreground vanished (threshold reached the top grey level " +
                  std::to_string(top) + ")";
  }
  if (failed) {
    res.status = DetectionStatus::kThresholdSearchFailed;
    return res;
  }

  // 4. Connected components of {transformed > t}: the first pixels of the descending order.
  const std::size_t fg = static_cast<std::size_t>(counter_.level_start_[t]);
  const std::int32_t stride = counter_.stride_;
  std::int32_t* parent = counter_.parent_.data();
  for (std::int32_t p : counter_.order_) parent[p] = 0;
  for (std::size_t k = 0; k < fg; ++k) parent[counter_.order_[k]] = -1;
  // Half of the 8 neighbours suffice: every adjacent pair is seen from one of its pixels.
  const std::int32_t fwd[4] = {1, stride - 1, stride, stride + 1};
  for (std::size_t k = 0; k < fg; ++k) {
    const std::int32_t p = counter_.order_[k];
    for (int j = 0; j < 4; ++j) {
      const std::int32_t q = p + fwd[j];
      if (parent[q] == 0) continue;
      std::int32_t rp = findRoot(parent, p), rq = findRoot(parent, q);
      if (rp == rq) continue;
      if (-parent[rp] < -parent[rq]) std::swap(rp, rq);
      parent[rp] += parent[rq];
      parent[rq] = rp;
    }
  }

  // 5. Region features. The persistence filter and the contrast test need the pixels even
  // when they are not kept.
  const bool contrast_test = config_.region_contrast != RegionBackground::kNone;
  const bool classify = classifier_.enabled();
  const bool keep_pixels = config_.keep_obstacle_pixels || config_.min_persistence_pings > 1 ||
                           contrast_test || classify || config_.compute_region_features;
  const bool drop_pixels = !config_.keep_obstacle_pixels && config_.min_persistence_pings <= 1;
  struct Acc {
    std::int64_t area = 0, sum_r = 0, sum_c = 0;
    int min_r = 0, max_r = 0, min_c = 0, max_c = 0;
    int obstacle = -1;
  };
  std::vector<Acc> regions;
  if (label_.size() != counter_.parent_.size()) label_.assign(counter_.parent_.size(), -1);
  for (std::size_t k = 0; k < fg; ++k) {
    const std::int32_t p = counter_.order_[k];
    const std::int32_t root = findRoot(parent, p);
    const int r = p / stride - 1, c = p % stride - 1;
    if (label_[root] < 0) {
      label_[root] = static_cast<std::int32_t>(regions.size());
      regions.emplace_back();
      regions.back().min_r = regions.back().max_r = r;
      regions.back().min_c = regions.back().max_c = c;
    }
    Acc& a = regions[static_cast<std::size_t>(label_[root])];
    ++a.area;
    a.sum_r += r;
    a.sum_c += c;
    a.min_r = std::min(a.min_r, r);
    a.max_r = std::max(a.max_r, r);
    a.min_c = std::min(a.min_c, c);
    a.max_c = std::max(a.max_c, c);
  }
  res.num_regions = static_cast<int>(regions.size());
  for (auto& a : regions) {
    if (a.area <= config_.min_obstacle_area_px) continue;  // section 6.2.3: area > 10 px
    Obstacle o;
    o.area_px = static_cast<int>(a.area);
    o.centroid_row = static_cast<double>(a.sum_r) / static_cast<double>(a.area);
    o.centroid_col = static_cast<double>(a.sum_c) / static_cast<double>(a.area);
    o.min_row = a.min_r;
    o.max_row = a.max_r;
    o.min_col = a.min_c;
    o.max_col = a.max_c;
    o.centroid_distance_m = geom.rowToRange(o.centroid_row);  // eq. (6.5), centroid row
    // The region's columns form an interval (8-connected), so the rounded centroid column
    // holds pixels of the region; its smallest row is found in the pass below.
    o.near_col =
        std::min(a.max_c, std::max(a.min_c, static_cast<int>(std::floor(o.centroid_col + 0.5))));
    o.near_row = a.max_r;
    o.bearing_rad = geom.colToBearing(o.centroid_col);
    o.side = geom.isLeft(o.centroid_col) ? Side::kLeft : Side::kRight;  // eq. (6.6)
    if (keep_pixels) o.pixels.reserve(static_cast<std::size_t>(a.area));
    a.obstacle = static_cast<int>(res.obstacles.size());
    res.obstacles.push_back(std::move(o));
  }
  if (!res.obstacles.empty()) {
    for (std::size_t k = 0; k < fg; ++k) {
      const std::int32_t p = counter_.order_[k];
      const int idx = regions[static_cast<std::size_t>(label_[findRoot(parent, p)])].obstacle;
      if (idx < 0) continue;
      Obstacle& o = res.obstacles[static_cast<std::size_t>(idx)];
      const int r = p / stride - 1, c = p % stride - 1;
      if (c == o.near_col && r < o.near_row) o.near_row = r;
      if (keep_pixels) o.pixels.push_back({r, c});
    }
    for (auto& o : res.obstacles) {
      // Eq. (6.5) at the near edge (row d = range d R / h) on the centroid bearing: the
      // obstacle's range, used by localize() for eq. (6.4).
      o.distance_m = geom.rowToRange(o.near_row);
    }
  }
  for (std::size_t k = 0; k < fg; ++k) label_[findRoot(parent, counter_.order_[k])] = -1;
  if ((classify || config_.compute_region_features) && !res.obstacles.empty()) {
    // Features of every candidate of step 5 for the region classifier (step 7, issue 18,
    // region_classifier.h), on the detector's input levels, before any region is dropped.
    features_.prepare(*input, transformed_, t);
    std::vector<cv::Point2d> centroids;
    centroids.reserve(res.obstacles.size());
    for (const auto& o : res.obstacles) centroids.emplace_back(o.centroid_col, o.centroid_row);
    for (std::size_t k = 0; k < res.obstacles.size(); ++k) {
      Obstacle& o = res.obstacles[k];
      const RegionFeatures f =
          features_.measure(o.pixels, o.min_row, o.max_row, o.min_col, o.max_col, centroids, k);
      if (classify) o.region_score = classifier_.score(f);
      if (config_.compute_region_features) o.region_features.assign(f.begin(), f.end());
    }
  }
  if (contrast_test && !res.obstacles.empty()) {
    // 6. Region contrast test (issue 18, preprocess.h): the echo against its own background,
    // on the detector's input levels; the foreground (transformed > t) is left out of the
    // annulus. Off by default (the thesis pipeline ends at step 5).
    contrast_.prepare(*input, transformed_, t);
    std::vector<Obstacle> kept;
    kept.reserve(res.obstacles.size());
    for (auto& o : res.obstacles) {
      const RegionContrast m =
          contrast_.measure(o.pixels, o.min_row, o.max_row, o.min_col, o.max_col);
      if (!contrast_.passes(m)) continue;
      if (drop_pixels && !classify) o.pixels.clear();
      kept.push_back(std::move(o));
    }
    res.contrast_rejected = static_cast<int>(res.obstacles.size() - kept.size());
    res.obstacles = std::move(kept);
  }
  if (classify && !res.obstacles.empty()) {
    // 7. Region classifier (issue 18, region_classifier.h): a learned second stage that keeps
    // or drops each region the improved Otsu (and the contrast test, when on) kept. Off by
    // default (no trees).
    std::vector<Obstacle> kept;
    kept.reserve(res.obstacles.size());
    for (auto& o : res.obstacles) {
      if (!classifier_.keeps(o.region_score)) continue;
      if (drop_pixels) o.pixels.clear();
      kept.push_back(std::move(o));
    }
    res.classifier_rejected = static_cast<int>(res.obstacles.size() - kept.size());
    res.obstacles = std::move(kept);
  }
  std::stable_sort(
      res.obstacles.begin(), res.obstacles.end(),
      [](const Obstacle& a, const Obstacle& b) { return a.distance_m < b.distance_m; });
  res.status = DetectionStatus::kOk;
  return res;
}

void ObstacleDetector::localize(DetectionResult& result, const VehiclePose& vehicle,
                                const SonarMount& mount) {
  const Eigen::Isometry3d world_T_sonar = sonarPoseInWorld(vehicle, mount);
  for (auto& o : result.obstacles) {
    // Eq. (6.2) then eq. (6.4), at the obstacle's range distance_m (near edge on the
    // centroid bearing, see detect()) and the centroid bearing.
    o.position_ned = world_T_sonar * sonarPlanePoint(o.distance_m, o.bearing_rad);
    o.has_world_position = true;
  }
}

}  // namespace hrov_sonar
