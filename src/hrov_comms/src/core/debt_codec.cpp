// DEBT-style embedded wavelet coder (thesis 4.2.1, 7.2.1): see debt_codec.h for the format.
//
// Coding order. The thesis's DEBT orders significance and refinement decisions by estimated
// rate-distortion gain (EPD model of the coefficients, Fig. 4.2). We use the classic
// embedded order that approximates it without side information: bit planes from the top,
// and in each plane (1) the insignificant coefficients (LIP), (2) the insignificant sets,
// split into the four children when they become significant (LIS), (3) refinement of the
// coefficients significant since an earlier plane (LSP) - the SPIHT order (Said & Pearlman
// 1996) on spatial-orientation trees. Every decision is coded with an adaptive binary range
// coder in a context (subband level, significance of neighbours, parent and siblings;
// signs in the context of the neighbours' signs). The stream is embedded: each symbol is coded only
// while the bytes it may need fit into the budget, a test the decoder repeats with the bytes it
// has, so that a stream cut anywhere decodes exactly the symbols it fully contains.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "hrov_comms/debt_codec.h"
#include "hrov_comms/debt_wavelet.h"

namespace hrov_comms {
namespace debt {

namespace {

constexpr uint8_t kMagic = 0xDB;
constexpr int kVersion = 1;
constexpr int kFracBits = 1;  // magnitudes are round(|c| * 2): half-unit precision
constexpr int kMaxPlanes = 32;
constexpr int kMaxRoiShift = 100;  // Table A.2 roi_shift range
constexpr int kRoiMargin = 2;      // ROI mask dilation per level (9/7 filter support)
// Reconstruction points inside the uncertainty interval [rec, rec + 2^low): coefficients only
// known to be significant sit a bit below the middle (Laplacian-like distribution), refined ones
// at the middle (tuned on the synthetic and scikit-image pictures).
constexpr double kRecOffset = 0.5;  // reconstruction point inside the uncertainty interval

// ----------------------------------------------------------------- range coder
// Binary adaptive range coder (LZMA-style carry-less low/range with a cache byte).
constexpr int kProbBits = 11;
constexpr uint16_t kProbInit = 1 << (kProbBits - 1);
constexpr int kAdaptShift = 3;
constexpr double kRecOffsetNew = 0.45;
constexpr int kSlowShift = 5;
// A symbol can shrink the range by at most 2^-11 -> at most 2 renormalisation bytes; the
// flush writes 4 more. A symbol is coded only if shifts + kReserve <= budget.
constexpr size_t kReserve = 2 + 4;

struct OutOfBudget {};

// Probability (of a 0) of a context: the mean of a fast (2^-3) and a slow (2^-5) adapting
// estimate, which tracks both the first symbols of a context and its long-run statistics.
struct Prob {
  uint16_t fast = kProbInit, slow = kProbInit;
  uint32_t p() const { return (static_cast<uint32_t>(fast) + slow) >> 1; }
  void update(int b) {
    if (!b) {
      fast += ((1 << kProbBits) - fast) >> kAdaptShift;
      slow += ((1 << kProbBits) - slow) >> kSlowShift;
    } else {
      fast -= fast >> kAdaptShift;
      slow -= slow >> kSlowShift;
    }
  }
};

class RcEncoder {
 public:
  explicit RcEncoder(size_t budget) : budget_(budget) {}
  void bit(int b, Prob* p) {
    if (shifts_ + kReserve > budget_) throw OutOfBudget{};
    const uint32_t bound = (range_ >> kProbBits) * p->p();
    if (!b) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    p->update(b);
    norm();
  }
  void direct(int b) {
    if (shifts_ + kReserve > budget_) throw OutOfBudget{};
    range_ >>= 1;
    if (b) low_ += range_;
    norm();
  }
  std::vector<uint8_t> finish() {
    for (int i = 0; i < 5; ++i) shiftLow();
    out_.erase(out_.begin());  // the first byte is always 0 (the interval lies in [0, 1))
    return std::move(out_);
  }

