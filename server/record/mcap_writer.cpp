#include "mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace bopbop::record {

namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

// The record opcodes of the specification.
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

// `value` appended to `bytes` little-endian (the specification's fixed-width types).
template <class T>
void append_uint(std::string& bytes, T value) {
  char le[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) le[i] = static_cast<char>((value >> (8 * i)) & 0xFF);
  bytes.append(le, sizeof(T));
}

// Little-endian fields appended to a record's content (the specification's Serialization).
class Fields {
 public:
  template <class T>
  Fields& uint(T value) {
    append_uint(bytes_, value);
    return *this;
  }
  Fields& u8(std::uint8_t v) { return uint(v); }
  Fields& u16(std::uint16_t v) { return uint(v); }
  Fields& u32(std::uint32_t v) { return uint(v); }
  Fields& u64(std::uint64_t v) { return uint(v); }
  /// String and uint32 length-prefixed Bytes.
  Fields& text(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes_.append(s);
    return *this;
  }
  Fields& raw(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  /// Map<string, string>: its byte length, then each key and value.
  Fields& map(const std::vector<std::pair<std::string, std::string>>& entries) {
    Fields inner;
    for (const auto& [key, value] : entries) inner.text(key).text(value);
    return text(inner.bytes());
  }
  /// Map<uint16, uint64>: its byte length, then each key and value.
  Fields& map(const std::map<std::uint16_t, std::uint64_t>& entries) {
    Fields inner;
    for (const auto& [key, value] : entries) inner.u16(key).u64(value);
    return text(inner.bytes());
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// <opcode><uint64 content length><content>
std::string record(Opcode opcode, std::string_view content) {
  Fields r;
  r.u8(opcode).u64(content.size()).raw(content);
  return r.bytes();
}

std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = crc_table();
  crc = ~crc;
  for (const char byte : bytes) crc = table[(crc ^ static_cast<std::uint8_t>(byte)) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, std::string_view profile, std::string_view library, std::size_t chunk_size)
    : out_(out), chunk_size_(chunk_size) {
  chunk_.reserve(chunk_size_ + chunk_size_ / 4);  // kept across chunks: clear() keeps the capacity
  write(kMagic);
  Fields header;
  header.text(profile).text(library);
  write(record(kHeader, header.bytes()));
}

void McapWriter::write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  position_ += bytes.size();
}

void McapWriter::add_schema(const McapSchema& schema) {
  if (schema.id == 0 || schemas_.count(schema.id))
    throw std::invalid_argument("MCAP schema id " + std::to_string(schema.id) + " is 0 or already used");
  Fields content;
  content.u16(schema.id).text(schema.name).text(schema.encoding).text(schema.data);
  chunk_ += schemas_[schema.id] = record(kSchema, content.bytes());
}

void McapWriter::add_channel(const McapChannel& channel) {
  if (channels_.count(channel.id) || (channel.schema_id != 0 && !schemas_.count(channel.schema_id)))
    throw std::invalid_argument("MCAP channel " + std::to_string(channel.id) + " is already used or has no schema");
  Fields content;
  content.u16(channel.id).u16(channel.schema_id).text(channel.topic).text(channel.message_encoding);
  content.map(channel.metadata);
  chunk_ += channels_[channel.id] = record(kChannel, content.bytes());
}

void McapWriter::add_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                             std::uint64_t publish_time, std::string_view data) {
  if (finished_) throw std::logic_error("MCAP message after finish()");
  if (!channels_.count(channel))
    throw std::invalid_argument("MCAP message on unknown channel " + std::to_string(channel));
  const bool first_in_chunk = chunk_messages_.empty();
  chunk_start_ = first_in_chunk ? log_time : std::min(chunk_start_, log_time);
  chunk_end_ = first_in_chunk ? log_time : std::max(chunk_end_, log_time);
  chunk_messages_[channel].emplace_back(log_time, chunk_.size());
  // The record's opcode, length and fixed fields straight into the chunk, then the data as it is.
  append_uint(chunk_, static_cast<std::uint8_t>(kMessage));
  append_uint(chunk_, static_cast<std::uint64_t>(2 + 4 + 8 + 8 + data.size()));
  append_uint(chunk_, channel);
  append_uint(chunk_, sequence);
  append_uint(chunk_, log_time);
  append_uint(chunk_, publish_time);
  chunk_.append(data);
  start_time_ = message_count_ == 0 ? log_time : std::min(start_time_, log_time);
  end_time_ = message_count_ == 0 ? log_time : std::max(end_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= chunk_size_) close_chunk();
}

void McapWriter::add_metadata(std::string_view name, const std::vector<std::pair<std::string, std::string>>& entries) {
  close_chunk();  // a Metadata record belongs to the data section, not to a chunk
  Fields content;
  content.text(name).map(entries);
  const std::string metadata = record(kMetadata, content.bytes());
  Fields index;
  index.u64(position_).u64(metadata.size()).text(name);
  metadata_indexes_.push_back(record(kMetadataIndex, index.bytes()));
  write(metadata);
}

// The Chunk record, then one Message Index record per channel in it, and its Chunk Index.
void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  const bool has_messages = !chunk_messages_.empty();
  ChunkIndex index{has_messages ? chunk_start_ : 0, has_messages ? chunk_end_ : 0, position_, 0, 0, chunk_.size(), {}};
  Fields head;
  head.u8(kChunk).u64(8 + 8 + 8 + 4 + 4 + 8 + chunk_.size());
  head.u64(index.start_time).u64(index.end_time).u64(chunk_.size()).u32(0).text("").u64(chunk_.size());
  write(head.bytes());
  write(chunk_);
  index.length = position_ - index.offset;
  for (const auto& [channel, messages] : chunk_messages_) {
    Fields entries;
    for (const auto& [time, offset] : messages) entries.u64(time).u64(offset);
    Fields content;
    content.u16(channel).text(entries.bytes());
    index.index_offsets[channel] = position_;
    write(record(kMessageIndex, content.bytes()));
  }
  index.index_length = position_ - index.offset - index.length;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
}

