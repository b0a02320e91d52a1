// DEBT-style camera image codec (thesis sections 4.2.1 and 7.2.1): grayscale, CDF 9/7 wavelet,
// embedded bit-plane set-partitioning coder (SPIHT-type spatial-orientation trees, "depth
// embedded block trees") with context-adaptive binary arithmetic coding, rate control to an
// exact byte budget, a rectangular region of interest whose wavelet coefficients are scaled
// up by 2^S (general scaling / MAXSHIFT when S exceeds the background's bit depth), and a
// fully embedded stream: any prefix of it decodes (to a lower quality).
//
// This is our own codec in the spirit of DEBT [27-29]; the thesis gives no bitstream, so the
// format below is ours (version 1):
//   u8  0xDB magic
//   u8  version (high nibble, 1) | wavelet levels (low nibble)
//   u16 width, u16 height (big endian)
//   u8  bit 7: ROI present, bits 5..0: number of bit planes P (0..40)
//   [u16 x0, y0, x1, y1 (ROI, half open [x0,x1) x [y0,y1), pixels); u8 effective shift S]
//   u8  CRC-8 (poly 0x07) of the header bytes before it
//   range-coded SPIHT passes, planes P-1 .. 0, until the budget ends.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hrov_comms {
namespace debt {

class DebtError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Rectangle [x0, x1) x [y0, y1) in image pixels (Table A.2 roi_coordinates).
struct Roi {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct EncodeParams {
  size_t budget_bytes = 0;  // total stream size, header included (exact unless all planes fit)
  int levels = -1;          // -1: automatic (up to 6, while the LL band stays >= 4 px)
  std::optional<Roi> roi;
  int roi_shift = 0;  // S in 0..100 (Table A.2); 0 with a ROI = ROI ignored for coding
};

struct Header {
  int width = 0, height = 0, levels = 0, planes = 0;
  std::optional<Roi> roi;
  int roi_shift = 0;  // effective shift (<= the background's number of planes)
  size_t bytes = 0;   // header length
};

struct EncodeStats {
  size_t header_bytes = 0;
  size_t coded_bytes = 0;         // range coder output before padding
  bool all_planes_coded = false;  // true if the whole image fitted below the budget
  int planes = 0, roi_shift_effective = 0;
};

// Bytes for a compression ratio: floor(width * height / ratio) (8-bit grayscale raw size).
size_t budgetForRatio(int width, int height, double ratio);
int defaultLevels(int width, int height);
// Header bytes for the given options (8, or 17 with a ROI).
size_t headerBytes(bool with_roi);

// gray: CV_8UC1 (a CV_8UC3 image is converted to gray first, as in section 7.2.1).
// Throws DebtError for an empty image, sizes above 65535, a budget below the header + 6
// bytes, a ROI outside the image or empty, or a shift outside 0..100.
std::vector<uint8_t> encode(const cv::Mat& image, const EncodeParams& params,
                            EncodeStats* stats = nullptr);

// Parses and validates the header (CRC-8, version, sizes, ROI). Throws DebtError.
Header parseHeader(const uint8_t* data, size_t n);

// Decodes a stream or any prefix of it that holds the whole header (fewer bytes = lower
// quality). Throws DebtError for a bad header; never reads outside the bytes.
cv::Mat decode(const std::vector<uint8_t>& bytes, Header* header = nullptr);

// PSNR in dB of b against a (8-bit, same size), over the whole image or a rectangle.
// Identical images give +inf.
double psnr(const cv::Mat& a, const cv::Mat& b, const std::optional<Roi>& roi = std::nullopt);

// Synthetic underwater camera image (grayscale): lit water column with vignetting, textured
// seabed, a wreck-like structure with edges, rope, marine snow, mild blur and sensor noise.
cv::Mat syntheticCameraImage(int width, int height, uint64_t seed);

}  // namespace debt
}  // namespace hrov_comms
