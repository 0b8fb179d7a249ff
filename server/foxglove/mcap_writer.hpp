#pragma once
// Writes MCAP recordings (https://mcap.dev/spec) that Foxglove and the mcap tools can open.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <boost/crc.hpp>

namespace drift::foxglove {

// McapWriter: writes an MCAP file (https://mcap.dev/spec) to a stream: magic, Header, then
// Schema/Channel records and the messages in uncompressed Chunks, each followed by its
// MessageIndex records; on finish() DataEnd, a summary (Schema, Channel, Statistics,
// ChunkIndex records, plus SummaryOffset records), Footer and the closing magic.
class McapWriter {
 public:
  explicit McapWriter(std::ostream& out, std::string profile = "", std::string library = "drift");
  ~McapWriter();  // calls finish() if not yet done, swallowing stream errors
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  // Ids start at 1 (0 is reserved for "no schema").
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding);
  // publish_time = log_time; sequence numbers count per channel from 0.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);
  void finish();  // idempotent
  std::uint64_t message_count() const;
  std::uint64_t message_count(std::uint16_t channel_id) const;

 private:
  struct ChannelState {
    std::uint32_t next_sequence = 0;
    std::uint64_t messages = 0;
  };
  using IndexEntries = std::vector<std::pair<std::uint64_t, std::uint64_t>>;  // (log_time, offset)

  void emit(std::string_view bytes);  // to the stream, counted and CRC'd as data section
  void close_chunk();
  void check_open() const;
  std::size_t channel_index(std::uint16_t channel_id) const;  // throws for unknown ids

  std::ostream& out_;
  std::uint64_t offset_ = 0;            // bytes written so far (stream may not be seekable)
  boost::crc_32_type data_crc_;         // everything before DataEnd
  bool finished_ = false;

  std::vector<std::string> schema_records_;   // index = id - 1, kept for the summary
  std::vector<std::string> channel_records_;  // index = id - 1, kept for the summary
  std::vector<ChannelState> channels_;        // index = id - 1

  // The chunk being built.
  std::string chunk_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::map<std::uint16_t, IndexEntries> chunk_index_;  // per channel with messages in the chunk

  std::vector<std::string> chunk_index_records_;  // ChunkIndex records for the summary
  std::uint64_t messages_ = 0;
  std::uint64_t start_time_ = 0;
  std::uint64_t end_time_ = 0;
};

}  // namespace drift::foxglove
