// Vector-quantisation codec of the sonar display images (thesis section 4.2.2, Fig. 4.3, 4.4).
//
// A 600x504 colour sonar image is cut into 4x4 tiles; only the tiles inside the sonar fan are
// considered (8088 of 18900). A tile whose largest channel value is below a threshold is black
// and not sent; every other tile is replaced by the index of the nearest codeword of a shared
// codebook of 2000 non-black tiles, searched by L2 distance in a 5-D PCA space (NIPALS, eq.
// (4.1)-(4.3)). The positions of the sent tiles are coded as clusters and gaps (Fig. 4.4).
//
// Images are cv::Mat CV_8UC3 in OpenCV's channel order (BGR, as cv::imread gives them); the
// codec does not care about the order as long as the codebook was trained in the same one.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace hrov_comms {
namespace vq {

// Thrown for malformed codebook files, bitstreams or images (message says what is wrong).
class VqError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kTilePx = 4;  // Thesis 4.2.2: 4x4 tiles
constexpr int kChannels = 3;
constexpr int kTileDim = kTilePx * kTilePx * kChannels;  // 48-dim vectors
constexpr int kDefaultCodebookSize = 2000;               // thesis: 2000 tiles -> 11-bit indices
constexpr int kDefaultPcaComponents = 5;                 // thesis: k = 5
constexpr int kWidthFieldBits = 4;                       // Fig. 4.4: 4-bit width fields

// Geometry of the sonar fan on the display image (thesis Fig. 6.2, Table section_6_1_sonar).
//
// The fan has its apex at (apex_x, apex_y) in continuous pixel coordinates (pixel (c, r)
// covers [c, c+1) x [r, r+1)), opens upwards with half-angle half_angle_deg and has radius
// radius_px (60 m range -> 504 px, 8.4 px/m). A pixel belongs to the fan when its centre
// (c + 0.5, r + 0.5) lies inside; that is what the synthetic images paint.
//
// Tile rule (how we get the thesis's 8088): a tile is coded when its centre lies inside the
// fan by at least tile_inset_px from the border (the arc and both straight edges). The
// thesis does not give its rule; with the apex at the bottom centre (300, 504), R = 504 px
// and 30 deg, the plain "centre inside" rule gives 8312 tiles, "all four corners inside"
// 8058, and an inset of 2.25 px (between the 2 px that contain a tile's sides and the 2.83
// px that contain its corners, i.e. the tile is all but a corner sliver inside) gives
// exactly 8088. Tiles are numbered row by row, top to bottom, left to right ("top-to-bottom
// sequence"): the fan-tile index used in the bitstream.
struct FanGeometry {
  int width = 600;
  int height = 504;
  double apex_x = 300.0;
  double apex_y = 504.0;
  double radius_px = 504.0;
  double half_angle_deg = 30.0;
  double tile_inset_px = 2.25;
};

// Tiles inside the fan, in bitstream order.
class FanMask {
 public:
  explicit FanMask(const FanGeometry& g = FanGeometry());
  const FanGeometry& geometry() const { return g_; }
  int tilesX() const { return tiles_x_; }
  int tilesY() const { return tiles_y_; }
  int allTiles() const { return tiles_x_ * tiles_y_; }
  int fanTiles() const { return static_cast<int>(tiles_.size()); }
  // Grid tile number (ty * tilesX + tx) of fan tile i.
  int gridTile(int i) const { return tiles_.at(static_cast<size_t>(i)); }
  int tileX(int i) const { return gridTile(i) % tiles_x_; }
  int tileY(int i) const { return gridTile(i) / tiles_x_; }
  // Bits of a tile position: ceil(log2(fanTiles())) = 13 for 8088.
  int positionBits() const { return position_bits_; }
  // Whether pixel (c, r) lies in the fan (centre rule, no inset).
  bool pixelInFan(int c, int r) const;

