// VQ codebook: NIPALS PCA basis (thesis eq. 4.1-4.2), two-level k-d search in the projected space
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

#if defined(__SSE2__)
#include <emmintrin.h>
#define HROV_VQ_SSE 1
#else
#define HROV_VQ_SSE 0
#endif
// x86-64 with GCC or clang: an AVX2 variant of the search kernels, chosen at run time
// (hrov_common/cpu_features.h, the one dispatch form of the stack).
#include "hrov_common/cpu_features.h"
#if HROV_X86_DISPATCH
#include <immintrin.h>
#define HROV_VQ_AVX2 1
#else
#define HROV_VQ_AVX2 0
#endif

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
  uint32_t u16() {
    need(2);
    uint32_t v = b[pos] | (b[pos + 1] << 8);
    pos += 2;
    return v;
  }
  uint32_t u32() {
    need(4);
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(b[pos + i]) << (8 * i);
    pos += 4;
    return v;
  }
  float f32() {
    uint32_t v = u32();
    float f;
    std::memcpy(&f, &v, 4);
    return f;
  }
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
    for (int j = 0; j < dim; ++j)
      (*basis)[static_cast<size_t>(c) * dim + j] = static_cast<float>(p(j));
  }
}

// ---------------------------------------------------------------- Codebook
Codebook Codebook::fromCodewords(std::vector<uint8_t> codewords, int pca_k, int black_threshold) {
  if (codewords.empty() || codewords.size() % kTileDim)
    throw VqError("Codebook: codeword bytes must be a positive multiple of 48");
  if (pca_k < 1 || pca_k > kTileDim) throw VqError("Codebook: pca_k must be 1..48");
  if (black_threshold < 0 || black_threshold > 255)
    throw VqError("Codebook: black_threshold 0..255");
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

#if HROV_VQ_AVX2
namespace {
// Codebook::project's transposed-basis sums with one 8-lane register for the components: the
// same single-precision operations in the same order per lane (x_j - mean_j is exact-converted
// then rounded once, as in the scalar code; separate multiply and add).
__attribute__((target("avx2"))) void projectAvx2(const uint8_t* x, const float* mean,
                                                 const float* bt, float* acc8) {
  alignas(32) float xc[kTileDim];
  for (int j = 0; j < kTileDim; j += 8) {
    const __m128i b8 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(x + j));
    const __m256 xf = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(b8));  // exact: 0..255
    _mm256_store_ps(xc + j, _mm256_sub_ps(xf, _mm256_loadu_ps(mean + j)));
  }
  __m256 acc = _mm256_setzero_ps();
  for (int j = 0; j < kTileDim; ++j)
    acc =
        _mm256_add_ps(acc, _mm256_mul_ps(_mm256_loadu_ps(bt + 8 * j), _mm256_broadcast_ss(xc + j)));
  _mm256_storeu_ps(acc8, acc);
}
}  // namespace
#endif

void Codebook::project(const uint8_t* x, float* out) const {
  if (!basis_t_.empty()) {
#if HROV_VQ_AVX2
    static_assert(kProjLanes == 8, "one AVX register of components");
    static const bool have_avx2 = searchKernelAvailable(SearchKernel::kAvx2);
    if (have_avx2) {
      float acc[kProjLanes];
      projectAvx2(x, mean_.data(), basis_t_.data(), acc);
      for (int c = 0; c < k_; ++c) out[c] = acc[c];
      return;
    }
#endif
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
      for (int j = 0; j < kTileDim; ++j)
        basis_t_[static_cast<size_t>(j) * kProjLanes + c] = basis(c)[j];
  }
  const std::vector<uint8_t> b = toBytes();
  std::copy(b.end() - 32, b.end(), hash_.begin());
}

