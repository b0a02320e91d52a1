// Oculus wire format: real recorded pings (test/data, liboculus BSD-3 recording of an M1200d)
// parsed by our code, and forged / truncated / corrupted messages that must be refused with
// the field named, never crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "forge.h"
#include "hrov_oculus/polar_layout.h"
#include "hrov_oculus/protocol.h"

using namespace hrov_oculus;
using namespace hrov_oculus_test;

namespace {
const std::string kRecording = std::string(HROV_OCULUS_TEST_DATA) + "/three_pings_8bit.raw";

std::vector<std::vector<uint8_t>> recorded() { return splitMessages(readFile(kRecording)); }

ParseResult parse(const std::vector<uint8_t>& m, Ping& p) {
  return parsePing(m.data(), m.size(), p);
}
}  // namespace

// --- real pings --------------------------------------------------------------------------

TEST(RecordedPings, GeometryAndKnownValues) {
  const auto msgs = recorded();
  ASSERT_EQ(msgs.size(), 3u);
  // Known from the file (read independently with Python's struct module): ids, the pixel at
  // row 100 / beam 128, and the sum of every pixel of each ping.
  const uint32_t ids[3] = {415323, 415324, 415325};
  const int px[3] = {10, 8, 7};
  const uint64_t sums[3] = {10052524, 10101513, 10008409};
  for (size_t k = 0; k < 3; ++k) {
    Ping p;
    const ParseResult r = parse(msgs[k], p);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_EQ(p.version, 1);
    EXPECT_EQ(p.ping_id, ids[k]);
    EXPECT_EQ(p.master_mode, 2);
    EXPECT_EQ(p.n_beams, 256);
    EXPECT_EQ(p.n_ranges, 703);
    EXPECT_EQ(p.bytes_per_pixel, 1);
    EXPECT_TRUE(p.row_gains.empty());
    EXPECT_NEAR(p.range_resolution_m, 0.0028421889710794315, 1e-15);
    EXPECT_NEAR(p.maxRange(), 2.0, 0.005);  // the 2 m range demand
    EXPECT_DOUBLE_EQ(p.range_demand, 2.0);
    EXPECT_DOUBLE_EQ(p.gain_percent, 50.0);
    EXPECT_EQ(p.gamma, 127);
    EXPECT_NEAR(p.frequency_hz, 2.1e6, 5e3);  // M1200d high-frequency mode
    EXPECT_NEAR(p.speed_of_sound_m_s, 1490.66, 0.01);
    EXPECT_NEAR(p.temperature_c, 0.0,
                1e-70);                       // 2.6e-76 deg C in the file: unset, but within bounds
    EXPECT_TRUE(std::isnan(p.pressure_bar));  // -1.4e194 bar: not a reading
    ASSERT_EQ(p.bearings_rad.size(), 256u);
    const double lim = modeLimits(Model::kM1200d, 2).aperture_deg / 2 * M_PI / 180;
    EXPECT_NEAR(p.bearings_rad.front(), -lim, 1e-9);
    EXPECT_NEAR(p.bearings_rad.back(), lim, 1e-9);
    for (size_t i = 1; i < p.bearings_rad.size(); ++i) {
      ASSERT_GT(p.bearings_rad[i], p.bearings_rad[i - 1]) << "beam " << i;
      EXPECT_LE(std::abs(p.bearings_rad[i]), lim + 1e-12);
    }
    EXPECT_EQ(p.at(100, 128), px[k]);
    uint64_t sum = 0;
    for (uint16_t v : p.image) sum += v;
    EXPECT_EQ(sum, sums[k]);
  }
}

TEST(RecordedPings, FramerSplitsTheStreamAtAnyChunkingAndSkipsGarbage) {
  const std::vector<uint8_t> file = readFile(kRecording);
  std::vector<uint8_t> stream = {0x01, 0x53, 0x02, 0x53};  // garbage, with a lone 'S'
  const size_t garbage = stream.size() + 5;
  stream.insert(stream.end(), file.begin(), file.begin() + 182016);
  const uint8_t junk[5] = {0xff, 0x53, 0x4e, 0x00, 0x53};
  stream.insert(stream.end(), junk, junk + 5);
  stream.insert(stream.end(), file.begin() + 182016, file.end());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    Framer f;
    std::vector<uint8_t> m;
    std::vector<uint32_t> ids;
    size_t off = 0;
    while (off < stream.size()) {
      const size_t n = std::min<size_t>(stream.size() - off, 1 + rng() % (trial == 0 ? 3 : 70000));
      f.push(&stream[off], n);
      off += n;
      while (f.next(m)) {
        Ping p;
        ASSERT_TRUE(parse(m, p).ok());
        ids.push_back(p.ping_id);
      }
    }
    EXPECT_EQ(ids, (std::vector<uint32_t>{415323, 415324, 415325}));
    EXPECT_EQ(f.discardedBytes(), garbage);
    EXPECT_EQ(f.buffered(), 0u);
  }
}

