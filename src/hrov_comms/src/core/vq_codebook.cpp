// VQ codebook: NIPALS PCA basis (thesis eq. 4.1-4.2), k-d tree search in the projected space
// (eq. 4.3), k-means training and the versioned, hashed file format.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_set>

#include "hrov_comms/bit_io.h"
#include "hrov_comms/crypto.h"
#include "hrov_comms/vq_codec.h"

namespace hrov_comms {
namespace vq {

namespace {
constexpr char kMagic[8] = {'H', 'R', 'V', 'Q', 'C', 'B', 0, 1};

void putU16(std::vector<uint8_t>* b, uint32_t v) {
  b->push_back(v & 0xFF);
  b->push_back((v >> 8) & 0xFF);
}
void putU32(std::vector<uint8_t>* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back((v >> (8 * i)) & 0xFF);
}
void putF32(std::vector<uint8_t>* b, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  putU32(b, v);
}

struct Reader {
  const std::vector<uint8_t>& b;
  size_t pos;
  const std::string& origin;
  void need(size_t n) {
    if (pos + n > b.size())
      throw VqError("codebook " + origin + ": truncated (needs " + std::to_string(pos + n) +
                    " bytes, has " + std::to_string(b.size()) + ")");
  }
  uint32_t u16() { need(2); uint32_t v = b[pos] | (b[pos + 1] << 8); pos += 2; return v; }
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b[pos + i]) << (8 * i);
    pos += 4;
    return v;
  }
  float f32() { uint32_t v = u32(); float f; std::memcpy(&f, &v, 4); return f; }
};

inline float dist2(const float* a, const float* b, int k) {
  float d = 0.f;
  for (int j = 0; j < k; ++j) {
    const float e = a[j] - b[j];
    d += e * e;
  }
  return d;
}
}  // namespace

// ---------------------------------------------------------------- NIPALS (thesis eq. 4.2)
void nipalsPca(const std::vector<float>& data, int n, int dim, int k, std::vector<float>* mean,
               std::vector<float>* basis, int max_iter, double tol) {
  if (n < 2 || dim < 1 || k < 1 || k > dim || data.size() != static_cast<size_t>(n) * dim)
    throw VqError("nipalsPca: bad sizes (n=" + std::to_string(n) + ", dim=" + std::to_string(dim) +
                  ", k=" + std::to_string(k) + ")");
  Eigen::MatrixXd X(n, dim);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dim; ++j) X(i, j) = data[static_cast<size_t>(i) * dim + j];
  // Eq. (4.1), read as: the mean tile is subtracted from every tile (the thesis writes
  // X(i,j) - mean_j; we take the mean over the tiles, i.e. ordinary PCA centring).
  const Eigen::RowVectorXd mu = X.colwise().mean();
  X.rowwise() -= mu;
  mean->assign(dim, 0.f);
  for (int j = 0; j < dim; ++j) (*mean)[j] = static_cast<float>(mu(j));
  basis->assign(static_cast<size_t>(k) * dim, 0.f);
  for (int c = 0; c < k; ++c) {
    Eigen::Index start;
    X.colwise().squaredNorm().maxCoeff(&start);
    Eigen::VectorXd t = X.col(start), p(dim);
    for (int it = 0; it < max_iter; ++it) {
      p = X.transpose() * t / std::max(t.squaredNorm(), 1e-300);
      const double pn = p.norm();
      if (pn < 1e-300) break;
      p /= pn;
      Eigen::VectorXd tn = X * p;
      const double change = (tn - t).squaredNorm();
      t = tn;
      if (change <= tol * std::max(t.squaredNorm(), 1e-300)) break;
    }
    Eigen::Index big;
    p.cwiseAbs().maxCoeff(&big);
    if (p(big) < 0) p = -p;
    t = X * p;
    X -= t * p.transpose();  // deflation: X_m = P T + E
    for (int j = 0; j < dim; ++j) (*basis)[static_cast<size_t>(c) * dim + j] = static_cast<float>(p(j));
  }
}

