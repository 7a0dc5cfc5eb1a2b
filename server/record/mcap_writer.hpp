#pragma once
// An MCAP file writer (https://mcap.dev/spec, major version 0): the file format only, nothing of
// gaits or of the network. Messages go into chunks, uncompressed, each followed by its message
// indexes; finish() writes the Data End record, then the summary (schemas, channels, statistics,
// chunk indexes, each group behind a summary offset), the footer and the closing magic, so that
// a reader can seek by time without reading the data section.
//
// CRCs: the footer's summary_crc is computed (CRC-32, as zlib's); a chunk's uncompressed_crc and
// the Data End's data_section_crc are 0, which the specification reads as "not computed": they
// would cost a pass over every byte written (docs/api.md, "Recordings").
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bopbop::record {

/// A Schema record: `encoding` a well-known schema encoding ("jsonschema"), `data` the schema.
struct McapSchema {
  std::uint16_t id = 0;  // 1 and up: 0 means "no schema" to a reader
  std::string name, encoding, data;
};

/// A Channel record: `message_encoding` a well-known message encoding ("json").
struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `bytes`, continuing from `crc`.
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

class McapWriter {
 public:
  /// Bytes of records a chunk holds before it is closed (a reader reads a chunk whole to seek in it).
  static constexpr std::size_t kChunkSize = 1 << 20;

  /// Writes the magic and the Header record to `out`, which must outlive the writer.
  McapWriter(std::ostream& out, std::string_view profile, std::string_view library,
             std::size_t chunk_size = kChunkSize);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Once per schema, before the channels that use it. @throws std::invalid_argument for id 0 or a repeated id.
  void add_schema(const McapSchema& schema);
  /// Once per channel, before its messages. @throws std::invalid_argument for a repeated id or an unknown schema.
  void add_channel(const McapChannel& channel);
  /// A Message record; times in ns. Messages may come in any time order (the indexes say each
  /// one's time). @throws std::invalid_argument for an unknown channel, std::logic_error after finish().
  void add_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                   std::string_view data);
  /// A Metadata record (name and key-value pairs) in the data section, indexed in the summary.
  void add_metadata(std::string_view name, const std::vector<std::pair<std::string, std::string>>& entries);
  /// Closes the last chunk and writes the summary, the footer and the magic; the file is complete.
  /// Idempotent. @throws std::ios_base::failure when `out` fails.
  void finish();

  /// Bytes written to `out` so far.
  std::uint64_t position() const { return position_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;  // channel -> its Message Index record's offset
  };
  void write(std::string_view bytes);
  void close_chunk();
  std::string summary(std::vector<std::pair<std::uint8_t, std::string>>& groups) const;

  std::ostream& out_;
  std::uint64_t position_ = 0;  // bytes written to out_
  std::size_t chunk_size_;
  bool finished_ = false;
  std::map<std::uint16_t, std::string> schemas_, channels_;  // id -> its record, for the summary
  std::vector<std::string> metadata_indexes_;                // Metadata Index records, for the summary
  // The open chunk: its records, time span and each channel's (log_time, offset in the chunk).
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  std::vector<ChunkIndex> chunk_indexes_;
  // Statistics.
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

}  // namespace bopbop::record
