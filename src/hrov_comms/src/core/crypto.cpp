#include "hrov_comms/crypto.h"

#include "hrov_common/limits.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>
#include <openssl/sha.h>
#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hrov_comms {

namespace {
struct Crc16Table {
  uint16_t t[256];
  Crc16Table() {
    for (int i = 0; i < 256; ++i) {
      uint16_t c = static_cast<uint16_t>(i << 8);
      for (int k = 0; k < 8; ++k)
        c = (c & 0x8000) ? static_cast<uint16_t>((c << 1) ^ 0x1021) : static_cast<uint16_t>(c << 1);
      t[i] = c;
    }
  }
};
const Crc16Table kCrcTable;
}  // namespace

uint16_t crc16Ccitt(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>((crc << 8) ^ kCrcTable.t[((crc >> 8) ^ data[i]) & 0xFF]);
  }
  return crc;
}

std::array<uint8_t, 32> sha256(const uint8_t* data, size_t n) {
  std::array<uint8_t, 32> out{};
  unsigned int len = 0;
  if (EVP_Digest(data, n, out.data(), &len, EVP_sha256(), nullptr) != 1 || len != 32) {
    throw std::runtime_error("sha256: EVP_Digest failed");
  }
  return out;
}

Key generateKey(size_t nbytes) {
  if (nbytes < kMinKeyBytes || nbytes > 1024) {
    throw std::invalid_argument("generateKey: key length " + std::to_string(nbytes) +
                                " bytes outside " + std::to_string(kMinKeyBytes) + "..1024");
  }
  Key k;
  k.bytes.resize(nbytes);
  if (RAND_bytes(k.bytes.data(), static_cast<int>(nbytes)) != 1) {
    throw std::runtime_error("generateKey: OpenSSL RAND_bytes failed (no entropy?)");
  }
  return k;
}

Key parseKeyHex(const std::string& text, const std::string& origin) {
  std::string hex;
  bool comment = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') comment = false;
    if (comment || std::isspace(static_cast<unsigned char>(c))) continue;
    if (c == '#') {
      comment = true;
      continue;
    }
    if (!std::isxdigit(static_cast<unsigned char>(c))) {
      throw std::runtime_error("key " + origin + ": character '" + std::string(1, c) +
                               "' at offset " + std::to_string(i) + " is not hex");
    }
    hex.push_back(c);
  }
  if (hex.size() % 2) throw std::runtime_error("key " + origin + ": odd number of hex digits");
  Key k;
  for (size_t i = 0; i < hex.size(); i += 2) {
    k.bytes.push_back(static_cast<uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  if (k.bytes.size() < kMinKeyBytes) {
    throw std::runtime_error("key " + origin + ": " + std::to_string(k.bytes.size()) +
                             " bytes, need at least " + std::to_string(kMinKeyBytes));
  }
  return k;
}

constexpr double kMaxKeyFileBytes = 65536.0;  // a key file is a comment line and hex digits

Key loadKeyFile(const std::string& path) {
  // A key readable by group or others is refused, as OpenSSH refuses such private keys:
  // keygen writes 0600, and a copy that lost its mode must be fixed, not used.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw std::runtime_error("key file " + path + ": cannot open: " + std::strerror(errno));
  if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("key file " + path + " is readable by group/others (mode " + mode +
                             "); the link key is secret: chmod 600 " + path);
  }
  std::string text;
  const std::string e = hrov::limits::readFileBounded(path, kMaxKeyFileBytes, &text);
  if (!e.empty()) throw std::runtime_error("key file " + path + " " + e);
  return parseKeyHex(text, path);
}

std::string toHex(const uint8_t* data, size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  s.reserve(2 * n);
  for (size_t i = 0; i < n; ++i) {
    s.push_back(d[data[i] >> 4]);
    s.push_back(d[data[i] & 15]);
  }
  return s;
}

void saveKeyFile(const std::string& path, const Key& key, bool overwrite) {
  if (key.bytes.size() < kMinKeyBytes) throw std::invalid_argument("saveKeyFile: key too short");
  struct stat st;
  if (!overwrite && ::stat(path.c_str(), &st) == 0) {
    throw std::runtime_error("key file " + path + " exists; not overwriting");
  }
  const mode_t old = ::umask(077);  // created 0600
  FILE* f = std::fopen(path.c_str(), "w");
  ::umask(old);
  if (!f) throw std::runtime_error("key file " + path + ": cannot create: " + std::strerror(errno));
  ::chmod(path.c_str(), 0600);
  const std::string text = "# hrov_comms shared link key (HMAC-SHA256), " +
                           std::to_string(key.bytes.size()) + " bytes; keep secret\n" +
                           toHex(key.bytes.data(), key.bytes.size()) + "\n";
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("key file " + path + ": write failed");
}

void hmacSha256Truncated(const Key& key, const uint8_t* data, size_t n, uint8_t* tag,
                         size_t tag_bytes) {
  if (tag_bytes < 1 || tag_bytes > 32) throw std::invalid_argument("HMAC tag bytes outside 1..32");
  uint8_t full[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (!HMAC(EVP_sha256(), key.bytes.data(), static_cast<int>(key.bytes.size()), data, n, full,
            &len) ||
      len != 32) {
    throw std::runtime_error("HMAC-SHA256 failed");
  }
  std::memcpy(tag, full, tag_bytes);
}

bool constantTimeEqual(const uint8_t* a, const uint8_t* b, size_t n) {
  return CRYPTO_memcmp(a, b, n) == 0;
}

}  // namespace hrov_comms
