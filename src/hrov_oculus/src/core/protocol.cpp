// Oculus wire format (see protocol.h for the sources of the layout).
#include "hrov_oculus/protocol.h"

#include "hrov_common/angles.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hrov_oculus {
namespace {

// Little-endian readers / writers (portable: no reinterpret_cast of packed structs).
uint16_t u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
int16_t i16(const uint8_t* p) { return static_cast<int16_t>(u16(p)); }
uint32_t u32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
uint64_t u64(const uint8_t* p) {
  return static_cast<uint64_t>(u32(p)) | (static_cast<uint64_t>(u32(p + 4)) << 32);
}
double f64(const uint8_t* p) {
  const uint64_t v = u64(p);
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}
float f32(const uint8_t* p) {
  const uint32_t v = u32(p);
  float f;
  std::memcpy(&f, &v, sizeof f);
  return f;
}
void put16(uint8_t* p, uint16_t v) {
  p[0] = v & 0xff;
  p[1] = v >> 8;
}
void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = (v >> (8 * i)) & 0xff;
}
void putf64(uint8_t* p, double d) {
  uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  put32(p, static_cast<uint32_t>(v));
  put32(p + 4, static_cast<uint32_t>(v >> 32));
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
void check(const char* field, double v, double lo, double hi, const std::string& why = "") {
  if (!(v >= lo && v <= hi))  // also refuses NaN
    throw std::invalid_argument(std::string(field) + " = " + num(v) + " outside [" + num(lo) +
                                ", " + num(hi) + "]" + (why.empty() ? "" : " (" + why + ")"));
}
ParseResult fail(ParseStatus s, const std::string& m) { return {s, m}; }

// Offsets of the fire message body (common to SimpleFire v1 and v2).
constexpr size_t kOffMasterMode = 16, kOffPingRate = 17, kOffNetSpeed = 18, kOffGamma = 19,
                 kOffFlags = 20, kOffRange = 21, kOffGain = 29, kOffSos = 37, kOffSalinity = 45,
                 kOffExtFlags = 53;

}  // namespace

MessageHeader readHeader(const uint8_t* d) {
  MessageHeader h;
  h.oculus_id = u16(d);
  h.src_device = u16(d + 2);
  h.dst_device = u16(d + 4);
  h.msg_id = u16(d + 6);
  h.msg_version = u16(d + 8);
  h.payload_size = u32(d + 10);
  return h;  // bytes 14-15: spare
}

void writeHeader(const MessageHeader& h, uint8_t* out) {
  put16(out, h.oculus_id);
  put16(out + 2, h.src_device);
  put16(out + 4, h.dst_device);
  put16(out + 6, h.msg_id);
  put16(out + 8, h.msg_version);
  put32(out + 10, h.payload_size);
  put16(out + 14, 0);
}

ModeLimits modeLimits(Model model, int mode) {
  if (mode != 1 && mode != 2)
    check("master_mode", mode, 1, 2, "1 = low frequency, 2 = high frequency");
  if (model == Model::kM750d)
    return mode == 1 ? ModeLimits{0.1, 120.0, 750e3, 130.0} : ModeLimits{0.1, 40.0, 1.2e6, 70.0};
  return mode == 1 ? ModeLimits{0.1, 40.0, 1.2e6, 130.0} : ModeLimits{0.1, 10.0, 2.1e6, 60.0};
}

Model modelFromString(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
  if (n == "m750d") return Model::kM750d;
  if (n == "m1200d") return Model::kM1200d;
  throw std::invalid_argument("model = '" + name + "' is not one of M750d, M1200d");
}

void FireConfig::validate() const {
  const ModeLimits lim = modeLimits(model, master_mode);
  check("ping_rate", static_cast<int>(ping_rate), 0, 5,
        "0 normal 10 Hz, 1 high 15 Hz, 2 highest 40 Hz, 3 low 5 Hz, 4 lowest 2 Hz, 5 standby");
  check("range_m", range_m, lim.min_range_m, lim.max_range_m,
        std::string(model == Model::kM750d ? "M750d" : "M1200d") + " in master mode " +
            std::to_string(master_mode));
  check("gain_percent", gain_percent, 0.0, 100.0);
  check("gamma", gamma, 1, 255, "device units: 255 = gamma 1.0, 127 = 0.5");
  check("network_speed", network_speed, 1, 255, "Mb/s, 255 = link speed");
  if (speed_of_sound_m_s != 0.0)
    check("speed_of_sound_m_s", speed_of_sound_m_s, 1400.0, 1600.0, "0 = computed by the device");
  check("salinity_ppt", salinity_ppt, 0.0, 50.0);
}

