// Test helpers: builds SimplePingResult / SimplePingResult2 messages byte by byte (the layout
// of protocol.h, written independently of the parser's reader) and loads the recorded pings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hrov_oculus_test {

struct ForgeSpec {
  int version = 2;  // 1 or 2
  uint32_t ping_id = 1;
  int n_beams = 256;
  int n_ranges = 100;
  int bytes_per_pixel = 1;  // 1 or 2
  bool gains = false;
  double range_resolution_m = 0.05;
  double half_aperture_deg = 65.0;
  uint32_t image_offset_pad = 0;  // bytes between the bearing table and the image
};
// Pixel value at (row, beam): a deterministic pattern the tests can check.
uint16_t forgedPixel(const ForgeSpec& s, int row, int beam);
float forgedGain(int row);
std::vector<uint8_t> forgePing(const ForgeSpec& s);
// A 142-byte status broadcast.
std::vector<uint8_t> forgeStatus(uint32_t device_id, uint16_t part_number);
// The recorded file, split into its messages (header payload_size).
std::vector<uint8_t> readFile(const std::string& path);
std::vector<std::vector<uint8_t>> splitMessages(const std::vector<uint8_t>& bytes);
void putU32(uint8_t* p, uint32_t v);

}  // namespace hrov_oculus_test
