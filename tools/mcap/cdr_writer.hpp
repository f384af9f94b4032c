// The CDR encoding of ROS 2 messages (rosbag2's and Foxglove's "cdr"
// message encoding): the 4-byte encapsulation header of plain CDR, little
// endian (00 01 00 00), then each field in order, aligned to its own size
// counted from the byte after the header (XCDR1); a string is its uint32
// length with the terminating NUL, its bytes and the NUL; a sequence its
// uint32 element count and its elements. No equation.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace barsim::mcap {

class CdrWriter {
 public:
  /// Starts a new message in the reused buffer.
  void begin() { bytes_.assign({0x00, 0x01, 0x00, 0x00}); }
  std::span<const std::uint8_t> bytes() const { return bytes_; }

  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void i32(std::int32_t v) { aligned(v); }
  void u32(std::uint32_t v) { aligned(v); }
  void i64(std::int64_t v) { aligned(v); }
  void f32(float v) { aligned(v); }
  void f64(double v) { aligned(v); }
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  /// The element count in front of a sequence's elements.
  void sequence(std::size_t count) { u32(static_cast<std::uint32_t>(count)); }

 private:
  static constexpr std::size_t kHeader = 4;
  template <typename T>
  void aligned(T v) {
    while ((bytes_.size() - kHeader) % sizeof(T) != 0) bytes_.push_back(0);
    const std::size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));  // x86-64 and aarch64 are little endian, as the header says
  }
  std::vector<std::uint8_t> bytes_;
};

static_assert(std::endian::native == std::endian::little, "CdrWriter writes the host's byte order, said little endian");

}  // namespace barsim::mcap
