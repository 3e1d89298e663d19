#pragma once
// A fixed-capacity text line for the example programs: integers, hex and three-decimal
// floats formatted with integer and single-precision arithmetic only, so the text is the
// same on every platform and no C library formatter (newlib's pulls in the heap) is needed.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace beckon::example {

/// The bits of a float (for exact comparison in traces).
inline std::uint32_t FloatBits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// Builds one line; text beyond the capacity is cut, never overflows.
class TextLine {
 public:
  TextLine& Text(const char* s) {
    while (*s != '\0') Put(*s++);
    return *this;
  }
  TextLine& Unsigned(std::uint64_t v) {
    char digits[20];
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10U);
      v /= 10U;
    } while (v != 0U);
    while (n > 0U) Put(digits[--n]);
    return *this;
  }
  /// With an explicit sign for non-zero values: +1, -1, 0.
  TextLine& Signed(int v) {
    if (v != 0) Put(v < 0 ? '-' : '+');
    return Unsigned(static_cast<std::uint32_t>(v < 0 ? -v : v));
  }
  TextLine& Hex(std::uint32_t v) {
    static constexpr char kDigits[] = "0123456789abcdef";
    for (int shift = 28; shift >= 0; shift -= 4) Put(kDigits[(v >> static_cast<unsigned>(shift)) & 0xFU]);
    return *this;
  }
  /// Three decimals, rounded half away from zero.
  TextLine& Fixed3(float v) {
    if (!std::isfinite(v)) return Text("nan");
    if (v < 0.0F) Put('-');
    const float scaled = std::fabs(v) * 1000.0F + 0.5F;
    if (scaled >= 4.0e9F) return Text("big");
    const auto milli = static_cast<std::uint32_t>(scaled);
    Unsigned(milli / 1000U);
    Put('.');
    Put(static_cast<char>('0' + milli / 100U % 10U));
    Put(static_cast<char>('0' + milli / 10U % 10U));
    Put(static_cast<char>('0' + milli % 10U));
    return *this;
  }
  /// Ends the line with '\n'; returns the text and its length.
  const char* Finish(std::size_t* length) {
    if (n_ == sizeof text_) --n_;
    text_[n_++] = '\n';
    *length = n_;
    return text_;
  }

 private:
  void Put(char c) {
    if (n_ < sizeof text_ - 1U) text_[n_++] = c;
  }
  char text_[200] = {};
  std::size_t n_ = 0;
};

}  // namespace beckon::example