TEST(RecordedPings, ResampledIntoTheDetectorLayout) {
  Ping p;
  ASSERT_TRUE(parse(recorded()[0], p).ok());
  // Layout with the ping's own range and rows: row d is Oculus row d exactly.
  DetectorLayout l;
  l.width = 256;
  l.height = p.n_ranges;
  l.max_range_m = p.maxRange();
  l.fov_rad = 90.0 * M_PI / 180.0;  // wider than the 60 deg aperture: the sides stay 0
  PolarResampler rs(l);
  std::vector<uint8_t> out;
  rs.resample(p, out);
  ASSERT_EQ(out.size(), 256u * p.n_ranges);
  int inside = 0;
  for (int c = 0; c < l.width; ++c) {
    const double b = l.bearingOfColumn(c);
    const bool in = b >= p.bearings_rad.front() && b <= p.bearings_rad.back();
    inside += in;
    for (int d = 0; d < l.height; d += 37) {
      const uint8_t v = out[static_cast<size_t>(d) * l.width + c];
      if (!in) {
        ASSERT_EQ(v, 0) << "column " << c << " outside the aperture";
        continue;
      }
      // Independent interpolation between the two beams around b.
      size_t j = 0;
      while (j + 2 < p.bearings_rad.size() && p.bearings_rad[j + 1] <= b) ++j;
      const double w = (b - p.bearings_rad[j]) / (p.bearings_rad[j + 1] - p.bearings_rad[j]);
      const double ref = (1 - w) * p.at(d, j) + w * p.at(d, j + 1);
      ASSERT_NEAR(v, ref, 0.51) << "row " << d << " column " << c;
    }
  }
  // 60 of the 90 deg are inside the aperture.
  EXPECT_NEAR(inside, 256 * 60 / 90, 2);
  // The detector's simulated layout (60 m, 512 x 512): only the first 2 m (17 rows) carry echo.
  PolarResampler sim(DetectorLayout{});
  sim.resample(p, out);
  int last_nonzero_row = -1;
  for (int d = 0; d < 512; ++d)
    for (int c = 0; c < 512; ++c)
      if (out[d * 512 + c]) last_nonzero_row = d;
  EXPECT_EQ(last_nonzero_row,
            static_cast<int>((p.n_ranges - 1) * p.range_resolution_m / (60.0 / 512)));
}

TEST(RecordedPings, SixteenBitDataIsScaledIntoTheMono8Layout) {
  Ping p8;
  ASSERT_TRUE(parse(recorded()[1], p8).ok());
  Ping p16 = p8;  // the same echo as 16-bit data: every value x 256
  p16.bytes_per_pixel = 2;
  for (uint16_t& v : p16.image) v = static_cast<uint16_t>(v * 256);
  DetectorLayout l;
  l.max_range_m = 2.0;
  PolarResampler rs(l);
  std::vector<uint8_t> a, b;
  rs.resample(p8, a);
  rs.resample(p16, b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);
  EXPECT_GT(*std::max_element(a.begin(), a.end()), 200);  // not an all-dark frame
}

// --- forged messages ---------------------------------------------------------------------

