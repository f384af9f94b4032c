// A writer of MCAP files (https://mcap.dev/spec, major version 0): the
// leading magic, the Header, Schema and Channel records, the messages in
// chunks (zstd-compressed when the build has zstd, else not) each followed by its Message Index
// records, Metadata records, Data End, a summary section (Schema, Channel,
// Statistics, Chunk Index and Metadata Index records, grouped by opcode),
// its Summary Offset records, the Footer and the trailing magic. Every CRC
// the format has is computed (zlib's crc32), so readers can validate them.
// No equation.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace barsim::mcap {

enum class Compression { kNone, kZstd };
/// kZstd when the build has zstd (Debian: libzstd-dev), else kNone.
Compression best_compression();
/// The Chunk record's name of it: "zstd", or "" (uncompressed).
std::string_view compression_name(Compression compression);

/// Nanoseconds since an epoch the file's user understands (here: the run's start).
using Timestamp = std::uint64_t;
using Metadata = std::map<std::string, std::string>;

class McapWriter {
 public:
  struct Options {
    std::string profile;  ///< e.g. "ros2" (the well-known profile of ROS 2 files)
    std::string library;  ///< the writer's name and version, for people debugging a file
    Compression compression = best_compression();
    std::size_t chunk_size = std::size_t{1} << 20;  ///< [bytes] of uncompressed records before a chunk is written
    int zstd_level = 6;
  };

  /// Creates (truncates) the file and writes the magic and the Header;
  /// throws std::runtime_error naming the file when it cannot, and
  /// std::invalid_argument for zstd in a build without it.
  McapWriter(const std::filesystem::path& path, Options options);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// A schema (e.g. name "geometry_msgs/msg/PoseStamped", encoding "ros2msg"); its id, from 1.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel of messages of schema_id on topic; its id, from 0.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const Metadata& metadata = {});
  /// A message; its sequence number counts the channel's messages from 0.
  void write_message(std::uint16_t channel_id, Timestamp log_time, Timestamp publish_time,
                     std::span<const std::uint8_t> data);
  /// A Metadata record, written after the last chunk.
  void add_metadata(std::string name, Metadata metadata);
  /// Writes the last chunk, the metadata, the summary and the footer, and
  /// closes the file; throws std::runtime_error naming the file on an I/O
  /// error. The destructor closes a writer not closed, ignoring errors.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t chunk_count() const { return chunk_indexes_.size(); }

 private:
  struct MessageIndex {
    std::vector<std::pair<Timestamp, std::uint64_t>> entries;  ///< log time, offset in the chunk's records
  };
  void flush_chunk();
  /// The chunk's records as the file holds them: compressed_, or chunk_ itself.
  const std::vector<std::uint8_t>& compressed_records();
  void write_data(const std::uint8_t* data, std::size_t size);
  void write_record(std::uint8_t opcode, const std::vector<std::uint8_t>& content);
  void write_summary();

  std::filesystem::path path_;
  Options options_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> file_buffer_;
  std::uint64_t offset_ = 0;  ///< bytes written so far
  std::uint32_t crc_ = 0;     ///< of every byte written since the last reset (the data section, then the summary)

  std::vector<std::vector<std::uint8_t>> schema_records_;   ///< contents, by id - 1
  std::vector<std::vector<std::uint8_t>> channel_records_;  ///< contents, by id
  std::vector<std::uint32_t> sequence_;                     ///< the next sequence number, by channel
  std::vector<std::uint64_t> channel_message_counts_;
  std::vector<std::pair<std::string, Metadata>> metadata_;
  std::size_t metadata_count_ = 0;
  std::vector<std::uint8_t> summary_metadata_indexes_;  ///< the Metadata Index records, once written

  std::vector<std::uint8_t> chunk_;  ///< the current chunk's uncompressed records
  std::map<std::uint16_t, MessageIndex> chunk_message_index_;
  Timestamp chunk_start_ = 0, chunk_end_ = 0;
  std::vector<std::uint8_t> compressed_;                  ///< reused between chunks
  std::vector<std::vector<std::uint8_t>> chunk_indexes_;  ///< Chunk Index contents

  std::uint64_t message_count_ = 0;
  Timestamp start_ = 0, end_ = 0;
  bool closed_ = false;
};

}  // namespace barsim::mcap