namespace {
constexpr int kLanes = 8;  // box bounds / distances computed 8 at a time (dimension-major rows)
constexpr float kFar = std::numeric_limits<float>::infinity();  // padding: bound and distance inf

// Splits order[b, e) into ceil((e - b) / unit) ranges of at most `unit` codewords (all full but
// possibly the last) by recursive cuts at a multiple of `unit` along the component of largest
// extent (ties of a coordinate by codeword index: deterministic); appends each range's end.
void kdSplit(std::vector<int>* order, int b, int e, int unit, const std::vector<float>& proj, int k,
             std::vector<int>* ends) {
  const int n = e - b;
  if (n <= unit) {
    ends->push_back(e);
    return;
  }
  int dim = 0;
  float extent = -1.f;
  for (int d = 0; d < k; ++d) {
    float lo = kFar, hi = -kFar;
    for (int i = b; i < e; ++i) {
      const float v = proj[static_cast<size_t>((*order)[i]) * k + d];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > extent) {
      extent = hi - lo;
      dim = d;
    }
  }
  auto c = [&](int i) { return std::make_pair(proj[static_cast<size_t>(i) * k + dim], i); };
  std::sort(order->begin() + b, order->begin() + e, [&](int x, int y) { return c(x) < c(y); });
  const int chunks = (n + unit - 1) / unit;
  const int mid = b + (chunks + 1) / 2 * unit;
  kdSplit(order, b, mid, unit, proj, k, ends);
  kdSplit(order, mid, e, unit, proj, k, ends);
}

// Lanes above the best distance on entry cannot win (best_d only decreases): the loop over the
// others (bits of mask), in lane order, is the full running minimum's (ties to the lower index).
inline void takeBest(const float* d, unsigned mask, const int* idx, int* best, float* best_d) {
  for (int i = 0; i < kLanes; ++i)
    if ((mask >> i & 1u) && d[i] <= *best_d && (d[i] < *best_d || idx[i] < *best)) {
      *best_d = d[i];
      *best = idx[i];
    }
}

// The two kernels of the search, 8 lanes at a time. K > 0 fixes the dimension at compile time
// (the shipped k = 5), K = 0 takes k at run time.
//   bounds: lower bounds on the distance to t of 8 boxes whose lo and hi corners are stored in
//     k rows `stride` floats apart (exactness: see the note before Codebook::searchKd);
//   leaf: distances of one leaf (k rows of 8 floats) to t with the same operations in the same
//     order as dist2, then the running minimum.
// Every variant does the same IEEE single-precision operations lane by lane (separate multiply
// and add, no FMA; max(x, 0) == (x > 0 ? x : 0) for every non-NaN x, and no x here is NaN as t
// is finite), so they all give the same bits; the fastest the CPU has is used.
struct PortableKernels {  // SSE2 (every x86-64) or plain loops
  template <int K>
  static void bounds(const float* lo, const float* hi, size_t stride, int k, const float* t,
                     float* out) {
    const int kk = K > 0 ? K : k;
#if HROV_VQ_SSE
    const __m128 zero = _mm_setzero_ps();
    __m128 a0 = zero, a1 = zero;
    for (int d = 0; d < kk; ++d, lo += stride, hi += stride) {
      const __m128 td = _mm_set1_ps(t[d]);
      const __m128 g0 = _mm_add_ps(_mm_max_ps(_mm_sub_ps(_mm_loadu_ps(lo), td), zero),
                                   _mm_max_ps(_mm_sub_ps(td, _mm_loadu_ps(hi)), zero));
      const __m128 g1 = _mm_add_ps(_mm_max_ps(_mm_sub_ps(_mm_loadu_ps(lo + 4), td), zero),
                                   _mm_max_ps(_mm_sub_ps(td, _mm_loadu_ps(hi + 4)), zero));
      a0 = _mm_add_ps(a0, _mm_mul_ps(g0, g0));
      a1 = _mm_add_ps(a1, _mm_mul_ps(g1, g1));
    }
    _mm_storeu_ps(out, a0);
    _mm_storeu_ps(out + 4, a1);
#else
    float acc[kLanes] = {};
    for (int d = 0; d < kk; ++d, lo += stride, hi += stride) {
      const float td = t[d];
      for (int i = 0; i < kLanes; ++i) {
        const float a = lo[i] - td, b = td - hi[i];
        const float g = (a > 0.f ? a : 0.f) + (b > 0.f ? b : 0.f);  // gap from td to [lo, hi]
        acc[i] += g * g;
      }
    }
    for (int i = 0; i < kLanes; ++i) out[i] = acc[i];
#endif
  }

