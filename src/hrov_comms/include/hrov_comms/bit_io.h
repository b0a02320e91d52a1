// Bit-level writer and reader (MSB first) for the virtual-tether frames (thesis section 4.3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace hrov_comms {

// Thrown by BitReader when a read would pass the end of its bit range.
class BitOverrun : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

// Appends bit fields MSB first to a byte vector. Unused bits of the last byte are zero.
class BitWriter {
 public:
  // Appends the low `nbits` bits of `value` (0 <= nbits <= 64). Throws std::invalid_argument
  // if `value` does not fit in `nbits` bits (a silent truncation would change the value).
  void write(uint64_t value, int nbits);
  // Appends the first `nbits` bits (MSB first) of `data`, which must hold ceil(nbits/8) bytes.
  void writeBits(const uint8_t* data, size_t nbits);
  void writeBytes(const uint8_t* data, size_t nbytes) { writeBits(data, nbytes * 8); }
  // Pads with zero bits up to the next byte boundary.
  void alignToByte();

  size_t bitCount() const { return bits_; }
  const std::vector<uint8_t>& bytes() const { return buf_; }
  std::vector<uint8_t> take();

 private:
  std::vector<uint8_t> buf_;
  size_t bits_ = 0;
};

// Reads bit fields MSB first from a byte range [data, data + nbytes); never reads outside.
class BitReader {
 public:
  BitReader(const uint8_t* data, size_t nbytes) : data_(data), limit_(nbytes * 8) {}

  // Reads `nbits` (0..64) bits. Throws BitOverrun if fewer remain.
  uint64_t read(int nbits);
  // Reads `nbits` bits into `out` (resized to ceil(nbits/8) bytes, MSB first, zero padded).
  void readBits(size_t nbits, std::vector<uint8_t>* out);

  size_t position() const { return pos_; }
  size_t remaining() const { return limit_ - pos_; }

 private:
  const uint8_t* data_;
  size_t limit_;
  size_t pos_ = 0;
};

// Number of bits needed to send one of `values` distinct codes: max(1, ceil(log2(values))).
int bitsForValues(uint64_t values);

}  // namespace hrov_comms
