// hrov_codec: inspect the field schema, make keys, encode and decode burst frames.
//   hrov_codec report [--json] [--schema FILE]
//   hrov_codec keygen KEYFILE [--bytes N] [--force]
//   hrov_codec encode --key KEYFILE --direction DIR --json VALUES|@FILE --out FRAME.bin
//                     [--seq N] [--mac-bits B] [--codebook-id HEX] [--schema FILE]
//   hrov_codec decode --key KEYFILE FRAME.bin [--direction DIR] [--mac-bits B]
//                     [--codebook-id HEX] [--schema FILE]
// Exit status: 0 ok, 1 bad frame / bad input, 2 usage error.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "hrov_common/limits.h"
#include "hrov_comms/crypto.h"
#include "hrov_comms/frame.h"
#include "hrov_comms/message_json.h"
#include "hrov_comms/schema.h"

using namespace hrov_comms;

namespace {

const char* kUsage =
    "usage:\n"
    "  hrov_codec report [--json] [--schema FILE]\n"
    "  hrov_codec keygen KEYFILE [--bytes N] [--force]\n"
    "  hrov_codec encode --key KEYFILE --direction operator_to_vehicle|vehicle_to_operator\n"
    "                    --json VALUES|@FILE --out FRAME.bin [--seq N] [--mac-bits B]\n"
    "                    [--codebook-id HEX] [--schema FILE]\n"
    "  hrov_codec decode --key KEYFILE FRAME.bin [--direction DIR] [--mac-bits B]\n"
    "                    [--codebook-id HEX] [--schema FILE]\n"
    "VALUES is {GROUP: {FIELD: value}}; angles and rates in degrees (Tables A.2/A.3).\n"
    "The schema defaults to $HROV_COMMS_SCHEMA, else the package's config/schema.yaml.\n"
    "decode takes the direction from the frame unless --direction is given.\n";

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> opts;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Args parseArgs(int argc, char** argv, int first, bool json_is_flag) {
  std::map<std::string, bool> kKnown = {
      // option -> takes a value
      {"--json", true},  {"--schema", true}, {"--key", true},      {"--direction", true},
      {"--out", true},   {"--seq", true},    {"--mac-bits", true}, {"--codebook-id", true},
      {"--bytes", true}, {"--force", false}};
  if (json_is_flag) kKnown["--json"] = false;  // `report --json` vs `encode --json VALUES`
  Args a;
  for (int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    if (s.rfind("--", 0) == 0) {
      auto it = kKnown.find(s);
      if (it == kKnown.end()) throw UsageError("unknown option " + s);
      if (it->second) {
        if (i + 1 >= argc) throw UsageError(s + " needs a value");
        a.opts[s] = argv[++i];
      } else {
        a.opts[s] = "1";
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

// Frames and JSON values: a burst frame is a few kB (8 kbit/s, section 4.1); anything above
// the input cap (1 MiB) is refused without reading it all (e.g. /dev/zero).
std::string readFile(const std::string& path) {
  std::string bytes;
  const std::string e =
      hrov::limits::readFileBounded(path, hrov::limits::kMaxInputFileBytes, &bytes);
  if (!e.empty()) throw std::runtime_error(path + " " + e);
  return bytes;
}

uint64_t parseUnsigned(const std::string& s, const std::string& what, int base = 10) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, base);
  if (s.empty() || *end || errno || s[0] == '-')
    throw UsageError(what + ": bad number '" + s + "'");
  return v;
}

FrameConfig frameConfig(const Args& a) {
  FrameConfig c;
  if (a.opts.count("--mac-bits"))
    c.mac_bits = static_cast<int>(parseUnsigned(a.opts.at("--mac-bits"), "--mac-bits"));
  if (a.opts.count("--codebook-id")) {
    const uint64_t v = parseUnsigned(a.opts.at("--codebook-id"), "--codebook-id", 16);
    if (v > 0xFFFFFFFFull) throw UsageError("--codebook-id: more than 32 bits");
    c.codebook_id = static_cast<uint32_t>(v);
  }
  c.validate();
  return c;
}

Schema loadSchema(const Args& a) {
  return Schema::loadFile(a.opts.count("--schema") ? a.opts.at("--schema") : defaultSchemaPath());
}

int cmdReport(const Args& a) {
  const Schema s = loadSchema(a);
  std::cout << (a.opts.count("--json") ? reportJson(s) : reportText(s));
  return 0;
}

int cmdKeygen(const Args& a) {
  if (a.positional.size() != 1) throw UsageError("keygen needs exactly one KEYFILE");
  const size_t n =
      a.opts.count("--bytes") ? parseUnsigned(a.opts.at("--bytes"), "--bytes") : kDefaultKeyBytes;
  saveKeyFile(a.positional[0], generateKey(n), a.opts.count("--force") > 0);
  std::cerr << "wrote " << n << "-byte key to " << a.positional[0]
            << " (mode 0600); copy the same file to the other end of the link\n";
  return 0;
}

int cmdEncode(const Args& a) {
  for (const char* o : {"--key", "--direction", "--json", "--out"})
    if (!a.opts.count(o)) throw UsageError(std::string("encode needs ") + o);
  if (!a.positional.empty()) throw UsageError("encode: unexpected argument " + a.positional[0]);
  const Schema s = loadSchema(a);
  const Direction d = parseDirection(a.opts.at("--direction"));
  std::string json = a.opts.at("--json");
  if (!json.empty() && json[0] == '@') json = readFile(json.substr(1));
  const Message m = messageFromJson(s.direction(d), json);
  FrameEncoder enc(s, d, loadKeyFile(a.opts.at("--key")), frameConfig(a));
  if (a.opts.count("--seq")) {
    const uint64_t seq = parseUnsigned(a.opts.at("--seq"), "--seq");
    if (seq > 0xFFFFFFFFull) throw UsageError("--seq: more than 32 bits");
    enc.setNextSequence(static_cast<uint32_t>(seq));
  }
  const EncodedFrame f = enc.encode(m);
  std::ofstream out(a.opts.at("--out"), std::ios::binary);
  if (!out) throw std::runtime_error("cannot create " + a.opts.at("--out"));
  out.write(reinterpret_cast<const char*>(f.bytes.data()),
            static_cast<std::streamsize>(f.bytes.size()));
  if (!out) throw std::runtime_error("write failed: " + a.opts.at("--out"));
  std::cerr << "frame: " << f.bytes.size() << " bytes, body " << f.body_bits << " bits, seq "
            << f.sequence << ", " << f.clamped_fields << " field(s) clamped\n";
  return 0;
}

int cmdDecode(const Args& a) {
  if (!a.opts.count("--key")) throw UsageError("decode needs --key");
  if (a.positional.size() != 1) throw UsageError("decode needs exactly one FRAME.bin");
  const Schema s = loadSchema(a);
  const std::string bytes = readFile(a.positional[0]);
  Direction d;
  if (a.opts.count("--direction")) {
    d = parseDirection(a.opts.at("--direction"));
  } else {
    if (bytes.empty()) {
      std::cerr << "rejected: truncated: empty file\n";
      return 1;
    }
    d = static_cast<Direction>((static_cast<uint8_t>(bytes[0]) >> 4) & 1);
  }
  FrameDecoder dec(s, d, loadKeyFile(a.opts.at("--key")), frameConfig(a));
  const DecodeResult r = dec.decode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (!r.ok()) {
    std::cerr << "rejected: " << reasonName(r.reason) << ": " << r.detail << "\n";
    return 1;
  }
  std::cout << messageToJson(*r.message);
  std::cerr << directionName(d) << " frame, seq " << r.sequence << ", " << bytes.size()
            << " bytes\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help") {
    std::cerr << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  try {
    const Args a = parseArgs(argc, argv, 2, cmd == "report");
    if (cmd == "report") return cmdReport(a);
    if (cmd == "keygen") return cmdKeygen(a);
    if (cmd == "encode") return cmdEncode(a);
    if (cmd == "decode") return cmdDecode(a);
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "hrov_codec: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hrov_codec: " << e.what() << "\n";
    return 1;
  }
}
