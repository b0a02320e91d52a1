// make_synthetic_frame OUT.png [--seed N] [--rows H] [--cols W] [--blobs N] [--specks N]
//                      [--speckle-grain G] [--speckle-max L] [--seabed-start PERMILLE]
//                      [--blocky LEVELS] [--truth TRUTH.json]
// --speckle-grain G > 0 draws the seabed speckle per G x G grain (--seabed-start 1 makes the
// whole frame seabed): the worst case of the detector. --blocky LEVELS writes the random
// blocky image of the N20 tests instead (makeRandomLevelImage, LEVELS raw levels).
// Writes a deterministic synthetic raw sonar frame (test/synthetic_frames.h) for the Python
// agreement test and the benchmark. Exit 2 on bad arguments or when OUT cannot be written.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "synthetic_frames.h"

int main(int argc, char** argv) {
  std::string out, truth;
  hrov_sonar::test::SyntheticFrameSpec spec;
  int blocky = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto intArg = [&](int& dst) {
      if (i + 1 >= argc) {
        std::cerr << "make_synthetic_frame: " << a << " needs a value\n";
        std::exit(2);
      }
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v < 0 || v > 100000) {
        std::cerr << "make_synthetic_frame: bad value for " << a << "\n";
        std::exit(2);
      }
      dst = static_cast<int>(v);
    };
    int tmp = 0;
    if (a == "--seed") {
      intArg(tmp);
      spec.seed = static_cast<std::uint32_t>(tmp);
    } else if (a == "--rows") {
      intArg(spec.rows);
    } else if (a == "--cols") {
      intArg(spec.cols);
    } else if (a == "--blobs") {
      intArg(spec.num_blobs);
    } else if (a == "--specks") {
      intArg(spec.num_specks);
    } else if (a == "--speckle-grain") {
      intArg(spec.speckle_grain);
    } else if (a == "--speckle-max") {
      intArg(spec.seabed_speckle_max);
    } else if (a == "--seabed-start") {
      intArg(tmp);
      if (tmp < 1 || tmp > 999) {
        std::cerr << "make_synthetic_frame: --seabed-start is in per mille, 1..999\n";
        return 2;
      }
      spec.seabed_start = tmp / 1000.0;
    } else if (a == "--blocky") {
      intArg(blocky);
    } else if (a == "--truth") {
      if (i + 1 >= argc) {
        std::cerr << "make_synthetic_frame: --truth needs a file name\n";
        return 2;
      }
      truth = argv[++i];
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "make_synthetic_frame: unknown option " << a << "\n";
      return 2;
    } else {
      out = a;
    }
  }
  if (out.empty()) {
    std::cerr << "usage: make_synthetic_frame OUT.png [--seed N] [--rows H] [--cols W] "
                 "[--blobs N] [--specks N] [--speckle-grain G] [--speckle-max L]\n"
                 "       [--seabed-start PERMILLE] [--blocky LEVELS] [--truth TRUTH.json]\n";
    return 2;
  }
  try {
    if (blocky > 0) {
      if (blocky > 256 || !truth.empty()) {
        std::cerr << "make_synthetic_frame: --blocky takes 1..256 levels and no --truth\n";
        return 2;
      }
      const cv::Mat img =
          hrov_sonar::test::makeRandomLevelImage(spec.rows, spec.cols, blocky, spec.seed);
      if (!cv::imwrite(out, img)) {
        std::cerr << "make_synthetic_frame: cannot write " << out << "\n";
        return 2;
      }
      return 0;
    }
    const auto frame = hrov_sonar::test::makeSyntheticFrame(spec);
    if (!cv::imwrite(out, frame.image)) {
      std::cerr << "make_synthetic_frame: cannot write " << out << "\n";
      return 2;
    }
    if (!truth.empty()) {
      std::ofstream f(truth);
      f << hrov_sonar::test::blobsToJson(frame) << "\n";
      if (!f) {
        std::cerr << "make_synthetic_frame: cannot write " << truth << "\n";
        return 2;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "make_synthetic_frame: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
