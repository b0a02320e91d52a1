// debt_codec: DEBT-style wavelet camera image codec of the virtual tether (thesis 4.2.1, 7.2.1).
#include <cstdio>
#include <iostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "hrov_comms/debt_codec.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

namespace {
const char* kUsage =
    "usage: debt_codec encode IN.png OUT.bin (--ratio R | --bytes N) [--roi X0,Y0,X1,Y1 "
    "--roi-shift S]\n"
    "                  [--levels L] [--repeat K]\n"
    "       debt_codec decode IN.bin OUT.png [--truncate N] [--repeat K]\n"
    "       debt_codec synth OUT.png [--width 768] [--height 492] [--seed S]\n"
    "       debt_codec psnr A.png B.png [--roi X0,Y0,X1,Y1]\n"
    "Colour input is converted to gray. The budget N (or width*height/R) counts the whole file.\n"
    "The ROI is half open [X0,X1) x [Y0,Y1) in pixels. --repeat K times the codec K times and\n"
    "reports the median (ms=). encode/decode print key=value ... on stdout.\n"
    "Exit: 0 ok, 1 bad input, 2 usage.\n";

debt::Roi parseRoi(const std::string& s) {
  std::stringstream ss(s);
  std::string part;
  std::vector<int> v;
  while (std::getline(ss, part, ','))
    v.push_back(static_cast<int>(parseInt(part, "--roi", 0, 65535)));
  if (v.size() != 4) throw UsageError("--roi needs X0,Y0,X1,Y1");
  return debt::Roi{v[0], v[1], v[2], v[3]};
}
}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw UsageError("missing command");
    const std::string cmd = argv[1];
    const Args a(argc, argv, 2,
                 {"--ratio", "--bytes", "--roi", "--roi-shift", "--levels", "--repeat",
                  "--truncate", "--width", "--height", "--seed"});
    const int repeat = static_cast<int>(parseInt(a.get("--repeat", "1"), "--repeat", 1, 10000));
    if (cmd == "encode") {
      if (a.pos.size() != 2) throw UsageError("encode needs IN.png OUT.bin");
      if (a.has("--ratio") == a.has("--bytes"))
        throw UsageError("give exactly one of --ratio R and --bytes N");
      const cv::Mat img = cv::imread(a.pos[0], cv::IMREAD_GRAYSCALE);
      if (img.empty()) throw std::runtime_error("cannot read image " + a.pos[0]);
      debt::EncodeParams p;
      if (a.has("--ratio")) {
        const double r = parseDouble(a.get("--ratio"), "--ratio");
        if (!(r >= 1)) throw UsageError("--ratio must be >= 1");
        p.budget_bytes = debt::budgetForRatio(img.cols, img.rows, r);
      } else {
        p.budget_bytes = static_cast<size_t>(parseInt(a.get("--bytes"), "--bytes", 1, 1L << 40));
      }
      if (a.has("--roi")) p.roi = parseRoi(a.get("--roi"));
      if (a.has("--roi-shift")) {
        if (!p.roi) throw UsageError("--roi-shift needs --roi");
        p.roi_shift = static_cast<int>(parseInt(a.get("--roi-shift"), "--roi-shift", 0, 100));
      }
      if (a.has("--levels"))
        p.levels = static_cast<int>(parseInt(a.get("--levels"), "--levels", 0, 15));
      std::vector<double> ms;
      std::vector<uint8_t> out;
      debt::EncodeStats st;
      for (int i = 0; i < repeat; ++i) {
        const double t0 = nowMs();
        out = debt::encode(img, p, &st);
        ms.push_back(nowMs() - t0);
      }
      writeFile(a.pos[1], out);
      std::printf("bytes=%zu budget=%zu header=%zu planes=%d roi_shift=%d complete=%d ms=%.3f\n",
                  out.size(), p.budget_bytes, st.header_bytes, st.planes, st.roi_shift_effective,
                  st.all_planes_coded ? 1 : 0, median(ms));
    } else if (cmd == "decode") {
      if (a.pos.size() != 2) throw UsageError("decode needs IN.bin OUT.png");
      std::vector<uint8_t> bytes = readFile(a.pos[0]);
      if (a.has("--truncate")) {
        const size_t t =
            static_cast<size_t>(parseInt(a.get("--truncate"), "--truncate", 0, 1L << 40));
        if (t < bytes.size()) bytes.resize(t);
      }
      std::vector<double> ms;
      cv::Mat img;
      debt::Header h;
      for (int i = 0; i < repeat; ++i) {
        const double t0 = nowMs();
        img = debt::decode(bytes, &h);
        ms.push_back(nowMs() - t0);
      }
      if (!cv::imwrite(a.pos[1], img)) throw std::runtime_error("cannot write image " + a.pos[1]);
      std::printf("bytes=%zu width=%d height=%d levels=%d planes=%d roi=%d roi_shift=%d ms=%.3f\n",
                  bytes.size(), h.width, h.height, h.levels, h.planes, h.roi ? 1 : 0, h.roi_shift,
                  median(ms));
    } else if (cmd == "synth") {
      if (a.pos.size() != 1) throw UsageError("synth needs OUT.png");
      const int w = static_cast<int>(parseInt(a.get("--width", "768"), "--width", 16, 65535));
      const int h = static_cast<int>(parseInt(a.get("--height", "492"), "--height", 16, 65535));
      const uint64_t seed =
          static_cast<uint64_t>(parseInt(a.get("--seed", "1"), "--seed", 0, 1L << 62));
      if (!cv::imwrite(a.pos[0], debt::syntheticCameraImage(w, h, seed)))
        throw std::runtime_error("cannot write " + a.pos[0]);
    } else if (cmd == "psnr") {
      if (a.pos.size() != 2) throw UsageError("psnr needs A.png B.png");
      const cv::Mat x = cv::imread(a.pos[0], cv::IMREAD_GRAYSCALE),
                    y = cv::imread(a.pos[1], cv::IMREAD_GRAYSCALE);
      if (x.empty() || y.empty()) throw std::runtime_error("cannot read the images");
      std::optional<debt::Roi> roi;
      if (a.has("--roi")) roi = parseRoi(a.get("--roi"));
      std::printf("psnr=%.4f\n", debt::psnr(x, y, roi));
    } else if (cmd == "-h" || cmd == "--help") {
      std::cout << kUsage;
    } else {
      throw UsageError("unknown command " + cmd);
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "debt_codec: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "debt_codec: " << e.what() << "\n";
    return 1;
  }
}