// ---------------------------------------------------------------- Codebook
Codebook Codebook::fromCodewords(std::vector<uint8_t> codewords, int pca_k, int black_threshold) {
  if (codewords.empty() || codewords.size() % kTileDim)
    throw VqError("Codebook: codeword bytes must be a positive multiple of 48");
  if (pca_k < 1 || pca_k > kTileDim) throw VqError("Codebook: pca_k must be 1..48");
  if (black_threshold < 0 || black_threshold > 255) throw VqError("Codebook: black_threshold 0..255");
  Codebook cb;
  cb.count_ = static_cast<int>(codewords.size() / kTileDim);
  if (cb.count_ < 2) throw VqError("Codebook: needs at least 2 codewords");
  if (cb.count_ > (1 << 16)) throw VqError("Codebook: at most 65536 codewords");
  cb.k_ = pca_k;
  cb.black_threshold_ = black_threshold;
  cb.codewords_ = std::move(codewords);
  std::vector<float> data(cb.codewords_.begin(), cb.codewords_.end());
  nipalsPca(data, cb.count_, kTileDim, pca_k, &cb.mean_, &cb.basis_);
  cb.finish();
  return cb;
}

int Codebook::indexBits() const { return bitsForValues(static_cast<uint64_t>(count_)); }

void Codebook::project(const uint8_t* x, float* out) const {
  if (!basis_t_.empty()) {
    // The same sums as the loop below in the same order (s = 0; s += p_j * xc_j, j = 0..47),
    // for all components at once from the transposed basis (one lane per component): this
    // vectorises without reassociating anything, so the results are bit for bit the loop's
    // (tested: every codeword projects onto its stored projection).
    float acc[kProjLanes] = {};
    for (int j = 0; j < kTileDim; ++j) {
      const float xc = static_cast<float>(x[j]) - mean_[j];
      const float* pj = &basis_t_[static_cast<size_t>(j) * kProjLanes];
      for (int c = 0; c < kProjLanes; ++c) acc[c] += pj[c] * xc;
    }
    for (int c = 0; c < k_; ++c) out[c] = acc[c];
    return;
  }
  float xc[kTileDim];
  for (int j = 0; j < kTileDim; ++j) xc[j] = static_cast<float>(x[j]) - mean_[j];
  for (int c = 0; c < k_; ++c) {
    const float* p = basis(c);
    float s = 0.f;
    for (int j = 0; j < kTileDim; ++j) s += p[j] * xc[j];
    out[c] = s;  // t(x) = P^T (x - mean), eq. (4.3)
  }
}

void Codebook::finish() {
  basis_t_.clear();  // the codewords are projected by the plain loop
  proj_.assign(static_cast<size_t>(count_) * k_, 0.f);
  for (int i = 0; i < count_; ++i) project(codeword(i), &proj_[static_cast<size_t>(i) * k_]);
  buildSearch();
  if (k_ <= kProjLanes) {
    basis_t_.assign(static_cast<size_t>(kTileDim) * kProjLanes, 0.f);
    for (int c = 0; c < k_; ++c)
      for (int j = 0; j < kTileDim; ++j) basis_t_[static_cast<size_t>(j) * kProjLanes + c] = basis(c)[j];
  }
  const std::vector<uint8_t> b = toBytes();
  std::copy(b.end() - 32, b.end(), hash_.begin());
}

void Codebook::buildSearch() {
  slabs_.clear();
  slab_hi0_.clear();
  block_lo1_.clear();
  block_hi1_.clear();
  block_soa_.clear();
  block_idx_.clear();
  const int d1 = k_ > 1 ? 1 : 0;
  auto c = [&](int i, int d) { return proj_[static_cast<size_t>(i) * k_ + d]; };
  std::vector<int> order(count_);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::make_pair(c(a, 0), a) < std::make_pair(c(b, 0), b); });
  for (int s0 = 0; s0 < count_; s0 += kSlab) {
    const int s1 = std::min(count_, s0 + kSlab);
    Slab slab{c(order[s0], 0), c(order[s1 - 1], 0), static_cast<int>(block_idx_.size() / kBlock), 0};
    std::sort(order.begin() + s0, order.begin() + s1,
              [&](int a, int b) { return std::make_pair(c(a, d1), a) < std::make_pair(c(b, d1), b); });
    for (int b0 = s0; b0 < s1; b0 += kBlock) {
      const int b1 = std::min(s1, b0 + kBlock);
      const size_t blk = block_idx_.size() / kBlock;
      block_lo1_.push_back(c(order[b0], d1));
      block_hi1_.push_back(c(order[b1 - 1], d1));
      block_idx_.resize(block_idx_.size() + kBlock, std::numeric_limits<int>::max());
      // padding: e^2 ~ 1e38 per dimension, the sum is +inf and never wins
      block_soa_.resize(block_soa_.size() + static_cast<size_t>(k_) * kBlock, 1e19f);
      for (int i = b0; i < b1; ++i) {
        block_idx_[blk * kBlock + (i - b0)] = order[i];
        for (int d = 0; d < k_; ++d) block_soa_[(blk * k_ + d) * kBlock + (i - b0)] = c(order[i], d);
      }
    }
    slab.block_end = static_cast<int>(block_idx_.size() / kBlock);
    slabs_.push_back(slab);
    slab_hi0_.push_back(slab.hi0);
  }
}

