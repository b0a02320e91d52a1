#include "hrov_comms/message_json.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hrov_comms/crypto.h"

namespace hrov_comms {

namespace {

struct JsonValue {
  enum Type { kNull, kBool, kNumber, kString, kArray, kObject } type = kNull;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<JsonValue> arr;
  std::vector<std::pair<std::string, JsonValue>> obj;  // keeps order, detects duplicates
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  JsonValue parseDocument() {
    JsonValue v = parseValue(0);
    ws();
    if (i_ != s_.size()) error("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    throw std::invalid_argument("JSON: " + what + " at offset " + std::to_string(i_));
  }
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool consume(const char* lit) {
    size_t n = std::char_traits<char>::length(lit);
    if (s_.compare(i_, n, lit) == 0) {
      i_ += n;
      return true;
    }
    return false;
  }
  JsonValue parseValue(int depth) {
    if (depth > 32) error("nesting too deep");
    ws();
    if (i_ >= s_.size()) error("unexpected end");
    JsonValue v;
    const char c = s_[i_];
    if (c == '{') {
      v.type = JsonValue::kObject;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == '}') {
        ++i_;
        return v;
      }
      for (;;) {
        ws();
        if (i_ >= s_.size() || s_[i_] != '"') error("expected a string key");
        std::string k = parseString();
        for (const auto& kv : v.obj)
          if (kv.first == k) error("duplicate key '" + k + "'");
        ws();
        if (i_ >= s_.size() || s_[i_] != ':') error("expected ':'");
        ++i_;
        v.obj.emplace_back(k, parseValue(depth + 1));
        ws();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == '}') {
          ++i_;
          return v;
        }
        error("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.type = JsonValue::kArray;
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return v;
      }
      for (;;) {
        v.arr.push_back(parseValue(depth + 1));
        ws();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == ']') {
          ++i_;
          return v;
        }
        error("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.type = JsonValue::kString;
      v.str = parseString();
      return v;
    }
    if (consume("true")) {
      v.type = JsonValue::kBool;
      v.b = true;
      return v;
    }
    if (consume("false")) {
      v.type = JsonValue::kBool;
      return v;
    }
    if (consume("null")) return v;
    if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      const size_t start = i_;
      if (s_[i_] == '-') ++i_;
      while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                                s_[i_] == 'e' || s_[i_] == 'E' || s_[i_] == '+' || s_[i_] == '-'))
        ++i_;
      const std::string tok = s_.substr(start, i_ - start);
      char* end = nullptr;
      v.num = std::strtod(tok.c_str(), &end);
      if (end != tok.c_str() + tok.size()) error("bad number '" + tok + "'");
      v.type = JsonValue::kNumber;
      return v;
    }
    error(std::string("unexpected character '") + c + "'");
  }
  std::string parseString() {
    ++i_;  // opening quote
    std::string out;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) error("control character in string");
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"':
          out.push_back('"');
          break;
        case '\\':
          out.push_back('\\');
          break;
        case '/':
          out.push_back('/');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) error("short \\u escape");
          const std::string h = s_.substr(i_, 4);
          for (char x : h)
            if (!std::isxdigit(static_cast<unsigned char>(x))) error("bad \\u escape");
          const long cp = std::strtol(h.c_str(), nullptr, 16);
          i_ += 4;
          if (cp > 0x7F) error("\\u escape above 0x7F (only ASCII is supported)");
          out.push_back(static_cast<char>(cp));
          break;
        }
        default:
          error(std::string("bad escape '\\") + e + "'");
      }
    }
    error("unterminated string");
  }
  const std::string& s_;
  size_t i_ = 0;
};

void appendEscaped(std::string* o, const std::string& s) {
  o->push_back('"');
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        *o += "\\\"";
        break;
      case '\\':
        *o += "\\\\";
        break;
      case '\n':
        *o += "\\n";
        break;
      case '\r':
        *o += "\\r";
        break;
      case '\t':
        *o += "\\t";
        break;
      default:
        if (c < 0x20 || c > 0x7E) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          *o += b;
        } else {
          o->push_back(static_cast<char>(c));
        }
    }
  }
  o->push_back('"');
}