TEST(ForgedPings, Version2With16BitDataAndGains) {
  ForgeSpec s;
  s.version = 2;
  s.bytes_per_pixel = 2;
  s.gains = true;
  s.image_offset_pad = 13;
  s.ping_id = 42;
  Ping p;
  const ParseResult r = parse(forgePing(s), p);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(p.version, 2);
  EXPECT_EQ(p.ping_id, 42u);
  EXPECT_EQ(p.bytes_per_pixel, 2);
  EXPECT_DOUBLE_EQ(p.ping_start_time, 123.456);
  EXPECT_DOUBLE_EQ(p.speed_of_sound_m_s, 1500.0);
  EXPECT_DOUBLE_EQ(p.temperature_c, 12.5);
  EXPECT_DOUBLE_EQ(p.heading_deg, 0.0);
  ASSERT_EQ(p.row_gains.size(), static_cast<size_t>(s.n_ranges));
  for (int r2 = 0; r2 < s.n_ranges; ++r2) EXPECT_FLOAT_EQ(p.row_gains[r2], forgedGain(r2));
  for (int r2 = 0; r2 < s.n_ranges; r2 += 9)
    for (int c = 0; c < s.n_beams; c += 17) ASSERT_EQ(p.at(r2, c), forgedPixel(s, r2, c));
  EXPECT_NEAR(p.bearings_rad.front(), -65.0 * M_PI / 180, 1e-4);
}

TEST(ForgedPings, Version1And8BitWithGains) {
  ForgeSpec s;
  s.version = 1;
  s.gains = true;
  Ping p;
  ASSERT_TRUE(parse(forgePing(s), p).ok());
  EXPECT_EQ(p.version, 1);
  EXPECT_TRUE(std::isnan(p.heading_deg));
  EXPECT_EQ(p.at(5, 7), forgedPixel(s, 5, 7));
  EXPECT_FLOAT_EQ(p.row_gains[3], forgedGain(3));
}

TEST(ForgedPings, EveryTruncationIsRefused) {
  for (int v : {1, 2}) {
    ForgeSpec s;
    s.version = v;
    s.n_beams = 16;
    s.n_ranges = 8;
    s.gains = true;
    const std::vector<uint8_t> m = forgePing(s);
    for (size_t n = 0; n < m.size(); ++n) {
      const std::vector<uint8_t> cut(m.begin(), m.begin() + n);
      Ping p;
      const ParseResult r = parse(cut, p);
      ASSERT_EQ(r.status, ParseStatus::kTruncated)
          << "v" << v << " cut at " << n << ": " << r.message;
    }
    // Header fields consistent with the cut (payload_size shortened): still refused.
    for (size_t n = 16; n < m.size(); n += 7) {
      std::vector<uint8_t> cut(m.begin(), m.begin() + n);
      putU32(&cut[10], static_cast<uint32_t>(n - 16));
      Ping p;
      ASSERT_FALSE(parse(cut, p).ok()) << "v" << v << " consistent cut at " << n;
    }
  }
}

namespace {
// Applies `edit` to a valid v2 message and expects refusal with `status` and `field` named.
void expectRefused(const std::function<void(std::vector<uint8_t>&)>& edit, ParseStatus status,
                   const std::string& field, ForgeSpec s = ForgeSpec()) {
  std::vector<uint8_t> m = forgePing(s);
  edit(m);
  Ping p;
  const ParseResult r = parse(m, p);
  EXPECT_EQ(r.status, status) << r.message;
  EXPECT_NE(r.message.find(field), std::string::npos)
      << "message '" << r.message << "' should name " << field;
}
void put16(std::vector<uint8_t>& m, size_t o, uint16_t v) { std::memcpy(&m[o], &v, 2); }
void putD(std::vector<uint8_t>& m, size_t o, double v) { std::memcpy(&m[o], &v, 8); }
}  // namespace

