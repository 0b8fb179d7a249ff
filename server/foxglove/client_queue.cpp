#include "server/foxglove/client_queue.hpp"

#include <utility>

namespace drift::foxglove {

bool ClientQueue::push(Item item) {
  bytes_ += item.data.size();
  items_.push_back(std::move(item));
  if (writing_) return false;
  writing_ = true;
  return true;
}

bool ClientQueue::push_control(std::string text) {
  std::lock_guard lock(mutex_);
  if (closed_ || overflow_) return false;
  if (bytes_ + text.size() > 4 * max_bytes_) {
    overflow_ = true;
    items_.clear();
    bytes_ = 0;
    const bool start = !writing_;
    writing_ = true;
    return start;  // the writer sees the overflow and ends the session
  }
  return push({false, std::move(text)});
}

ClientQueue::Pushed ClientQueue::push_message(std::string bytes) {
  std::lock_guard lock(mutex_);
  if (closed_ || overflow_) return {};
  if (bytes_ + bytes.size() > max_bytes_) {
    ++dropped_;
    return {false, true};
  }
  return {push({true, std::move(bytes)}), false};
}

std::optional<ClientQueue::Item> ClientQueue::pop() {
  std::lock_guard lock(mutex_);
  if (items_.empty() || closed_) {
    writing_ = false;
    return std::nullopt;
  }
  Item item = std::move(items_.front());
  items_.pop_front();
  bytes_ -= item.data.size();
  return item;
}

bool ClientQueue::overflowed() const {
  std::lock_guard lock(mutex_);
  return overflow_;
}

void ClientQueue::close() {
  std::lock_guard lock(mutex_);
  closed_ = true;
  items_.clear();
  bytes_ = 0;
}

std::uint64_t ClientQueue::take_dropped() {
  std::lock_guard lock(mutex_);
  return std::exchange(dropped_, 0);
}

}  // namespace drift::foxglove
