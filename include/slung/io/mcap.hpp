// A small MCAP writer (https://mcap.dev/spec, major version 0): header, schemas and channels,
// messages in chunks (zstd, lz4 frame or no compression) each followed by its message indexes,
// attachments, metadata, data end with the data section's CRC-32, and a summary section
// (schemas, channels, statistics, chunk, attachment and metadata indexes) with summary
// offsets, footer and magic. Written from the specification; tested against the npm reader
// @mcap/core (tests/mcap). Times are uint64 nanoseconds (slung: simulation time).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slung::io::mcap {

enum class Compression { kNone, kZstd, kLz4 };
// "zstd", "lz4" or "none"; nullopt for anything else.
std::optional<Compression> parse_compression(std::string_view name);
// The name in a chunk record: "zstd", "lz4" or "".
const char* compression_name(Compression c);

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::size_t chunk_size = 1 << 20;  // bytes of uncompressed records per chunk (about)
  int zstd_level = 3;
  std::string profile;  // header profile ("ros2" for ROS 2 messages)
  std::string library;  // header library ("slung 0.1.0")
};

// Receives the file's bytes in order; throws to abort (a failed write).
using Sink = std::function<void(const std::uint8_t* data, std::size_t n)>;

class Writer {
 public:
  // Writes the magic and the header at once.
  Writer(Sink sink, WriterOptions opt);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Schema and channel records go in the data section at once (and again in the summary).
  // Ids count from 1.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  // A message on a channel; sequence numbers count per channel from 0. Messages should come
  // in log time order (the chunk and file time ranges take the min and max either way).
  void write_message(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time,
                     const std::uint8_t* data, std::size_t n);
  void write_message(std::uint16_t channel, std::uint64_t log_time, std::string_view data) {
    write_message(channel, log_time, log_time, reinterpret_cast<const std::uint8_t*>(data.data()),
                  data.size());
  }
  // Attachment and metadata records (outside chunks: the open chunk is closed first).
  void add_attachment(const std::string& name, const std::string& media_type, std::string_view data,
                      std::uint64_t log_time = 0, std::uint64_t create_time = 0);
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& kv);
  // Closes the last chunk, writes data end, the summary, the footer and the magic.
  void finish();

  std::uint64_t bytes_written() const { return offset_; }
  std::uint64_t message_count() const { return message_count_; }
  std::size_t channel_count() const { return channel_records_.size(); }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, compressed_size, uncompressed_size;
  };
  struct AttachmentIndex {
    std::uint64_t offset, length, log_time, create_time, data_size;
    std::string name, media_type;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  void emit(const std::uint8_t* data, std::size_t n);  // to the sink, with offset and CRC
  void emit(const std::vector<std::uint8_t>& b) { emit(b.data(), b.size()); }
  void flush_chunk();

  Sink sink_;
  WriterOptions opt_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool crc_on_ = true;  // the data section's CRC accumulates up to data end
  bool finished_ = false;

  std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;
  std::vector<std::uint32_t> sequence_;  // per channel id - 1
  std::vector<std::uint64_t> channel_counts_;

  std::vector<std::uint8_t> chunk_;  // uncompressed records of the open chunk
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::uint8_t> compressed_;

  std::vector<ChunkIndex> chunks_;
  std::vector<AttachmentIndex> attachments_;
  std::vector<MetadataIndex> metadata_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  void* zstd_ = nullptr;  // ZSTD_CCtx, reused across chunks
};

}  // namespace slung::io::mcap
