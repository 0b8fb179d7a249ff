#include "server/ws/outgoing_queue.hpp"

#include <cstring>

namespace drift::ws {

bool OutgoingQueue::kick() {
  if (writing_ || items_.empty()) return false;
  writing_ = true;
  return true;
}

bool OutgoingQueue::push(Item item) {
  if (closed_) return false;
  bytes_ += item.bytes();
  items_.push_back(std::move(item));
  if (bytes_ > max_bytes_) overflow_ = true;
  return kick();
}

bool OutgoingQueue::push_text(std::string text) {
  std::lock_guard lock(mutex_);
  Item item;
  item.text = std::move(text);
  return push(std::move(item));
}

bool OutgoingQueue::push_frame(std::string text) {
  std::lock_guard lock(mutex_);
  if (closed_) return false;
  if (!items_.empty() && items_.back().kind == Kind::Frame) {
    bytes_ -= items_.back().bytes();
    items_.back().text = std::move(text);
    bytes_ += items_.back().bytes();
    stats_.frames_coalesced++;
    return kick();
  }
  Item item;
  item.kind = Kind::Frame;
  item.text = std::move(text);
  return push(std::move(item));
}

bool OutgoingQueue::push_search(std::span<const Cell> opened, std::span<const Cell> closed, int grid_width) {
  std::lock_guard lock(mutex_);
  if (closed_) return false;
  const bool merge = !items_.empty() && items_.back().kind == Kind::Search;
  if (!merge) {
    Item item;
    item.kind = Kind::Search;
    items_.push_back(std::move(item));
  } else {
    stats_.batches_merged++;
  }
  Item& b = items_.back();
  bytes_ -= merge ? b.bytes() : 0;
  auto add = [&](std::span<const Cell> cells, std::vector<std::uint32_t>& into, std::uint32_t& skipped) {
    for (const Cell& c : cells) {
      if (into.size() < max_batch_cells_) {
        into.push_back(static_cast<std::uint32_t>(c.y) * static_cast<std::uint32_t>(grid_width) +
                       static_cast<std::uint32_t>(c.x));
      } else {
        ++skipped;
      }
    }
  };
  add(opened, b.opened, b.opened_skipped);
  add(closed, b.closed, b.closed_skipped);
  bytes_ += b.bytes();
  if (bytes_ > max_bytes_) overflow_ = true;
  return kick();
}

std::string OutgoingQueue::encode_batch(const std::vector<std::uint32_t>& opened, const std::vector<std::uint32_t>& closed,
                                        std::uint32_t opened_skipped, std::uint32_t closed_skipped) {
  std::string out(20 + 4 * (opened.size() + closed.size()), '\0');
  std::memcpy(out.data(), "DSB1", 4);
  const std::uint32_t head[4] = {static_cast<std::uint32_t>(opened.size()), static_cast<std::uint32_t>(closed.size()),
                                 opened_skipped, closed_skipped};
  std::memcpy(out.data() + 4, head, sizeof head);
  if (!opened.empty()) std::memcpy(out.data() + 20, opened.data(), 4 * opened.size());
  if (!closed.empty()) std::memcpy(out.data() + 20 + 4 * opened.size(), closed.data(), 4 * closed.size());
  return out;
}

std::optional<OutgoingMessage> OutgoingQueue::pop() {
  std::lock_guard lock(mutex_);
  if (items_.empty() || closed_) {
    writing_ = false;
    return std::nullopt;
  }
  Item item = std::move(items_.front());
  items_.pop_front();
  bytes_ -= item.bytes();
  OutgoingMessage m;
  m.kind = item.kind;
  if (item.kind == Kind::Search) {
    m.binary = true;
    m.data = encode_batch(item.opened, item.closed, item.opened_skipped, item.closed_skipped);
  } else {
    m.data = std::move(item.text);
  }
  return m;
}

bool OutgoingQueue::overflowed() const {
  std::lock_guard lock(mutex_);
  return overflow_;
}

void OutgoingQueue::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  items_.clear();
  bytes_ = 0;
}

OutgoingQueue::Stats OutgoingQueue::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace drift::ws
