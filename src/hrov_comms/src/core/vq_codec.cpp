// VQ sonar bitstream: cluster/gap coding of the sent tile positions (thesis 4.2.2, Fig. 4.4).
//
// Layout (MSB first):
//   first fan-tile index (13 bits) | last fan-tile index (13 bits)
//   cluster width wc (4 bits) | gap width wg (4 bits)
//   c_1 (wc bits) g_1 (wg bits) c_2 ... c_n       (no gap after the last cluster)
//   n_tiles codebook indices (11 bits each), in fan-tile order
// An all-black image is the two position fields only, both zero (26 bits).
//
// Reading of Fig. 4.4 (the thesis is not consistent with itself):
// * cluster value c = last - first index of the cluster (i.e. tile count - 1) and gap
//   g = first index of the next cluster - last index of the previous one. Only this reading
//   makes the example add up: "20 contiguous tiles ... from 4598 to 4618", "spaced by 30 ...
//   start at index 4648", "9 elements ... from 4648 to 4657". So g >= 2 always.
// * The width fields carry the width itself (wc = 5, wg = 6 in the example, as the text and
//   the 5- and 6-bit fields drawn after them say). The figure prints 1001 and 1010 (9 and 10
//   = the text's values + 4); we take that as a drawing error: a "+4" offset would not even
//   allow the 13-bit widths a 4-bit field must hold. A width is the bit length of the largest
//   value to send, at least 1 (wg = 1 when there is a single cluster).
// * The decoder stops reading clusters when a cluster ends at the last index ("until the
//   maximum index is reached").
// * A single sent tile at fan index 0 also has first = last = 0; it is told from an
//   all-black image by the length (a non-black stream has at least 26 + 8 + 1 + 11 bits).
#include <algorithm>
#include <cstring>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/vq_codec.h"

