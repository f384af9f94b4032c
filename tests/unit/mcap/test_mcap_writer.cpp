// The frame of an MCAP file as the specification lays it out
// (tools/mcap/mcap_writer.hpp): magic at both ends, the footer pointing at
// the summary and the summary offsets, the CRCs of the data and the summary.
#include "tools/mcap/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace barsim::mcap {
namespace {

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
T read(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  T value{};
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

std::uint32_t crc(const std::vector<std::uint8_t>& bytes, std::size_t from, std::size_t to) {
  return static_cast<std::uint32_t>(crc32(0, bytes.data() + from, static_cast<uInt>(to - from)));
}

/// A small file of 20 messages in chunks of 64 bytes: its footer, summary and CRCs.
void check_the_frame(Compression compression) {
  // A file of this process's own: ctest runs each test in a process of its own, side by side.
  const auto path =
      std::filesystem::temp_directory_path() / ("barsim_test_mcap_writer_" + std::to_string(::getpid()) + "_" +
                                                std::to_string(static_cast<int>(compression)) + ".mcap");
  {
    McapWriter w(path, McapWriter::Options{"ros2", "test", compression, 64});
    const std::uint16_t schema = w.add_schema("pkg/msg/T", "ros2msg", "float64 x\n");
    const std::uint16_t channel = w.add_channel(schema, "/x", "cdr");
    const std::uint8_t data[] = {0, 1, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8};
    for (std::uint64_t k = 0; k < 20; ++k) w.write_message(channel, k * 10, k * 10, data);
    w.add_metadata("m", {{"key", "value"}});
    w.close();
    EXPECT_EQ(w.message_count(), 20U);
    EXPECT_GT(w.chunk_count(), 1U);  // 64 bytes a chunk: a few messages each
  }
  const std::vector<std::uint8_t> bytes = file_bytes(path);
  const std::uint8_t magic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(bytes.size(), 64U);
  EXPECT_EQ(std::memcmp(bytes.data(), magic, 8), 0);
  EXPECT_EQ(std::memcmp(bytes.data() + bytes.size() - 8, magic, 8), 0);
  const std::size_t footer = bytes.size() - 8 - (1 + 8 + 20);
  ASSERT_EQ(bytes[footer], 0x02);
  const auto summary_start = read<std::uint64_t>(bytes, footer + 9);
  const auto summary_offset_start = read<std::uint64_t>(bytes, footer + 17);
  EXPECT_EQ(bytes[summary_start], 0x03);         // the summary starts with its schemas
  EXPECT_EQ(bytes[summary_offset_start], 0x0E);  // then come the summary offsets
  EXPECT_EQ(read<std::uint32_t>(bytes, footer + 25), crc(bytes, summary_start, footer + 25));
  // The Data End record (opcode, length 4, CRC) ends the data section, just before the summary.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(bytes[data_end], 0x0F);
  EXPECT_EQ(read<std::uint32_t>(bytes, data_end + 9), crc(bytes, 0, data_end));
  std::filesystem::remove(path);
}

TEST(McapWriter, AnUncompressedFileHasItsFrameAndCrcs) { check_the_frame(Compression::kNone); }

TEST(McapWriter, AZstdFileHasItsFrameAndCrcs) {
  if (best_compression() != Compression::kZstd) GTEST_SKIP() << "this build has no zstd (libzstd-dev)";
  check_the_frame(Compression::kZstd);
}

}  // namespace
}  // namespace barsim::mcap
