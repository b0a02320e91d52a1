#include "forge.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace hrov_oculus_test {
namespace {
void put(std::vector<uint8_t>& m, size_t off, const void* v, size_t n) {
  if (m.size() < off + n) m.resize(off + n, 0);
  std::memcpy(&m[off], v, n);  // the test machine is little-endian, as the wire
}
template <class T>
void put(std::vector<uint8_t>& m, size_t off, T v) {
  put(m, off, &v, sizeof v);
}
}  // namespace

void putU32(uint8_t* p, uint32_t v) { std::memcpy(p, &v, 4); }

uint16_t forgedPixel(const ForgeSpec& s, int row, int beam) {
  const int v = (row * 7 + beam * 3) % (s.bytes_per_pixel == 2 ? 65536 : 256);
  return static_cast<uint16_t>(s.bytes_per_pixel == 2 ? v * 1 + (row % 2) * 256 : v);
}
float forgedGain(int row) { return 1.0f + 0.01f * row; }

std::vector<uint8_t> forgePing(const ForgeSpec& s) {
  const size_t fixed = s.version == 2 ? 202 : 122;
  const size_t bearings_end = fixed + 2 * s.n_beams;
  const uint32_t image_offset = static_cast<uint32_t>(bearings_end + s.image_offset_pad);
  const size_t row_bytes = s.n_beams * s.bytes_per_pixel + (s.gains ? 4 : 0);
  const uint32_t image_size = static_cast<uint32_t>(row_bytes * s.n_ranges);
  const uint32_t total = image_offset + image_size;
  std::vector<uint8_t> m(total, 0);
  put<uint16_t>(m, 0, 0x4f53);
  put<uint16_t>(m, 2, 7892);
  put<uint16_t>(m, 6, 0x23);
  put<uint16_t>(m, 8, static_cast<uint16_t>(s.version));
  put<uint32_t>(m, 10, total - 16);
  m[16] = 1;    // master mode
  m[17] = 0;    // ping rate
  m[18] = 255;  // network speed
  m[19] = 127;  // gamma
  m[20] = static_cast<uint8_t>(0x01 | 0x08 | (s.bytes_per_pixel == 2 ? 0x02 : 0) |
                               (s.gains ? 0x04 : 0));
  put<double>(m, 21, s.n_ranges * s.range_resolution_m);
  put<double>(m, 29, 40.0);
  put<double>(m, 37, 0.0);
  put<double>(m, 45, 35.0);
  const size_t b = s.version == 2 ? 89 : 53;
  put<uint32_t>(m, b, s.ping_id);
  put<double>(m, b + 8, s.version == 2 ? 1.2e6 : 750e3);
  put<double>(m, b + 16, 12.5);
  if (s.version == 2) {
    put<double>(m, b + 56, 1500.0);
    put<double>(m, b + 64, 123.456);
    m[b + 72] = s.bytes_per_pixel == 2 ? 1 : 0;
    put<double>(m, b + 73, s.range_resolution_m);
    put<uint16_t>(m, b + 81, static_cast<uint16_t>(s.n_ranges));
    put<uint16_t>(m, b + 83, static_cast<uint16_t>(s.n_beams));
    put<uint32_t>(m, b + 101, image_offset);
    put<uint32_t>(m, b + 105, image_size);
    put<uint32_t>(m, b + 109, total);
  } else {
    put<double>(m, b + 32, 1500.0);
    m[b + 44] = s.bytes_per_pixel == 2 ? 1 : 0;
    put<double>(m, b + 45, s.range_resolution_m);
    put<uint16_t>(m, b + 53, static_cast<uint16_t>(s.n_ranges));
    put<uint16_t>(m, b + 55, static_cast<uint16_t>(s.n_beams));
    put<uint32_t>(m, b + 57, image_offset);
    put<uint32_t>(m, b + 61, image_size);
    put<uint32_t>(m, b + 65, total);
  }
  // Bearings: slightly uneven (as the devices' are), strictly increasing, +-half aperture.
  for (int i = 0; i < s.n_beams; ++i) {
    const double u = s.n_beams == 1 ? 0.0 : 2.0 * i / (s.n_beams - 1) - 1.0;
    const double deg = s.half_aperture_deg * (0.9 * u + 0.1 * u * u * u);
    put<int16_t>(m, fixed + 2 * i, static_cast<int16_t>(std::lround(deg * 100.0)));
  }
  for (int r = 0; r < s.n_ranges; ++r) {
    size_t o = image_offset + r * row_bytes;
    if (s.gains) {
      put<float>(m, o, forgedGain(r));
      o += 4;
    }
    for (int c = 0; c < s.n_beams; ++c) {
      const uint16_t v = forgedPixel(s, r, c);
      if (s.bytes_per_pixel == 2)
        put<uint16_t>(m, o + 2 * c, v);
      else
        m[o + c] = static_cast<uint8_t>(v);
    }
  }
  return m;
}

std::vector<uint8_t> forgeStatus(uint32_t device_id, uint16_t part_number) {
  std::vector<uint8_t> m(142, 0);
  put<uint16_t>(m, 0, 0x4f53);
  put<uint16_t>(m, 6, 0x01);
  put<uint32_t>(m, 10, 142 - 16);
  put<uint32_t>(m, 16, device_id);
  put<uint16_t>(m, 20, 1);
  put<uint16_t>(m, 22, part_number);
  put<double>(m, 70, 21.5);
  put<double>(m, 134, 1.25);
  return m;
}

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::vector<std::vector<uint8_t>> splitMessages(const std::vector<uint8_t>& bytes) {
  std::vector<std::vector<uint8_t>> out;
  size_t off = 0;
  while (off + 16 <= bytes.size()) {
    uint32_t payload;
    std::memcpy(&payload, &bytes[off + 10], 4);
    const size_t n = 16 + payload;
    if (off + n > bytes.size()) throw std::runtime_error("recording ends inside a message");
    out.emplace_back(bytes.begin() + off, bytes.begin() + off + n);
    off += n;
  }
  return out;
}

}  // namespace hrov_oculus_test
