// Integrity and authentication primitives of the burst frames: CRC-16, SHA-256,
// truncated HMAC-SHA256 (OpenSSL libcrypto) and the shared key (hex key file).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hrov_comms {

// CRC-16/CCITT-FALSE: polynomial 0x1021, init 0xFFFF, no reflection, no final xor
// (check value of "123456789" is 0x29B1). Detects all 1-3 bit errors and all bursts of
// <= 16 bits in frames up to 4 KB; authentication is the HMAC's job, not the CRC's.
uint16_t crc16Ccitt(const uint8_t* data, size_t n);

std::array<uint8_t, 32> sha256(const uint8_t* data, size_t n);

// Shared secret of vehicle and topside.
struct Key {
  std::vector<uint8_t> bytes;
};

constexpr size_t kMinKeyBytes = 16;
constexpr size_t kDefaultKeyBytes = 32;

// New key from OpenSSL's CSPRNG (RAND_bytes). Throws std::runtime_error if it fails.
Key generateKey(size_t nbytes = kDefaultKeyBytes);
// Key file: hex text (upper or lower case), whitespace ignored, '#' starts a comment to the
// end of the line. At least kMinKeyBytes bytes. Throws std::runtime_error naming the file.
Key loadKeyFile(const std::string& path);
Key parseKeyHex(const std::string& text, const std::string& origin = "<string>");
// Writes the key as hex with a comment header; file mode 0600. Refuses to overwrite an
// existing file unless `overwrite`.
void saveKeyFile(const std::string& path, const Key& key, bool overwrite = false);
std::string toHex(const uint8_t* data, size_t n);

// First `tag_bytes` (1..32) bytes of HMAC-SHA256(key, data).
void hmacSha256Truncated(const Key& key, const uint8_t* data, size_t n, uint8_t* tag,
                         size_t tag_bytes);
// Constant-time comparison (CRYPTO_memcmp).
bool constantTimeEqual(const uint8_t* a, const uint8_t* b, size_t n);

}  // namespace hrov_comms
