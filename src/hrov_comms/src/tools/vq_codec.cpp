// vq_codec: VQ sonar image codec of the virtual tether (thesis 4.2.2).
#include <cstdio>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "hrov_comms/vq_codec.h"
#include "tool_util.h"

using namespace hrov_comms;
using namespace hrov_comms::tools;

namespace {
const char* kUsage =
    "usage: vq_codec encode IN.png OUT.bin [--codebook FILE]\n"
    "       vq_codec decode IN.bin OUT.png [--codebook FILE] [--bits N]\n"
    "       vq_codec synth OUT.png [--seed S]      (synthetic 600x504 sonar display image)\n"
    "       vq_codec info [--codebook FILE]\n"
    "The default codebook is config/vq_codebook.bin ($HROV_COMMS_VQ_CODEBOOK overrides).\n"
    "encode/decode print one line: key=value ... on stdout. Exit: 0 ok, 1 bad input, 2 usage.\n";

vq::Codebook loadCodebook(const Args& a) {
  return vq::Codebook::load(a.has("--codebook") ? a.get("--codebook") : vq::defaultCodebookPath());
}
}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw UsageError("missing command");
    const std::string cmd = argv[1];
    const Args a(argc, argv, 2, {"--codebook", "--bits", "--seed"});
    const vq::FanMask mask;
    if (cmd == "encode") {
      if (a.pos.size() != 2) throw UsageError("encode needs IN.png OUT.bin");
      const vq::Codebook cb = loadCodebook(a);
      const cv::Mat img = cv::imread(a.pos[0], cv::IMREAD_COLOR);
      if (img.empty()) throw std::runtime_error("cannot read image " + a.pos[0]);
      const vq::VqCodec codec(cb, mask);
      const double t0 = nowMs();
      const vq::VqEncoded e = codec.encode(img);
      const double t1 = nowMs();
      writeFile(a.pos[1], e.bytes);
      std::printf(
          "bits=%zu bytes=%zu tiles=%zu clusters=%d cluster_bits=%d gap_bits=%d codebook_id=%08x "
          "ms=%.3f\n",
          e.bits, e.bytes.size(), e.fan_tiles.size(), e.clusters, e.cluster_bits, e.gap_bits,
          cb.id(), t1 - t0);
    } else if (cmd == "decode") {
      if (a.pos.size() != 2) throw UsageError("decode needs IN.bin OUT.png");
      const vq::Codebook cb = loadCodebook(a);
      const std::vector<uint8_t> bytes = readFile(a.pos[0]);
      const size_t bits =
          a.has("--bits") ? static_cast<size_t>(parseInt(a.get("--bits"), "--bits", 1, 1L << 40))
                          : 0;
      const vq::VqCodec codec(cb, mask);
      const double t0 = nowMs();
      const vq::VqDecoded d = codec.decode(bytes, bits);
      const double t1 = nowMs();
      if (!cv::imwrite(a.pos[1], d.image))
        throw std::runtime_error("cannot write image " + a.pos[1]);
      std::printf("tiles=%zu codebook_id=%08x ms=%.3f\n", d.fan_tiles.size(), cb.id(), t1 - t0);
    } else if (cmd == "synth") {
      if (a.pos.size() != 1) throw UsageError("synth needs OUT.png");
      const uint64_t seed =
          static_cast<uint64_t>(parseInt(a.get("--seed", "1"), "--seed", 0, 1L << 62));
      if (!cv::imwrite(a.pos[0], vq::syntheticSonarImage(seed)))
        throw std::runtime_error("cannot write " + a.pos[0]);
    } else if (cmd == "info") {
      if (!a.pos.empty()) throw UsageError("info takes no positional arguments");
      const std::string path =
          a.has("--codebook") ? a.get("--codebook") : vq::defaultCodebookPath();
      const vq::Codebook cb = vq::Codebook::load(path);
      std::printf(
          "codebook %s\n  codewords %d (index bits %d), pca_k %d, black threshold %d\n  id %08x\n  "
          "sha256 %s\n"
          "fan tiles %d of %d (position bits %d)\n",
          path.c_str(), cb.size(), cb.indexBits(), cb.pcaComponents(), cb.blackThreshold(), cb.id(),
          cb.hashHex().c_str(), mask.fanTiles(), mask.allTiles(), mask.positionBits());
    } else if (cmd == "-h" || cmd == "--help") {
      std::cout << kUsage;
    } else {
      throw UsageError("unknown command " + cmd);
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "vq_codec: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vq_codec: " << e.what() << "\n";
    return 1;
  }
}
