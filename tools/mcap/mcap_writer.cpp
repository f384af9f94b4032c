// The records of an MCAP file as https://mcap.dev/spec lays them out:
// little-endian integers, strings and byte arrays with a uint32 length,
// maps with a uint32 byte length. No equation.

#include "tools/mcap/mcap_writer.hpp"

#include <fmt/format.h>
#include <zlib.h>
#if BARSIM_MCAP_ZSTD
#include <zstd.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <tuple>

namespace barsim::mcap {
namespace {

constexpr std::uint8_t kMagic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::size_t kFileBuffer = std::size_t{1} << 20;

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void put(Bytes& out, T value) {
  for (std::size_t k = 0; k < sizeof(T); ++k) out.push_back(static_cast<std::uint8_t>(value >> (8 * k)));
}

void put_string(Bytes& out, std::string_view s) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}

/// A Map<string, string>: its byte length, then each key and value.
void put_map(Bytes& out, const Metadata& map) {
  Bytes entries;
  for (const auto& [key, value] : map) {
    put_string(entries, key);
    put_string(entries, value);
  }
  put<std::uint32_t>(out, static_cast<std::uint32_t>(entries.size()));
  out.insert(out.end(), entries.begin(), entries.end());
}

/// A record's opcode and uint64 length, in front of its content.
void put_record_prefix(Bytes& out, std::uint8_t opcode, std::uint64_t length) {
  out.push_back(opcode);
  put<std::uint64_t>(out, length);
}

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0) {
  // zlib's crc32 takes a uInt length: feed it in pieces below 4 GiB.
  while (size > 0) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(size, std::size_t{1} << 30));
    crc = static_cast<std::uint32_t>(crc32(crc, data, piece));
    data += piece;
    size -= piece;
  }
  return crc;
}

}  // namespace

Compression best_compression() { return BARSIM_MCAP_ZSTD ? Compression::kZstd : Compression::kNone; }

std::string_view compression_name(Compression compression) { return compression == Compression::kZstd ? "zstd" : ""; }

McapWriter::McapWriter(const std::filesystem::path& path, Options options)
    : path_(path),
      options_(std::move(options)),
      file_(std::fopen(path.c_str(), "wb")),
      file_buffer_(std::make_unique_for_overwrite<char[]>(kFileBuffer)) {
  if (file_ == nullptr)
    throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), std::strerror(errno)));
  std::setvbuf(file_, file_buffer_.get(), _IOFBF, kFileBuffer);
  write_data(kMagic, sizeof kMagic);
  Bytes header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  write_record(kHeader, header);
  chunk_.reserve(options_.chunk_size + (std::size_t{1} << 16));
}

McapWriter::~McapWriter() {
  if (closed_) return;
  try {
    close();
  } catch (const std::exception&) {
    // a destructor cannot report it; close() does
  }
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes content;
  put<std::uint16_t>(content, id);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);  // uint32 length-prefixed bytes, as a string is
  write_record(kSchema, content);
  schema_records_.push_back(std::move(content));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding, const Metadata& metadata) {
  if (schema_id == 0 || schema_id > schema_records_.size()) {
    throw std::invalid_argument(fmt::format("MCAP channel {}: schema id {} is not one of the file's 1 to {}", topic,
                                            schema_id, schema_records_.size()));
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Bytes content;
  put<std::uint16_t>(content, id);
  put<std::uint16_t>(content, schema_id);
  put_string(content, topic);
  put_string(content, message_encoding);
  put_map(content, metadata);
  write_record(kChannel, content);
  channel_records_.push_back(std::move(content));
  sequence_.push_back(0);
  channel_message_counts_.push_back(0);
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, Timestamp log_time, Timestamp publish_time,
                               std::span<const std::uint8_t> data) {
  if (channel_id >= channel_records_.size()) {
    throw std::invalid_argument(fmt::format("MCAP message: channel {} was never added", channel_id));
  }
  if (chunk_message_index_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (message_count_ == 0) start_ = end_ = log_time;
  start_ = std::min(start_, log_time);
  end_ = std::max(end_, log_time);
  chunk_message_index_[channel_id].entries.emplace_back(log_time, chunk_.size());
  put_record_prefix(chunk_, kMessage, 2 + 4 + 8 + 8 + data.size());
  put<std::uint16_t>(chunk_, channel_id);
  put<std::uint32_t>(chunk_, sequence_[channel_id]++);
  put<std::uint64_t>(chunk_, log_time);
  put<std::uint64_t>(chunk_, publish_time);
  chunk_.insert(chunk_.end(), data.begin(), data.end());
  ++channel_message_counts_[channel_id];
  ++message_count_;
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::add_metadata(std::string name, Metadata metadata) {
  metadata_.emplace_back(std::move(name), std::move(metadata));
}

/// The Chunk record, then one Message Index record per channel in it, and
/// the Chunk Index that the summary will hold.
void McapWriter::flush_chunk() {
  if (chunk_message_index_.empty()) return;
  const std::uint32_t uncompressed_crc = crc32_of(chunk_.data(), chunk_.size());
  const std::string_view compression = compression_name(options_.compression);
  const Bytes* records = &compressed_records();
  Bytes head;
  put<std::uint64_t>(head, chunk_start_);
  put<std::uint64_t>(head, chunk_end_);
  put<std::uint64_t>(head, chunk_.size());
  put<std::uint32_t>(head, uncompressed_crc);
  put_string(head, compression);
  put<std::uint64_t>(head, records->size());
  const std::uint64_t chunk_start_offset = offset_;
  Bytes prefix;
  put_record_prefix(prefix, kChunk, head.size() + records->size());
  write_data(prefix.data(), prefix.size());
  write_data(head.data(), head.size());
  write_data(records->data(), records->size());
  const std::uint64_t chunk_length = offset_ - chunk_start_offset;

  Bytes index_offsets;  // Map<uint16, uint64>
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, index] : chunk_message_index_) {
    put<std::uint16_t>(index_offsets, channel);
    put<std::uint64_t>(index_offsets, offset_);
    Bytes content;
    put<std::uint16_t>(content, channel);
    put<std::uint32_t>(content, static_cast<std::uint32_t>(index.entries.size() * 16));
    for (const auto& [time, at] : index.entries) {
      put<std::uint64_t>(content, time);
      put<std::uint64_t>(content, at);
    }
    write_record(kMessageIndex, content);
  }
  Bytes chunk_index;
  put<std::uint64_t>(chunk_index, chunk_start_);
  put<std::uint64_t>(chunk_index, chunk_end_);
  put<std::uint64_t>(chunk_index, chunk_start_offset);
  put<std::uint64_t>(chunk_index, chunk_length);
  put<std::uint32_t>(chunk_index, static_cast<std::uint32_t>(index_offsets.size()));
  chunk_index.insert(chunk_index.end(), index_offsets.begin(), index_offsets.end());
  put<std::uint64_t>(chunk_index, offset_ - indexes_start);
  put_string(chunk_index, compression);
  put<std::uint64_t>(chunk_index, records->size());
  put<std::uint64_t>(chunk_index, chunk_.size());
  chunk_indexes_.push_back(std::move(chunk_index));
  chunk_.clear();
  chunk_message_index_.clear();
}

const std::vector<std::uint8_t>& McapWriter::compressed_records() {
#if BARSIM_MCAP_ZSTD
  if (options_.compression == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t size =
        ZSTD_compress(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(size) != 0) {
      throw std::runtime_error(fmt::format("{}: zstd failed on a chunk: {}", path_.string(), ZSTD_getErrorName(size)));
    }
    compressed_.resize(size);
    return compressed_;
  }
#endif
  return chunk_;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  Bytes metadata_indexes;
  for (const auto& [name, map] : metadata_) {
    const std::uint64_t at = offset_;
    Bytes content;
    put_string(content, name);
    put_map(content, map);
    write_record(kMetadata, content);
    put_record_prefix(metadata_indexes, kMetadataIndex, 8 + 8 + 4 + name.size());
    put<std::uint64_t>(metadata_indexes, at);
    put<std::uint64_t>(metadata_indexes, offset_ - at);
    put_string(metadata_indexes, name);
  }
  Bytes data_end;
  put<std::uint32_t>(data_end, crc_);  // of every byte before the Data End record
  write_record(kDataEnd, data_end);
  metadata_count_ = metadata_.size();
  metadata_.clear();
  summary_metadata_indexes_ = std::move(metadata_indexes);
  write_summary();
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const int error = errno;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(failed ? error : errno)));
  }
}