 private:
  void norm() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      shiftLow();
      ++shifts_;
    }
  }
  void shiftLow() {
    if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
      uint8_t temp = cache_;
      do {
        out_.push_back(static_cast<uint8_t>(temp + carry));
        temp = 0xFF;
      } while (--cache_size_ != 0);
      cache_ = static_cast<uint8_t>(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  size_t budget_, shifts_ = 0;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  std::vector<uint8_t> out_;
};

class RcDecoder {
 public:
  RcDecoder(const uint8_t* d, size_t n) : d_(d), n_(n) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }
  int bit(int /*unused*/, Prob* p) {
    if (shifts_ + kReserve > n_) throw OutOfBudget{};
    const uint32_t bound = (range_ >> kProbBits) * p->p();
    int b;
    if (code_ < bound) {
      range_ = bound;
      b = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      b = 1;
    }
    p->update(b);
    norm();
    return b;
  }
  int direct(int /*unused*/) {
    if (shifts_ + kReserve > n_) throw OutOfBudget{};
    range_ >>= 1;
    int b = 0;
    if (code_ >= range_) {
      code_ -= range_;
      b = 1;
    }
    norm();
    return b;
  }

 private:
  uint8_t next() { return pos_ < n_ ? d_[pos_++] : 0; }
  void norm() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | next();
      ++shifts_;
    }
  }
  const uint8_t* d_;
  size_t n_, pos_ = 0, shifts_ = 0;
  uint32_t code_ = 0, range_ = 0xFFFFFFFFu;
};

// The encoder's bit() returns the bit it was given.
struct EncAdapter {
  RcEncoder rc;
  int bit(int b, Prob* p) {
    rc.bit(b, p);
    return b;
  }
  int direct(int b) {
    rc.direct(b);
    return b;
  }
};

// ----------------------------------------------------------------- tree geometry
struct Band {
  int level;         // 1 = finest ... L; LL is level 0 here for contexts (see below)
  int x0, y0, w, h;  // rectangle in the Mallat layout
};

struct Geometry {
  int w = 0, h = 0, levels = 0;
  std::vector<int> ws, hs;              // LL size after each level (ws[0] = w)
  std::vector<Band> bands;              // detail bands from the finest level up, then LL
  std::vector<int32_t> parent;          // -1 for LL
  std::vector<uint8_t> ctx_level;       // 0 = LL, 1..L (L = coarsest detail level)
  std::vector<uint32_t> cstart, clist;  // children (CSR)
  std::vector<uint32_t> ll;             // LL nodes

  Geometry(int w_, int h_, int levels_) : w(w_), h(h_), levels(levels_) {
    ws.assign(levels + 1, w);
    hs.assign(levels + 1, h);
    for (int l = 1; l <= levels; ++l) {
      ws[l] = (ws[l - 1] + 1) / 2;
      hs[l] = (hs[l - 1] + 1) / 2;
    }
    for (int l = 1; l <= levels; ++l) {
      const int wp = ws[l - 1], hp = hs[l - 1], wl = ws[l], hl = hs[l];
      bands.push_back({l, wl, 0, wp - wl, hl});        // HL
      bands.push_back({l, 0, hl, wl, hp - hl});        // LH
      bands.push_back({l, wl, hl, wp - wl, hp - hl});  // HH
    }
    bands.push_back({levels + 1, 0, 0, ws[levels], hs[levels]});  // LL
    const size_t n = static_cast<size_t>(w) * h;
    parent.assign(n, -1);
    ctx_level.assign(n, 0);
    for (size_t bi = 0; bi + 1 < bands.size(); ++bi) {
      const Band& b = bands[bi];
      const bool top = b.level == levels;
      const Band& pb = top ? bands.back() : bands[bi + 3];
      for (int i = 0; i < b.h; ++i)
        for (int j = 0; j < b.w; ++j) {
          const int pi = std::min(top ? i : i / 2, pb.h - 1),
                    pj = std::min(top ? j : j / 2, pb.w - 1);
          const size_t id = static_cast<size_t>(b.y0 + i) * w + b.x0 + j;
          parent[id] = (pb.y0 + pi) * w + pb.x0 + pj;
          ctx_level[id] = static_cast<uint8_t>(b.level);
        }
    }
    cstart.assign(n + 1, 0);
    for (size_t i = 0; i < n; ++i)
      if (parent[i] >= 0) ++cstart[parent[i] + 1];
    for (size_t i = 0; i < n; ++i) cstart[i + 1] += cstart[i];
    clist.assign(cstart[n], 0);
    std::vector<uint32_t> fill(cstart.begin(), cstart.end() - 1);
    for (const Band& b : bands) {  // band order keeps children grouped per band
      if (b.level > levels) continue;
      for (int i = 0; i < b.h; ++i)
        for (int j = 0; j < b.w; ++j) {
          const size_t id = static_cast<size_t>(b.y0 + i) * w + b.x0 + j;
          clist[fill[parent[id]]++] = static_cast<uint32_t>(id);
        }
    }
    const Band& llb = bands.back();
    for (int i = 0; i < llb.h; ++i)
      for (int j = 0; j < llb.w; ++j) ll.push_back(static_cast<uint32_t>(i * w + j));
  }
  bool hasChildren(uint32_t n) const { return cstart[n + 1] > cstart[n]; }
};

