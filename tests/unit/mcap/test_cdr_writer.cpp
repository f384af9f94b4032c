// The CDR of ROS 2 messages: the encapsulation header, then each field
// aligned to its size from the byte after the header (tools/mcap/cdr_writer.hpp).
#include "tools/mcap/cdr_writer.hpp"

#include <gtest/gtest.h>

namespace barsim::mcap {
namespace {

TEST(CdrWriter, AlignsEachFieldToItsSizeAfterTheHeader) {
  CdrWriter cdr;
  cdr.begin();
  cdr.u8(7);
  cdr.f64(1.0);  // 7 bytes of padding: offset 8 after the header
  cdr.string("ab");
  cdr.u32(5);                                           // after the string's 4 + 3 bytes at 16: offset 23, padded to 24
  const std::vector<std::uint8_t> expected{0, 1, 0, 0,  // little-endian plain CDR
                                           7, 0, 0, 0, 0,   0,   0,    0,     // u8, padding
                                           0, 0, 0, 0, 0,   0,   0xF0, 0x3F,  // 1.0
                                           3, 0, 0, 0, 'a', 'b', 0,    0,     // "ab" with its NUL, padding
                                           5, 0, 0, 0};
  const auto bytes = cdr.bytes();
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), expected);
}

TEST(CdrWriter, BeginStartsAnewMessage) {
  CdrWriter cdr;
  cdr.begin();
  cdr.i32(-1);
  cdr.begin();
  cdr.sequence(2);
  const auto bytes = cdr.bytes();
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), (std::vector<std::uint8_t>{0, 1, 0, 0, 2, 0, 0, 0}));
}

}  // namespace
}  // namespace barsim::mcap