  template <int K>
  static void leaf(const float* x, const int* idx, int k, const float* t, int* best,
                   float* best_d) {
    const int kk = K > 0 ? K : k;
    float d[kLanes];
    unsigned mask;  // lanes with d <= best_d
#if HROV_VQ_SSE
    __m128 d0 = _mm_setzero_ps(), d1 = d0;
    for (int j = 0; j < kk; ++j, x += kLanes) {
      const __m128 tj = _mm_set1_ps(t[j]);
      const __m128 e0 = _mm_sub_ps(tj, _mm_loadu_ps(x)), e1 = _mm_sub_ps(tj, _mm_loadu_ps(x + 4));
      d0 = _mm_add_ps(d0, _mm_mul_ps(e0, e0));
      d1 = _mm_add_ps(d1, _mm_mul_ps(e1, e1));
    }
    const __m128 bd = _mm_set1_ps(*best_d);
    mask = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(d0, bd)) |
                                 (_mm_movemask_ps(_mm_cmple_ps(d1, bd)) << 4));
    if (!mask) return;
    _mm_storeu_ps(d, d0);
    _mm_storeu_ps(d + 4, d1);
#else
    for (int i = 0; i < kLanes; ++i) d[i] = 0.f;
    for (int j = 0; j < kk; ++j, x += kLanes) {
      const float tj = t[j];
      for (int i = 0; i < kLanes; ++i) {
        const float e = tj - x[i];
        d[i] += e * e;
      }
    }
    mask = 0;
    for (int i = 0; i < kLanes; ++i) mask |= (d[i] <= *best_d ? 1u : 0u) << i;
    if (!mask) return;
#endif
    takeBest(d, mask, idx, best, best_d);
  }
};

#if HROV_VQ_AVX2
struct Avx2Kernels {  // one 8-lane register per row
  template <int K>
  __attribute__((target("avx2"))) static void bounds(const float* lo, const float* hi,
                                                     size_t stride, int k, const float* t,
                                                     float* out) {
    const int kk = K > 0 ? K : k;
    const __m256 zero = _mm256_setzero_ps();
    __m256 acc = zero;
    for (int d = 0; d < kk; ++d, lo += stride, hi += stride) {
      const __m256 td = _mm256_set1_ps(t[d]);
      const __m256 g = _mm256_add_ps(_mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(lo), td), zero),
                                     _mm256_max_ps(_mm256_sub_ps(td, _mm256_loadu_ps(hi)), zero));
      acc = _mm256_add_ps(acc, _mm256_mul_ps(g, g));
    }
    _mm256_storeu_ps(out, acc);
  }

  template <int K>
  __attribute__((target("avx2"))) static void leaf(const float* x, const int* idx, int k,
                                                   const float* t, int* best, float* best_d) {
    const int kk = K > 0 ? K : k;
    __m256 acc = _mm256_setzero_ps();
    for (int j = 0; j < kk; ++j, x += kLanes) {
      const __m256 e = _mm256_sub_ps(_mm256_set1_ps(t[j]), _mm256_loadu_ps(x));
      acc = _mm256_add_ps(acc, _mm256_mul_ps(e, e));
    }
    const unsigned mask = static_cast<unsigned>(
        _mm256_movemask_ps(_mm256_cmp_ps(acc, _mm256_set1_ps(*best_d), _CMP_LE_OQ)));
    if (!mask) return;
    float d[kLanes];
    _mm256_storeu_ps(d, acc);
    takeBest(d, mask, idx, best, best_d);
  }
};
#endif

// Lanes of v[i, i + 4) that are <= lim and < +inf, as bits.
inline unsigned lanesAtMost(const float* v, float lim) {
#if HROV_VQ_SSE
  const __m128 x = _mm_loadu_ps(v);
  return static_cast<unsigned>(_mm_movemask_ps(
      _mm_and_ps(_mm_cmple_ps(x, _mm_set1_ps(lim)), _mm_cmplt_ps(x, _mm_set1_ps(kFar)))));
#else
  unsigned m = 0;
  for (int i = 0; i < 4; ++i) m |= (v[i] <= lim && v[i] < kFar ? 1u : 0u) << i;
  return m;
#endif
}

// Index of the smallest finite one of v[0, n) (n a multiple of 4; the first of equal ones), -1
// if none is finite.
inline int argminFinite(const float* v, int n) {
#if HROV_VQ_SSE
  __m128 m = _mm_loadu_ps(v);
  for (int i = 4; i < n; i += 4) m = _mm_min_ps(m, _mm_loadu_ps(v + i));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));  // the minimum in all lanes
  if (!(_mm_cvtss_f32(m) < kFar)) return -1;
  for (int i = 0; i < n; i += 4) {
    const int bits = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(v + i), m));
    if (bits) return i + __builtin_ctz(static_cast<unsigned>(bits));
  }
  return -1;
