// image_codec_bench: median encode/decode times of the VQ sonar and DEBT camera codecs, beside
// the thesis's figures (section 7.2: DEBT 60-100 ms / 20-40 ms, VQ 130-230 ms / 40-120 ms).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>

#include "hrov_comms/debt_codec.h"
#include "hrov_comms/vq_codec.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

int main(int argc, char** argv) {
  try {
    const Args a(argc, argv, 1, {"--runs", "--codebook", "--images", "--clock"});
    const std::string clock = a.get("--clock", "cpu");
    if (clock != "cpu" && clock != "wall")
      throw UsageError("--clock must be cpu or wall, not " + clock);
    // cpu: this thread's CPU time (robust on a shared machine: time while preempted is not
    // counted); wall: steady clock.
    auto nowMs = [&clock]() {
      if (clock == "wall") return tools::nowMs();
      timespec ts;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
    };
    std::printf("# times in ms (%s clock), median and maximum over %s runs\n",
                clock == "cpu" ? "thread CPU" : "wall", a.get("--runs", "15").c_str());
    const int runs = static_cast<int>(parseInt(a.get("--runs", "15"), "--runs", 1, 100000));
    const int nimg = static_cast<int>(parseInt(a.get("--images", "4"), "--images", 1, 1000));
    const vq::Codebook cb =
        vq::Codebook::load(a.has("--codebook") ? a.get("--codebook") : vq::defaultCodebookPath());
    const vq::FanMask mask;
    const vq::VqCodec vqc(cb, mask);
    std::printf("%-38s %8s %8s %8s %8s %8s  %s\n", "case", "enc med", "enc max", "dec med",
                "dec max", "bytes", "thesis enc / dec ms");
    double vq_worst_enc = 0, vq_worst_dec = 0;
    auto vqCase = [&](const cv::Mat& img, const std::string& label, bool worst) {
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
      const double emax = *std::max_element(te.begin(), te.end()),
                   dmax = *std::max_element(td.begin(), td.end());
      if (worst) {
        vq_worst_enc = std::max(vq_worst_enc, median(te));
        vq_worst_dec = std::max(vq_worst_dec, median(td));
      }
      char name[96];
      std::snprintf(name, sizeof name, "%s (%zu tiles)", label.c_str(), e.fan_tiles.size());
      std::printf("%-38s %8.3f %8.3f %8.3f %8.3f %8zu  130-230 / 40-120\n", name, median(te), emax,
                  median(td), dmax, e.bytes.size());
    };
    for (int s = 0; s < nimg; ++s)
      vqCase(vq::syntheticSonarImage(1000 + s), "VQ sonar seed " + std::to_string(1000 + s), false);
    // Worst cases: every one of the 8088 fan tiles non-black (all sent): a bright fan (the
    // synthetic image + 40 on every channel) and uniform noise (tiles far from any codeword).
    {
      cv::Mat img = vq::syntheticSonarImage(7);
      img += cv::Scalar(40, 40, 40);
      vqCase(img, "VQ worst case: bright fan", true);
      cv::Mat noise(img.rows, img.cols, CV_8UC3);
      cv::RNG rng(3);
      rng.fill(noise, cv::RNG::UNIFORM, 8, 256);
      vqCase(noise, "VQ worst case: noise", true);
    }
    std::printf(
        "VQ worst case (median over runs): encode %.3f ms (target <= 5), decode %.3f ms (target <= "
        "2): %s\n",
        vq_worst_enc, vq_worst_dec, vq_worst_enc <= 5.0 && vq_worst_dec <= 2.0 ? "met" : "NOT met");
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
        std::snprintf(name, sizeof name, "DEBT 768x492 1:%g seed %d %.2f dB", ratio, 2000 + s,
                      debt::psnr(img, dec));
        std::printf("%-38s %8.3f %8.3f %8.3f %8.3f %8zu  60-100 / 20-40\n", name, median(te),
                    *std::max_element(te.begin(), te.end()), median(td),
                    *std::max_element(td.begin(), td.end()), bytes.size());
      }
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "image_codec_bench: " << e.what()
              << "\nusage: image_codec_bench [--runs 15] [--images 4] [--codebook FILE] [--clock "
                 "cpu|wall]\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "image_codec_bench: " << e.what() << "\n";
    return 1;
  }
}
