#include "hrov_sim/sonar_sim.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"  // rotationNedFrd: thesis eq. (2.2)
#include "hrov_sim/raycast.h"
#include "hrov_sim/sonar_util.h"

namespace hrov_sim {
namespace {

std::atomic<bool> g_previous_finish{false};

// The last stage of a frame (issue 18): additive noise (one uniform per pixel, row by row from
// `rng`), log compression to dB and the 8-bit scale. The uniforms of a row are drawn first, in
// the generator's order, then the row's arithmetic runs without a dependence from pixel to
// pixel and without branches, so that it vectorises (3.2 -> 0.85 ms of a 4.4 ms frame). The
// same operations in the same order as finishRowsPrevious, so the same image bit for bit; the
// clamp: g <= 0 gives g + 0.5 <= 0.5, truncated to 0, and g >= 254.5 gives 255 either way.
void finishRows(const std::vector<float>& E, int H, int W, float noise, float floorDb, float scale,
                Rng& rng, cv::Mat* raw) {
  std::vector<float> u(W);
  for (int k = 0; k < H; ++k) {
    const float* row = &E[static_cast<size_t>(k) * W];
    uchar* out = raw->ptr<uchar>(k);
    for (int b = 0; b < W; ++b) u[b] = static_cast<float>(rng.uniformOpen());
    for (int b = 0; b < W; ++b) {
      const float n = -fastLn(u[b]) * noise;
      const float db = 10.0f * 0.30103f * fastLog2(row[b] + n);
      const float g = (db - floorDb) * scale + 0.5f;
      out[b] = static_cast<uchar>(std::min(std::max(g, 0.0f), 255.0f));
    }
  }
}

// The same stage as it was before issue 18's sonar step, pixel by pixel with the generator
// in the loop and a branch per pixel (the side-by-side baseline of sonar_bench).
void finishRowsPrevious(const std::vector<float>& E, int H, int W, float noise, float floorDb,
                        float scale, Rng& rng, cv::Mat* raw) {
  for (int k = 0; k < H; ++k) {
    const float* row = &E[static_cast<size_t>(k) * W];
    uchar* out = raw->ptr<uchar>(k);
    for (int b = 0; b < W; ++b) {
      const float n = -fastLn(static_cast<float>(rng.uniformOpen())) * noise;
      const float db = 10.0f * 0.30103f * fastLog2(row[b] + n);
      const float g = (db - floorDb) * scale;
      out[b] = static_cast<uchar>(g <= 0 ? 0 : (g >= 255 ? 255 : g + 0.5f));
    }
  }
}

constexpr double kCell = 0.25;  // seabed scatterer cell, m (see World::seabed_scatterer_density)

// Colour palette of the operator fan: navy water, bronze -> gold -> white returns (BGR).
cv::Mat fanPalette() {
  cv::Mat lut(1, 256, CV_8UC3);
  for (int i = 0; i < 256; ++i) {
    const double x = i / 255.0;
    const double r = std::min(1.0, 1.6 * x), g = std::min(1.0, std::max(0.0, 1.4 * x - 0.15)),
                 b = std::max(0.0, 1.8 * x - 0.8);
    lut.at<cv::Vec3b>(0, i) = cv::Vec3b(cv::saturate_cast<uchar>(40 * (1 - x) + 255 * b),
                                        cv::saturate_cast<uchar>(14 * (1 - x) + 255 * g),
                                        cv::saturate_cast<uchar>(4 * (1 - x) + 255 * r));
  }
  return lut;
}

}  // namespace

void SonarConfig::validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw std::invalid_argument("SonarConfig." + f + ": " + why);
  };
  if (beams < 2 || beams > 4096) bad("beams", "must be in [2, 4096]");
  if (rows < 2 || rows > 8192) bad("rows", "must be in [2, 8192]");
  if (!(fov_azimuth_deg > 0 && fov_azimuth_deg < 180))
    bad("fov_azimuth_deg", "must be in (0, 180)");
  if (!(fov_elevation_deg > 0 && fov_elevation_deg < 90))
    bad("fov_elevation_deg", "must be in (0, 90)");
  if (!(beam_width_elevation_deg > 0)) bad("beam_width_elevation_deg", "must be > 0");
  if (!(max_range_m > 0 && max_range_m <= 1000)) bad("max_range_m", "must be in (0, 1000]");
  if (!(min_range_m >= 0 && min_range_m < max_range_m))
    bad("min_range_m", "must be in [0, max_range_m)");
  if (!(frequency_hz > 0)) bad("frequency_hz", "must be > 0");
  if (!(sound_speed_m_s > 0)) bad("sound_speed_m_s", "must be > 0");
  if (rays_per_beam < 2 || rays_per_beam > 256) bad("rays_per_beam", "must be in [2, 256]");
  if (!mount_frd.allFinite()) bad("mount_frd", "must be finite");
  if (!std::isfinite(mount_tilt_deg) || std::abs(mount_tilt_deg) > 90)
    bad("mount_tilt_deg", "must be in [-90, 90]");
  if (!std::isfinite(mount_yaw_deg)) bad("mount_yaw_deg", "must be finite");
  const double max_rate = sound_speed_m_s / (2.0 * max_range_m);
  if (!(ping_rate_hz > 0 && ping_rate_hz <= max_rate * (1 + 1e-9)))
    bad("ping_rate_hz",
        "must be in (0, c / (2 R) = " + std::to_string(max_rate) + "] (two-way travel time)");
  if (!(absorption_db_per_m >= 0)) bad("absorption_db_per_m", "must be >= 0");
  if (!(tvg_spreading_db_per_decade >= 0 && tvg_spreading_db_per_decade <= 40))
    bad("tvg_spreading_db_per_decade", "must be in [0, 40]");
  if (!(incidence_exponent >= 0)) bad("incidence_exponent", "must be >= 0");
  if (!(scatterer_gain >= 0)) bad("scatterer_gain", "must be >= 0");
  if (!(scatterer_radius_m > 0 && scatterer_radius_m < 0.5 * kCell))
    bad("scatterer_radius_m", "must be in (0, 0.125)");
  if (!(reference_level > 0)) bad("reference_level", "must be > 0");
  if (!(dynamic_range_db > 0)) bad("dynamic_range_db", "must be > 0");
  if (!std::isfinite(noise_db)) bad("noise_db", "must be finite");
  if (speckle_looks < 0 || speckle_looks > 16) bad("speckle_looks", "must be in [0, 16]");
  if (!(crosstalk_sigma_beams >= 0 && crosstalk_sigma_beams <= 16))
    bad("crosstalk_sigma_beams", "must be in [0, 16]");
  if (display_width < 16 || display_height < 16) bad("display_width/height", "must be >= 16");
}