#else
  int a = -1;
  float m = kFar;
  for (int i = 0; i < n; ++i)
    if (v[i] < m) {
      m = v[i];
      a = i;
    }
  return a;
#endif
}

// Calls visit(i) for the entries of bound[0, n) (n a multiple of 4; visited ones and padding
// +inf) that can hold a codeword at most *best_d away: the smallest first (it usually gives a
// near-final best), then the others that are still <= *best_d in index order, each checked
// again against the best so far (visit may lower *best_d). Sorting them all by bound was
// measured slower: they are few and the sort's branches cost more than the extra visits.
template <class Visit>
inline void visitByBound(float* bound, int n, const float* best_d, Visit visit) {
  const int first = argminFinite(bound, n);
  if (first < 0 || !(bound[first] <= *best_d)) return;
  bound[first] = kFar;
  visit(first);
  for (int i = 0; i < n; i += 4)
    for (unsigned bits = lanesAtMost(bound + i, *best_d); bits; bits &= bits - 1) {
      const int c = i + __builtin_ctz(bits);
      if (bound[c] <= *best_d) visit(c);
    }
}
}  // namespace

void Codebook::buildSearch() {
  std::vector<int> order(count_);
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> group_ends;
  kdSplit(&order, 0, count_, kGroupLeaves * kLeaf, proj_, k_, &group_ends);
  groups_ = static_cast<int>(group_ends.size());
  group_rows_ = (groups_ + kLanes - 1) / kLanes * kLanes;
  const size_t k = static_cast<size_t>(k_);
  group_lo_.assign(k * group_rows_, kFar);
  group_hi_.assign(k * group_rows_, kFar);
  group_leaves_.assign(groups_, 0);
  leaf_lo_.assign(groups_ * k * kGroupLeaves, kFar);
  leaf_hi_.assign(groups_ * k * kGroupLeaves, kFar);
  leaf_soa_.assign(static_cast<size_t>(groups_) * kGroupLeaves * k * kLeaf, kFar);
  leaf_idx_.assign(static_cast<size_t>(groups_) * kGroupLeaves * kLeaf,
                   std::numeric_limits<int>::max());
  auto c = [&](int i, size_t d) { return proj_[static_cast<size_t>(i) * k + d]; };
  int gb = 0;
  for (int g = 0; g < groups_; ++g) {
    const int ge = group_ends[static_cast<size_t>(g)];
    std::vector<int> leaf_ends;
    kdSplit(&order, gb, ge, kLeaf, proj_, k_, &leaf_ends);
    group_leaves_[g] = static_cast<int>(leaf_ends.size());  // <= kGroupLeaves: ge - gb <= 64
    int lb = gb;
    for (int l = 0; l < group_leaves_[g]; ++l) {
      const int le = leaf_ends[static_cast<size_t>(l)];
      const size_t slot = static_cast<size_t>(g) * kGroupLeaves + l;
      for (size_t d = 0; d < k; ++d) {
        float lo = kFar, hi = -kFar;
        for (int i = lb; i < le; ++i) {
          const float v = c(order[i], d);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          leaf_soa_[(slot * k + d) * kLeaf + (i - lb)] = v;
        }
        leaf_lo_[(g * k + d) * kGroupLeaves + l] = lo;
        leaf_hi_[(g * k + d) * kGroupLeaves + l] = hi;
        float& glo = group_lo_[d * group_rows_ + g];
        float& ghi = group_hi_[d * group_rows_ + g];
        glo = l == 0 ? lo : std::min(glo, lo);
        ghi = l == 0 ? hi : std::max(ghi, hi);
      }
      for (int i = lb; i < le; ++i) leaf_idx_[slot * kLeaf + (i - lb)] = order[i];
      lb = le;
    }
    gb = ge;
  }
}