uint8_t FireConfig::flags() const {
  return kFlagRangeAsMeters | kFlagSimpleReturn | (data_16bit ? kFlagData16Bit : 0) |
         (send_gain ? kFlagSendGain : 0) | (gain_assist ? kFlagGainAssist : 0) |
         (beams_512 ? kFlag512Beams : 0);
}

std::vector<uint8_t> encodeSimpleFire2(const FireConfig& c, uint16_t src, uint16_t dst) {
  c.validate();
  std::vector<uint8_t> m(kSimpleFire2Size, 0);
  MessageHeader h;
  h.oculus_id = kOculusId;
  h.src_device = src;
  h.dst_device = dst;
  h.msg_id = kMsgSimpleFire;
  h.msg_version = 2;
  h.payload_size = static_cast<uint32_t>(kSimpleFire2Size - kHeaderSize);
  writeHeader(h, m.data());
  m[kOffMasterMode] = static_cast<uint8_t>(c.master_mode);
  m[kOffPingRate] = static_cast<uint8_t>(c.ping_rate);
  m[kOffNetSpeed] = static_cast<uint8_t>(c.network_speed);
  m[kOffGamma] = static_cast<uint8_t>(c.gamma);
  m[kOffFlags] = c.flags();
  putf64(&m[kOffRange], c.range_m);
  putf64(&m[kOffGain], c.gain_percent);
  putf64(&m[kOffSos], c.speed_of_sound_m_s);
  putf64(&m[kOffSalinity], c.salinity_ppt);
  put32(&m[kOffExtFlags], 0);  // 8/16-bit only (0x200 would ask for 32-bit data)
  return m;                    // bytes 57-88: reserved, zero
}

const char* toString(ParseStatus s) {
  switch (s) {
    case ParseStatus::kOk:
      return "ok";
    case ParseStatus::kTruncated:
      return "truncated";
    case ParseStatus::kBadHeader:
      return "bad_header";
    case ParseStatus::kNotAPing:
      return "not_a_ping";
    case ParseStatus::kUnsupported:
      return "unsupported";
    case ParseStatus::kMalformed:
      return "malformed";
  }
  return "?";
}

