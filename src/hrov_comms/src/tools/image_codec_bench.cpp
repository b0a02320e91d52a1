// image_codec_bench: median encode/decode times of the VQ sonar and DEBT camera codecs, beside
// the thesis's figures (section 7.2: DEBT 60-100 ms / 20-40 ms, VQ 130-230 ms / 40-120 ms).
#include <cstdio>
#include <iostream>

#include "hrov_comms/debt_codec.h"
#include "hrov_comms/vq_codec.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

int main(int argc, char** argv) {
  try {
    const Args a(argc, argv, 1, {"--runs", "--codebook", "--images"});
    const int runs = static_cast<int>(parseInt(a.get("--runs", "15"), "--runs", 1, 100000));
    const int nimg = static_cast<int>(parseInt(a.get("--images", "4"), "--images", 1, 1000));
    const vq::Codebook cb = vq::Codebook::load(a.has("--codebook") ? a.get("--codebook") : vq::defaultCodebookPath());
    const vq::FanMask mask;
    const vq::VqCodec vqc(cb, mask);
    std::printf("%-34s %10s %10s %8s  %s\n", "case", "enc ms", "dec ms", "bytes", "thesis enc / dec ms");
    for (int s = 0; s < nimg; ++s) {
      const cv::Mat img = vq::syntheticSonarImage(1000 + s);
      std::vector<double> te, td;
      vq::VqEncoded e;
      for (int r = 0; r < runs; ++r) {
        double t0 = nowMs();
        e = vqc.encode(img);
        te.push_back(nowMs() - t0);
        t0 = nowMs();
        vqc.decode(e.bytes, e.bits);
        td.push_back(nowMs() - t0);
      }
      char name[64];
      std::snprintf(name, sizeof name, "VQ sonar 600x504 seed %d (%zu tiles)", 1000 + s, e.fan_tiles.size());
      std::printf("%-34s %10.3f %10.3f %8zu  130-230 / 40-120\n", name, median(te), median(td), e.bytes.size());
    }
    // Worst case: every fan tile non-black.
    {
      cv::Mat img = vq::syntheticSonarImage(7);
      img += cv::Scalar(40, 40, 40);
      std::vector<double> te, td;
      vq::VqEncoded e;
      for (int r = 0; r < runs; ++r) {
        double t0 = nowMs();
        e = vqc.encode(img);
        te.push_back(nowMs() - t0);
        t0 = nowMs();
        vqc.decode(e.bytes, e.bits);
        td.push_back(nowMs() - t0);
      }
      char name[64];
      std::snprintf(name, sizeof name, "VQ worst case (%zu tiles)", e.fan_tiles.size());
      std::printf("%-34s %10.3f %10.3f %8zu  130-230 / 40-120\n", name, median(te), median(td), e.bytes.size());
    }
    for (double ratio : {100.0, 500.0, 1000.0}) {
      for (int s = 0; s < nimg; ++s) {
        const cv::Mat img = debt::syntheticCameraImage(768, 492, 2000 + s);
        debt::EncodeParams p;
        p.budget_bytes = debt::budgetForRatio(768, 492, ratio);
        std::vector<double> te, td;
        std::vector<uint8_t> bytes;
        cv::Mat dec;
        for (int r = 0; r < runs; ++r) {
          double t0 = nowMs();
          bytes = debt::encode(img, p);
          te.push_back(nowMs() - t0);
          t0 = nowMs();
          dec = debt::decode(bytes);
          td.push_back(nowMs() - t0);
        }
        char name[64];
        std::snprintf(name, sizeof name, "DEBT 768x492 1:%g seed %d %.2f dB", ratio, 2000 + s, debt::psnr(img, dec));
        std::printf("%-34s %10.3f %10.3f %8zu  60-100 / 20-40\n", name, median(te), median(td), bytes.size());
      }
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "image_codec_bench: " << e.what()
              << "\nusage: image_codec_bench [--runs 15] [--images 4] [--codebook FILE]\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "image_codec_bench: " << e.what() << "\n";
    return 1;
  }
}