namespace hrov_comms {
namespace vq {

namespace {
int bitLength(uint64_t v) {
  int b = 0;
  while (v) {
    ++b;
    v >>= 1;
  }
  return std::max(1, b);
}
}  // namespace

VqCodec::VqCodec(const Codebook& cb, const FanMask& mask) : cb_(cb), mask_(mask) {
  if (cb.size() < 2) throw VqError("VqCodec: empty codebook");
  if (mask.positionBits() > 15)
    throw VqError("VqCodec: fan has too many tiles for 4-bit width fields");
}

VqEncoded VqCodec::encode(const cv::Mat& img) const {
  const FanGeometry& g = mask_.geometry();
  if (img.empty() || img.type() != CV_8UC3 || img.cols != g.width || img.rows != g.height)
    throw VqError("vq encode: image must be 8-bit 3-channel " + std::to_string(g.width) + "x" +
                  std::to_string(g.height) + " (got " + std::to_string(img.cols) + "x" +
                  std::to_string(img.rows) + ", " + std::to_string(img.channels()) + " channels)");
  VqEncoded out;
  const int thr = cb_.blackThreshold();
  uint8_t t[kTileDim];
  int hint = -1;  // the previous sent tile's codeword seeds the exact search's bound
  out.fan_tiles.reserve(static_cast<size_t>(mask_.fanTiles()));
  out.indices.reserve(static_cast<size_t>(mask_.fanTiles()));
  for (int i = 0; i < mask_.fanTiles(); ++i) {
    extractTile(img, mask_, i, t);
    uint8_t mx = 0;
    for (int j = 0; j < kTileDim; ++j) mx = std::max(mx, t[j]);  // (vectorises, unlike max_element)
    if (mx < thr) continue;                                      // black tile: not sent
    out.fan_tiles.push_back(i);
    hint = cb_.nearest(t, hint);
    out.indices.push_back(hint);
  }
  const int pb = mask_.positionBits();
  BitWriter w;
  if (out.fan_tiles.empty()) {
    w.write(0, pb);  // all black: first = last = 0 and nothing else
    w.write(0, pb);
  } else {
    std::vector<int> cl, gaps;
    int start = out.fan_tiles[0];
    for (size_t j = 1; j <= out.fan_tiles.size(); ++j) {
      if (j < out.fan_tiles.size() && out.fan_tiles[j] == out.fan_tiles[j - 1] + 1) continue;
      const int end = out.fan_tiles[j - 1];
      cl.push_back(end - start);
      if (j < out.fan_tiles.size()) {
        gaps.push_back(out.fan_tiles[j] - end);
        start = out.fan_tiles[j];
      }
    }
    out.clusters = static_cast<int>(cl.size());
    out.cluster_bits = bitLength(static_cast<uint64_t>(*std::max_element(cl.begin(), cl.end())));
    out.gap_bits =
        gaps.empty()
            ? 1
            : bitLength(static_cast<uint64_t>(*std::max_element(gaps.begin(), gaps.end())));
    w.write(static_cast<uint64_t>(out.fan_tiles.front()), pb);
    w.write(static_cast<uint64_t>(out.fan_tiles.back()), pb);
    w.write(static_cast<uint64_t>(out.cluster_bits), kWidthFieldBits);
    w.write(static_cast<uint64_t>(out.gap_bits), kWidthFieldBits);
    for (size_t j = 0; j < cl.size(); ++j) {
      w.write(static_cast<uint64_t>(cl[j]), out.cluster_bits);
      if (j < gaps.size()) w.write(static_cast<uint64_t>(gaps[j]), out.gap_bits);
    }
    const int ib = cb_.indexBits();
    for (int idx : out.indices) w.write(static_cast<uint64_t>(idx), ib);
  }
  out.bits = w.bitCount();
  out.bytes = w.take();
  return out;
}

VqDecoded VqCodec::decode(const std::vector<uint8_t>& bytes, size_t bits) const {
  if (bits == 0) bits = bytes.size() * 8;
  if (bits > bytes.size() * 8)
    throw VqError("vq decode: bit length " + std::to_string(bits) + " exceeds the " +
                  std::to_string(bytes.size()) + " bytes given");
  const FanGeometry& g = mask_.geometry();
  VqDecoded out;
  out.image = cv::Mat(g.height, g.width, CV_8UC3, cv::Scalar(0, 0, 0));
  const int pb = mask_.positionBits(), ib = cb_.indexBits();
  const int fan = mask_.fanTiles();
  BitReader r(bytes.data(), (bits + 7) / 8);
  const size_t limit = bits;
  auto rd = [&](int n, const char* what) -> uint64_t {
    if (r.position() + static_cast<size_t>(n) > limit)
      throw VqError(std::string("vq decode: stream truncated while reading ") + what + " at bit " +
                    std::to_string(r.position()) + " of " + std::to_string(limit));
    return r.read(n);
  };
  const int first = static_cast<int>(rd(pb, "the first tile index"));
  const int last = static_cast<int>(rd(pb, "the last tile index"));
  const size_t min_payload = 2 * kWidthFieldBits + 1 + static_cast<size_t>(ib);
  if (first == 0 && last == 0 && limit - r.position() < min_payload) return out;  // all black
  if (first > last)
    throw VqError("vq decode: first tile index " + std::to_string(first) + " > last " +
                  std::to_string(last));
  if (last >= fan)
    throw VqError("vq decode: last tile index " + std::to_string(last) + " outside the " +
                  std::to_string(fan) + " fan tiles");
  const int wc = static_cast<int>(rd(kWidthFieldBits, "the cluster width"));
  const int wg = static_cast<int>(rd(kWidthFieldBits, "the gap width"));
  if (wc < 1 || wc > pb || wg < 1 || wg > pb)
    throw VqError("vq decode: width fields " + std::to_string(wc) + "/" + std::to_string(wg) +
                  " outside 1.." + std::to_string(pb));
  int pos = first;
  for (;;) {
    const int c = static_cast<int>(rd(wc, "a cluster size"));
    if (pos + c > last)
      throw VqError("vq decode: cluster at " + std::to_string(pos) + " of " +
                    std::to_string(c + 1) + " tiles runs past the last index " +
                    std::to_string(last));
    for (int i = pos; i <= pos + c; ++i) out.fan_tiles.push_back(i);
    if (pos + c == last) break;
    const int gap = static_cast<int>(rd(wg, "a gap"));
    if (gap < 2)
      throw VqError("vq decode: gap " + std::to_string(gap) + " < 2 after tile " +
                    std::to_string(pos + c));
    pos = pos + c + gap;
    if (pos > last)
      throw VqError("vq decode: gap leads to tile " + std::to_string(pos) +
                    " past the last index " + std::to_string(last));
  }
  const size_t need = out.fan_tiles.size() * static_cast<size_t>(ib);
  if (limit - r.position() < need)
    throw VqError("vq decode: stream truncated: " + std::to_string(out.fan_tiles.size()) +
                  " codebook indices need " + std::to_string(need) + " bits, " +
                  std::to_string(limit - r.position()) + " left");
  out.indices.reserve(out.fan_tiles.size());
  for (size_t j = 0; j < out.fan_tiles.size(); ++j) {
    const int idx = static_cast<int>(r.read(ib));
    if (idx >= cb_.size())
      throw VqError("vq decode: codebook index " + std::to_string(idx) + " >= codebook size " +
                    std::to_string(cb_.size()));
    out.indices.push_back(idx);
    const int x0 = mask_.tileX(out.fan_tiles[j]) * kTilePx,
              y0 = mask_.tileY(out.fan_tiles[j]) * kTilePx;
    const uint8_t* cw = cb_.codeword(idx);
    for (int rr = 0; rr < kTilePx; ++rr)
      std::memcpy(out.image.ptr<uint8_t>(y0 + rr) + x0 * kChannels, cw + rr * kTilePx * kChannels,
                  kTilePx * kChannels);
  }
  if (limit - r.position() >= 8)
    throw VqError("vq decode: " + std::to_string(limit - r.position()) +
                  " unexpected trailing bits");
  return out;
}

}  // namespace vq
}  // namespace hrov_comms
