#pragma once
// ClientQueue: what a Foxglove client has yet to be sent, bounded whatever it does.
// Message data is dropped (and counted) while the queue holds more than its byte limit,
// so a slow client sees gaps and costs bounded memory; control ops (advertise,
// unadvertise, status) are always queued, up to four times the limit, past which the
// queue reports overflow and the session ends. Producers on any thread; one writer pops.
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace drift::foxglove {

class ClientQueue {
 public:
  struct Item {
    bool binary = false;
    std::string data;
  };

  explicit ClientQueue(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  // True when the caller must start the writer (it was idle).
  bool push_control(std::string text);
  struct Pushed {
    bool start_writer = false;
    bool dropped = false;
  };
  Pushed push_message(std::string bytes);

  std::optional<Item> pop();  // nullopt (and the writer idle) when empty
  bool overflowed() const;
  void close();  // drops everything; later pushes are ignored
  // Messages dropped since the last call.
  std::uint64_t take_dropped();

 private:
  bool push(Item item);  // caller holds mutex_

  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::deque<Item> items_;
  std::size_t bytes_ = 0;
  std::uint64_t dropped_ = 0;
  bool writing_ = false, overflow_ = false, closed_ = false;
};

}  // namespace drift::foxglove
