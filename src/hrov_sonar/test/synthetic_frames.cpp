#include "synthetic_frames.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace hrov_sonar {
namespace test {

namespace {

std::uint8_t clampLevel(double v) {
  return static_cast<std::uint8_t>(std::lround(std::min(255.0, std::max(0.0, v))));
}

}  // namespace

SyntheticFrame makeSyntheticFrame(const SyntheticFrameSpec& s) {
  if (s.rows < 64 || s.cols < 64)
    throw std::invalid_argument("makeSyntheticFrame: image must be at least 64 x 64");
  if (s.seabed_start <= 0.0 || s.seabed_start >= 1.0)
    throw std::invalid_argument("makeSyntheticFrame: seabed_start must be in (0, 1)");
  if (s.num_blobs < 0 || s.num_specks < 0)
    throw std::invalid_argument("makeSyntheticFrame: negative counts");
  if (s.speckle_grain < 0 || s.speckle_grain > 64)
    throw std::invalid_argument("makeSyntheticFrame: speckle_grain must be in [0, 64]");
  std::mt19937 rng(s.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  SyntheticFrame f;
  cv::Mat img(s.rows, s.cols, CV_64FC1);
  const int seabed_row = static_cast<int>(s.seabed_start * s.rows);
  // Water column: near zero (absolute Gaussian noise). Seabed band: low uniform speckle.
  if (s.speckle_grain > 0) {
    // Coarse speckle: one uniform level per G x G grain (own generator, so that the default
    // frames keep their random sequence), plain water noise above the seabed.
    const int g = s.speckle_grain;
    std::mt19937 grain_rng(s.seed ^ 0x9E3779B9u);
    const int gc = (s.cols + g - 1) / g;
    std::vector<double> grains(static_cast<std::size_t>(gc));
    for (int r = 0; r < s.rows; ++r) {
      if (r >= seabed_row && (r - seabed_row) % g == 0)
        for (double& v : grains) v = u01(grain_rng) * s.seabed_speckle_max;
      double* row = img.ptr<double>(r);
      for (int c = 0; c < s.cols; ++c)
        row[c] = r >= seabed_row ? grains[static_cast<std::size_t>(c / g)]
                                 : std::abs(gauss(rng)) * s.water_noise_sigma;
    }
  } else {
    for (int r = 0; r < s.rows; ++r) {
      double* row = img.ptr<double>(r);
      for (int c = 0; c < s.cols; ++c) {
        double v = std::abs(gauss(rng)) * s.water_noise_sigma;
        if (r >= seabed_row) v += u01(rng) * s.seabed_speckle_max;
        row[c] = v;
      }
    }
  }
  // Obstacles: filled ellipses with a bright plateau and a one-pixel soft rim, placed in the
  // water column or over the seabed, not overlapping each other, away from the borders.
  for (int b = 0; b < s.num_blobs; ++b) {
    SyntheticBlob blob{};
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      blob.half_rows = s.blob_half_min + u01(rng) * (s.blob_half_max - s.blob_half_min);
      blob.half_cols = s.blob_half_min + u01(rng) * (s.blob_half_max - s.blob_half_min);
      const double margin_r = blob.half_rows + 4.0, margin_c = blob.half_cols + 4.0;
      blob.row = margin_r + u01(rng) * (s.rows - 2.0 * margin_r);
      blob.col = margin_c + u01(rng) * (s.cols - 2.0 * margin_c);
      blob.peak = s.blob_peak_min + static_cast<int>(u01(rng) * (255 - s.blob_peak_min + 1));
      blob.peak = std::min(blob.peak, 255);
      placed = true;
      for (const auto& o : f.blobs) {
        const double dr = (o.row - blob.row) / (o.half_rows + blob.half_rows + 8.0);
        const double dc = (o.col - blob.col) / (o.half_cols + blob.half_cols + 8.0);
        if (dr * dr + dc * dc < 1.0) placed = false;
      }
    }
    if (!placed) throw std::invalid_argument("makeSyntheticFrame: cannot place the blobs");
    for (int r = static_cast<int>(blob.row - blob.half_rows - 2);
         r <= static_cast<int>(blob.row + blob.half_rows + 2); ++r) {
      for (int c = static_cast<int>(blob.col - blob.half_cols - 2);
           c <= static_cast<int>(blob.col + blob.half_cols + 2); ++c) {
        if (r < 0 || r >= s.rows || c < 0 || c >= s.cols) continue;
        const double dr = (r - blob.row) / blob.half_rows, dc = (c - blob.col) / blob.half_cols;
        const double e = std::sqrt(dr * dr + dc * dc);
        double& v = img.at<double>(r, c);
        if (e <= 1.0) {
          v = blob.peak - 8.0 * u01(rng);
        } else if (e <= 1.25) {
          v = std::max(v, 0.5 * blob.peak);
        }
      }
    }
    f.blobs.push_back(blob);
  }
  // Seabed specks: small Gaussian spots, as bright as (or a little darker than) obstacles.
  for (int k = 0; k < s.num_specks; ++k) {
    const double row = seabed_row + 2.0 + u01(rng) * (s.rows - seabed_row - 4.0);
    const double col = 2.0 + u01(rng) * (s.cols - 4.0);
    const double peak = s.speck_peak_min + u01(rng) * (s.speck_peak_max - s.speck_peak_min);
    const double sigma = s.speck_sigma_min + u01(rng) * (s.speck_sigma_max - s.speck_sigma_min);
    bool on_blob = false;
    for (const auto& o : f.blobs) {
      const double dr = (o.row - row) / (o.half_rows + 6.0),
                   dc = (o.col - col) / (o.half_cols + 6.0);
      if (dr * dr + dc * dc < 1.0) on_blob = true;
    }
    if (on_blob) continue;
    f.specks.emplace_back(col, row);
    for (int r = static_cast<int>(row) - 3; r <= static_cast<int>(row) + 3; ++r) {
      for (int c = static_cast<int>(col) - 3; c <= static_cast<int>(col) + 3; ++c) {
        if (r < 0 || r >= s.rows || c < 0 || c >= s.cols) continue;
        const double d2 = (r - row) * (r - row) + (c - col) * (c - col);
        double& v = img.at<double>(r, c);
        v = std::max(v, peak * std::exp(-0.5 * d2 / (sigma * sigma)));
      }
    }
  }
  f.image.create(s.rows, s.cols, CV_8UC1);
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.cols; ++c)
      f.image.at<std::uint8_t>(r, c) = clampLevel(img.at<double>(r, c));
  return f;
}