SonarSimulator::SonarSimulator(const SonarConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  // Cross-talk kernel across beams.
  if (cfg_.crosstalk_sigma_beams > 0) {
    const int rad = static_cast<int>(std::ceil(3 * cfg_.crosstalk_sigma_beams));
    double sum = 0;
    for (int k = -rad; k <= rad; ++k) {
      kernel_.push_back(static_cast<float>(
          std::exp(-0.5 * k * k / (cfg_.crosstalk_sigma_beams * cfg_.crosstalk_sigma_beams))));
      sum += kernel_.back();
    }
    for (float& k : kernel_) k = static_cast<float>(k / sum);
  }
  cv::Mat map_x, map_y;
  displayMaps(&map_x, &map_y);
  mask_ = map_x >= 0.0f;
  // Outside the fan: any in-range source (blanked by mask_) rather than remap's border path.
  map_x.setTo(0.0f, ~mask_);
  map_y.setTo(0.0f, ~mask_);
  cv::convertMaps(map_x, map_y, map_xy_, map_frac_, CV_16SC2, false);
}

void SonarSimulator::displayMaps(cv::Mat* map_x, cv::Mat* map_y) const {
  // Fan geometry: apex at the bottom centre, radius = the largest that fits (Fig. 6.2).
  const int W = cfg_.display_width, H = cfg_.display_height;
  const double half = 0.5 * cfg_.fov_azimuth_deg * hrov::kDegToRad;
  const double radius = std::min(H - 1.0, 0.5 * W / std::sin(std::min(half, hrov::kPi / 2)));
  const double ax = 0.5 * W, ay = H - 0.5;
  map_x->create(H, W, CV_32FC1);
  map_y->create(H, W, CV_32FC1);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double dx = x + 0.5 - ax, dy = ay - (y + 0.5);
      const double rho = std::hypot(dx, dy), th = std::atan2(dx, dy);
      float mx = -1, my = -1;
      if (rho <= radius && std::abs(th) <= half && dy >= 0) {
        mx = static_cast<float>((th / (2 * half) + 0.5) * cfg_.beams);  // column (eq. 6.6 layout)
        mx = std::min(mx, cfg_.beams - 1.0f);
        my = static_cast<float>(
            std::min(rho / radius * cfg_.rows, cfg_.rows - 1.0));  // row (eq. 6.5)
      }
      map_x->at<float>(y, x) = mx;
      map_y->at<float>(y, x) = my;
    }
}