// Exactness of the pruning (the result is bit for bit the exhaustive search's): a candidate's
// distance is d = fl(fl(0 + e_0^2) + e_1^2 + ...) summed in dimension order with
// e_j = fl(t_j - c_j) (dist2). The bound of a slab is b_0^2 and of a block b_0^2 + b_1^2, with
// b_j = fl(lo_j - t_j) if t_j < lo_j, fl(t_j - hi_j) if t_j > hi_j, else 0, for the range
// [lo_j, hi_j] of its codewords along j. Rounding is monotone, so b_j <= |e_j| for each of them;
// fl(x^2) and each partial sum are monotone, hence bound <= d exactly in float. Ranges are
// sorted (slabs along PC1, blocks of a slab along PC2), so the bounds grow outwards and a side
// stops at the first bound > best (strict: a codeword at the same distance with a lower index
// is still scanned and wins the tie, as in the brute force). scanBlock computes every d with
// the same operations in the same order as dist2. The core is compiled with -ffp-contract=off,
// so no site fuses a multiply-add differently.
namespace {
inline float rangeGap(float t, float lo, float hi) { return t < lo ? lo - t : (t > hi ? t - hi : 0.f); }
}  // namespace

namespace {
// Distances of one block (k rows of B floats) to t, then the running minimum; K > 0 fixes the
// dimension at compile time (the shipped k = 5), K = 0 takes k at run time.
template <int K, int B>
inline void scanBlockImpl(const float* x, const int* idx, int k, const float* t, int* best, float* best_d) {
  const int kk = K > 0 ? K : k;
  float d[B] = {};
  for (int j = 0; j < kk; ++j, x += B) {  // vectorises: B lanes per dimension
    const float tj = t[j];
    for (int i = 0; i < B; ++i) {
      const float e = tj - x[i];
      d[i] += e * e;
    }
  }
  float m = d[0];
  for (int i = 1; i < B; ++i) m = d[i] < m ? d[i] : m;
  if (!(m <= *best_d)) return;
  for (int i = 0; i < B; ++i)
    if (d[i] <= *best_d && (d[i] < *best_d || idx[i] < *best)) { *best_d = d[i]; *best = idx[i]; }
}
}  // namespace

void Codebook::scanBlock(int b, const float* t, int* best, float* best_d) const {
  const float* x = &block_soa_[static_cast<size_t>(b) * k_ * kBlock];
  const int* idx = &block_idx_[static_cast<size_t>(b) * kBlock];
  if (k_ == 5)
    scanBlockImpl<5, kBlock>(x, idx, k_, t, best, best_d);
  else
    scanBlockImpl<0, kBlock>(x, idx, k_, t, best, best_d);
  if (stats_) {
    ++stats_->blocks;
    stats_->distances += kBlock;
  }
}

void Codebook::scanSlab(const Slab& s, float b0sq, const float* t, int* best, float* best_d) const {
  if (k_ == 1) {  // one dimension: no second-level bound
    for (int b = s.block_begin; b < s.block_end; ++b) scanBlock(b, t, best, best_d);
    return;
  }
  const float t1 = t[1];
  int up = s.block_begin;
  while (up < s.block_end - 1 && block_hi1_[static_cast<size_t>(up)] < t1) ++up;  // first block reaching t1
  int dn = up - 1;
  constexpr float kNone = std::numeric_limits<float>::infinity();
  auto bound = [&](int b) {
    const float g = rangeGap(t1, block_lo1_[static_cast<size_t>(b)], block_hi1_[static_cast<size_t>(b)]);
    return b0sq + g * g;
  };
  float bu = bound(up), bd = dn >= s.block_begin ? bound(dn) : kNone;
  for (;;) {
    if (bu <= bd) {
      if (!(bu <= *best_d)) return;  // the nearer side is beyond the bound: so is the other
      scanBlock(up++, t, best, best_d);
      bu = up < s.block_end ? bound(up) : kNone;
    } else {
      if (!(bd <= *best_d)) return;
      scanBlock(dn--, t, best, best_d);
      bd = dn >= s.block_begin ? bound(dn) : kNone;
    }
    if (up >= s.block_end && dn < s.block_begin) return;
  }
}