ParseResult parsePing(const uint8_t* d, size_t size, Ping& out) {
  if (size < kHeaderSize)
    return fail(ParseStatus::kTruncated,
                "message of " + std::to_string(size) + " bytes < header 16");
  const MessageHeader h = readHeader(d);
  if (h.oculus_id != kOculusId)
    return fail(
        ParseStatus::kBadHeader, "oculus_id = 0x" + [&] {
          std::ostringstream s;
          s << std::hex << h.oculus_id;
          return s.str();
        }() + " (expected 0x4f53)");
  if (h.msg_id != kMsgSimplePingResult)
    return fail(ParseStatus::kNotAPing, "msg_id = " + std::to_string(h.msg_id));
  const size_t total = kHeaderSize + static_cast<size_t>(h.payload_size);
  if (size < total)
    return fail(ParseStatus::kTruncated, "message of " + std::to_string(size) +
                                             " bytes < header + payload_size " +
                                             std::to_string(total));
  int version;
  size_t fixed;
  if (h.msg_version == 0 || h.msg_version == 1) {
    version = 1;
    fixed = kPingV1FixedSize;
  } else if (h.msg_version == 2) {
    version = 2;
    fixed = kPingV2FixedSize;
  } else
    return fail(ParseStatus::kUnsupported,
                "msg_version = " + std::to_string(h.msg_version) + " not in {0, 1, 2}");
  if (total < fixed)
    return fail(ParseStatus::kTruncated, "SimplePingResult" + std::string(version == 2 ? "2" : "") +
                                             " of " + std::to_string(total) +
                                             " bytes < its fixed part " + std::to_string(fixed));

  Ping p;
  p.version = version;
  p.src_device = h.src_device;
  p.master_mode = d[kOffMasterMode];
  p.ping_rate = d[kOffPingRate];
  p.gamma = d[kOffGamma];
  p.flags = d[kOffFlags];
  p.range_demand = f64(d + kOffRange);
  p.gain_percent = f64(d + kOffGain);
  p.speed_of_sound_demand = f64(d + kOffSos);
  p.salinity_ppt = f64(d + kOffSalinity);
  // Offsets of the ping fields from the end of the fire body (v1: 53, v2: 89).
  struct Layout {
    size_t body;
    int heading;  // -1: not in this version (pitch and roll follow heading)
    int sos, start, data_size, res, n_ranges, n_beams, image_offset, image_size, message_size;
    bool start_is_double;
  };
  static constexpr Layout kV1{53, -1, 32, 40, 44, 45, 53, 55, 57, 61, 65, false};
  static constexpr Layout kV2{89, 32, 56, 64, 72, 73, 81, 83, 101, 105, 109, true};
  const Layout& L = version == 1 ? kV1 : kV2;
  const uint8_t* b = d + L.body;
  p.ping_id = u32(b);
  p.status = u32(b + 4);
  p.frequency_hz = f64(b + 8);
  p.temperature_c = f64(b + 16);
  p.pressure_bar = f64(b + 24);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.heading_deg = L.heading < 0 ? nan : f64(b + L.heading);
  p.pitch_deg = L.heading < 0 ? nan : f64(b + L.heading + 8);
  p.roll_deg = L.heading < 0 ? nan : f64(b + L.heading + 16);
  p.speed_of_sound_m_s = f64(b + L.sos);
  p.ping_start_time = L.start_is_double ? f64(b + L.start) : u32(b + L.start);
  // Auxiliary readings outside physical bounds (the recorded M1200d pings carry -1.4e194 bar
  // and 2.6e-76 deg C: fields the firmware leaves unset; the latter passes as 0) become NaN; they
  // never drop a ping.
  auto plausible = [nan](double v, double lo, double hi) { return v >= lo && v <= hi ? v : nan; };
  p.temperature_c = plausible(p.temperature_c, -5.0, 60.0);
  p.pressure_bar = plausible(p.pressure_bar, 0.0, 1000.0);
  p.heading_deg = plausible(p.heading_deg, -360.0, 360.0);
  p.pitch_deg = plausible(p.pitch_deg, -180.0, 180.0);
  p.roll_deg = plausible(p.roll_deg, -180.0, 180.0);
  const uint8_t data_size = b[L.data_size];
  p.range_resolution_m = f64(b + L.res);
  p.n_ranges = u16(b + L.n_ranges);
  p.n_beams = u16(b + L.n_beams);
  const uint32_t image_offset = u32(b + L.image_offset);
  const uint32_t image_size = u32(b + L.image_size);
  const uint32_t message_size = u32(b + L.message_size);
  if (data_size == 0)
    p.bytes_per_pixel = 1;
  else if (data_size == 1)
    p.bytes_per_pixel = 2;
  else
    return fail(ParseStatus::kUnsupported,
                "data_size = " + std::to_string(data_size) + " (only 0 = 8 bit and 1 = 16 bit)");
  if (p.n_beams < 1 || p.n_beams > kMaxBeams)
    return fail(ParseStatus::kMalformed, "n_beams = " + std::to_string(p.n_beams) +
                                             " outside [1, " + std::to_string(kMaxBeams) + "]");
  if (p.n_ranges < 1 || p.n_ranges > kMaxRanges)
    return fail(ParseStatus::kMalformed, "n_ranges = " + std::to_string(p.n_ranges) +
                                             " outside [1, " + std::to_string(kMaxRanges) + "]");
  if (!(p.range_resolution_m > 0.0 && p.range_resolution_m <= 1.0))
    return fail(ParseStatus::kMalformed,
                "range_resolution_m = " + num(p.range_resolution_m) + " outside (0, 1]");
  if (message_size != total)
    return fail(ParseStatus::kMalformed, "message_size = " + std::to_string(message_size) +
                                             " != header + payload_size " + std::to_string(total));
  const size_t bearings_end = fixed + 2 * static_cast<size_t>(p.n_beams);
  if (total < bearings_end)
    return fail(ParseStatus::kTruncated, "bearing table needs " + std::to_string(bearings_end) +
                                             " bytes, message has " + std::to_string(total));
  const bool gains = (p.flags & kFlagSendGain) != 0;
  const size_t row_bytes = static_cast<size_t>(p.n_beams) * p.bytes_per_pixel + (gains ? 4 : 0);
  const size_t expect = row_bytes * static_cast<size_t>(p.n_ranges);
  if (image_size != expect)
    return fail(ParseStatus::kMalformed, "image_size = " + std::to_string(image_size) +
                                             " != n_ranges x row = " + std::to_string(expect) +
                                             (gains ? " (with per-row gains)" : ""));
  if (image_offset < bearings_end)
    return fail(ParseStatus::kMalformed, "image_offset = " + std::to_string(image_offset) +
                                             " < end of the bearing table " +
                                             std::to_string(bearings_end));
  if (static_cast<size_t>(image_offset) + image_size > total)
    return fail(ParseStatus::kTruncated,
                "image [" + std::to_string(image_offset) + ", +" + std::to_string(image_size) +
                    ") beyond the message's " + std::to_string(total) + " bytes");

  // Bearing table: 0.01 deg, strictly increasing, within +-90 deg.
  p.bearings_rad.resize(p.n_beams);
  int prev = std::numeric_limits<int>::min();
  for (int i = 0; i < p.n_beams; ++i) {
    const int b = i16(d + fixed + 2 * i);
    if (b <= prev || b < -9000 || b > 9000)
      return fail(ParseStatus::kMalformed,
                  "bearing[" + std::to_string(i) + "] = " + num(b / 100.0) +
                      " deg: bearings must increase strictly within [-90, 90] deg");
    prev = b;
    p.bearings_rad[i] = b / 100.0 * hrov::kPi / 180.0;
  }
  p.image.resize(static_cast<size_t>(p.n_ranges) * p.n_beams);
  if (gains) p.row_gains.resize(p.n_ranges);
  const uint8_t* img = d + image_offset;
  for (int r = 0; r < p.n_ranges; ++r) {
    const uint8_t* row = img + r * row_bytes;
    if (gains) {
      const float g = f32(row);
      if (!std::isfinite(g) || g < 0.0f)
        return fail(ParseStatus::kMalformed,
                    "row_gain[" + std::to_string(r) + "] = " + num(g) + " (must be finite, >= 0)");
      p.row_gains[r] = g;
      row += 4;
    }
    uint16_t* o = &p.image[static_cast<size_t>(r) * p.n_beams];
    if (p.bytes_per_pixel == 1)
      std::copy(row, row + p.n_beams, o);
    else
      for (int c = 0; c < p.n_beams; ++c) o[c] = u16(row + 2 * c);
  }
  out = std::move(p);
  return {ParseStatus::kOk, ""};
}

