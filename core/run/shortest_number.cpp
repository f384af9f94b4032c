// fmt's "{}" of a double from Dragonbox's digits (fmt::detail's to_decimal,
// the routine fmt itself calls), written directly: no equation.

#include "core/run/shortest_number.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>

namespace barsim {
namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr std::uint64_t kPowersOf10[20] = {1ULL,
                                           10ULL,
                                           100ULL,
                                           1000ULL,
                                           10000ULL,
                                           100000ULL,
                                           1000000ULL,
                                           10000000ULL,
                                           100000000ULL,
                                           1000000000ULL,
                                           10000000000ULL,
                                           100000000000ULL,
                                           1000000000000ULL,
                                           10000000000000ULL,
                                           100000000000000ULL,
                                           1000000000000000ULL,
                                           10000000000000000ULL,
                                           100000000000000000ULL,
                                           1000000000000000000ULL,
                                           10000000000000000000ULL};

/// How many decimal digits d has (1 for 0).
int digit_count(std::uint64_t d) {
  const int guess = (static_cast<int>(std::bit_width(d)) * 1233) >> 12;  // log10(2) ~ 1233 / 4096
  return std::max(1, guess + (d >= kPowersOf10[guess] ? 1 : 0));
}

/// Writes v < 10^8 as exactly 8 digits at p: four independent pairs.
void write_8_digits(char* p, std::uint32_t v) {
  const std::uint32_t high = v / 10000, low = v % 10000;
  std::memcpy(p, kPairs + 2 * (high / 100), 2);
  std::memcpy(p + 2, kPairs + 2 * (high % 100), 2);
  std::memcpy(p + 4, kPairs + 2 * (low / 100), 2);
  std::memcpy(p + 6, kPairs + 2 * (low % 100), 2);
}

/// Writes the n digits of d so that they end at end: the low ones eight at a
/// time, the first at most eight in pairs.
void write_digits(char* end, std::uint64_t d, int n) {
  for (; n > 8; n -= 8) {
    end -= 8;
    write_8_digits(end, static_cast<std::uint32_t>(d % 100000000));
    d /= 100000000;
  }
  for (; n >= 2; n -= 2) {
    end -= 2;
    std::memcpy(end, kPairs + 2 * (d % 100), 2);
    d /= 100;
  }
  if (n == 1) end[-1] = static_cast<char>('0' + d);
}

/// Writes d's n digits at p with a '.' after the first `whole` of them (0 < whole < n); returns their end.
char* write_pointed(char* p, std::uint64_t d, int n, int whole) {
  write_digits(p + 1 + n, d, n);  // one to the right, then the whole part back over the gap
  for (int k = 0; k < whole; ++k) p[k] = p[k + 1];
  p[whole] = '.';
  return p + 1 + n;
}

}  // namespace

void append_shortest(fmt::memory_buffer& out, double value) {
  constexpr std::uint64_t kExponentBits = 0x7FF0000000000000ULL;
  if ((std::bit_cast<std::uint64_t>(value) & kExponentBits) == kExponentBits) {  // inf, nan: fmt's own words
    fmt::format_to(std::back_inserter(out), "{}", value);
    return;
  }
  constexpr std::size_t kLongest = 32;  // -d.dddddddddddddddde-XXX, or -0.0000ddddddddddddddddd
  const std::size_t start = out.size();
  out.resize(start + kLongest);
  char* p = out.data() + start;
  if (std::signbit(value)) {
    *p++ = '-';
    value = -value;
  }
  const fmt::detail::dragonbox::decimal_fp<double> dec = fmt::detail::dragonbox::to_decimal(value);
  const int n = digit_count(dec.significand);
  const int output_exp = dec.exponent + n - 1;  // of the first digit
  if (output_exp < -4 || output_exp >= 16) {
    // d[.ddd]e+XX, at least two digits of exponent
    if (n == 1) {
      *p++ = static_cast<char>('0' + dec.significand);
    } else {
      p = write_pointed(p, dec.significand, n, 1);
    }
    *p++ = 'e';
    *p++ = output_exp < 0 ? '-' : '+';
    const int e = output_exp < 0 ? -output_exp : output_exp;
    const int e_digits = e >= 100 ? 3 : 2;
    p += e_digits;
    write_digits(p, static_cast<std::uint64_t>(e), e_digits);
  } else if (dec.exponent >= 0) {
    // 1234e2: 123400
    p += n;
    write_digits(p, dec.significand, n);
    for (int k = 0; k < dec.exponent; ++k) *p++ = '0';
  } else if (n + dec.exponent > 0) {
    // 1234e-2: 12.34
    p = write_pointed(p, dec.significand, n, n + dec.exponent);
  } else {
    // 1234e-6: 0.001234
    *p++ = '0';
    *p++ = '.';
    for (int k = 0; k < -(n + dec.exponent); ++k) *p++ = '0';
    p += n;
    write_digits(p, dec.significand, n);
  }
  out.resize(static_cast<std::size_t>(p - out.data()));
}

}  // namespace barsim