const Geometry& geometryFor(int w, int h, int levels) {
  thread_local std::unique_ptr<Geometry> cache;
  if (!cache || cache->w != w || cache->h != h || cache->levels != levels)
    cache = std::make_unique<Geometry>(w, h, levels);
  return *cache;
}

// ROI mask on the coefficients: a coefficient at level l is in the ROI if its position in its
// band lies in [floor(x0 / 2^l) - m, ceil(x1 / 2^l) + m) (same for y), m = kRoiMargin.
std::vector<uint8_t> roiMask(const Geometry& g, const Roi& roi) {
  std::vector<uint8_t> m(static_cast<size_t>(g.w) * g.h, 0);
  for (const Band& b : g.bands) {
    const int l = std::min(b.level, g.levels);
    const int s = 1 << l;
    const int bx0 = std::max(0, roi.x0 / s - kRoiMargin),
              by0 = std::max(0, roi.y0 / s - kRoiMargin);
    const int bx1 = std::min(b.w, (roi.x1 + s - 1) / s + kRoiMargin);
    const int by1 = std::min(b.h, (roi.y1 + s - 1) / s + kRoiMargin);
    for (int i = by0; i < by1; ++i)
      for (int j = bx0; j < bx1; ++j) m[static_cast<size_t>(b.y0 + i) * g.w + b.x0 + j] = 1;
  }
  return m;
}

// ----------------------------------------------------------------- SPIHT passes
struct Contexts {
  Prob lip[16][3][2], child[16][3][3], seta[16][2][3], setb[16][2], ref[2][3], sign[3][3];
};

struct State {
  const Geometry& g;
  // encoder inputs (null when decoding)
  const uint32_t* mag = nullptr;
  const uint32_t* dmax = nullptr;
  const uint32_t* lmax = nullptr;
  const uint8_t* neg_in = nullptr;
  // shared state
  std::vector<uint8_t> sig, low, neg;
  std::vector<uint32_t> rec;  // decoder: magnitude bits known so far
  explicit State(const Geometry& geo) : g(geo) {
    const size_t n = static_cast<size_t>(g.w) * g.h;
    sig.assign(n, 0);
    low.assign(n, 0);
    neg.assign(n, 0);
    rec.assign(n, 0);
  }
  int nbr(uint32_t n) const {
    const int x = static_cast<int>(n % static_cast<uint32_t>(g.w)),
              y = static_cast<int>(n / static_cast<uint32_t>(g.w));
    int c = 0;
    if (x > 0) c += sig[n - 1];
    if (x + 1 < g.w) c += sig[n + 1];
    if (y > 0) c += sig[n - g.w];
    if (y + 1 < g.h) c += sig[n + g.w];
    return std::min(c, 2);
  }
};

