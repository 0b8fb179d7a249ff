// McapWriter against the MCAP spec: the byte layout, the summary's offsets, CRCs and counts.
// Set MCAP_OUT=path to keep the sample recording for checking with another reader.
#include <gtest/gtest.h>

#include <boost/crc.hpp>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "server/foxglove/mcap_writer.hpp"

namespace drift::foxglove {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

// Little-endian field reads; throw rather than read past the end of a malformed file.
struct Cursor {
  std::string_view bytes;
  std::size_t pos = 0;
  std::uint64_t uint(std::size_t n) {
    if (pos + n > bytes.size()) throw std::out_of_range("read past end");
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{static_cast<unsigned char>(bytes[pos + i])} << (8 * i);
    pos += n;
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(uint(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }
  std::string_view take(std::size_t n) {
    if (pos + n > bytes.size()) throw std::out_of_range("read past end");
    pos += n;
    return bytes.substr(pos - n, n);
  }
  std::string_view str() { return take(u32()); }
  bool done() const { return pos == bytes.size(); }
};

struct Record {
  std::uint8_t opcode;
  std::uint64_t offset;  // of the opcode byte, within the parsed range's base
  std::string_view body;
};

// Splits [begin, end) of `bytes` into records; the lengths must tile the range exactly.
std::vector<Record> records(std::string_view bytes, std::size_t begin, std::size_t end) {
  std::vector<Record> out;
  Cursor c{bytes.substr(0, end), begin};
  while (!c.done()) {
    const std::uint64_t at = c.pos;
    const std::uint8_t op = c.u8();
    out.push_back({op, at, c.take(c.u64())});
  }
  return out;
}

std::uint32_t crc32(std::string_view s) {
  boost::crc_32_type crc;
  crc.process_bytes(s.data(), s.size());
  return crc.checksum();
}

struct Footer {
  std::uint64_t offset, summary_start, summary_offset_start;
  std::uint32_t summary_crc;
};

Footer footer(std::string_view file) {
  const std::size_t at = file.size() - kMagic.size() - 29;
  Cursor c{file, at};
  EXPECT_EQ(c.u8(), 0x02);
  EXPECT_EQ(c.u64(), 20u);
  Footer f{at, c.u64(), c.u64(), 0};
  f.summary_crc = c.u32();
  return f;
}

// The same payloads the external reader check recomputes.
std::string payload(int channel, std::uint32_t seq) {
  std::string s = "ch" + std::to_string(channel) + " seq" + std::to_string(seq) + " ";
  s.resize(100 + (seq * 37) % 300, static_cast<char>('a' + (seq + channel) % 26));
  return s;
}

constexpr int kSampleMessages = 9000;  // ~2.7 MB: several chunks

// Three channels (one without a schema), messages interleaved round-robin.
std::string sample_recording() {
  std::ostringstream out;
  McapWriter w(out, "drift-test");
  const auto pose = w.add_schema("drift.Pose", "jsonschema", R"({"type":"object"})");
  const auto grid = w.add_schema("drift.Grid", "jsonschema", "{}");
  w.add_channel(pose, "/pose", "json");
  w.add_channel(grid, "/grid", "json");
  w.add_channel(0, "/log", "json");
  for (int i = 0; i < kSampleMessages; ++i) {
    const int ch = i % 3 + 1;
    w.write(static_cast<std::uint16_t>(ch), 1'000'000'000ull + i * 1000ull, payload(ch, i / 3));
  }
  w.finish();
  return out.str();
}

const std::string& sample() {
  static const std::string file = [] {
    std::string f = sample_recording();
    if (const char* path = std::getenv("MCAP_OUT")) std::ofstream(path, std::ios::binary) << f;
    return f;
  }();
  return file;
}

TEST(McapWriter, FramesFileWithMagicHeaderAndFooter) {
  const std::string& f = sample();
  ASSERT_GT(f.size(), 2 * kMagic.size() + 29);
  EXPECT_EQ(std::string_view(f).substr(0, 8), kMagic);
  EXPECT_EQ(std::string_view(f).substr(f.size() - 8), kMagic);

  Cursor c{f, 8};
  EXPECT_EQ(c.u8(), 0x01);
  Cursor header{c.take(c.u64())};
  EXPECT_EQ(header.str(), "drift-test");
  EXPECT_EQ(header.str(), "drift");
  EXPECT_TRUE(header.done());

  const Footer ft = footer(f);
  ASSERT_LT(ft.summary_start, ft.summary_offset_start);
  ASSERT_LT(ft.summary_offset_start, ft.offset);
  EXPECT_EQ(static_cast<std::uint8_t>(f[ft.summary_start]), 0x03);  // the summary opens with a Schema
  // summary_crc covers the summary through the footer's summary_offset_start field.
  EXPECT_EQ(ft.summary_crc, crc32(std::string_view(f).substr(ft.summary_start, ft.offset + 1 + 8 + 16 - ft.summary_start)));
}

TEST(McapWriter, DataSectionIsChunksWithMessageIndexesThenDataEnd) {
  const std::string& f = sample();
  const Footer ft = footer(f);
  const auto data = records(f, 8, ft.summary_start);
  ASSERT_GE(data.size(), 3u);
  EXPECT_EQ(data.front().opcode, 0x01);
  ASSERT_EQ(data.back().opcode, 0x0F);
  Cursor data_end{data.back().body};
  EXPECT_EQ(data_end.u32(), crc32(std::string_view(f).substr(0, data.back().offset)));

  int chunks = 0;
  std::map<std::uint16_t, std::uint32_t> next_sequence;
  for (std::size_t i = 1; i + 1 < data.size(); ++i) {
    if (data[i].opcode == 0x07) continue;
    ASSERT_EQ(data[i].opcode, 0x06) << "record " << i;
    ++chunks;
    Cursor chunk{data[i].body};
    const std::uint64_t start = chunk.u64(), end = chunk.u64(), size = chunk.u64();
    const std::uint32_t crc = chunk.u32();
    EXPECT_EQ(chunk.str(), "");
    const std::string_view inner = chunk.take(chunk.u64());
    EXPECT_TRUE(chunk.done());
    EXPECT_EQ(size, inner.size());
    EXPECT_EQ(crc, crc32(inner));

    // Each message sits at the offset its channel's MessageIndex gives, with consecutive sequences.
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> seen;
    for (const Record& r : records(inner, 0, inner.size())) {
      if (r.opcode != 0x05) {
        EXPECT_TRUE(r.opcode == 0x03 || r.opcode == 0x04);
        continue;
      }
      Cursor m{r.body};
      const std::uint16_t ch = m.u16();
      EXPECT_EQ(m.u32(), next_sequence[ch]++);
      const std::uint64_t log_time = m.u64();
      EXPECT_EQ(m.u64(), log_time);  // publish_time
      EXPECT_GE(log_time, start);
      EXPECT_LE(log_time, end);
      seen[ch].emplace_back(log_time, r.offset);
    }
    ASSERT_FALSE(seen.empty());
    for (std::size_t k = 0; k < seen.size(); ++k) {
      ASSERT_LT(i + 1 + k, data.size());
      ASSERT_EQ(data[i + 1 + k].opcode, 0x07);
      Cursor idx{data[i + 1 + k].body};
      const std::uint16_t ch = idx.u16();
      ASSERT_TRUE(seen.count(ch));
      Cursor entries{idx.take(idx.u32())};
      EXPECT_TRUE(idx.done());
      std::vector<std::pair<std::uint64_t, std::uint64_t>> got;
      while (!entries.done()) {
        const std::uint64_t t = entries.u64();
        got.emplace_back(t, entries.u64());
      }
      EXPECT_EQ(got, seen[ch]);
    }
  }
  EXPECT_GT(chunks, 1);
  EXPECT_EQ(next_sequence[1] + next_sequence[2] + next_sequence[3], std::uint32_t{kSampleMessages});
}

TEST(McapWriter, SummaryIndexesChunksAndCounts) {
  const std::string& f = sample();
  const Footer ft = footer(f);
  const auto summary = records(f, ft.summary_start, ft.summary_offset_start);
  std::map<std::uint8_t, int> count;
  for (const Record& r : summary) ++count[r.opcode];
  EXPECT_EQ(count[0x03], 2);
  EXPECT_EQ(count[0x04], 3);
  EXPECT_EQ(count[0x0B], 1);
  EXPECT_GT(count[0x08], 1);

  for (const Record& r : summary) {
    if (r.opcode == 0x0B) {
      Cursor s{r.body};
      EXPECT_EQ(s.u64(), std::uint64_t{kSampleMessages});
      EXPECT_EQ(s.u16(), 2);             // schemas
      EXPECT_EQ(s.u32(), 3u);            // channels
      EXPECT_EQ(s.u32(), 0u);            // attachments
      EXPECT_EQ(s.u32(), 0u);            // metadata
      EXPECT_EQ(s.u32(), std::uint32_t(count[0x08]));  // chunks
      EXPECT_EQ(s.u64(), 1'000'000'000u);
      EXPECT_EQ(s.u64(), 1'000'000'000u + (kSampleMessages - 1) * 1000u);
      Cursor counts{s.str()};
      EXPECT_TRUE(s.done());
      std::map<std::uint16_t, std::uint64_t> per_channel;
      while (!counts.done()) {
        const std::uint16_t ch = counts.u16();
        per_channel[ch] = counts.u64();
      }
      EXPECT_EQ(per_channel, (std::map<std::uint16_t, std::uint64_t>{{1, 3000}, {2, 3000}, {3, 3000}}));
    }
    if (r.opcode == 0x08) {
      Cursor ci{r.body};
      ci.u64();
      ci.u64();
      const std::uint64_t chunk_start = ci.u64(), chunk_length = ci.u64();
      ASSERT_EQ(static_cast<std::uint8_t>(f[chunk_start]), 0x06);
      EXPECT_EQ((Cursor{f, chunk_start + 1}.u64() + 9), chunk_length);
      Cursor offsets{ci.str()};
      const std::uint64_t index_length = ci.u64();
      std::uint64_t first = 0;
      while (!offsets.done()) {
        const std::uint16_t ch = offsets.u16();
        const std::uint64_t at = offsets.u64();
        if (first == 0) first = at;
        ASSERT_EQ(static_cast<std::uint8_t>(f[at]), 0x07);
        EXPECT_EQ((Cursor{f, at + 9}.u16()), ch);
      }
      EXPECT_EQ(first, chunk_start + chunk_length);
      // message_index_length runs from the chunk's end to the next chunk or DataEnd.
      const std::uint8_t next = static_cast<std::uint8_t>(f[chunk_start + chunk_length + index_length]);
      EXPECT_TRUE(next == 0x06 || next == 0x0F);
      EXPECT_EQ(ci.str(), "");
      const std::uint64_t compressed = ci.u64();
      EXPECT_EQ(compressed, ci.u64());
      EXPECT_EQ(compressed + 8 + 8 + 8 + 4 + 4 + 8 + 9, chunk_length);
      EXPECT_TRUE(ci.done());
    }
  }

  // One SummaryOffset per group, each spanning exactly that group's records.
  for (const Record& r : records(f, ft.summary_offset_start, ft.offset)) {
    ASSERT_EQ(r.opcode, 0x0E);
    Cursor so{r.body};
    const std::uint8_t group = so.u8();
    const std::uint64_t start = so.u64(), length = so.u64();
    const auto in_group = records(f, start, start + length);
    EXPECT_EQ(in_group.size(), std::size_t(count[group]));
    for (const Record& g : in_group) EXPECT_EQ(g.opcode, group);
    count.erase(group);
  }
  EXPECT_TRUE(count.empty());
}

TEST(McapWriter, EmptyRecordingIsWellFormed) {
  std::ostringstream out;
  { McapWriter w(out); }  // the destructor finishes
  const std::string f = out.str();
  EXPECT_EQ(std::string_view(f).substr(0, 8), kMagic);
  EXPECT_EQ(std::string_view(f).substr(f.size() - 8), kMagic);
  const Footer ft = footer(f);
  const auto data = records(f, 8, ft.summary_start);
  ASSERT_EQ(data.size(), 2u);  // Header, DataEnd
  EXPECT_EQ(data[1].opcode, 0x0F);
  EXPECT_EQ(static_cast<std::uint8_t>(f[ft.summary_start]), 0x0B);
}

TEST(McapWriter, CountsMessagesPerChannel) {
  std::ostringstream out;
  McapWriter w(out);
  const auto a = w.add_channel(0, "/a", "json");
  const auto b = w.add_channel(0, "/b", "json");
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 2);
  w.write(a, 5, "x");
  w.write(b, 3, "y");
  w.write(a, 4, "z");  // out of order: still indexed sorted by time
  EXPECT_EQ(w.message_count(), 3u);
  EXPECT_EQ(w.message_count(a), 2u);
  EXPECT_EQ(w.message_count(b), 1u);
  w.finish();
  const std::string f = out.str();
  for (const Record& r : records(f, 8, footer(f).summary_start)) {
    if (r.opcode == 0x06) {
      Cursor chunk{r.body};
      EXPECT_EQ(chunk.u64(), 3u);
      EXPECT_EQ(chunk.u64(), 5u);
    }
    if (r.opcode == 0x07 && (Cursor{r.body}.u16()) == a) {
      Cursor idx{r.body, 6};
      EXPECT_EQ(idx.u64(), 4u);
      idx.u64();
      EXPECT_EQ(idx.u64(), 5u);
    }
  }
}

TEST(McapWriter, RejectsUnknownIds) {
  std::ostringstream out;
  McapWriter w(out);
  EXPECT_THROW(w.add_channel(1, "/a", "json"), std::invalid_argument);
  const auto s = w.add_schema("s", "jsonschema", "{}");
  EXPECT_EQ(s, 1);
  EXPECT_THROW(w.add_channel(2, "/a", "json"), std::invalid_argument);
  const auto c = w.add_channel(s, "/a", "json");
  EXPECT_THROW(w.write(0, 1, "x"), std::invalid_argument);
  EXPECT_THROW(w.write(c + 1, 1, "x"), std::invalid_argument);
  EXPECT_THROW(w.message_count(c + 1), std::invalid_argument);
  EXPECT_NO_THROW(w.write(c, 1, "x"));
}

TEST(McapWriter, FinishIsIdempotent) {
  std::ostringstream out;
  McapWriter w(out);
  w.write(w.add_channel(0, "/a", "json"), 1, "x");
  w.finish();
  const std::size_t size = out.str().size();
  w.finish();
  EXPECT_EQ(out.str().size(), size);
  EXPECT_THROW(w.write(1, 2, "y"), std::logic_error);
}

TEST(McapWriter, ReportsStreamFailure) {
  std::ostringstream bad;
  bad.setstate(std::ios::badbit);
  EXPECT_THROW(McapWriter{bad}, std::runtime_error);

  std::ostringstream out;
  {
    McapWriter w(out);
    w.add_channel(0, "/a", "json");
    out.setstate(std::ios::badbit);
    EXPECT_THROW(w.finish(), std::runtime_error);
  }  // the destructor does not throw again
  std::ostringstream out2;
  {
    McapWriter w(out2);
    const auto c = w.add_channel(0, "/a", "json");
    out2.setstate(std::ios::badbit);
    const std::string big(2 * 1024 * 1024, 'x');
    EXPECT_THROW(w.write(c, 1, big), std::runtime_error);  // closing the chunk hits the stream
  }  // the destructor swallows the failure
}

}  // namespace
}  // namespace drift::foxglove
