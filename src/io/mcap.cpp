#include "slung/io/mcap.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace slung::io::mcap {

namespace {

// Record opcodes (the specification's "Records" section).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Little-endian serialisation of the specification's field types.
struct Bytes {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  template <class T>
  void le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u16(std::uint16_t v) { le(v); }
  void u32(std::uint32_t v) { le(v); }
  void u64(std::uint64_t v) { le(v); }
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  }
  void str(std::string_view s) {  // String: uint32 length, UTF-8 bytes
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void string_map(const std::map<std::string, std::string>& m) {  // Map<string, string>
    Bytes e;
    for (const auto& [k, v] : m) {
      e.str(k);
      e.str(v);
    }
    u32(static_cast<std::uint32_t>(e.b.size()));
    raw(e.b.data(), e.b.size());
  }
  void id_map(const std::map<std::uint16_t, std::uint64_t>& m) {  // Map<uint16, uint64>
    u32(static_cast<std::uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) {
      u16(k);
      u64(v);
    }
  }
  std::size_t size() const { return b.size(); }
};

// <opcode><uint64 content length><content>
std::vector<std::uint8_t> record(Op op, const Bytes& content) {
  Bytes r;
  r.b.reserve(content.size() + 9);
  r.u8(op);
  r.u64(content.size());
  r.raw(content.b.data(), content.size());
  return std::move(r.b);
}

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
  // zlib's CRC-32 (the ISO-HDLC polynomial the specification uses), in blocks below 4 GiB.
  while (n > 0) {
    const auto k = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, k));
    p += k;
    n -= k;
  }
  return crc;
}

}  // namespace

std::optional<Compression> parse_compression(std::string_view name) {
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  if (name == "none") return Compression::kNone;
  return std::nullopt;
}

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "";
}

Writer::Writer(Sink sink, WriterOptions opt) : sink_(std::move(sink)), opt_(std::move(opt)) {
  if (opt_.compression == Compression::kZstd) {
    zstd_ = ZSTD_createCCtx();
    if (!zstd_) throw std::runtime_error("mcap: cannot create a zstd context");
  }
  // A sink that fails already at the header (a full disk) throws from here, where the
  // destructor will not run: the zstd context goes first.
  try {
    chunk_.reserve(opt_.chunk_size + (64 << 10));
    emit(kMagic, sizeof kMagic);
    Bytes h;
    h.str(opt_.profile);
    h.str(opt_.library);
    emit(record(kHeader, h));
  } catch (...) {
    if (zstd_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
    zstd_ = nullptr;
    throw;
  }
}

Writer::~Writer() {
  if (zstd_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void Writer::emit(const std::uint8_t* data, std::size_t n) {
  if (crc_on_) data_crc_ = crc32_update(data_crc_, data, n);
  sink_(data, n);
  offset_ += n;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 std::string_view data) {
  if (schema_records_.size() >= 0xFFFF) throw std::length_error("mcap: too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes s;
  s.u16(id);
  s.str(name);
  s.str(encoding);
  s.str(data);  // uint32 length-prefixed bytes
  schema_records_.push_back(record(kSchema, s));
  flush_chunk();
  emit(schema_records_.back());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (channel_records_.size() >= 0xFFFF) throw std::length_error("mcap: too many channels");
  if (schema_id > schema_records_.size()) throw std::invalid_argument("mcap: no such schema");
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Bytes c;
  c.u16(id);
  c.u16(schema_id);
  c.str(topic);
  c.str(message_encoding);
  c.string_map(metadata);
  channel_records_.push_back(record(kChannel, c));
  sequence_.push_back(0);
  channel_counts_.push_back(0);
  flush_chunk();
  emit(channel_records_.back());
  return id;
}

void Writer::write_message(std::uint16_t channel, std::uint64_t log_time,
                           std::uint64_t publish_time, const std::uint8_t* data, std::size_t n) {
  if (channel == 0 || channel > channel_records_.size())
    throw std::invalid_argument("mcap: no such channel");
  const std::size_t at = chunk_.size();
  // Message record, straight into the chunk buffer.
  const std::uint64_t len = 2 + 4 + 8 + 8 + n;
  chunk_.push_back(kMessage);
  const auto put = [this](auto v) {
    for (std::size_t i = 0; i < sizeof(v); ++i)
      chunk_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put(len);
  put(channel);
  put(sequence_[channel - 1u]++);
  put(log_time);
  put(publish_time);
  chunk_.insert(chunk_.end(), data, data + n);
  chunk_index_[channel].emplace_back(log_time, at);
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time;
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (message_count_ == 0) start_time_ = end_time_ = log_time;
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel - 1u];
  if (chunk_.size() >= opt_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  const std::uint32_t crc = crc32_update(0, chunk_.data(), chunk_.size());
  const std::uint8_t* payload = chunk_.data();
  std::size_t payload_size = chunk_.size();
  if (opt_.compression == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t r =
        ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                          chunk_.data(), chunk_.size(), opt_.zstd_level);
    if (ZSTD_isError(r))
      throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(r));
    payload = compressed_.data();
    payload_size = r;
  } else if (opt_.compression == Compression::kLz4) {
    // The LZ4 frame format, as the registry's "lz4" names it.
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = chunk_.size();
    compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), &prefs));
    const std::size_t r = LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(),
                                             chunk_.size(), &prefs);
    if (LZ4F_isError(r))
      throw std::runtime_error(std::string("mcap: lz4: ") + LZ4F_getErrorName(r));
    payload = compressed_.data();
    payload_size = r;
  }
  Bytes c;
  c.b.reserve(payload_size + 64);
  c.u64(chunk_has_messages_ ? chunk_start_ : 0);
  c.u64(chunk_has_messages_ ? chunk_end_ : 0);
  c.u64(chunk_.size());
  c.u32(crc);
  c.str(compression_name(opt_.compression));
  c.u64(payload_size);
  c.raw(payload, payload_size);
  ChunkIndex ci{};
  ci.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  ci.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  ci.offset = offset_;
  ci.compressed_size = payload_size;
  ci.uncompressed_size = chunk_.size();
  const std::vector<std::uint8_t> rec = record(kChunk, c);
  ci.length = rec.size();
  emit(rec);
  // Message indexes, one per channel with messages in the chunk (channel id order).
  const std::uint64_t index_start = offset_;
  for (const auto& [ch, entries] : chunk_index_) {
    Bytes m;
    m.u16(ch);
    m.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.u64(t);
      m.u64(off);
    }
    ci.index_offsets[ch] = offset_;
    emit(record(kMessageIndex, m));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::add_attachment(const std::string& name, const std::string& media_type,
                            std::string_view data, std::uint64_t log_time,
                            std::uint64_t create_time) {
  flush_chunk();
  Bytes a;
  a.u64(log_time);
  a.u64(create_time);
  a.str(name);
  a.str(media_type);
  a.u64(data.size());
  a.raw(data.data(), data.size());
  // crc: of the preceding fields of the record.
  a.u32(crc32_update(0, a.b.data(), a.size()));
  const std::vector<std::uint8_t> rec = record(kAttachment, a);
  attachments_.push_back(
      {offset_, rec.size(), log_time, create_time, data.size(), name, media_type});
  emit(rec);
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& kv) {
  flush_chunk();
  Bytes m;
  m.str(name);
  m.string_map(kv);
  const std::vector<std::uint8_t> rec = record(kMetadata, m);
  metadata_.push_back({offset_, rec.size(), name});
  emit(rec);
}