template <class RC, bool kEnc>
void spihtPasses(RC& rc, State& st, int planes) {
  const Geometry& g = st.g;
  Contexts ctx;
  std::vector<uint32_t> lip(g.ll.begin(), g.ll.end()), lsp, lis;
  for (uint32_t n : g.ll)
    if (g.hasChildren(n)) lis.push_back(n << 1);
  auto significant = [&](uint32_t n, int p) {
    // Sign in the context of the signs of the left and upper neighbours (0 = not yet known).
    const uint32_t x = n % static_cast<uint32_t>(g.w);
    const int sl = x > 0 && st.sig[n - 1] ? 1 + st.neg[n - 1] : 0;
    const int su = n >= static_cast<uint32_t>(g.w) && st.sig[n - g.w] ? 1 + st.neg[n - g.w] : 0;
    const int s = rc.bit(kEnc ? st.neg_in[n] : 0, &ctx.sign[sl][su]);
    st.neg[n] = static_cast<uint8_t>(s);
    st.sig[n] = 1;
    st.low[n] = static_cast<uint8_t>(p);
    st.rec[n] = 1u << p;
    lsp.push_back(n);
  };
  for (int p = planes - 1; p >= 0; --p) {
    const uint32_t thr = 1u << p;
    const size_t lsp_old = lsp.size();
    // (1) insignificant coefficients
    size_t keep = 0;
    for (size_t i = 0; i < lip.size(); ++i) {
      const uint32_t n = lip[i];
      const int par = g.parent[n];
      Prob* c = &ctx.lip[g.ctx_level[n]][st.nbr(n)][par < 0 ? 1 : st.sig[par]];
      if (rc.bit(kEnc ? st.mag[n] >= thr : 0, c)) {
        significant(n, p);
      } else {
        lip[keep++] = n;
      }
    }
    lip.resize(keep);
    // (2) insignificant sets
    size_t w = 0;
    for (size_t i = 0; i < lis.size(); ++i) {
      const uint32_t e = lis[i], n = e >> 1;
      const int lvl = g.ctx_level[n];
      if (!(e & 1)) {  // type A: all descendants D(n)
        if (!rc.bit(kEnc ? st.dmax[n] >= thr : 0, &ctx.seta[lvl][st.sig[n]][st.nbr(n)])) {
          lis[w++] = e;
          continue;
        }
        int sibs = 0;
        for (uint32_t k = g.cstart[n]; k < g.cstart[n + 1]; ++k) {
          const uint32_t c = g.clist[k];
          if (rc.bit(kEnc ? st.mag[c] >= thr : 0,
                     &ctx.child[g.ctx_level[c]][st.nbr(c)][std::min(sibs, 2)])) {
            significant(c, p);
            ++sibs;
          } else {
            lip.push_back(c);
          }
        }
        bool grand = false;
        for (uint32_t k = g.cstart[n]; k < g.cstart[n + 1] && !grand; ++k)
          grand = g.hasChildren(g.clist[k]);
        if (grand) lis.push_back((n << 1) | 1);
      } else {  // type B: descendants except the children, L(n)
        if (!rc.bit(kEnc ? st.lmax[n] >= thr : 0, &ctx.setb[lvl][st.sig[n]])) {
          lis[w++] = e;
          continue;
        }
        for (uint32_t k = g.cstart[n]; k < g.cstart[n + 1]; ++k)
          if (g.hasChildren(g.clist[k])) lis.push_back(g.clist[k] << 1);
      }
    }
    lis.resize(w);
    // (3) refinement
    for (size_t i = 0; i < lsp_old; ++i) {
      const uint32_t n = lsp[i];
      const int first = st.low[n] == p + 1 ? 0 : 1;
      if (rc.bit(kEnc ? (st.mag[n] >> p) & 1 : 0, &ctx.ref[first][st.nbr(n)])) st.rec[n] |= thr;
      st.low[n] = static_cast<uint8_t>(p);
    }
  }
}

