// Wire format of the Blueprint Subsea Oculus multibeam imaging sonars (M750d, M1200d, ...):
// the 16-byte message header, the SimpleFire v2 request, the SimplePingResult (v1) and
// SimplePingResult2 (v2) replies, the UDP status broadcast, and the framing of the TCP byte
// stream. Written from the public description of the protocol (Blueprint's Oculus.h as
// published with the Oculus ViewPoint SDK and read in apl-ocean-engineering/liboculus); no
// code is taken from either. Every multi-byte field is little-endian and the structures are
// packed (no padding): the offsets below are the byte offsets in the message.
//
// ROS-free (C++17 + STL). Nothing here throws on bad *input*: a malformed message is reported
// through a status and a message saying which field is wrong, its value and the bound.
// Bad *configuration* (FireConfig) throws std::invalid_argument naming the field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hrov_oculus {

constexpr uint16_t kOculusId = 0x4f53;   // "SO" on the wire
constexpr uint16_t kDataPort = 52100;    // TCP: fire requests and pings
constexpr uint16_t kStatusPort = 52102;  // UDP: status broadcasts (discovery)
constexpr size_t kHeaderSize = 16;
constexpr uint16_t kMsgSimpleFire = 0x15;
constexpr uint16_t kMsgPingResult = 0x22;  // full ping (not for third parties)
constexpr uint16_t kMsgSimplePingResult = 0x23;
constexpr uint16_t kMsgUserConfig = 0x55;
constexpr size_t kSimpleFire2Size = 89;                // header + SimpleFire v2 body
constexpr size_t kPingV1FixedSize = 122;               // SimplePingResult up to the bearing table
constexpr size_t kPingV2FixedSize = 202;               // SimplePingResult2 up to the bearing table
constexpr size_t kStatusSize = 142;                    // OculusStatusMsg
constexpr uint32_t kMaxPayload = 16u * 1024u * 1024u;  // larger claims are treated as corrupt
constexpr int kMaxBeams = 1024;                        // the devices form 256 or 512 beams
constexpr int kMaxRanges = 8192;

// Fire flags (byte 20 of a fire message, echoed in every ping).
constexpr uint8_t kFlagRangeAsMeters = 0x01;
constexpr uint8_t kFlagData16Bit = 0x02;
constexpr uint8_t kFlagSendGain = 0x04;      // a 4-byte gain at the start of each image row
constexpr uint8_t kFlagSimpleReturn = 0x08;  // reply with SimplePingResult(2)
constexpr uint8_t kFlagGainAssist = 0x10;
constexpr uint8_t kFlag512Beams = 0x40;

struct MessageHeader {
  uint16_t oculus_id = 0;
  uint16_t src_device = 0;
  uint16_t dst_device = 0;
  uint16_t msg_id = 0;
  uint16_t msg_version = 0;
  uint32_t payload_size = 0;  // bytes after the header
};
// Reads the header at `data` (needs kHeaderSize bytes). No validation.
MessageHeader readHeader(const uint8_t* data);
void writeHeader(const MessageHeader& h, uint8_t* out);

// Ping rates of the fire message (the device's own enumeration).
enum class PingRate : uint8_t {
  kNormal10Hz = 0,
  kHigh15Hz = 1,
  kHighest40Hz = 2,
  kLow5Hz = 3,
  kLowest2Hz = 4,
  kStandby = 5
};

// Device models and their range limits per master mode (Blueprint data sheets).
enum class Model { kM750d, kM1200d };
struct ModeLimits {
  double min_range_m;
  double max_range_m;
  double frequency_hz;  // nominal
  double aperture_deg;  // horizontal
};
// mode 1 = low frequency (wide aperture), mode 2 = high frequency. Throws on others.
ModeLimits modeLimits(Model model, int master_mode);
Model modelFromString(const std::string& name);  // "M750d" / "M1200d" (case-insensitive); throws

// What a SimpleFire v2 request asks for. Every field is bounds-checked by validate().
struct FireConfig {
  Model model = Model::kM1200d;
  int master_mode = 1;  // 1 low frequency / 2 high frequency
  PingRate ping_rate = PingRate::kNormal10Hz;
  double range_m = 20.0;       // in [min, max] of the model's mode (range sent in metres)
  double gain_percent = 50.0;  // [0, 100]
  int gamma = 127;             // device units [1, 255]: 255 = gamma 1.0, 127 = 0.5
  bool data_16bit = false;
  bool send_gain = false;  // per-row gains in the ping
  bool gain_assist = true;
  bool beams_512 = true;            // 512 beams (else 256)
  int network_speed = 255;          // Mb/s cap, 255 = link speed; [1, 255]
  double speed_of_sound_m_s = 0.0;  // 0 = the device computes it from salinity; else [1400, 1600]
  double salinity_ppt = 0.0;        // [0, 50]
  // Throws std::invalid_argument("<field> = <value> outside [lo, hi] (<why>)") on the first
  // bad field; a valid config is unchanged.
  void validate() const;
  uint8_t flags() const;
};
// The 89-byte SimpleFire v2 message (header version 2). Validates first (throws).
std::vector<uint8_t> encodeSimpleFire2(const FireConfig& cfg, uint16_t src_device = 0,
                                       uint16_t dst_device = 0);

