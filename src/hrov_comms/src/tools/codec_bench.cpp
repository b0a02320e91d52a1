// codec_bench: seeded mutation fuzz of burst frames and encode/decode timing.
//   codec_bench [--frames N (default 1000000)] [--seed S (default 1)] [--schema FILE]
// Exit status 1 if any mutated frame was accepted or an unmutated one rejected.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../../test/fuzz_common.h"
#include "hrov_comms/message_json.h"

using namespace hrov_comms;
using Clock = std::chrono::steady_clock;

namespace {

double medianUs(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Fig. 4.5 example frame: HROV state, obstacle distance, task flag and a 3476-bit image.
Message fig45Message(const DirectionSchema& ds) {
  Message m(ds);
  m.set("hrov_state", "northing", 4301234.567).set("hrov_state", "easting", 492001.2345);
  m.set("hrov_state", "surge", 0.25)
      .set("hrov_state", "sway", -0.1)
      .set("hrov_state", "heave", 0.0);
  m.set("hrov_state", "yaw_rate", 3.2)
      .set("hrov_state", "roll", 1.5)
      .set("hrov_state", "pitch", -2.25);
  m.set("hrov_state", "yaw", 123.456)
      .set("hrov_state", "depth", 12.345)
      .set("hrov_state", "altitude", 3.21);
  m.setValue("obstacle_distance", 17.42).setValue("task_flag", 1);
  std::vector<uint8_t> img((3476 + 7) / 8);
  for (size_t i = 0; i < img.size(); ++i) img[i] = static_cast<uint8_t>(i * 37 + 11);
  m.set("image", "kind", 1).setPayload("image", img, 3476);
  return m;
}

Message joystickMessage(const DirectionSchema& ds) {
  Message m(ds);
  m.set("joystick_commands", "surge_ref", 0.3).set("joystick_commands", "sway_ref", 0.0);
  m.set("joystick_commands", "heave_ref", -0.1).set("joystick_commands", "yaw_rate_ref", 5.0);
  m.set("joystick_commands", "yaw_ref", -45.0).set("joystick_commands", "depth_ref", 10.0);
  m.setValue("operational_mode_flag", 2);
  return m;
}

void timeFrame(const char* name, const Schema& s, Direction d, const Message& m, int reps) {
  const Key key = generateKey();
  FrameEncoder enc(s, d, key);
  FrameDecoder dec(s, d, key);
  std::vector<double> te, td;
  size_t bytes = 0;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    const EncodedFrame f = enc.encode(m);
    const auto t1 = Clock::now();
    const DecodeResult r = dec.decode(f.bytes);
    const auto t2 = Clock::now();
    if (!r.ok()) {
      std::fprintf(stderr, "timing frame rejected: %s\n", r.detail.c_str());
      std::exit(1);
    }
    bytes = f.bytes.size();
    te.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    td.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
  }
  std::printf("%-34s %5zu bytes  encode median %7.2f us  decode median %7.2f us  (%d reps)\n", name,
              bytes, medianUs(te), medianUs(td), reps);
}

}  // namespace

int main(int argc, char** argv) {
  uint64_t frames = 1000000, seed = 1;
  std::string schema_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 < argc && a == "--frames")
      frames = std::strtoull(argv[++i], nullptr, 10);
    else if (i + 1 < argc && a == "--seed")
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (i + 1 < argc && a == "--schema")
      schema_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: codec_bench [--frames N] [--seed S] [--schema FILE]\n");
      return 2;
    }
  }
  try {
    const Schema s = Schema::loadFile(schema_path.empty() ? defaultSchemaPath() : schema_path);
    timeFrame("fig4.5 state+dist+task+image", s, Direction::kVehicleToOperator,
              fig45Message(s.direction(Direction::kVehicleToOperator)), 20001);
    timeFrame("joystick+mode", s, Direction::kOperatorToVehicle,
              joystickMessage(s.direction(Direction::kOperatorToVehicle)), 20001);

    const auto t0 = Clock::now();
    const fuzz::FuzzStats st = fuzz::runMutationFuzz(s, seed, frames);
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("mutation fuzz: %llu mutated frames (seed %llu) in %.1f s, %.2f us/frame\n",
                static_cast<unsigned long long>(st.frames), static_cast<unsigned long long>(seed),
                secs, 1e6 * secs / static_cast<double>(std::max<uint64_t>(1, st.frames)));
    std::printf(
        "  unchanged by mutation %llu, originals accepted %llu, mutated frames accepted %llu\n",
        static_cast<unsigned long long>(st.unchanged),
        static_cast<unsigned long long>(st.accepted_original),
        static_cast<unsigned long long>(st.accepted_mutated));
    for (size_t r = 0; r < kRejectReasonCount; ++r) {
      if (st.reasons[r]) {
        std::printf("  %-22s %llu\n", reasonName(static_cast<RejectReason>(r)),
                    static_cast<unsigned long long>(st.reasons[r]));
      }
    }
    std::printf(
        "re-signed body mutations (reach the parser): %llu, accepted with out-of-range values "
        "%llu\n",
        static_cast<unsigned long long>(st.resigned),
        static_cast<unsigned long long>(st.resigned_out_of_range));
    for (size_t r = 0; r < kRejectReasonCount; ++r) {
      if (st.resigned_reasons[r]) {
        std::printf("  %-22s %llu\n", reasonName(static_cast<RejectReason>(r)),
                    static_cast<unsigned long long>(st.resigned_reasons[r]));
      }
    }
    const uint64_t expected_originals = (frames + 15) / 16;
    return (st.accepted_mutated == 0 && st.resigned_out_of_range == 0 &&
            st.accepted_original == expected_originals)
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "codec_bench: %s\n", e.what());
    return 1;
  }
}