cv::Mat makeRandomLevelImage(int rows, int cols, int levels, std::uint32_t seed) {
  if (rows <= 0 || cols <= 0 || levels < 1 || levels > 256)
    throw std::invalid_argument("makeRandomLevelImage: bad size or level count");
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, levels - 1);
  std::uniform_int_distribution<int> block(1, 6);
  cv::Mat img(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(level(rng));
  // Paint random rectangles so that larger components (>= 20 px) exist at several levels.
  const int n_rect = rows * cols / 60;
  std::uniform_int_distribution<int> rr(0, rows - 1), cc(0, cols - 1);
  for (int k = 0; k < n_rect; ++k) {
    const int r0 = rr(rng), c0 = cc(rng), h = block(rng), w = block(rng);
    const auto v = static_cast<std::uint8_t>(level(rng));
    for (int r = r0; r < std::min(rows, r0 + h); ++r)
      for (int c = c0; c < std::min(cols, c0 + w); ++c) img.at<std::uint8_t>(r, c) = v;
  }
  return img;
}

std::string blobsToJson(const SyntheticFrame& frame) {
  std::ostringstream os;
  os.precision(10);
  os << "{\"rows\": " << frame.image.rows << ", \"cols\": " << frame.image.cols << ", \"blobs\": [";
  for (std::size_t i = 0; i < frame.blobs.size(); ++i) {
    const auto& b = frame.blobs[i];
    os << (i ? ", " : "") << "{\"row\": " << b.row << ", \"col\": " << b.col
       << ", \"half_rows\": " << b.half_rows << ", \"half_cols\": " << b.half_cols
       << ", \"peak\": " << b.peak << "}";
  }
  os << "], \"num_specks\": " << frame.specks.size() << "}";
  return os.str();
}

}  // namespace test
}  // namespace hrov_sonar