TEST(ForgedPings, CorruptedFieldsAreRefusedWithTheFieldNamed) {
  // v2 offsets: ping body at 89 (data size +72, range resolution +73, n_ranges +81,
  // n_beams +83, image offset +101, image size +105, message size +109), bearings at 202.
  expectRefused([](auto& m) { m[0] = 0x00; }, ParseStatus::kBadHeader, "oculus_id");
  expectRefused([](auto& m) { put16(m, 8, 7); }, ParseStatus::kUnsupported, "msg_version = 7");
  expectRefused([](auto& m) { m[89 + 72] = 2; }, ParseStatus::kUnsupported, "data_size = 2");
  expectRefused([](auto& m) { put16(m, 89 + 83, 0); }, ParseStatus::kMalformed, "n_beams = 0");
  expectRefused([](auto& m) { put16(m, 89 + 83, 2000); }, ParseStatus::kMalformed,
                "n_beams = 2000");
  expectRefused([](auto& m) { put16(m, 89 + 81, 0); }, ParseStatus::kMalformed, "n_ranges = 0");
  expectRefused([](auto& m) { putD(m, 89 + 73, 0.0); }, ParseStatus::kMalformed,
                "range_resolution_m = 0");
  expectRefused([](auto& m) { putD(m, 89 + 73, std::nan("")); }, ParseStatus::kMalformed,
                "range_resolution_m");
  expectRefused([](auto& m) { putU32(&m[89 + 105], 12345); }, ParseStatus::kMalformed,
                "image_size = 12345");
  expectRefused([](auto& m) { putU32(&m[89 + 101], 300); }, ParseStatus::kMalformed,
                "image_offset = 300");
  expectRefused([](auto& m) { putU32(&m[89 + 109], 99); }, ParseStatus::kMalformed,
                "message_size = 99");
  expectRefused([](auto& m) { put16(m, 202 + 2 * 10, static_cast<uint16_t>(-6500)); },
                ParseStatus::kMalformed, "bearing[10]");
  expectRefused([](auto& m) { std::memcpy(&m[202 + 2 * 11], &m[202 + 2 * 10], 2); },
                ParseStatus::kMalformed,
                "bearing[11]");  // equal to its neighbour: not strictly increasing
  expectRefused([](auto& m) { put16(m, 202, static_cast<uint16_t>(-9500)); },
                ParseStatus::kMalformed, "bearing[0] = -95");
  ForgeSpec g;
  g.gains = true;
  expectRefused(
      [](auto& m) {
        const float n = std::nanf("");
        std::memcpy(&m[202 + 2 * 256 + 4 * 260], &n, 4);
      },
      ParseStatus::kMalformed, "row_gain[4]", g);
  // Image offset pushed past the end of the message (a forged "big" image).
  expectRefused([](auto& m) { putU32(&m[89 + 101], static_cast<uint32_t>(m.size() - 10)); },
                ParseStatus::kTruncated, "image [");
  // Other message types are recognised and ignored, not errors.
  expectRefused([](auto& m) { put16(m, 6, 0x15); }, ParseStatus::kNotAPing, "msg_id = 21");
}

TEST(ForgedPings, RandomCorruptionNeverCrashesAndNeverAcceptsBadGeometry) {
  ForgeSpec s;
  s.n_beams = 32;
  s.n_ranges = 20;
  s.gains = true;
  const std::vector<uint8_t> good = forgePing(s);
  std::mt19937 rng(1234);
  int accepted = 0;
  for (int t = 0; t < 20000; ++t) {
    std::vector<uint8_t> m = good;
    const int flips = 1 + rng() % 8;
    for (int k = 0; k < flips; ++k)
      m[rng() % 400] = static_cast<uint8_t>(rng());  // header, tables, gains
    if (rng() % 4 == 0) m.resize(rng() % m.size());
    Ping p;
    if (!parse(m, p).ok()) continue;
    ++accepted;  // whatever got through is self-consistent
    ASSERT_EQ(p.image.size(), static_cast<size_t>(p.n_ranges) * p.n_beams);
    ASSERT_EQ(p.bearings_rad.size(), static_cast<size_t>(p.n_beams));
    for (size_t i = 1; i < p.bearings_rad.size(); ++i)
      ASSERT_GT(p.bearings_rad[i], p.bearings_rad[i - 1]);
    ASSERT_GT(p.range_resolution_m, 0.0);
  }
  EXPECT_GT(accepted, 0);  // flips of the pixel bytes are harmless
}

TEST(Framer, CorruptLengthDoesNotStallTheStream) {
  ForgeSpec s;
  s.n_beams = 8;
  s.n_ranges = 4;
  std::vector<uint8_t> bad = forgePing(s);
  putU32(&bad[10], 0xfffffff0u);  // claims 4 GB
  const std::vector<uint8_t> good = forgePing(s);
  std::vector<uint8_t> stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  Framer f;
  f.push(stream.data(), stream.size());
  std::vector<uint8_t> m;
  ASSERT_TRUE(f.next(m));
  EXPECT_EQ(m, good);
  EXPECT_EQ(f.discardedBytes(), bad.size());
}