 private:
  FanGeometry g_;
  int tiles_x_ = 0, tiles_y_ = 0;
  int position_bits_ = 1;
  std::vector<int> tiles_;
};

// Codebook of non-black tiles with its PCA basis and an exact nearest-codeword search over the
// projected codewords.
//
// File format (binary, little endian), version 1:
//   "HRVQCB\0\1" (8 bytes: magic + version 1)
//   u16 tile_px (4), u16 channels (3), u16 pca_k, u16 reserved 0, u32 count,
//   u8 black_threshold, u8[3] reserved 0,
//   count * 48 u8 codewords (tile rows top to bottom, pixels left to right, channels),
//   48 f32 mean tile, pca_k * 48 f32 basis vectors (each of 48, unit length),
//   32 bytes SHA-256 of everything before it.
// id() = the first 4 bytes of that SHA-256 (big endian): the frame's codebook-id field.
// Kernel set of the exact search (all give the same bits; kAuto: the fastest the CPU has).
enum class SearchKernel { kAuto, kPortable, kAvx2 };

class Codebook {
 public:
  Codebook() = default;
  // Builds from codewords (count x 48 bytes) and computes the PCA basis by NIPALS (eq. 4.2).
  static Codebook fromCodewords(std::vector<uint8_t> codewords, int pca_k = kDefaultPcaComponents,
                                int black_threshold = 8);
  static Codebook load(const std::string& path);
  static Codebook fromBytes(const std::vector<uint8_t>& bytes, const std::string& origin);
  void save(const std::string& path) const;
  std::vector<uint8_t> toBytes() const;

  int size() const { return count_; }
  int pcaComponents() const { return k_; }
  int blackThreshold() const { return black_threshold_; }
  // Bits of a codebook index: ceil(log2(size())) = 11 for 2000.
  int indexBits() const;
  const uint8_t* codeword(int i) const { return &codewords_[static_cast<size_t>(i) * kTileDim]; }
  const std::vector<float>& mean() const { return mean_; }
  // Basis vector j (0 <= j < k), 48 floats.
  const float* basis(int j) const { return &basis_[static_cast<size_t>(j) * kTileDim]; }
  // Projection t(x) = P^T (x - mean) (thesis eq. 4.3), out has k floats.
  void project(const uint8_t* tile48, float* out) const;
  const float* projected(int i) const { return &proj_[static_cast<size_t>(i) * k_]; }

  // Nearest codeword to a tile by L2 distance in the projected space (eq. 4.3), exact in
  // that space (same result as nearestProjectedBrute); ties go to the lower index. `hint` (a
  // codeword index, e.g. the answer for the previous, neighbouring tile; -1 = none) only seeds the
  // search bound: the result is the same for any hint.
  int nearest(const uint8_t* tile48, int hint = -1) const;
  // `kernel` selects the vector code (for tests and benchmarks; throws VqError for kAvx2 on a
  // CPU without AVX2).
  int nearestProjected(const float* t, int hint = -1,
                       SearchKernel kernel = SearchKernel::kAuto) const;
  static bool searchKernelAvailable(SearchKernel kernel);
  // Brute force over all codewords (reference for tests): the exhaustive L2 search.
  int nearestProjectedBrute(const float* t) const;
  // The squared distance both searches compare (same float operations, same order).
  float projectedDistance2(const float* t, int i) const;
  // Searches made / leaves (blocks of 8 codewords) scanned / distances computed / groups
  // scanned (diagnostics, not thread safe).
  struct SearchStats {
    uint64_t queries = 0, blocks = 0, distances = 0, groups = 0;
  };
  void enableSearchStats(SearchStats* s) const { stats_ = s; }

  const std::array<uint8_t, 32>& hash() const { return hash_; }
  uint32_t id() const;
  std::string hashHex() const;

 private:
  void finish();  // projections, search structure, hash
  // Exact search structure over the projected codewords (eq. 4.3), a two-level k-d partition:
  // the codewords are split (recursively, at the median of the component of largest extent)
  // into groups of at most kGroupLeaves * kLeaf and each group likewise into leaves of at most
  // kLeaf. Every group and leaf keeps its bounding box in the k-D space; boxes and leaf
  // coordinates are stored dimension-major (k rows of 8 floats) so that the 8 box bounds or the
  // 8 distances of a leaf vectorise. A query computes the lower bound (squared distance to the
  // box) of every group, visits groups in increasing bound and, inside a group, its leaves in
  // increasing bound, and stops as soon as the smallest remaining bound exceeds the best
  // distance found (see vq_codebook.cpp for why the result is bit for bit the brute force's).
  static constexpr int kLeaf = 8;         // codewords per leaf
  static constexpr int kGroupLeaves = 8;  // leaves per group
  void buildSearch();
  // The search from a seed (best, best_d); K = k at compile time (5) or 0 (k_ at run time).
  template <class Kern, int K>
  int searchKd(const float* t, int best, float best_d) const;
  friend struct KdSearch;

