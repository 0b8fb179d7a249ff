#include "server/foxglove/mcap_writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace drift::foxglove {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
constexpr std::size_t kChunkLimit = 1024 * 1024;  // close a chunk once its records pass this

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
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// MCAP integers are little-endian whatever the host is, so build them byte by byte.
template <typename T>
void put(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
}
void put_u8(std::string& out, std::uint8_t v) { put(out, v); }
void put_u16(std::string& out, std::uint16_t v) { put(out, v); }
void put_u32(std::string& out, std::uint32_t v) { put(out, v); }
void put_u64(std::string& out, std::uint64_t v) { put(out, v); }

std::uint32_t u32_length(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("McapWriter: field longer than 4 GiB");
  return static_cast<std::uint32_t>(n);
}

// Strings and byte arrays with a u32 length prefix.
void put_bytes32(std::string& out, std::string_view s) {
  put_u32(out, u32_length(s.size()));
  out.append(s);
}

std::string record(std::uint8_t opcode, std::string_view content) {
  std::string r;
  r.reserve(9 + content.size());
  put_u8(r, opcode);
  put_u64(r, content.size());
  r.append(content);
  return r;
}

}  // namespace

McapWriter::McapWriter(std::ostream& out, std::string profile, std::string library) : out_(out) {
  std::string header;
  put_bytes32(header, profile);
  put_bytes32(header, library);
  emit(kMagic);
  emit(record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (finished_) return;
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; callers who care about errors call finish() themselves.
  }
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  check_open();
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("McapWriter: too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string content;
  put_u16(content, id);
  put_bytes32(content, name);
  put_bytes32(content, encoding);
  put_bytes32(content, data);
  schema_records_.push_back(record(kSchema, content));
  chunk_ += schema_records_.back();
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding) {
  check_open();
  if (schema_id > schema_records_.size()) throw std::invalid_argument("McapWriter: unknown schema id");
  if (channel_records_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("McapWriter: too many channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  std::string content;
  put_u16(content, id);
  put_u16(content, schema_id);
  put_bytes32(content, topic);
  put_bytes32(content, message_encoding);
  put_u32(content, 0);  // metadata: empty map
  channel_records_.push_back(record(kChannel, content));
  channels_.emplace_back();
  chunk_ += channel_records_.back();
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
  check_open();
  ChannelState& ch = channels_[channel_index(channel_id)];
  std::string content;
  content.reserve(22 + data.size());
  put_u16(content, channel_id);
  put_u32(content, ch.next_sequence);
  put_u64(content, log_time_ns);
  put_u64(content, log_time_ns);  // publish_time
  content.append(data);

  if (chunk_index_.empty()) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
  } else {
    chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
    chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  }
  if (messages_ == 0) {
    start_time_ = end_time_ = log_time_ns;
  } else {
    start_time_ = std::min(start_time_, log_time_ns);
    end_time_ = std::max(end_time_, log_time_ns);
  }
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_ += record(kMessage, content);
  ++ch.next_sequence;
  ++ch.messages;
  ++messages_;
  if (chunk_.size() > kChunkLimit) close_chunk();
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  if (chunk_index_.empty()) {
    // Only Schema/Channel records: they are valid in the data section as they are, and a
    // chunk without messages would only add an empty entry to the chunk index.
    emit(chunk_);
    chunk_.clear();
    return;
  }

  boost::crc_32_type crc;
  crc.process_bytes(chunk_.data(), chunk_.size());
  std::string head;  // the Chunk record up to its records bytes, which are emitted in place
  put_u8(head, kChunk);
  put_u64(head, 8 + 8 + 8 + 4 + 4 + 8 + chunk_.size());
  put_u64(head, chunk_start_time_);
  put_u64(head, chunk_end_time_);
  put_u64(head, chunk_.size());  // uncompressed_size
  put_u32(head, crc.checksum());
  put_bytes32(head, "");  // compression: none
  put_u64(head, chunk_.size());
  const std::uint64_t chunk_start = offset_;
  emit(head);
  emit(chunk_);
  const std::uint64_t chunk_length = offset_ - chunk_start;

  std::string index_offsets;
  const std::uint64_t indexes_start = offset_;
  for (auto& [channel_id, entries] : chunk_index_) {
    // Readers binary-search these by time, so they must be sorted even if writes were not.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string content;
    put_u16(content, channel_id);
    put_u32(content, u32_length(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put_u64(content, time);
      put_u64(content, offset);
    }
    put_u16(index_offsets, channel_id);
    put_u64(index_offsets, offset_);
    emit(record(kMessageIndex, content));
  }

  std::string content;
  put_u64(content, chunk_start_time_);
  put_u64(content, chunk_end_time_);
  put_u64(content, chunk_start);
  put_u64(content, chunk_length);
  put_bytes32(content, index_offsets);
  put_u64(content, offset_ - indexes_start);  // message_index_length
  put_bytes32(content, "");                   // compression
  put_u64(content, chunk_.size());            // compressed_size
  put_u64(content, chunk_.size());            // uncompressed_size
  chunk_index_records_.push_back(record(kChunkIndex, content));

  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;  // set first so a failed finish is not retried by the destructor
  close_chunk();

  std::string data_end;
  put_u32(data_end, data_crc_.checksum());
  emit(record(kDataEnd, data_end));

  // The summary, summary offsets and footer are small, so build them whole: the footer's CRC
  // covers all of it up to the CRC field.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::string offsets;
  auto group = [&](std::uint8_t opcode, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary += r;
    std::string content;
    put_u8(content, opcode);
    put_u64(content, start);
    put_u64(content, summary_start + summary.size() - start);
    offsets += record(kSummaryOffset, content);
  };

  std::string stats;
  put_u64(stats, messages_);
  put_u16(stats, static_cast<std::uint16_t>(schema_records_.size()));
  put_u32(stats, static_cast<std::uint32_t>(channel_records_.size()));
  put_u32(stats, 0);  // attachment_count
  put_u32(stats, 0);  // metadata_count
  put_u32(stats, static_cast<std::uint32_t>(chunk_index_records_.size()));
  put_u64(stats, start_time_);
  put_u64(stats, end_time_);
  put_u32(stats, u32_length(channels_.size() * 10));
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    put_u16(stats, static_cast<std::uint16_t>(i + 1));
    put_u64(stats, channels_[i].messages);
  }

  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  group(kStatistics, {record(kStatistics, stats)});
  group(kChunkIndex, chunk_index_records_);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  summary += offsets;

  put_u8(summary, kFooter);
  put_u64(summary, 8 + 8 + 4);
  put_u64(summary, summary_start);
  put_u64(summary, summary_offset_start);
  boost::crc_32_type crc;
  crc.process_bytes(summary.data(), summary.size());
  put_u32(summary, crc.checksum());
  summary.append(kMagic);
  emit(summary);
  out_.flush();
  if (!out_.good()) throw std::runtime_error("McapWriter: stream flush failed");
}

std::uint64_t McapWriter::message_count() const { return messages_; }

std::uint64_t McapWriter::message_count(std::uint16_t channel_id) const {
  return channels_[channel_index(channel_id)].messages;
}

void McapWriter::emit(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_.good()) throw std::runtime_error("McapWriter: stream write failed");
  offset_ += bytes.size();
  data_crc_.process_bytes(bytes.data(), bytes.size());
}

void McapWriter::check_open() const {
  if (finished_) throw std::logic_error("McapWriter: already finished");
}

std::size_t McapWriter::channel_index(std::uint16_t channel_id) const {
  if (channel_id == 0 || channel_id > channels_.size()) throw std::invalid_argument("McapWriter: unknown channel id");
  return channel_id - 1u;
}

}  // namespace drift::foxglove
