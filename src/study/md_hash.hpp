#pragma once
// The Merkle-Damgard frame shared by SHA-1 and SHA-256 (FIPS 180-4 §5.1.1, §6): 64-byte
// blocks, big-endian words, the padding 0x80 0... and the 64-bit message length in bits,
// the digest as lower-case hex of the state words. `Compress` mixes one block into the
// state: static void compress(std::array<std::uint32_t, N>&, const unsigned char* block).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace quadmc::detail {

template <class Compress, std::size_t N>
class MdHash {
 public:
  explicit MdHash(const std::array<std::uint32_t, N>& iv) : h_(iv) {}
  void update(const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      block_[used_++] = p[i];
      if (used_ == 64) {
        Compress::compress(h_, block_);
        used_ = 0;
      }
    }
    bytes_ += n;
  }
  std::string hex() {
    const std::uint64_t bits = bytes_ * 8;
    const unsigned char one = 0x80, zero = 0;
    update(&one, 1);
    while (used_ != 56) update(&zero, 1);
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
    update(len, 8);
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (std::uint32_t w : h_)
      for (int s = 28; s >= 0; s -= 4) out += digits[(w >> s) & 0xf];
    return out;
  }

 private:
  std::array<std::uint32_t, N> h_;
  unsigned char block_[64]{};
  std::size_t used_{0};
  std::uint64_t bytes_{0};
};

/// Big-endian 32-bit word i of a block.
inline std::uint32_t be_word(const unsigned char* b, int i) {
  return static_cast<std::uint32_t>(b[4 * i]) << 24 |
         static_cast<std::uint32_t>(b[4 * i + 1]) << 16 |
         static_cast<std::uint32_t>(b[4 * i + 2]) << 8 | b[4 * i + 3];
}

}  // namespace quadmc::detail
