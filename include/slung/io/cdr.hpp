// Plain CDR, little endian, as ROS 2 serialises messages (encapsulation CDR_LE: 00 01 00 00):
// each primitive aligned to its own size, counted from the end of the 4-byte encapsulation
// header; a string is a uint32 length that counts its terminating NUL, the bytes, the NUL.
#pragma once

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace slung::io::cdr {

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : b_(out) {
    b_.resize(4);
    b_[0] = 0x00;
    b_[1] = 0x01;  // CDR_LE
    b_[2] = b_[3] = 0x00;
  }
  void i32(std::int32_t v) { prim(v); }
  void u32(std::uint32_t v) { prim(v); }
  void f64(double v) { prim(v); }
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
  }

 private:
  template <class T>
  void prim(T v) {
    while ((b_.size() - 4) % sizeof(T) != 0) b_.push_back(0);
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // little-endian hosts only (x86-64, aarch64)
    b_.insert(b_.end(), raw, raw + sizeof(T));
  }
  std::vector<std::uint8_t>& b_;
};

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "cdr::Writer writes host byte order");

}  // namespace slung::io::cdr