float Codebook::projectedDistance2(const float* t, int i) const {
  if (i < 0 || i >= count_) throw VqError("Codebook: codeword index " + std::to_string(i) + " outside 0.." +
                                          std::to_string(count_ - 1));
  return dist2(t, projected(i), k_);
}

int Codebook::nearestProjected(const float* t, int hint) const {
  if (count_ == 0) throw VqError("Codebook: empty");
  for (int j = 0; j < k_; ++j)
    if (!std::isfinite(t[j])) throw VqError("Codebook: non-finite projected coordinate " + std::to_string(j));
  int best = -1;
  float best_d = std::numeric_limits<float>::infinity();
  if (hint >= 0 && hint < count_) {  // seed the bound (neighbouring tiles are alike)
    best = hint;
    best_d = dist2(t, projected(hint), k_);
  }
  if (stats_) ++stats_->queries;
  const int ns = static_cast<int>(slabs_.size());
  int up = static_cast<int>(std::lower_bound(slab_hi0_.begin(), slab_hi0_.end(), t[0]) - slab_hi0_.begin());
  up = std::min(up, ns - 1);  // first slab reaching t0 (or the last)
  int dn = up - 1;
  const float t0 = t[0];
  constexpr float kNone = std::numeric_limits<float>::infinity();
  auto bound = [&](int i) {
    const float g = rangeGap(t0, slabs_[static_cast<size_t>(i)].lo0, slabs_[static_cast<size_t>(i)].hi0);
    return g * g;  // == fl(0 + g^2), the first partial sum
  };
  float bu = bound(up), bd = dn >= 0 ? bound(dn) : kNone;
  for (;;) {
    if (bu <= bd) {
      if (!(bu <= best_d)) break;
      scanSlab(slabs_[static_cast<size_t>(up++)], bu, t, &best, &best_d);
      bu = up < ns ? bound(up) : kNone;
    } else {
      if (!(bd <= best_d)) break;
      scanSlab(slabs_[static_cast<size_t>(dn--)], bd, t, &best, &best_d);
      bd = dn >= 0 ? bound(dn) : kNone;
    }
    if (up >= ns && dn < 0) break;
  }
  return best;
}

int Codebook::nearestProjectedBrute(const float* t) const {
  int best = -1;
  float best_d = std::numeric_limits<float>::infinity();
  for (int i = 0; i < count_; ++i) {
    const float d = dist2(t, projected(i), k_);
    if (d < best_d) { best_d = d; best = i; }
  }
  return best;
}

int Codebook::nearest(const uint8_t* tile48, int hint) const {
  float t[kTileDim];
  project(tile48, t);
  return nearestProjected(t, hint);
}

uint32_t Codebook::id() const {
  return (uint32_t{hash_[0]} << 24) | (uint32_t{hash_[1]} << 16) | (uint32_t{hash_[2]} << 8) | hash_[3];
}

std::string Codebook::hashHex() const { return toHex(hash_.data(), hash_.size()); }

std::vector<uint8_t> Codebook::toBytes() const {
  std::vector<uint8_t> b(kMagic, kMagic + 8);
  putU16(&b, kTilePx);
  putU16(&b, kChannels);
  putU16(&b, static_cast<uint32_t>(k_));
  putU16(&b, 0);
  putU32(&b, static_cast<uint32_t>(count_));
  b.push_back(static_cast<uint8_t>(black_threshold_));
  b.insert(b.end(), 3, 0);
  b.insert(b.end(), codewords_.begin(), codewords_.end());
  for (float f : mean_) putF32(&b, f);
  for (float f : basis_) putF32(&b, f);
  const auto h = sha256(b.data(), b.size());
  b.insert(b.end(), h.begin(), h.end());
  return b;
}

void Codebook::save(const std::string& path) const {
  const std::vector<uint8_t> b = toBytes();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw VqError("cannot write codebook " + path);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!f) throw VqError("error writing codebook " + path);
}

Codebook Codebook::load(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw VqError("cannot read codebook " + path);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return fromBytes(b, path);
}