  int count_ = 0;
  int k_ = kDefaultPcaComponents;
  int black_threshold_ = 8;
  std::vector<uint8_t> codewords_;
  std::vector<float> mean_, basis_, proj_;
  static constexpr int kProjLanes = 8;
  std::vector<float> basis_t_;       // 48 x kProjLanes transposed basis (k <= 8), zero padded
  int groups_ = 0, group_rows_ = 0;  // groups, groups rounded up to a multiple of 8
  std::vector<float> group_lo_, group_hi_;  // k rows of group_rows_ box corners (padding far away)
  std::vector<int> group_leaves_;           // leaves of each group (1..kGroupLeaves)
  std::vector<float> leaf_lo_, leaf_hi_;    // per group: k rows of kGroupLeaves leaf box corners
  std::vector<float> leaf_soa_;             // per leaf slot (group * kGroupLeaves + l): k x kLeaf
  std::vector<int> leaf_idx_;  // per leaf slot: kLeaf codeword indices (padding INT_MAX)
  mutable SearchStats* stats_ = nullptr;
  std::array<uint8_t, 32> hash_{};
};

// Principal components of the rows of data (n x dim, row major) by NIPALS (thesis eq. 4.2):
// returns k unit vectors (k x dim) and the mean row (dim). Deterministic: the iteration starts
// from the column of largest variance and each vector's largest-magnitude entry is positive.
void nipalsPca(const std::vector<float>& data, int n, int dim, int k, std::vector<float>* mean,
               std::vector<float>* basis, int max_iter = 500, double tol = 1e-10);

// k-means (k-means++ seeding with `seed`, then Lloyd iterations) of training tiles
// (n x 48 bytes) into `count` non-black codewords. Throws VqError if there are fewer than
// `count` distinct training tiles.
std::vector<uint8_t> trainCodewords(const std::vector<uint8_t>& tiles, int count, uint64_t seed,
                                    int iterations, int black_threshold, int max_training_tiles,
                                    std::string* log = nullptr);

// Non-black fan tiles of an image (48 bytes each), appended to *tiles.
void collectTiles(const cv::Mat& bgr, const FanMask& mask, int black_threshold,
                  std::vector<uint8_t>* tiles);

// Result of encoding one image.
struct VqEncoded {
  std::vector<uint8_t> bytes;  // bitstream, zero padded to a byte
  size_t bits = 0;             // exact bit length (the frame's image `bits` field)
  std::vector<int> fan_tiles;  // fan-tile indices sent, increasing
  std::vector<int> indices;    // their codebook indices
  int clusters = 0;
  int cluster_bits = 0, gap_bits = 0;
};

struct VqDecoded {
  cv::Mat image;  // CV_8UC3, black where nothing was sent
  std::vector<int> fan_tiles;
  std::vector<int> indices;
};

// The tile of the image at fan tile i, as 48 bytes.
void extractTile(const cv::Mat& bgr, const FanMask& mask, int i, uint8_t* out48);

class VqCodec {
 public:
  // The codebook and mask must outlive the codec.
  VqCodec(const Codebook& codebook, const FanMask& mask);
  // Throws VqError if the image is not CV_8UC3 of the mask's size.
  VqEncoded encode(const cv::Mat& bgr) const;
  // `bits` is the exact stream length when known (0: all of `bytes`). Throws VqError with a
  // message for truncated or inconsistent streams; never reads outside `bytes`.
  VqDecoded decode(const std::vector<uint8_t>& bytes, size_t bits = 0) const;

 private:
  const Codebook& cb_;
  const FanMask& mask_;
};

// Synthetic sonar display image (thesis Fig. 6.2 look): dark speckled fan, seabed texture
// towards the far range, a few bright obstacle blobs and arcs with acoustic shadows, colour
// mapped; black outside the fan. Deterministic for a seed.
cv::Mat syntheticSonarImage(uint64_t seed, const FanGeometry& g = FanGeometry());

// Intensity (0..1) -> BGR of the display colour map (black -> copper -> yellow -> white).
cv::Vec3b sonarColour(double v);

// Shipped codebook: $HROV_COMMS_VQ_CODEBOOK, else config/vq_codebook.bin found like the schema
// (<exe dir>/../../share/hrov_comms/config, <exe dir>/../config, install share, source dir).
std::string defaultCodebookPath();

}  // namespace vq
}  // namespace hrov_comms
