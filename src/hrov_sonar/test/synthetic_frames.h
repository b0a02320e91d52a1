// Deterministic synthetic raw sonar frames for the tests and the benchmark: a dark water
// column, a seabed band with low speckle and many small bright specks (the seabed
// reflections the improved Otsu method rejects, section 6.2.1), and a few large bright blobs
// (obstacles). Everything derives from an explicit seed.
#ifndef HROV_SONAR_TEST_SYNTHETIC_FRAMES_H
#define HROV_SONAR_TEST_SYNTHETIC_FRAMES_H

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hrov_sonar {
namespace test {

struct SyntheticBlob {
  double row, col;              ///< centre [px]
  double half_rows, half_cols;  ///< ellipse semi-axes [px]
  int peak;                     ///< raw plateau grey level
};

struct SyntheticFrameSpec {
  int rows = 600;
  int cols = 512;
  std::uint32_t seed = 1;
  int num_blobs = 3;
  int num_specks = 250;
  double water_noise_sigma = 3.0;  ///< raw grey levels, |N(0, s)| in the water column
  double seabed_start = 0.55;      ///< fraction of the rows where the seabed band starts
  int seabed_speckle_max = 45;     ///< raw grey level of the seabed speckle (uniform 0..max)
  /// 0: per-pixel speckle (default). G > 0: the speckle is drawn per G x G grain (coarse
  /// speckle, no isolated pixels: the detector's worst case, see README "Worst case").
  int speckle_grain = 0;
  int speck_peak_min = 110, speck_peak_max = 215;       ///< raw peak of the seabed specks
  double speck_sigma_min = 0.5, speck_sigma_max = 0.9;  ///< Gaussian spot radius [px]
  int blob_peak_min = 235;                              ///< raw plateau of the obstacles (to 255)
  double blob_half_min = 5.0, blob_half_max = 14.0;     ///< obstacle semi-axes [px]
};

struct SyntheticFrame {
  cv::Mat image;  ///< CV_8UC1 raw sonar image
  std::vector<SyntheticBlob> blobs;
  std::vector<cv::Point2d> specks;  ///< (x = col, y = row)
};

/// Throws std::invalid_argument for inconsistent specs (e.g. too small an image).
SyntheticFrame makeSyntheticFrame(const SyntheticFrameSpec& spec);

/// Random image for the N20 brute-force comparison: random grey levels in [0, levels) with
/// blocky structure so that components of all sizes appear.
cv::Mat makeRandomLevelImage(int rows, int cols, int levels, std::uint32_t seed);

/// Writes the blobs of a frame as JSON (for the Python tests).
std::string blobsToJson(const SyntheticFrame& frame);

}  // namespace test
}  // namespace hrov_sonar

#endif  // HROV_SONAR_TEST_SYNTHETIC_FRAMES_H