// The summary section; `groups` gets each group's opcode and bytes, in the section's order.
std::string McapWriter::summary(std::vector<std::pair<std::uint8_t, std::string>>& groups) const {
  std::string schemas, channels;
  for (const auto& entry : schemas_) schemas += entry.second;
  for (const auto& entry : channels_) channels += entry.second;
  Fields statistics;
  statistics.u64(message_count_).u16(static_cast<std::uint16_t>(schemas_.size()));
  statistics.u32(static_cast<std::uint32_t>(channels_.size())).u32(0);
  statistics.u32(static_cast<std::uint32_t>(metadata_indexes_.size()));
  statistics.u32(static_cast<std::uint32_t>(chunk_indexes_.size())).u64(start_time_).u64(end_time_);
  statistics.map(channel_counts_);
  std::string chunks;
  for (const ChunkIndex& c : chunk_indexes_) {
    Fields content;
    content.u64(c.start_time).u64(c.end_time).u64(c.offset).u64(c.length).map(c.index_offsets).u64(c.index_length);
    content.text("").u64(c.size).u64(c.size);
    chunks += record(kChunkIndex, content.bytes());
  }
  std::string metadata;
  for (const std::string& index : metadata_indexes_) metadata += index;
  // Channels before the statistics (the specification asks it when they count per channel).
  groups = {{kSchema, schemas},
            {kChannel, channels},
            {kStatistics, record(kStatistics, statistics.bytes())},
            {kChunkIndex, chunks},
            {kMetadataIndex, metadata}};
  groups.erase(std::remove_if(groups.begin(), groups.end(), [](const auto& g) { return g.second.empty(); }),
               groups.end());
  std::string section;
  for (const auto& group : groups) section += group.second;
  return section;
}

void McapWriter::finish() {
  if (finished_) return;
  close_chunk();
  finished_ = true;
  Fields data_end;
  data_end.u32(0);  // data_section_crc: not computed
  write(record(kDataEnd, data_end.bytes()));
  const std::uint64_t summary_start = position_;
  std::vector<std::pair<std::uint8_t, std::string>> groups;
  std::string tail = summary(groups);
  const std::uint64_t summary_offset_start = summary_start + tail.size();
  std::uint64_t group_start = summary_start;
  for (const auto& [opcode, bytes] : groups) {
    Fields offset;
    offset.u8(opcode).u64(group_start).u64(bytes.size());
    group_start += bytes.size();
    tail += record(kSummaryOffset, offset.bytes());
  }
  Fields footer;
  footer.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  tail += footer.bytes();
  Fields crc;
  crc.u32(crc32(tail));  // from the summary's first byte to the footer's summary_offset_start
  tail += crc.bytes();
  tail += kMagic;
  write(tail);
  out_.flush();
  if (!out_) throw std::ios_base::failure("MCAP: the output refused a write");
}

}  // namespace bopbop::record
