#include "hrov_comms/bit_io.h"

#include <string>

namespace hrov_comms {

void BitWriter::write(uint64_t value, int nbits) {
  if (nbits < 0 || nbits > 64) {
    throw std::invalid_argument("BitWriter::write: nbits " + std::to_string(nbits) +
                                " outside 0..64");
  }
  if (nbits < 64 && (value >> nbits) != 0) {
    throw std::invalid_argument("BitWriter::write: value " + std::to_string(value) +
                                " does not fit in " + std::to_string(nbits) + " bits");
  }
  int left = nbits;
  while (left > 0) {
    const size_t used = bits_ % 8;
    if (used == 0) buf_.push_back(0);
    const int room = 8 - static_cast<int>(used);
    const int take = left < room ? left : room;
    const uint64_t chunk = (value >> (left - take)) & ((uint64_t{1} << take) - 1);
    buf_.back() |= static_cast<uint8_t>(chunk << (room - take));
    bits_ += static_cast<size_t>(take);
    left -= take;
  }
}

void BitWriter::writeBits(const uint8_t* data, size_t nbits) {
  if (bits_ % 8 == 0) {  // fast path: byte aligned
    const size_t whole = nbits / 8;
    buf_.insert(buf_.end(), data, data + whole);
    bits_ += whole * 8;
    const int rest = static_cast<int>(nbits % 8);
    if (rest) write(static_cast<uint64_t>(data[whole] >> (8 - rest)), rest);
    return;
  }
  size_t i = 0;
  for (; i + 8 <= nbits; i += 8) write(data[i / 8], 8);
  const int rest = static_cast<int>(nbits - i);
  if (rest) write(static_cast<uint64_t>(data[i / 8] >> (8 - rest)), rest);
}

void BitWriter::alignToByte() { bits_ = buf_.size() * 8; }

std::vector<uint8_t> BitWriter::take() {
  bits_ = 0;
  return std::move(buf_);
}

uint64_t BitReader::read(int nbits) {
  if (nbits < 0 || nbits > 64) {
    throw std::invalid_argument("BitReader::read: nbits " + std::to_string(nbits) +
                                " outside 0..64");
  }
  if (static_cast<size_t>(nbits) > remaining()) {
    throw BitOverrun("BitReader: need " + std::to_string(nbits) + " bits, " +
                     std::to_string(remaining()) + " left");
  }
  uint64_t v = 0;
  int left = nbits;
  while (left > 0) {
    const int used = static_cast<int>(pos_ % 8);
    const int avail = 8 - used;
    const int take = left < avail ? left : avail;
    const uint8_t byte = data_[pos_ / 8];
    const uint64_t chunk = (byte >> (avail - take)) & ((1u << take) - 1);
    v = (take == 64 ? 0 : (v << take)) | chunk;
    pos_ += static_cast<size_t>(take);
    left -= take;
  }
  return v;
}

void BitReader::readBits(size_t nbits, std::vector<uint8_t>* out) {
  if (nbits > remaining()) {
    throw BitOverrun("BitReader: need " + std::to_string(nbits) + " bits, " +
                     std::to_string(remaining()) + " left");
  }
  out->assign((nbits + 7) / 8, 0);
  if (pos_ % 8 == 0) {
    const size_t whole = nbits / 8;
    for (size_t i = 0; i < whole; ++i) (*out)[i] = data_[pos_ / 8 + i];
    pos_ += whole * 8;
    const int rest = static_cast<int>(nbits % 8);
    if (rest) (*out)[whole] = static_cast<uint8_t>(read(rest) << (8 - rest));
    return;
  }
  size_t i = 0;
  for (; i + 8 <= nbits; i += 8) (*out)[i / 8] = static_cast<uint8_t>(read(8));
  const int rest = static_cast<int>(nbits - i);
  if (rest) (*out)[i / 8] = static_cast<uint8_t>(read(rest) << (8 - rest));
}

int bitsForValues(uint64_t values) {
  int b = 1;
  while (b < 64 && (uint64_t{1} << b) < values) ++b;
  return b;
}

}  // namespace hrov_comms