/// The summary section, grouped by opcode, its Summary Offset records, the
/// Footer (with the CRC of all of it) and the trailing magic.
void McapWriter::write_summary() {
  const std::uint64_t summary_start = offset_;
  crc_ = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;  // opcode, start, length
  const auto group = [&](std::uint8_t opcode, const auto& write) {
    const std::uint64_t start = offset_;
    write();
    if (offset_ > start) groups.emplace_back(opcode, start, offset_ - start);
  };
  group(kSchema, [&] {
    for (const Bytes& s : schema_records_) write_record(kSchema, s);
  });
  group(kChannel, [&] {
    for (const Bytes& c : channel_records_) write_record(kChannel, c);
  });
  group(kStatistics, [&] {
    Bytes stats;
    put<std::uint64_t>(stats, message_count_);
    put<std::uint16_t>(stats, static_cast<std::uint16_t>(schema_records_.size()));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(channel_records_.size()));
    put<std::uint32_t>(stats, 0);  // attachments
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(metadata_count_));
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put<std::uint64_t>(stats, start_);
    put<std::uint64_t>(stats, end_);
    put<std::uint32_t>(stats, static_cast<std::uint32_t>(channel_message_counts_.size() * 10));
    for (std::size_t c = 0; c < channel_message_counts_.size(); ++c) {
      put<std::uint16_t>(stats, static_cast<std::uint16_t>(c));
      put<std::uint64_t>(stats, channel_message_counts_[c]);
    }
    write_record(kStatistics, stats);
  });
  group(kChunkIndex, [&] {
    for (const Bytes& c : chunk_indexes_) write_record(kChunkIndex, c);
  });
  group(kMetadataIndex, [&] { write_data(summary_metadata_indexes_.data(), summary_metadata_indexes_.size()); });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [opcode, start, length] : groups) {
    Bytes offset;
    offset.push_back(opcode);
    put<std::uint64_t>(offset, start);
    put<std::uint64_t>(offset, length);
    write_record(kSummaryOffset, offset);
  }
  Bytes footer;
  put_record_prefix(footer, kFooter, 8 + 8 + 4);
  put<std::uint64_t>(footer, summary_start);
  put<std::uint64_t>(footer, summary_offset_start);
  write_data(footer.data(), footer.size());
  Bytes crc;
  put<std::uint32_t>(crc, crc_);  // from the summary's first byte through summary_offset_start
  write_data(crc.data(), crc.size());
  write_data(kMagic, sizeof kMagic);
}

void McapWriter::write_data(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
  crc_ = crc32_of(data, size, crc_);
  offset_ += size;
}

void McapWriter::write_record(std::uint8_t opcode, const Bytes& content) {
  Bytes prefix;
  put_record_prefix(prefix, opcode, content.size());
  write_data(prefix.data(), prefix.size());
  write_data(content.data(), content.size());
}

}  // namespace barsim::mcap