std::vector<uint8_t> parseHex(const std::string& h, const std::string& where) {
  if (h.size() % 2) throw std::invalid_argument(where + ": odd number of hex digits");
  std::vector<uint8_t> out;
  for (size_t i = 0; i < h.size(); i += 2) {
    if (!std::isxdigit(static_cast<unsigned char>(h[i])) ||
        !std::isxdigit(static_cast<unsigned char>(h[i + 1]))) {
      throw std::invalid_argument(where + ": non-hex character near offset " + std::to_string(i));
    }
    out.push_back(static_cast<uint8_t>(std::strtol(h.substr(i, 2).c_str(), nullptr, 16)));
  }
  return out;
}

}  // namespace

Message messageFromJson(const DirectionSchema& ds, const std::string& json) {
  const JsonValue root = JsonParser(json).parseDocument();
  if (root.type != JsonValue::kObject)
    throw std::invalid_argument("JSON: top level must be an object {GROUP: {FIELD: value}}");
  Message m(ds);
  for (const auto& [gname, gval] : root.obj) {
    const int gi = ds.findGroup(gname);
    if (gi < 0) {
      throw std::invalid_argument(gname + ": no such group in " + directionName(ds.direction));
    }
    const GroupSpec& gs = ds.groups[static_cast<size_t>(gi)];
    if (gval.type != JsonValue::kObject)
      throw std::invalid_argument(gname + ": must be an object {FIELD: value}");
    std::string hex;
    bool has_hex = false, has_text = false;
    double bits = -1;
    std::string text;
    for (const auto& [fname, fval] : gval.obj) {
      const std::string where = gname + "." + fname;
      if (gs.has_payload && fname == "text") {
        if (fval.type != JsonValue::kString)
          throw std::invalid_argument(where + ": must be a string");
        text = fval.str;
        has_text = true;
        continue;
      }
      if (gs.has_payload && fname == "hex") {
        if (fval.type != JsonValue::kString)
          throw std::invalid_argument(where + ": must be a string");
        hex = fval.str;
        has_hex = true;
        continue;
      }
      if (gs.has_payload && fname == "bits") {
        if (fval.type != JsonValue::kNumber || fval.num < 0 || fval.num != std::floor(fval.num))
          throw std::invalid_argument(where + ": must be a non-negative integer");
        bits = fval.num;
        continue;
      }
      const int fi = gs.findField(fname);
      if (fi < 0) throw std::invalid_argument(where + ": no such field in group " + gname);
      double v;
      if (fval.type == JsonValue::kNumber)
        v = fval.num;
      else if (fval.type == JsonValue::kBool)
        v = fval.b ? 1.0 : 0.0;
      else if (fval.type == JsonValue::kString && (fval.str == "nan" || fval.str == "NaN"))
        v = std::nan("");
      else
        throw std::invalid_argument(where + ": must be a number");
      if (!std::isfinite(v)) throw std::invalid_argument(where + ": NaN/inf refused");
      m.set(static_cast<size_t>(gi), static_cast<size_t>(fi), v);
    }
    m.mark(gname);
    if (has_text && has_hex)
      throw std::invalid_argument(gname + ": give either text or hex, not both");
    if (has_text)
      m.setPayload(static_cast<size_t>(gi), std::vector<uint8_t>(text.begin(), text.end()));
    if (has_hex) {
      std::vector<uint8_t> data = parseHex(hex, gname + ".hex");
      const uint64_t nb = bits < 0 ? 8ull * data.size() : static_cast<uint64_t>(bits);
      m.setPayload(static_cast<size_t>(gi), std::move(data), nb);
    }
    if (!has_text && !has_hex && bits >= 0)
      throw std::invalid_argument(gname + ".bits: given without hex");
    for (size_t f = 0; f < gs.fields.size(); ++f) {
      if (!m.group(static_cast<size_t>(gi)).set[f]) {
        throw std::invalid_argument(gname + "." + gs.fields[f].name +
                                    ": missing (a group is sent whole)");
      }
    }
  }
  return m;
}

