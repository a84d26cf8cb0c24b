// rolldem-hash64: the 64-bit checksum of checkpoints (app/run_checkpoint.hpp), of series.csv up
// to a checkpoint's row, and of packs' "# checksum" line (scene/pack_io.hpp). Written here, no
// dependency: the bytes are taken as little-endian 64-bit words w_0 .. w_{m-1} (the last one
// padded with zero bytes), and
//
//   h_0 = 0x9e3779b97f4a7c15,  h_{k+1} = mix(h_k ^ w_k),  hash = mix(h_m ^ mix(byte count))
//
// with mix the splitmix64 finaliser (x ^= x >> 30; x *= 0xbf58476d1ce4e5b9; x ^= x >> 27;
// x *= 0x94d049bb133111eb; x ^= x >> 31). Why this one: mix is a bijection of 64-bit words, so
// any change confined to one aligned 8-byte word (every flipped bit, every changed byte) changes
// the hash with certainty, and a change of the length changes the final mix; other damage goes
// unnoticed with probability about 2^-64, the most a 64-bit check can offer. It takes 8 bytes
// per step, a few times faster than FNV-1a's one byte (docs/results.md), and it is not meant to
// resist deliberate forgery (nothing here needs that).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace rolldem {

class Hash64 {
public:
  static constexpr std::uint64_t mix(std::uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ull;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }

  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    length_ += n;
    while (fill_ != 0 && n > 0) { // complete a word begun by an earlier call
      word_ |= std::uint64_t(*p++) << (8 * fill_);
      --n;
      if (++fill_ == 8)
        absorb();
    }
    for (; n >= 8; n -= 8, p += 8) {
      std::uint64_t w = 0;
      for (int b = 7; b >= 0; --b) // little-endian on every machine; compilers make it one load
        w = (w << 8) | p[b];
      h_ = mix(h_ ^ w);
    }
    for (; n > 0; --n)
      word_ |= std::uint64_t(*p++) << (8 * fill_++);
  }
  void add(const std::string& s) { add(s.data(), s.size()); }

  //! The hash of everything added so far (more may be added after).
  std::uint64_t value() const {
    std::uint64_t h = h_;
    if (fill_ != 0)
      h = mix(h ^ word_);
    return mix(h ^ mix(length_));
  }
  std::uint64_t length() const { return length_; }

  //! value() as 16 lower-case hex digits.
  std::string hex() const { return to_hex(value()); }
  static std::string to_hex(std::uint64_t v) {
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(v));
    return s;
  }

private:
  void absorb() {
    h_ = mix(h_ ^ word_);
    word_ = 0;
    fill_ = 0;
  }

  std::uint64_t h_ = 0x9e3779b97f4a7c15ull;
  std::uint64_t word_ = 0; // the word being filled ...
  unsigned fill_ = 0;      // ... and its bytes so far
  std::uint64_t length_ = 0;
};

inline std::uint64_t hash64(const void* data, std::size_t n) {
  Hash64 h;
  h.add(data, n);
  return h.value();
}
inline std::uint64_t hash64(const std::string& s) {
  return hash64(s.data(), s.size());
}

} // namespace rolldem