double SonarSimulator::beamAzimuth(int beam) const {
  return (beam - 0.5 * cfg_.beams) * cfg_.fov_azimuth_deg / cfg_.beams * hrov::kDegToRad;
}
double SonarSimulator::rowRange(double row) const {
  return row * cfg_.max_range_m / cfg_.rows;
}  // eq. (6.5)
double SonarSimulator::minPingPeriod() const {
  return 2.0 * cfg_.max_range_m / cfg_.sound_speed_m_s;
}
double SonarSimulator::pingPeriod() const { return 1.0 / cfg_.ping_rate_hz; }

SonarFrame SonarSimulator::render(const World& world, const VehiclePose& pose, double t,
                                  std::uint64_t seed) const {
  if (!pose.position_ned.allFinite() || !std::isfinite(pose.roll) || !std::isfinite(pose.pitch) ||
      !std::isfinite(pose.yaw) || !std::isfinite(t))
    throw std::invalid_argument("SonarSimulator::render: non-finite pose or time");
  const int W = cfg_.beams, H = cfg_.rows, N = cfg_.rays_per_beam;
  const double R = cfg_.max_range_m;
  SonarFrame frame;
  frame.time_s = t;
  frame.pose = pose;
  const Eigen::Matrix3d Rb = hrov::rotationNedFrd(pose.roll, pose.pitch, pose.yaw);
  // Sonar frame: mount yaw, then tilt down (a negative pitch in FRD).
  const Eigen::Matrix3d Rs = Rb * hrov::rotationNedFrd(0, -cfg_.mount_tilt_deg * hrov::kDegToRad,
                                                       cfg_.mount_yaw_deg * hrov::kDegToRad);
  const Eigen::Vector3d o = pose.position_ned + Rb * cfg_.mount_frd;
  frame.sonar_position_ned = o;
  frame.sonar_rotation = Rs;

  const Scene scene(world, t);
  const int M = scene.primitiveCount();
  for (const Obstacle& ob : scene.obstacles()) frame.obstacle_names.push_back(ob.name);

  // Per-beam candidate lists from each obstacle's bounding sphere (azimuth interval in the
  // sonar frame, elevation interval against the vertical field of view, range).
  const double dAz = cfg_.fov_azimuth_deg / W * hrov::kDegToRad;
  const double halfEl = 0.5 * cfg_.fov_elevation_deg * hrov::kDegToRad;
  std::vector<int> b0(M, 1), b1(M, 0), start(W + 1, 0), cand;
  for (int j = 0; j < M; ++j) {
    const Eigen::Vector3d c = Rs.transpose() * (scene.boundCenter(j) - o);
    const double r = scene.boundRadius(j), dist = c.norm(), rho = std::hypot(c.x(), c.y());
    if (dist - r > R) continue;
    if (dist > r) {
      const double el = std::atan2(c.z(), rho), elh = std::asin(r / dist);
      if (std::abs(el) - elh > halfEl) continue;
    }
    if (rho > r) {
      const double az = std::atan2(c.y(), c.x()), azh = std::asin(r / rho);
      b0[j] = std::max(0, static_cast<int>(std::floor((az - azh) / dAz + 0.5 * W)) - 1);
      b1[j] = std::min(W - 1, static_cast<int>(std::ceil((az + azh) / dAz + 0.5 * W)) + 1);
    } else {
      b0[j] = 0;
      b1[j] = W - 1;
    }
    for (int b = b0[j]; b <= b1[j]; ++b) ++start[b + 1];
  }
  for (int b = 0; b < W; ++b) start[b + 1] += start[b];
  cand.resize(start[W]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int j = 0; j < M; ++j)
      for (int b = b0[j]; b <= b1[j]; ++b) cand[fill[b]++] = j;
  }

  // Elevation rays, their vertical beam-pattern weight and direction cosines.
  std::vector<double> phi(N), wgt(N);
  const double bw = cfg_.beam_width_elevation_deg * hrov::kDegToRad;
  for (int i = 0; i < N; ++i) {
    phi[i] = -halfEl + 2 * halfEl * i / (N - 1);
    wgt[i] = std::exp(-4 * std::log(2.0) * (phi[i] / bw) * (phi[i] / bw)) / (N - 1);
  }
  // Net range gain after the sonar's TVG: two-way spreading 40 log r and absorption 2 a r
  // (sonar equation), minus the compensated part.
  const double a = cfg_.absorption_db_per_m, kt = cfg_.tvg_spreading_db_per_decade;
  auto rangeGain = [&](double r) {
    r = std::max(r, 1.0);
    const double db = -(40.0 - kt) * std::log10(r) - (cfg_.tvg_absorption ? 0.0 : 2.0 * a * r);
    return std::pow(10.0, db / 10.0);
  };
  const double binPerM = H / R;
  const int kMin = static_cast<int>(std::ceil(cfg_.min_range_m * binPerM));
  std::vector<float> E(static_cast<size_t>(W) * H, 0.0f);
  std::vector<char> rowUsed(H, 0);
  auto deposit = [&](int b, int k, double e) {
    if (k < kMin || k >= H || !(e > 0)) return;
    E[static_cast<size_t>(k) * W + b] += static_cast<float>(e);
    rowUsed[k] = 1;
  };
  const double rs = cfg_.scatterer_radius_m;
  const double dens = world.seabed_scatterer_density;
  const double muS = world.seabed_scatterer_reflectivity * cfg_.scatterer_gain;
  // Scatterer of a seabed cell (hash of its indices): present, centre, strength.
  auto scatterer = [&](std::int64_t ci, std::int64_t cj, Eigen::Vector2d* c, double* s) {
    const std::uint64_t h = hashCell(ci, cj, cfg_.seabed_seed);
    if ((h & 0xFFFFFF) * (1.0 / 16777216.0) >= dens) return false;
    const double u1 = ((h >> 24) & 0xFFFF) / 65536.0, u2 = ((h >> 40) & 0xFFFF) / 65536.0;
    *c = {(ci + 0.0) * kCell + rs + u1 * (kCell - 2 * rs),
          (cj + 0.0) * kCell + rs + u2 * (kCell - 2 * rs)};
    *s = std::pow(10.0, -1.5 * (h >> 56) / 255.0);  // strengths log-uniform over 15 dB
    return true;
  };

  frame.truth.resize(W);
  std::vector<double> rr(N), ee(N), span(N);
  std::vector<int> obj(N);
  std::vector<Eigen::Vector3d> pts(N);
  std::vector<int> candB;
  for (int b = 0; b < W; ++b) {
    const double th = beamAzimuth(b);
    BeamTruth& bt = frame.truth[b];
    bt.bearing_rad = th;
    candB.assign(cand.begin() + start[b], cand.begin() + start[b + 1]);
    for (int i = 0; i < N; ++i) {
      // Thesis eq. (6.1): direction of azimuth theta, elevation phi in the sonar frame.
      const Eigen::Vector3d ds(std::cos(phi[i]) * std::cos(th), std::cos(phi[i]) * std::sin(th),
                               std::sin(phi[i]));
      const Eigen::Vector3d d = Rs * ds;
      RayHit hit;
      obj[i] = -2;
      // Cast past the range so that a surface continuing beyond R still pairs with its
      // neighbour (its echo is then spread up to the last row).
      if (!scene.intersect(o, d, 3 * R, &hit, &candB)) continue;
      obj[i] = hit.object;
      rr[i] = hit.t;
      pts[i] = o + hit.t * d;
      const double cosInc = std::max(0.0, -hit.normal.dot(d));
      ee[i] = wgt[i] * scene.reflectivity(hit.object) * std::pow(cosInc, cfg_.incidence_exponent) *
              rangeGain(hit.t);
      if (hit.t > R) {
        if (hit.object != RayHit::kSeabed) obj[i] = -2;
        continue;
      }
      if (hit.t < bt.first_range_m) bt.first_range_m = hit.t;
      if (hit.object >= 0 && hit.t < bt.obstacle_range_m) {
        bt.obstacle_range_m = hit.t;
        bt.obstacle = hit.object;
        bt.obstacle_point_ned = pts[i];
      }
    }
    // Bins per elevation step around each ray (for the density interpolation below).
    for (int i = 0; i < N; ++i) {
      double sum = 0;
      int cnt = 0;
      for (int j : {i - 1, i + 1}) {
        if (j < 0 || j >= N || obj[i] == -2 || obj[j] != obj[i]) continue;
        sum += std::abs(rr[i] - rr[j]) * binPerM + 1;
        ++cnt;
      }
      span[i] = cnt ? sum / cnt : 1.0;
    }
    // Deposit each elevation interval's echo over the range bins it spans. Adjacent rays
    // on the same surface: spread linearly between their ranges; otherwise each ray keeps
    // its half at its own bin. Nothing is deposited behind a first hit: acoustic shadow.
    for (int i = 0; i + 1 < N; ++i) {
      const bool h0 = obj[i] != -2, h1 = obj[i + 1] != -2;
      const bool paired = h0 && h1 && obj[i] == obj[i + 1] &&
                          (obj[i] == RayHit::kSeabed ||
                           std::abs(rr[i] - rr[i + 1]) < 0.25 * std::max(rr[i], rr[i + 1]) + 0.5);
      if (paired) {
        const bool rev = rr[i] > rr[i + 1];
        const int lo = rev ? i + 1 : i, hi = rev ? i : i + 1;
        const int klo = static_cast<int>(std::lround(rr[lo] * binPerM)),
                  khi = static_cast<int>(std::lround(rr[hi] * binPerM));
        const int n = khi - klo + 1;
        // Echo density per bin: each ray's energy over the bins per elevation step around it
        // (mean of its paired intervals), interpolated across the interval so that the
        // seabed brightness has no steps at the ray boundaries; scaled to keep the energy.
        const double dlo = ee[lo] / span[lo], dhi = ee[hi] / span[hi];
        double tot = 0;
        for (int k = klo; k <= khi; ++k)
          tot += dlo + (n > 1 ? double(k - klo) / (n - 1) : 0.5) * (dhi - dlo);
        const double norm = tot > 0 ? 0.5 * (ee[lo] + ee[hi]) / tot : 0.0;
        for (int k = klo; k <= std::min(khi, H - 1); ++k) {
          const double s = n > 1 ? double(k - klo) / (n - 1) : 0.5;
          deposit(b, k, norm * (dlo + s * (dhi - dlo)));
        }
        if (obj[i] == RayHit::kSeabed && dens > 0 && muS > 0) {
          // Bright point scatterers on this seabed strip: the specks of section 6.2.1.
          const double dr = rr[hi] - rr[lo];
          for (int k = std::max(klo, kMin); k <= khi && k < H; ++k) {
            if (k / binPerM > R) break;
            const double sa =
                dr > 1e-9 ? std::clamp((k - 0.5) / binPerM - rr[lo], 0.0, dr) / dr : 0.0;
            const double sb =
                dr > 1e-9 ? std::clamp((k + 0.5) / binPerM - rr[lo], 0.0, dr) / dr : 1.0;
            const Eigen::Vector2d pa = (pts[lo] + sa * (pts[hi] - pts[lo])).head<2>();
            const Eigen::Vector2d pb = (pts[lo] + sb * (pts[hi] - pts[lo])).head<2>();
            const std::int64_t ca[2] = {static_cast<std::int64_t>(std::floor(pa.x() / kCell)),
                                        static_cast<std::int64_t>(std::floor(pa.y() / kCell))};
            const std::int64_t cb[2] = {static_cast<std::int64_t>(std::floor(pb.x() / kCell)),
                                        static_cast<std::int64_t>(std::floor(pb.y() / kCell))};
            for (int q = 0; q < 2; ++q) {
              const std::int64_t ci = q == 0 ? ca[0] : cb[0], cj = q == 0 ? ca[1] : cb[1];
              if (q == 1 && ci == ca[0] && cj == ca[1]) break;
              Eigen::Vector2d c;
              double strength;
              if (!scatterer(ci, cj, &c, &strength)) continue;
              const Eigen::Vector2d ab = pb - pa;
              const double u = ab.squaredNorm() > 0
                                   ? std::clamp((c - pa).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
                                   : 0.0;
              if ((pa + u * ab - c).norm() > rs) continue;
              const double s = 0.5 * (sa + sb);
              const double w = (wgt[lo] + s * (wgt[hi] - wgt[lo])) * (N - 1);
              deposit(b, k, w * muS * strength * rangeGain(k / binPerM));
            }
          }
        }
      } else {
        if (h0 && rr[i] <= R)
          deposit(b, static_cast<int>(std::lround(rr[i] * binPerM)), 0.5 * ee[i]);
        if (h1 && rr[i + 1] <= R)
          deposit(b, static_cast<int>(std::lround(rr[i + 1] * binPerM)), 0.5 * ee[i + 1]);
      }
    }
  }

  // Speckle (multiplicative, Gamma(L) intensity), beam cross-talk, additive noise, then
  // log compression to 8 bits.
  Rng rng(seed);
  const int L = cfg_.speckle_looks;
  if (L > 0) {
    for (int k = 0; k < H; ++k) {
      if (!rowUsed[k]) continue;
      float* row = &E[static_cast<size_t>(k) * W];
      for (int b = 0; b < W; ++b) {
        if (row[b] <= 0) continue;
        double prod = 1.0;
        for (int l = 0; l < L; ++l) prod *= rng.uniformOpen();
        row[b] *= static_cast<float>(-fastLn(static_cast<float>(prod)) / L);
      }
    }
  }
  std::vector<float> tmp(W);
  const int kr = static_cast<int>(kernel_.size()) / 2;
  if (kr > 0) {
    for (int k = 0; k < H; ++k) {
      if (!rowUsed[k]) continue;
      float* row = &E[static_cast<size_t>(k) * W];
      for (int b = 0; b < W; ++b) {
        float s = 0;
        const int lo = std::max(0, b - kr), hi = std::min(W - 1, b + kr);
        for (int q = lo; q <= hi; ++q) s += kernel_[q - b + kr] * row[q];
        tmp[b] = s;
      }
      std::memcpy(row, tmp.data(), sizeof(float) * W);
    }
  }
  frame.raw.create(H, W, CV_8UC1);
  const float noise =
      static_cast<float>(cfg_.reference_level * std::pow(10.0, cfg_.noise_db / 10.0));
  const float dbRef = static_cast<float>(10.0 * std::log10(cfg_.reference_level));
  const float scale = static_cast<float>(255.0 / cfg_.dynamic_range_db);
  const float floorDb = dbRef - static_cast<float>(cfg_.dynamic_range_db);
  (g_previous_finish.load() ? finishRowsPrevious : finishRows)(E, H, W, noise, floorDb, scale, rng,
                                                               &frame.raw);
  return frame;
}

void sonarUsePreviousFinish(bool previous) { g_previous_finish.store(previous); }

cv::Mat SonarSimulator::displayImage(const cv::Mat& raw) const {
  if (raw.empty() || raw.type() != CV_8UC1 || raw.rows != cfg_.rows || raw.cols != cfg_.beams)
    throw std::invalid_argument("SonarSimulator::displayImage: expected a CV_8UC1 image of " +
                                std::to_string(cfg_.rows) + " x " + std::to_string(cfg_.beams));
  static const cv::Mat lut = fanPalette();
  cv::Mat fan;
  cv::remap(raw, fan, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  // Palette inside the fan, black outside, in one pass (was cvtColor + LUT + masked copy).
  const cv::Vec3b* palette = lut.ptr<cv::Vec3b>(0);
  cv::Mat out(fan.size(), CV_8UC3);
  for (int y = 0; y < fan.rows; ++y) {
    const uchar* g = fan.ptr<uchar>(y);
    const uchar* m = mask_.ptr<uchar>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < fan.cols; ++x) o[x] = m[x] ? palette[g[x]] : cv::Vec3b(0, 0, 0);
  }
  return out;
}

cv::Mat SonarSimulator::displayMask() const { return mask_.clone(); }

}  // namespace hrov_sim