// Exactness of the pruning (the result is bit for bit the exhaustive search's): a candidate's
// distance is d = fl(fl(0 + e_0^2) + e_1^2 + ...) summed in dimension order with
// e_j = fl(t_j - c_j) (dist2). The bound of a box (a group's or a leaf's) is the same sum over
// b_j = fl(lo_j - t_j) if t_j < lo_j, fl(t_j - hi_j) if t_j > hi_j, else 0, for the range
// [lo_j, hi_j] of its codewords along j. Rounding is monotone, so b_j <= |e_j| for each of them;
// fl(x^2) and each partial sum are monotone, hence bound <= d exactly in float for every
// codeword in the box. A box is skipped only when its bound > best (strict: a codeword at the
// same distance with a lower index is still scanned and wins the tie, as in the brute force),
// and best only decreases, so a skipped codeword is farther than the final best: the visiting
// order (increasing bound) changes the work, never the result. The leaf scan computes every d
// with the same operations in the same order as dist2. The core is compiled with
// -ffp-contract=off, so no site fuses a multiply-add differently.
template <class Kern, int K>
int Codebook::searchKd(const float* t, int best, float best_d) const {
  const int k = K > 0 ? K : k_;
  const size_t rows = static_cast<size_t>(group_rows_);
  const float* const group_lo = group_lo_.data();
  const float* const group_hi = group_hi_.data();
  const float* const leaf_lo = leaf_lo_.data();
  const float* const leaf_hi = leaf_hi_.data();
  const float* const leaf_soa = leaf_soa_.data();
  const int* const leaf_idx = leaf_idx_.data();
  SearchStats* const stats = stats_;
  constexpr int kMaxGroupRows = (1 << 16) / (kGroupLeaves * kLeaf);  // count_ <= 65536
  static_assert(kMaxGroupRows % kLanes == 0, "group rows come in whole vectors");
  static_assert(kGroupLeaves == kLanes, "one box-bound pass covers the leaves of a group");
  float gb[kMaxGroupRows];
  for (size_t r = 0; r < rows; r += kLanes)
    Kern::template bounds<K>(group_lo + r, group_hi + r, rows, k, t, gb + r);
  auto scanGroup = [&](int g) {
    float lb[kGroupLeaves];
    const size_t off = static_cast<size_t>(g) * k * kGroupLeaves;
    Kern::template bounds<K>(leaf_lo + off, leaf_hi + off, kGroupLeaves, k, t, lb);
    if (stats) ++stats->groups;
    // Absent leaves of a group have +inf bounds: never visited.
    visitByBound(lb, kGroupLeaves, &best_d, [&](int l) {
      const size_t slot = static_cast<size_t>(g) * kGroupLeaves + l;
      Kern::template leaf<K>(leaf_soa + slot * k * kLeaf, leaf_idx + slot * kLeaf, k, t, &best,
                             &best_d);
      if (stats) {
        ++stats->blocks;
        stats->distances += kLeaf;
      }
    });
  };
  visitByBound(gb, group_rows_, &best_d, scanGroup);
  // Every codeword at a finite distance had a finite bound and was compared; if none was, the
  // exhaustive search has no answer either.
  return best_d < kFar ? best : -1;
}

float Codebook::projectedDistance2(const float* t, int i) const {
  if (i < 0 || i >= count_)
    throw VqError("Codebook: codeword index " + std::to_string(i) + " outside 0.." +
                  std::to_string(count_ - 1));
  return dist2(t, projected(i), k_);
}

// The search instantiated per kernel set; the AVX2 one is compiled for AVX2 as a whole
// (flatten: the driver and its kernels are inlined into it).
struct KdSearch {
  template <class Kern>
  static int run(const Codebook& cb, const float* t, int best, float best_d) {
    return cb.k_ == 5 ? cb.searchKd<Kern, 5>(t, best, best_d)
                      : cb.searchKd<Kern, 0>(t, best, best_d);
  }
  static int portable(const Codebook& cb, const float* t, int best, float best_d) {
    return run<PortableKernels>(cb, t, best, best_d);
  }
#if HROV_VQ_AVX2
  __attribute__((target("avx2"), flatten)) static int avx2(const Codebook& cb, const float* t,
                                                           int best, float best_d) {
    return run<Avx2Kernels>(cb, t, best, best_d);
  }
#endif
};

bool Codebook::searchKernelAvailable(SearchKernel kernel) {
  switch (kernel) {
    case SearchKernel::kAuto:
    case SearchKernel::kPortable:
      return true;
    case SearchKernel::kAvx2:
#if HROV_VQ_AVX2
      return hrov::cpuHasAvx2();
#else
      return false;
#endif
  }
  return false;
}