ParseResult parseStatus(const uint8_t* d, size_t size, DeviceStatus& out) {
  if (size < kStatusSize)
    return fail(ParseStatus::kTruncated,
                "status of " + std::to_string(size) + " bytes < " + std::to_string(kStatusSize));
  const MessageHeader h = readHeader(d);
  if (h.oculus_id != kOculusId)
    return fail(ParseStatus::kBadHeader,
                "oculus_id = " + std::to_string(h.oculus_id) + " (expected 0x4f53)");
  DeviceStatus s;
  s.device_id = u32(d + 16);
  s.device_type = u16(d + 20);
  s.part_number = u16(d + 22);
  s.status = u32(d + 24);
  s.ip_addr = u32(d + 52);
  s.connected_ip = u32(d + 60);
  for (int i = 0; i < 8; ++i) s.temperatures_c[i] = f64(d + 70 + 8 * i);
  s.pressure_bar = f64(d + 134);
  out = s;
  return {ParseStatus::kOk, ""};
}

void Framer::push(const uint8_t* data, size_t n) {
  if (start_ > 0 && start_ >= buf_.size() / 2) {  // compact
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buf_.insert(buf_.end(), data, data + n);
}

void Framer::discard(size_t n) {
  start_ += n;
  discarded_ += n;
}

bool Framer::next(std::vector<uint8_t>& msg) {
  for (;;) {
    const size_t avail = buf_.size() - start_;
    if (avail < 2) return false;
    const uint8_t* p = buf_.data() + start_;
    if (u16(p) != kOculusId) {
      // Resynchronise on the next "SO" (0x53 0x4f); keep a trailing 0x53 that may start one.
      ++resyncs_;
      size_t k = 1;
      while (k + 1 < avail && !(p[k] == 0x53 && p[k + 1] == 0x4f)) ++k;
      if (k + 1 >= avail && p[avail - 1] != 0x53) k = avail;
      discard(k);
      continue;
    }
    if (avail < kHeaderSize) return false;
    const MessageHeader h = readHeader(p);
    if (h.payload_size > kMaxPayload) {  // a corrupt length would stall the stream: skip this "SO"
      ++resyncs_;
      discard(2);
      continue;
    }
    const size_t total = kHeaderSize + h.payload_size;
    if (avail < total) return false;
    msg.assign(p, p + total);
    start_ += total;
    return true;
  }
}

bool PingSequence::accept(uint32_t id) {
  if (have_) {
    const int32_t step = static_cast<int32_t>(id - last_);
    if (step <= 0) {
      if (++rejected_in_row_ < resync_after_) return false;
      // The device restarted its counter: follow it.
    } else {
      missed_ += static_cast<uint64_t>(step - 1);
    }
  }
  have_ = true;
  last_ = id;
  rejected_in_row_ = 0;
  return true;
}

}  // namespace hrov_oculus