Codebook Codebook::fromBytes(const std::vector<uint8_t>& b, const std::string& origin) {
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 6) != 0)
    throw VqError("codebook " + origin + ": not a codebook file (bad magic)");
  if (b[6] != 0 || b[7] != 1)
    throw VqError("codebook " + origin + ": unsupported version " + std::to_string(b[6] * 256 + b[7]));
  if (b.size() < 8 + 32) throw VqError("codebook " + origin + ": truncated");
  const auto h = sha256(b.data(), b.size() - 32);
  if (!std::equal(h.begin(), h.end(), b.end() - 32))
    throw VqError("codebook " + origin + ": SHA-256 mismatch (file corrupted)");
  Reader r{b, 8, origin};
  const uint32_t tile = r.u16(), ch = r.u16(), k = r.u16();
  r.u16();
  const uint32_t count = r.u32();
  r.need(4);
  const int thr = b[r.pos];
  r.pos += 4;
  if (tile != kTilePx || ch != kChannels)
    throw VqError("codebook " + origin + ": tile " + std::to_string(tile) + "x" + std::to_string(tile) +
                  "x" + std::to_string(ch) + " unsupported (need 4x4x3)");
  if (k < 1 || k > kTileDim) throw VqError("codebook " + origin + ": pca_k " + std::to_string(k) + " outside 1..48");
  if (count < 2 || count > (1u << 16)) throw VqError("codebook " + origin + ": count " + std::to_string(count));
  const size_t expect = 8 + 16 + count * size_t{kTileDim} + 4 * (kTileDim + k * size_t{kTileDim}) + 32;
  if (b.size() != expect)
    throw VqError("codebook " + origin + ": size " + std::to_string(b.size()) + " bytes, expected " +
                  std::to_string(expect));
  Codebook cb;
  cb.count_ = static_cast<int>(count);
  cb.k_ = static_cast<int>(k);
  cb.black_threshold_ = thr;
  cb.codewords_.assign(b.begin() + r.pos, b.begin() + r.pos + count * kTileDim);
  r.pos += count * kTileDim;
  cb.mean_.resize(kTileDim);
  for (auto& m : cb.mean_) m = r.f32();
  cb.basis_.resize(static_cast<size_t>(k) * kTileDim);
  for (auto& v : cb.basis_) {
    v = r.f32();
    if (!std::isfinite(v)) throw VqError("codebook " + origin + ": non-finite basis value");
  }
  for (auto m : cb.mean_)
    if (!std::isfinite(m)) throw VqError("codebook " + origin + ": non-finite mean value");
  cb.finish();
  return cb;
}

// ---------------------------------------------------------------- training
void extractTile(const cv::Mat& img, const FanMask& mask, int i, uint8_t* out) {
  const int x0 = mask.tileX(i) * kTilePx, y0 = mask.tileY(i) * kTilePx;
  for (int r = 0; r < kTilePx; ++r)
    std::memcpy(out + r * kTilePx * kChannels, img.ptr<uint8_t>(y0 + r) + x0 * kChannels, kTilePx * kChannels);
}

void collectTiles(const cv::Mat& img, const FanMask& mask, int thr, std::vector<uint8_t>* tiles) {
  if (img.type() != CV_8UC3 || img.cols != mask.geometry().width || img.rows != mask.geometry().height)
    throw VqError("collectTiles: image must be CV_8UC3 of " + std::to_string(mask.geometry().width) + "x" +
                  std::to_string(mask.geometry().height));
  uint8_t t[kTileDim];
  for (int i = 0; i < mask.fanTiles(); ++i) {
    extractTile(img, mask, i, t);
    if (*std::max_element(t, t + kTileDim) >= thr) tiles->insert(tiles->end(), t, t + kTileDim);
  }
}