int Codebook::nearestProjected(const float* t, int hint, SearchKernel kernel) const {
  if (count_ == 0) throw VqError("Codebook: empty");
  for (int j = 0; j < k_; ++j)
    if (!std::isfinite(t[j]))
      throw VqError("Codebook: non-finite projected coordinate " + std::to_string(j));
  int best = -1;
  float best_d = kFar;
  if (hint >= 0 && hint < count_) {  // seed the bound (neighbouring tiles are alike)
    best = hint;
    best_d = dist2(t, projected(hint), k_);
  }
  if (stats_) ++stats_->queries;
  static const bool have_avx2 = searchKernelAvailable(SearchKernel::kAvx2);
  if (kernel == SearchKernel::kAvx2 && !have_avx2) throw VqError("Codebook: this CPU has no AVX2");
#if HROV_VQ_AVX2
  if (kernel == SearchKernel::kAvx2 || (kernel == SearchKernel::kAuto && have_avx2))
    return KdSearch::avx2(*this, t, best, best_d);
#endif
  return KdSearch::portable(*this, t, best, best_d);
}

int Codebook::nearestProjectedBrute(const float* t) const {
  int best = -1;
  float best_d = std::numeric_limits<float>::infinity();
  for (int i = 0; i < count_; ++i) {
    const float d = dist2(t, projected(i), k_);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

int Codebook::nearest(const uint8_t* tile48, int hint) const {
  float t[kTileDim];
  project(tile48, t);
  return nearestProjected(t, hint);
}

uint32_t Codebook::id() const {
  return (uint32_t{hash_[0]} << 24) | (uint32_t{hash_[1]} << 16) | (uint32_t{hash_[2]} << 8) |
         hash_[3];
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
    throw VqError("codebook " + origin + ": unsupported version " +
                  std::to_string(b[6] * 256 + b[7]));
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
    throw VqError("codebook " + origin + ": tile " + std::to_string(tile) + "x" +
                  std::to_string(tile) + "x" + std::to_string(ch) + " unsupported (need 4x4x3)");
  if (k < 1 || k > kTileDim)
    throw VqError("codebook " + origin + ": pca_k " + std::to_string(k) + " outside 1..48");
  if (count < 2 || count > (1u << 16))
    throw VqError("codebook " + origin + ": count " + std::to_string(count));
  const size_t expect =
      8 + 16 + count * size_t{kTileDim} + 4 * (kTileDim + k * size_t{kTileDim}) + 32;
  if (b.size() != expect)
    throw VqError("codebook " + origin + ": size " + std::to_string(b.size()) +
                  " bytes, expected " + std::to_string(expect));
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
    std::memcpy(out + r * kTilePx * kChannels, img.ptr<uint8_t>(y0 + r) + x0 * kChannels,
                kTilePx * kChannels);
}

void collectTiles(const cv::Mat& img, const FanMask& mask, int thr, std::vector<uint8_t>* tiles) {
  if (img.type() != CV_8UC3 || img.cols != mask.geometry().width ||
      img.rows != mask.geometry().height)
    throw VqError("collectTiles: image must be CV_8UC3 of " +
                  std::to_string(mask.geometry().width) + "x" +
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
  if (max_training > 0 && pick.size() > static_cast<size_t>(max_training))
    pick.resize(max_training);
  std::sort(pick.begin(), pick.end());
  {
    std::unordered_set<std::string> distinct;
    for (size_t i : pick)
      distinct.emplace(reinterpret_cast<const char*>(&tiles[i * kTileDim]), kTileDim);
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
      if (acc > u && d2[i] > 0) {
        cur = i;
        break;
      }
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
          if (d < bd) {
            bd = d;
            arg = c;
          }
        }
        if (assign[b0 + i] != arg) {
          assign[b0 + i] = arg;
          ++changed;
        }
        best[b0 + i] = std::max(0.f, bd + xn(b0 + i));
        sse += best[b0 + i];
      }
    }
    Mat S = Mat::Zero(count, kTileDim);
    std::vector<int> cnt(count, 0);
    for (int i = 0; i < n; ++i) {
      S.row(assign[i]) += X.row(i);
      ++cnt[assign[i]];
    }
    std::vector<char> taken(n, 0);
    int empty = 0;
    for (int c = 0; c < count; ++c) {
      if (cnt[c] > 0) {
        C.row(c) = S.row(c) / static_cast<float>(cnt[c]);
        continue;
      }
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
        if (bi < 0 || d < bd) {
          bd = d;
          bi = i;
        }
      }
      if (bi >= 0)
        for (int j = 0; j < kTileDim; ++j) w[j] = static_cast<uint8_t>(X(bi, j));
    }
  }
  return out;
}

}  // namespace vq
}  // namespace hrov_comms