uint8_t crc8(const uint8_t* d, size_t n) {
  uint8_t c = 0;
  for (size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int b = 0; b < 8; ++b) c = static_cast<uint8_t>((c & 0x80) ? (c << 1) ^ 0x07 : c << 1);
  }
  return c;
}

int bitLength(uint64_t v) {
  int b = 0;
  while (v) {
    ++b;
    v >>= 1;
  }
  return b;
}

void put16(std::vector<uint8_t>* b, int v) {
  b->push_back(static_cast<uint8_t>(v >> 8));
  b->push_back(static_cast<uint8_t>(v & 0xFF));
}

void checkRoi(const Roi& r, int w, int h) {
  if (r.x0 < 0 || r.y0 < 0 || r.x1 > w || r.y1 > h || r.x0 >= r.x1 || r.y0 >= r.y1)
    throw DebtError("ROI " + std::to_string(r.x0) + "," + std::to_string(r.y0) + "," +
                    std::to_string(r.x1) + "," + std::to_string(r.y1) +
                    " is empty or outside the " + std::to_string(w) + "x" + std::to_string(h) +
                    " image (need 0 <= x0 < x1 <= width, 0 <= y0 < y1 <= height)");
}

}  // namespace

size_t budgetForRatio(int width, int height, double ratio) {
  if (!(ratio >= 1.0) || !std::isfinite(ratio)) throw DebtError("compression ratio must be >= 1");
  return static_cast<size_t>(std::floor(static_cast<double>(width) * height / ratio));
}

int defaultLevels(int w, int h) {
  int l = 0;
  const int maxl = maxLevels(w, h);
  while (l < 6 && l < maxl && (w + (2 << l) - 1) / (2 << l) >= 4 &&
         (h + (2 << l) - 1) / (2 << l) >= 4)
    ++l;
  return l;
}

size_t headerBytes(bool with_roi) { return with_roi ? 17 : 8; }