TEST(PingSequence, DropsOldAndDuplicateIdsCountsGapsAndFollowsARestartedCounter) {
  PingSequence q(3);
  EXPECT_TRUE(q.accept(10));
  EXPECT_TRUE(q.accept(11));
  EXPECT_FALSE(q.accept(11));  // duplicate
  EXPECT_FALSE(q.accept(9));   // older
  EXPECT_TRUE(q.accept(14));   // gap of 2
  EXPECT_EQ(q.missed(), 2u);
  // The device restarted at 1: two are dropped, the third in a row is followed.
  EXPECT_FALSE(q.accept(1));
  EXPECT_FALSE(q.accept(2));
  EXPECT_TRUE(q.accept(3));
  EXPECT_TRUE(q.accept(4));
  EXPECT_EQ(q.missed(), 2u);
  q.reset();  // a new connection: any id starts the sequence
  EXPECT_TRUE(q.accept(2));
}

// --- fire request and status -------------------------------------------------------------

TEST(SimpleFire2, EncodesTheRequestedFields) {
  FireConfig c;
  c.model = Model::kM750d;
  c.master_mode = 1;
  c.range_m = 80.0;
  c.gain_percent = 35.0;
  c.gamma = 200;
  c.data_16bit = true;
  c.send_gain = true;
  c.ping_rate = PingRate::kHigh15Hz;
  const std::vector<uint8_t> m = encodeSimpleFire2(c);
  ASSERT_EQ(m.size(), kSimpleFire2Size);
  const MessageHeader h = readHeader(m.data());
  EXPECT_EQ(h.oculus_id, kOculusId);
  EXPECT_EQ(h.msg_id, kMsgSimpleFire);
  EXPECT_EQ(h.msg_version, 2);
  EXPECT_EQ(h.payload_size, 73u);
  EXPECT_EQ(m[16], 1);
  EXPECT_EQ(m[17], 1);
  EXPECT_EQ(m[19], 200);
  EXPECT_EQ(m[20], kFlagRangeAsMeters | kFlagSimpleReturn | kFlagData16Bit | kFlagSendGain |
                       kFlagGainAssist | kFlag512Beams);
  double range, gain;
  std::memcpy(&range, &m[21], 8);
  std::memcpy(&gain, &m[29], 8);
  EXPECT_EQ(range, 80.0);
  EXPECT_EQ(gain, 35.0);
}

TEST(SimpleFire2, OutOfBoundsFieldsAreRefusedNamingFieldValueAndBound) {
  auto expectThrow = [](const std::function<void(FireConfig&)>& edit, const std::string& text) {
    FireConfig c;
    edit(c);
    try {
      encodeSimpleFire2(c);
      ADD_FAILURE() << "accepted, expected: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expectThrow([](FireConfig& c) { c.range_m = 50; },
              "range_m = 50 outside [0.1, 40] (M1200d in master mode 1)");
  expectThrow(
      [](FireConfig& c) {
        c.master_mode = 2;
        c.range_m = 12;
      },
      "range_m = 12 outside [0.1, 10]");
  expectThrow(
      [](FireConfig& c) {
        c.model = Model::kM750d;
        c.range_m = 121;
      },
      "range_m = 121 outside [0.1, 120]");
  expectThrow([](FireConfig& c) { c.range_m = std::nan(""); }, "range_m = nan");
  expectThrow([](FireConfig& c) { c.gain_percent = 101; }, "gain_percent = 101 outside [0, 100]");
  expectThrow([](FireConfig& c) { c.gamma = 0; }, "gamma = 0 outside [1, 255]");
  expectThrow([](FireConfig& c) { c.master_mode = 3; }, "master_mode = 3 outside [1, 2]");
  expectThrow([](FireConfig& c) { c.speed_of_sound_m_s = 1000; },
              "speed_of_sound_m_s = 1000 outside [1400, 1600]");
  expectThrow([](FireConfig& c) { c.salinity_ppt = -1; }, "salinity_ppt = -1");
  EXPECT_THROW(modelFromString("M900"), std::invalid_argument);
  EXPECT_EQ(modelFromString("m750D"), Model::kM750d);
}

TEST(Status, ParsesTheBroadcastAndRefusesShortOnes) {
  const std::vector<uint8_t> m = forgeStatus(7892, 1042);
  DeviceStatus s;
  ASSERT_TRUE(parseStatus(m.data(), m.size(), s).ok());
  EXPECT_EQ(s.device_id, 7892u);
  EXPECT_EQ(s.part_number, 1042);
  EXPECT_DOUBLE_EQ(s.temperatures_c[0], 21.5);
  EXPECT_DOUBLE_EQ(s.pressure_bar, 1.25);
  EXPECT_EQ(parseStatus(m.data(), 100, s).status, ParseStatus::kTruncated);
}
