// build_vq_codebook: trains the VQ sonar codebook (thesis 4.2.2) from sonar display images.
#include <cstdio>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "hrov_comms/vq_codec.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

namespace {
const char* kUsage =
    "usage: build_vq_codebook OUT.bin [--synthetic N] [--seed S] [IMAGE.png ...]\n"
    "         [--size 2000] [--pca-k 5] [--threshold 8] [--iterations 30] [--max-training 60000]\n"
    "Trains `size` non-black 4x4 RGB codewords by k-means (k-means++ seeding with --seed) on the\n"
    "non-black fan tiles of the given images and/or N synthetic sonar images (seeds S..S+N-1),\n"
    "computes the PCA basis by NIPALS and writes the codebook file. Deterministic.\n";
}

int main(int argc, char** argv) {
  try {
    const Args a(argc, argv, 1,
                 {"--synthetic", "--seed", "--size", "--pca-k", "--threshold", "--iterations",
                  "--max-training"},
                 {"--help"});
    if (a.has("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (a.pos.empty()) throw UsageError("missing OUT.bin");
    const int nsyn =
        static_cast<int>(parseInt(a.get("--synthetic", "0"), "--synthetic", 0, 100000));
    const uint64_t seed =
        static_cast<uint64_t>(parseInt(a.get("--seed", "1"), "--seed", 0, 1L << 62));
    const int size = static_cast<int>(parseInt(a.get("--size", "2000"), "--size", 2, 65536));
    const int k = static_cast<int>(parseInt(a.get("--pca-k", "5"), "--pca-k", 1, 48));
    const int thr = static_cast<int>(parseInt(a.get("--threshold", "8"), "--threshold", 1, 255));
    const int iters =
        static_cast<int>(parseInt(a.get("--iterations", "30"), "--iterations", 0, 1000));
    const int maxt = static_cast<int>(
        parseInt(a.get("--max-training", "60000"), "--max-training", 0, 100000000));
    if (nsyn == 0 && a.pos.size() < 2)
      throw UsageError("give training images and/or --synthetic N");
    const vq::FanMask mask;
    std::vector<uint8_t> tiles;
    for (size_t i = 1; i < a.pos.size(); ++i) {
      const cv::Mat img = cv::imread(a.pos[i], cv::IMREAD_COLOR);
      if (img.empty()) throw std::runtime_error("cannot read image " + a.pos[i]);
      vq::collectTiles(img, mask, thr, &tiles);
    }
    for (int i = 0; i < nsyn; ++i)
      vq::collectTiles(vq::syntheticSonarImage(seed + i), mask, thr, &tiles);
    std::fprintf(stderr, "%zu non-black training tiles\n", tiles.size() / vq::kTileDim);
    const double t0 = nowMs();
    std::string log;
    std::vector<uint8_t> cw = vq::trainCodewords(tiles, size, seed, iters, thr, maxt, &log);
    std::cerr << log;
    const vq::Codebook cb = vq::Codebook::fromCodewords(std::move(cw), k, thr);
    cb.save(a.pos[0]);
    std::fprintf(stderr, "trained in %.1f s\n", (nowMs() - t0) / 1000.0);
    std::printf("wrote %s: %d codewords, pca_k %d, threshold %d, id %08x, sha256 %s\n",
                a.pos[0].c_str(), cb.size(), cb.pcaComponents(), cb.blackThreshold(), cb.id(),
                cb.hashHex().c_str());
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "build_vq_codebook: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "build_vq_codebook: " << e.what() << "\n";
    return 1;
  }
}
