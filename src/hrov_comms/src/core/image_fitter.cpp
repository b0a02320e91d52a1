// Image fitting of the vehicle gateway; see image_fitter.h.
#include "hrov_comms/image_fitter.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

#include "hrov_comms/debt_codec.h"

namespace hrov_comms {

cv::Mat imageToMat(const ImageData& im, bool want_color) {
  int type;
  if (im.encoding == "bgr8" || im.encoding == "rgb8")
    type = CV_8UC3;
  else if (im.encoding == "mono8")
    type = CV_8UC1;
  else
    throw std::invalid_argument("image encoding '" + im.encoding +
                                "' not supported (bgr8, rgb8, mono8)");
  const size_t need = static_cast<size_t>(im.step) * im.height;
  if (im.data == nullptr || im.size < need || im.step < im.width * (type == CV_8UC3 ? 3u : 1u))
    throw std::invalid_argument("image data shorter than step * height");
  cv::Mat m(static_cast<int>(im.height), static_cast<int>(im.width), type,
            const_cast<uint8_t*>(im.data), im.step);
  cv::Mat out;
  if (want_color) {
    if (type == CV_8UC1)
      cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
    else if (im.encoding == "rgb8")
      cv::cvtColor(m, out, cv::COLOR_RGB2BGR);
    else
      out = m.clone();
  } else {
    if (type == CV_8UC3)
      cv::cvtColor(m, out, im.encoding == "rgb8" ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
    else
      out = m.clone();
  }
  return out;
}

const std::vector<int>& sonarBlackLevels() {
  static const std::vector<int> levels{0, 24, 40, 64, 96, 128, 160, 200};
  return levels;
}

bool fitSonar(const vq::VqCodec& codec, const cv::Mat& img, size_t room_bytes, FittedImage& out) {
  for (int level : sonarBlackLevels()) {
    cv::Mat src = img;
    if (level > 0) {
      // black out every pixel whose brightest channel is below the level
      std::vector<cv::Mat> ch;
      cv::split(img, ch);
      cv::Mat mx = cv::max(cv::max(ch[0], ch[1]), ch[2]);
      src = img.clone();
      src.setTo(cv::Scalar::all(0), mx < level);
    }
    vq::VqEncoded e = codec.encode(src);
    if (e.bytes.size() > room_bytes) continue;
    out.bits = e.bits;
    out.bytes = std::move(e.bytes);
    out.black_level = level;
    return true;
  }
  return false;
}

bool fitCamera(const cv::Mat& gray, const CameraRequest& req, size_t room_bytes, FittedImage& out) {
  if (req.ratio <= 0) return false;
  debt::EncodeParams p;
  p.budget_bytes = std::min(debt::budgetForRatio(gray.cols, gray.rows, req.ratio), room_bytes);
  if (req.roi_on && req.roi[2] > req.roi[0] && req.roi[3] > req.roi[1]) {
    debt::Roi r;
    r.x0 = std::min(req.roi[0], gray.cols);
    r.y0 = std::min(req.roi[1], gray.rows);
    r.x1 = std::min(req.roi[2], gray.cols);
    r.y1 = std::min(req.roi[3], gray.rows);
    if (r.x1 > r.x0 && r.y1 > r.y0) {
      p.roi = r;
      p.roi_shift = req.roi_shift;
    }
  }
  if (p.budget_bytes < debt::headerBytes(p.roi.has_value()) + 4) return false;
  out.bytes = debt::encode(gray, p);
  out.bits = 0;
  out.black_level = 0;
  return true;
}

}  // namespace hrov_comms