std::vector<uint8_t> trainCodewords(const std::vector<uint8_t>& tiles, int count, uint64_t seed,
                                    int iterations, int thr, int max_training, std::string* log) {
  using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  if (count < 2) throw VqError("trainCodewords: count must be >= 2");
  const size_t n_all = tiles.size() / kTileDim;
  std::vector<size_t> pick(n_all);
  std::iota(pick.begin(), pick.end(), 0);
  std::mt19937_64 rng(seed);
  for (size_t i = n_all; i > 1; --i) std::swap(pick[i - 1], pick[rng() % i]);  // Fisher-Yates
  if (max_training > 0 && pick.size() > static_cast<size_t>(max_training)) pick.resize(max_training);
  std::sort(pick.begin(), pick.end());
  {
    std::unordered_set<std::string> distinct;
    for (size_t i : pick) distinct.emplace(reinterpret_cast<const char*>(&tiles[i * kTileDim]), kTileDim);
    if (distinct.size() < static_cast<size_t>(count))
      throw VqError("trainCodewords: only " + std::to_string(distinct.size()) +
                    " distinct non-black training tiles, need at least " + std::to_string(count));
  }
  const int n = static_cast<int>(pick.size());
  Mat X(n, kTileDim);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < kTileDim; ++j) X(i, j) = tiles[pick[i] * kTileDim + j];
  const Eigen::VectorXf xn = X.rowwise().squaredNorm();

  // k-means++ seeding.
  Mat C(count, kTileDim);
  std::vector<float> d2(n, std::numeric_limits<float>::infinity());
  auto uni = [&] { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  int cur = static_cast<int>(rng() % static_cast<uint64_t>(n));
  for (int c = 0; c < count; ++c) {
    C.row(c) = X.row(cur);
    double total = 0;
    for (int i = 0; i < n; ++i) {
      const float d = (X.row(i) - C.row(c)).squaredNorm();
      if (d < d2[i]) d2[i] = d;
      total += d2[i];
    }
    if (c + 1 == count) break;
    double u = uni() * total, acc = 0;
    cur = n - 1;
    for (int i = 0; i < n; ++i) {
      acc += d2[i];
      if (acc > u && d2[i] > 0) { cur = i; break; }
    }
  }

  std::vector<int> assign(n, -1);
  std::vector<float> best(n);
  const int block = 1024;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXf cn = C.rowwise().squaredNorm();
    int changed = 0;
    double sse = 0;
    for (int b0 = 0; b0 < n; b0 += block) {
      const int bn = std::min(block, n - b0);
      const Mat G = X.middleRows(b0, bn) * C.transpose();  // bn x count
      for (int i = 0; i < bn; ++i) {
        int arg = 0;
        float bd = std::numeric_limits<float>::max();
        for (int c = 0; c < count; ++c) {
          const float d = cn(c) - 2.f * G(i, c);
          if (d < bd) { bd = d; arg = c; }
        }
        if (assign[b0 + i] != arg) { assign[b0 + i] = arg; ++changed; }
        best[b0 + i] = std::max(0.f, bd + xn(b0 + i));
        sse += best[b0 + i];
      }
    }
    Mat S = Mat::Zero(count, kTileDim);
    std::vector<int> cnt(count, 0);
    for (int i = 0; i < n; ++i) { S.row(assign[i]) += X.row(i); ++cnt[assign[i]]; }
    std::vector<char> taken(n, 0);
    int empty = 0;
    for (int c = 0; c < count; ++c) {
      if (cnt[c] > 0) { C.row(c) = S.row(c) / static_cast<float>(cnt[c]); continue; }
      // Empty cluster: move it to the worst-fitted training tile (deterministic).
      int far = -1;
      for (int i = 0; i < n; ++i)
        if (!taken[i] && (far < 0 || best[i] > best[far])) far = i;
      taken[far] = 1;
      best[far] = 0;
      C.row(c) = X.row(far);
      ++empty;
    }
    if (log) {
      std::ostringstream s;
      s << "k-means iteration " << it + 1 << ": rms error " << std::sqrt(sse / n / kTileDim)
        << ", changed " << changed << ", empty " << empty << "\n";
      *log += s.str();
    }
    if (changed == 0 && empty == 0) break;
  }

  std::vector<uint8_t> out(static_cast<size_t>(count) * kTileDim);
  for (int c = 0; c < count; ++c) {
    uint8_t* w = &out[static_cast<size_t>(c) * kTileDim];
    for (int j = 0; j < kTileDim; ++j)
      w[j] = static_cast<uint8_t>(std::lround(std::clamp(C(c, j), 0.f, 255.f)));
    if (*std::max_element(w, w + kTileDim) < thr) {
      // A centroid can average to black; use its closest member (non-black) instead.
      int bi = -1;
      float bd = 0;
      for (int i = 0; i < n; ++i) {
        if (assign[i] != c) continue;
        const float d = (X.row(i) - C.row(c)).squaredNorm();
        if (bi < 0 || d < bd) { bd = d; bi = i; }
      }
      if (bi >= 0)
        for (int j = 0; j < kTileDim; ++j) w[j] = static_cast<uint8_t>(X(bi, j));
    }
  }
  return out;
}

}  // namespace vq
}  // namespace hrov_comms
