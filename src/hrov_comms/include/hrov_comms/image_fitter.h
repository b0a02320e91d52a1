// Fitting an image into what is left of a vehicle frame (ROS-free; thesis 4.2, 7.3.2).
// Sonar: the VQ stream of the fan; when it does not fit, the dim tiles are blacked out with a
// rising black level until it does, so that the bright echoes (the obstacles) always get
// through. Camera: the DEBT stream of the gray image at the requested ratio, cut to the room
// left, with the operator's ROI coded finer.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hrov_comms/gateway_types.h"
#include "hrov_comms/vq_codec.h"

namespace hrov_comms {

// The pixels of an ImageData as a BGR (want_color) or gray cv::Mat of its own. Throws
// std::invalid_argument for an encoding other than bgr8, rgb8, mono8 or data shorter than
// step * height.
cv::Mat imageToMat(const ImageData& im, bool want_color);

struct FittedImage {
  std::vector<uint8_t> bytes;
  size_t bits = 0;      // payload bits (VQ streams are not byte aligned); 0 = 8 * bytes
  int black_level = 0;  // sonar: the black level it took (0: the whole fan)
};

// The black levels tried in turn (0 = the image as it is).
const std::vector<int>& sonarBlackLevels();

// The VQ stream of `bgr` within room_bytes; false when even the last black level does not fit.
bool fitSonar(const vq::VqCodec& codec, const cv::Mat& bgr, size_t room_bytes, FittedImage& out);

struct CameraRequest {
  double ratio = 0;  // 1:ratio, <= 0 = no camera image
  bool roi_on = false;
  int roi[4] = {0, 0, 0, 0};  // x0, y0, x1, y1
  int roi_shift = 0;
};

// The DEBT stream of `gray` at the request's ratio within room_bytes; false when the room
// cannot hold a header and a few bytes of image.
bool fitCamera(const cv::Mat& gray, const CameraRequest& req, size_t room_bytes, FittedImage& out);

}  // namespace hrov_comms