std::vector<uint8_t> encode(const cv::Mat& image, const EncodeParams& prm, EncodeStats* stats) {
  if (image.empty()) throw DebtError("debt encode: empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw DebtError("debt encode: image must be 8-bit gray or 8-bit 3-channel");
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else
    gray = image;
  const int w = gray.cols, h = gray.rows;
  if (w > 65535 || h > 65535) throw DebtError("debt encode: image larger than 65535 px");
  const int levels = prm.levels < 0 ? defaultLevels(w, h) : prm.levels;
  if (levels > maxLevels(w, h) || levels > 15)
    throw DebtError("debt encode: " + std::to_string(levels) + " levels too many for " +
                    std::to_string(w) + "x" + std::to_string(h) + " (max " +
                    std::to_string(std::min(15, maxLevels(w, h))) + ")");
  if (prm.roi) checkRoi(*prm.roi, w, h);
  if (prm.roi_shift < 0 || prm.roi_shift > kMaxRoiShift)
    throw DebtError("debt encode: ROI shift " + std::to_string(prm.roi_shift) + " outside 0..100");
  const size_t hdr_len = headerBytes(prm.roi.has_value());
  if (prm.budget_bytes < hdr_len + kReserve)
    throw DebtError("debt encode: budget " + std::to_string(prm.budget_bytes) +
                    " bytes below the minimum " + std::to_string(hdr_len + kReserve));

  // Level shift and transform.
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<float> c(n);
  for (int r = 0; r < h; ++r) {
    const uint8_t* s = gray.ptr<uint8_t>(r);
    for (int j = 0; j < w; ++j)
      c[static_cast<size_t>(r) * w + j] = static_cast<float>(s[j]) - 128.f;
  }
  forward97_2d(c.data(), w, h, static_cast<size_t>(w), levels);
  const Geometry& g = geometryFor(w, h, levels);
  std::vector<uint32_t> mag(n);
  std::vector<uint8_t> neg(n);
  for (size_t i = 0; i < n; ++i) {
    mag[i] = static_cast<uint32_t>(std::lround(std::fabs(c[i]) * (1 << kFracBits)));
    neg[i] = c[i] < 0;
  }
  int shift = 0;
  if (prm.roi && prm.roi_shift > 0) {
    // General scaling: ROI coefficients x 2^S. A shift beyond the background's number of
    // planes changes nothing more (all ROI bits already come first: MAXSHIFT), so it is
    // capped there (and so that the top plane stays below 32).
    const std::vector<uint8_t> m = roiMask(g, *prm.roi);
    uint32_t bg = 0, fg = 0;
    for (size_t i = 0; i < n; ++i) (m[i] ? fg : bg) = std::max(m[i] ? fg : bg, mag[i]);
    shift = std::min({prm.roi_shift, bitLength(bg), kMaxPlanes - 1 - bitLength(fg)});
    shift = std::max(shift, 0);
    for (size_t i = 0; i < n; ++i)
      if (m[i]) mag[i] <<= shift;
  }
  uint32_t top = 0;
  for (uint32_t v : mag) top = std::max(top, v);
  const int planes = bitLength(top);
  std::vector<uint32_t> dmax(n, 0), lmax(n, 0);
  for (const Band& b : g.bands) {  // finest first: children are final before their parent
    if (b.level > levels) continue;
    for (int i = 0; i < b.h; ++i)
      for (int j = 0; j < b.w; ++j) {
        const size_t id = static_cast<size_t>(b.y0 + i) * w + b.x0 + j;
        const int32_t p = g.parent[id];
        dmax[p] = std::max(dmax[p], std::max(mag[id], dmax[id]));
        lmax[p] = std::max(lmax[p], dmax[id]);
      }
  }

  std::vector<uint8_t> out;
  out.push_back(kMagic);
  out.push_back(static_cast<uint8_t>((kVersion << 4) | levels));
  put16(&out, w);
  put16(&out, h);
  out.push_back(static_cast<uint8_t>((prm.roi ? 0x80 : 0) | planes));
  if (prm.roi) {
    put16(&out, prm.roi->x0);
    put16(&out, prm.roi->y0);
    put16(&out, prm.roi->x1);
    put16(&out, prm.roi->y1);
    out.push_back(static_cast<uint8_t>(shift));
  }
  out.push_back(crc8(out.data(), out.size()));

  EncAdapter rc{RcEncoder(prm.budget_bytes - hdr_len)};
  State st(g);
  st.mag = mag.data();
  st.dmax = dmax.data();
  st.lmax = lmax.data();
  st.neg_in = neg.data();
  bool complete = true;
  try {
    spihtPasses<EncAdapter, true>(rc, st, planes);
  } catch (const OutOfBudget&) {
    complete = false;
  }
  const std::vector<uint8_t> body = rc.rc.finish();
  out.insert(out.end(), body.begin(), body.end());
  if (stats) {
    stats->header_bytes = hdr_len;
    stats->coded_bytes = body.size();
    stats->all_planes_coded = complete;
    stats->planes = planes;
    stats->roi_shift_effective = shift;
  }
  if (!complete) out.resize(prm.budget_bytes, 0);  // exact budget (the decoder stops the same way)
  return out;
}

Header parseHeader(const uint8_t* d, size_t n) {
  if (n < 7)
    throw DebtError("debt stream: " + std::to_string(n) + " bytes, too short for a header");
  if (d[0] != kMagic) throw DebtError("debt stream: bad magic byte (not a DEBT stream)");
  if ((d[1] >> 4) != kVersion)
    throw DebtError("debt stream: unsupported version " + std::to_string(d[1] >> 4));
  Header h;
  h.levels = d[1] & 0x0F;
  h.width = (d[2] << 8) | d[3];
  h.height = (d[4] << 8) | d[5];
  const bool roi = d[6] & 0x80;
  h.planes = d[6] & 0x3F;
  h.bytes = headerBytes(roi);
  if (n < h.bytes)
    throw DebtError("debt stream: truncated header (" + std::to_string(n) + " of " +
                    std::to_string(h.bytes) + " bytes)");
  if (crc8(d, h.bytes - 1) != d[h.bytes - 1])
    throw DebtError("debt stream: header CRC mismatch (corrupted header)");
  if (d[6] & 0x40) throw DebtError("debt stream: reserved header bit set");
  if (h.width < 1 || h.height < 1) throw DebtError("debt stream: zero image size");
  if (h.levels > maxLevels(h.width, h.height))
    throw DebtError("debt stream: " + std::to_string(h.levels) + " levels impossible for " +
                    std::to_string(h.width) + "x" + std::to_string(h.height));
  if (h.planes > kMaxPlanes)
    throw DebtError("debt stream: " + std::to_string(h.planes) + " bit planes (max 32)");
  if (roi) {
    Roi r;
    r.x0 = (d[7] << 8) | d[8];
    r.y0 = (d[9] << 8) | d[10];
    r.x1 = (d[11] << 8) | d[12];
    r.y1 = (d[13] << 8) | d[14];
    checkRoi(r, h.width, h.height);
    h.roi = r;
    h.roi_shift = d[15];
    if (h.roi_shift >= kMaxPlanes)
      throw DebtError("debt stream: ROI shift " + std::to_string(h.roi_shift) + " too large");
  }
  return h;
}

cv::Mat decode(const std::vector<uint8_t>& bytes, Header* hdr_out) {
  const Header hdr = parseHeader(bytes.data(), bytes.size());
  if (hdr_out) *hdr_out = hdr;
  const int w = hdr.width, h = hdr.height;
  const Geometry& g = geometryFor(w, h, hdr.levels);
  State st(g);
  RcDecoder rc(bytes.data() + hdr.bytes, bytes.size() - hdr.bytes);
  try {
    spihtPasses<RcDecoder, false>(rc, st, hdr.planes);
  } catch (const OutOfBudget&) {
  }
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<float> c(n, 0.f);
  std::vector<uint8_t> m;
  if (hdr.roi && hdr.roi_shift > 0) m = roiMask(g, *hdr.roi);
  for (size_t i = 0; i < n; ++i) {
    if (!st.sig[i]) continue;
    const int lowp = st.low[i];
    const double off = (st.rec[i] >> lowp) == 1 ? kRecOffsetNew : kRecOffset;
    double v = st.rec[i] + (lowp > 0 ? off * ((1u << lowp) - 1) : 0.0);
    int s = kFracBits;
    if (!m.empty() && m[i]) s += hdr.roi_shift;
    v = std::ldexp(v, -s);
    c[i] = static_cast<float>(st.neg[i] ? -v : v);
  }
  inverse97_2d(c.data(), w, h, static_cast<size_t>(w), hdr.levels);
  cv::Mat out(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r) {
    uint8_t* dst = out.ptr<uint8_t>(r);
    for (int j = 0; j < w; ++j) {
      const float v = c[static_cast<size_t>(r) * w + j] + 128.f;
      dst[j] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  return out;
}

double psnr(const cv::Mat& a, const cv::Mat& b, const std::optional<Roi>& roi) {
  if (a.size() != b.size() || a.type() != CV_8UC1 || b.type() != CV_8UC1)
    throw DebtError("psnr: images must be 8-bit gray of the same size");
  Roi r{0, 0, a.cols, a.rows};
  if (roi) {
    checkRoi(*roi, a.cols, a.rows);
    r = *roi;
  }
  double se = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    const uint8_t* pa = a.ptr<uint8_t>(y);
    const uint8_t* pb = b.ptr<uint8_t>(y);
    for (int x = r.x0; x < r.x1; ++x) {
      const double e = static_cast<double>(pa[x]) - pb[x];
      se += e * e;
    }
  }
  const double mse = se / (static_cast<double>(r.x1 - r.x0) * (r.y1 - r.y0));
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace debt
}  // namespace hrov_comms