std::string messageToJson(const Message& msg, bool pretty) {
  const DirectionSchema& ds = msg.schema();
  const char* nl = pretty ? "\n" : "";
  const char* in1 = pretty ? "  " : "";
  const char* in2 = pretty ? "    " : "";
  const char* sp = pretty ? " " : "";
  std::string o = "{";
  o += nl;
  bool first_g = true;
  for (size_t g = 0; g < ds.groups.size(); ++g) {
    if (!msg.has(g)) continue;
    const GroupSpec& gs = ds.groups[g];
    const GroupValue& gv = msg.group(g);
    if (!first_g) o += std::string(",") + nl;
    first_g = false;
    o += in1;
    appendEscaped(&o, gs.name);
    o += std::string(":") + sp + "{";
    bool first_f = true;
    auto sep = [&]() {
      o += first_f ? std::string(nl) : std::string(",") + nl;
      first_f = false;
      o += in2;
    };
    for (size_t f = 0; f < gs.fields.size(); ++f) {
      sep();
      appendEscaped(&o, gs.fields[f].name);
      char b[64];
      std::snprintf(b, sizeof b, "%.*f", fieldDecimals(gs.fields[f]), gv.fields[f]);
      o += std::string(":") + sp + b;
    }
    if (gs.has_payload) {
      if (gs.payload.ascii) {
        sep();
        o += std::string("\"text\":") + sp;
        appendEscaped(&o, std::string(gv.data.begin(), gv.data.end()));
      } else {
        sep();
        o += std::string("\"bits\":") + sp + std::to_string(gv.data_bits);
        sep();
        o += std::string("\"hex\":") + sp + "\"" + toHex(gv.data.data(), gv.data.size()) + "\"";
      }
    }
    o += first_f ? "}" : std::string(nl) + in1 + "}";
  }
  o += std::string(nl) + "}";
  if (pretty) o += "\n";
  return o;
}

std::string reportJson(const Schema& s) {
  std::ostringstream o;
  char hb[16];
  std::snprintf(hb, sizeof hb, "%08x", s.hash());
  o << "{\n";
  for (Direction d : {Direction::kOperatorToVehicle, Direction::kVehicleToOperator}) {
    const DirectionSchema& ds = s.direction(d);
    o << "  \"" << directionName(d) << "\": {\n    \"header_bits\": " << ds.groups.size()
      << ",\n    \"groups\": {";
    for (size_t g = 0; g < ds.groups.size(); ++g)
      o << (g ? ", " : "") << "\"" << ds.groups[g].name << "\": " << ds.groups[g].fixedBits();
    o << "},\n    \"fields\": {";
    for (size_t g = 0; g < ds.groups.size(); ++g) {
      o << (g ? ", " : "") << "\"" << ds.groups[g].name << "\": {";
      const auto& fs = ds.groups[g].fields;
      for (size_t f = 0; f < fs.size(); ++f)
        o << (f ? ", " : "") << "\"" << fs[f].name << "\": " << fs[f].bits;
      if (ds.groups[g].has_payload)
        o << (fs.empty() ? "" : ", ") << "\"length_field\": " << ds.groups[g].payload.length_bits;
      o << "}";
    }
    o << "},\n    \"variable_groups\": [";
    bool first = true;
    for (const auto& g : ds.groups) {
      if (!g.has_payload) continue;
      o << (first ? "" : ", ") << "\"" << g.name << "\"";
      first = false;
    }
    o << "]\n  },\n";
  }
  o << "  \"schema_hash\": \"" << hb << "\"\n}\n";
  return o.str();
}

std::string reportText(const Schema& s) {
  std::ostringstream o;
  char b[256];
  for (Direction d : {Direction::kOperatorToVehicle, Direction::kVehicleToOperator}) {
    const DirectionSchema& ds = s.direction(d);
    o << directionName(d) << " (header bitmask " << ds.groups.size() << " bits)\n";
    for (const auto& g : ds.groups) {
      std::snprintf(b, sizeof b, "  %-30s %4d bits%s\n", g.name.c_str(), g.fixedBits(),
                    g.has_payload ? " + variable data" : "");
      o << b;
      for (const auto& f : g.fields) {
        std::snprintf(b, sizeof b,
                      "      %-14s [%.10g, %.10g] step %.10g%s -> %llu values, %d bits\n",
                      f.name.c_str(), f.lower, f.upper, f.resolution, f.wrap ? " (wraps)" : "",
                      static_cast<unsigned long long>(f.steps + 1), f.bits);
        o << b;
      }
      if (g.has_payload) {
        std::snprintf(b, sizeof b, "      %-14s %d bits (counts %s%s)\n", "length",
                      g.payload.length_bits,
                      g.payload.unit == PayloadUnit::kBits ? "bits" : "bytes",
                      g.payload.ascii ? ", ASCII" : "");
        o << b;
      }
    }
  }
  std::snprintf(b, sizeof b, "schema hash %08x\n", s.hash());
  o << b;
  return o.str();
}

}  // namespace hrov_comms
