#pragma once
// OutgoingQueue: what a WebSocket session has yet to send, bounded whatever the client
// does. Producers (engine threads) push; the one writer pops. A simulation frame replaces
// a frame still waiting at the back (a slow client sees the latest state, not a backlog);
// a search batch is merged into one still waiting at the back, and past a cap its cells
// are only counted, so the counts always add up. Anything else is queued; past the byte
// limit the queue reports overflow and the session ends. Thread-safe.
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/core/geometry.hpp"

namespace drift::ws {

enum class MessageKind { Text, Frame, Search };

struct OutgoingMessage {
  MessageKind kind = MessageKind::Text;
  bool binary = false;
  std::string data;
};

class OutgoingQueue {
 public:
  struct Stats {
    std::uint64_t frames_coalesced = 0, batches_merged = 0;
  };

  OutgoingQueue(std::size_t max_bytes, std::size_t max_batch_cells = 1 << 20)
      : max_bytes_(max_bytes), max_batch_cells_(max_batch_cells) {}

  // Each returns true when the caller must start the writer (it was idle).
  bool push_text(std::string text);
  bool push_frame(std::string text);
  // Cells as row-major indices into a grid of the given width.
  bool push_search(std::span<const Cell> opened, std::span<const Cell> closed, int grid_width);

  // The next message, encoded; nullopt (and the writer idle) when empty.
  std::optional<OutgoingMessage> pop();
  bool overflowed() const;
  void close();  // drops everything; later pushes are ignored
  Stats stats() const;

  // Binary search batch: "DSB1", then u32 opened, closed, opened_skipped, closed_skipped,
  // then the opened and the closed cell indices (u32, little-endian).
  static std::string encode_batch(const std::vector<std::uint32_t>& opened, const std::vector<std::uint32_t>& closed,
                                  std::uint32_t opened_skipped, std::uint32_t closed_skipped);

 private:
  using Kind = MessageKind;
  struct Item {
    Kind kind = Kind::Text;
    std::string text;
    std::vector<std::uint32_t> opened, closed;
    std::uint32_t opened_skipped = 0, closed_skipped = 0;
    std::size_t bytes() const { return text.size() + 4 * (opened.size() + closed.size()) + 64; }
  };
  bool push(Item item);  // caller holds mutex_
  bool kick();           // caller holds mutex_

  const std::size_t max_bytes_, max_batch_cells_;
  mutable std::mutex mutex_;
  std::deque<Item> items_;
  std::size_t bytes_ = 0;
  bool writing_ = false, overflow_ = false, closed_ = false;
  Stats stats_;
};

}  // namespace drift::ws