void Writer::finish() {
  if (finished_) return;
  flush_chunk();
  // Data end: the CRC of every byte from the start of the file up to this record.
  crc_on_ = false;
  Bytes de;
  de.u32(data_crc_);
  emit(record(kDataEnd, de));

  // Summary: groups by opcode, each noted by a summary offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  const auto out = [&](const std::vector<std::uint8_t>& r) {
    summary_crc = crc32_update(summary_crc, r.data(), r.size());
    emit(r);
  };
  std::vector<std::pair<Op, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](Op op, auto&& write_all) {
    const std::uint64_t start = offset_;
    write_all();
    if (offset_ > start) groups.push_back({op, {start, offset_ - start}});
  };
  group(kSchema, [&] {
    for (const auto& r : schema_records_) out(r);
  });
  group(kChannel, [&] {
    for (const auto& r : channel_records_) out(r);
  });
  group(kStatistics, [&] {
    Bytes s;
    s.u64(message_count_);
    s.u16(static_cast<std::uint16_t>(schema_records_.size()));
    s.u32(static_cast<std::uint32_t>(channel_records_.size()));
    s.u32(static_cast<std::uint32_t>(attachments_.size()));
    s.u32(static_cast<std::uint32_t>(metadata_.size()));
    s.u32(static_cast<std::uint32_t>(chunks_.size()));
    s.u64(start_time_);
    s.u64(end_time_);
    std::map<std::uint16_t, std::uint64_t> counts;
    for (std::size_t i = 0; i < channel_counts_.size(); ++i)
      counts[static_cast<std::uint16_t>(i + 1)] = channel_counts_[i];
    s.id_map(counts);
    out(record(kStatistics, s));
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunks_) {
      Bytes c;
      c.u64(ci.start_time);
      c.u64(ci.end_time);
      c.u64(ci.offset);
      c.u64(ci.length);
      c.id_map(ci.index_offsets);
      c.u64(ci.index_length);
      c.str(compression_name(opt_.compression));
      c.u64(ci.compressed_size);
      c.u64(ci.uncompressed_size);
      out(record(kChunkIndex, c));
    }
  });
  group(kAttachmentIndex, [&] {
    for (const AttachmentIndex& a : attachments_) {
      Bytes c;
      c.u64(a.offset);
      c.u64(a.length);
      c.u64(a.log_time);
      c.u64(a.create_time);
      c.u64(a.data_size);
      c.str(a.name);
      c.str(a.media_type);
      out(record(kAttachmentIndex, c));
    }
  });
  group(kMetadataIndex, [&] {
    for (const MetadataIndex& m : metadata_) {
      Bytes c;
      c.u64(m.offset);
      c.u64(m.length);
      c.str(m.name);
      out(record(kMetadataIndex, c));
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, range] : groups) {
    Bytes so;
    so.u8(op);
    so.u64(range.first);
    so.u64(range.second);
    out(record(kSummaryOffset, so));
  }
  // Footer: its CRC covers the summary, the summary offsets and the footer up to this field.
  Bytes f;
  f.u8(kFooter);
  f.u64(8 + 8 + 4);
  f.u64(summary_start);
  f.u64(summary_offset_start);
  summary_crc = crc32_update(summary_crc, f.b.data(), f.size());
  f.u32(summary_crc);
  emit(f.b);
  emit(kMagic, sizeof kMagic);
  finished_ = true;
}

}  // namespace slung::io::mcap