enum class ParseStatus {
  kOk,
  kTruncated,    // fewer bytes than the header / fixed part / tables / image need
  kBadHeader,    // wrong id
  kNotAPing,     // another message type (valid, but not a SimplePingResult)
  kUnsupported,  // unknown version or data size
  kMalformed,    // inconsistent fields (geometry, sizes, bearings, gains)
};
const char* toString(ParseStatus s);

// One parsed SimplePingResult / SimplePingResult2 (copied out of the message buffer).
struct Ping {
  int version = 0;  // 1: SimplePingResult, 2: SimplePingResult2
  uint16_t src_device = 0;
  // echo of the fire request
  int master_mode = 0;
  int ping_rate = 0;
  int gamma = 0;
  uint8_t flags = 0;
  double range_demand = 0;  // metres or percent per flags
  double gain_percent = 0;
  double speed_of_sound_demand = 0;
  double salinity_ppt = 0;
  // ping
  uint32_t ping_id = 0;
  uint32_t status = 0;
  double frequency_hz = 0;
  double temperature_c = 0;  // NaN when outside [-5, 60] (unset by the firmware)
  double pressure_bar = 0;   // NaN when outside [0, 1000]
  double heading_deg = 0, pitch_deg = 0, roll_deg = 0;  // v2 only (NaN for v1 or when implausible)
  double speed_of_sound_m_s = 0;
  double ping_start_time = 0;  // v1: device counter (u32, unit unspecified), v2: s since power-up
  int bytes_per_pixel = 1;     // 1 or 2
  double range_resolution_m = 0;
  int n_ranges = 0;                  // image rows; row i at range i * range_resolution_m
  int n_beams = 0;                   // image columns
  std::vector<double> bearings_rad;  // per beam, strictly increasing, + to starboard
  std::vector<float> row_gains;      // per row, only when kFlagSendGain
  std::vector<uint16_t> image;       // n_ranges x n_beams, row-major (row = range)
  uint16_t at(int row, int beam) const { return image[static_cast<size_t>(row) * n_beams + beam]; }
  double maxRange() const { return n_ranges * range_resolution_m; }
};

struct ParseResult {
  ParseStatus status = ParseStatus::kTruncated;
  std::string message;  // what is wrong (empty when ok)
  bool ok() const { return status == ParseStatus::kOk; }
};
// Parses one whole message (header included; `size` = header + payload). Never throws and
// never reads past `size`.
ParseResult parsePing(const uint8_t* data, size_t size, Ping& out);

// The UDP status broadcast (discovery).
struct DeviceStatus {
  uint32_t device_id = 0;
  uint16_t device_type = 0;
  uint16_t part_number = 0;
  uint32_t status = 0;
  uint32_t ip_addr = 0;  // as sent (the sender address of the datagram is more reliable)
  uint32_t connected_ip = 0;
  double temperatures_c[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  double pressure_bar = 0;
};
ParseResult parseStatus(const uint8_t* data, size_t size, DeviceStatus& out);

// Splits the TCP byte stream into messages. Bytes that do not start a valid header are
// discarded up to the next "SO" (counted); a header claiming more than kMaxPayload is corrupt.
class Framer {
 public:
  void push(const uint8_t* data, size_t n);
  // Moves the next complete message into `msg`; false when more bytes are needed.
  bool next(std::vector<uint8_t>& msg);
  void reset() {
    buf_.clear();
    start_ = 0;
  }
  uint64_t discardedBytes() const { return discarded_; }
  uint64_t resyncs() const { return resyncs_; }
  size_t buffered() const { return buf_.size() - start_; }

 private:
  void discard(size_t n);
  std::vector<uint8_t> buf_;
  size_t start_ = 0;
  uint64_t discarded_ = 0;
  uint64_t resyncs_ = 0;
};

// Ping ids must increase. A ping whose id is not newer than the last accepted one is out of
// sequence and dropped; after `resync_after` such pings in a row the device is taken to have
// restarted its counter and the sequence restarts there (so a reset can never drop every ping).
class PingSequence {
 public:
  explicit PingSequence(int resync_after = 3) : resync_after_(resync_after) {}
  // true: accept. `missed` accumulates the gaps (ids skipped).
  bool accept(uint32_t id);
  void reset() {
    have_ = false;
    rejected_in_row_ = 0;
  }
  uint64_t missed() const { return missed_; }

 private:
  int resync_after_;
  bool have_ = false;
  uint32_t last_ = 0;
  int rejected_in_row_ = 0;
  uint64_t missed_ = 0;
};

}  // namespace hrov_oculus
