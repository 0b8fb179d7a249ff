#pragma once
// McapSink: a run's topics recorded as an MCAP file, with the schemas and topic names the
// live stream advertises (json messages, jsonschema schemas).
#include <array>
#include <ostream>
#include <span>
#include <string>

#include "server/foxglove/mcap_writer.hpp"
#include "server/foxglove/run_publisher.hpp"

namespace drift::foxglove {

class McapSink : public TopicSink {
 public:
  // Every topic of the run gets its channel up front, as the live stream advertises them.
  McapSink(std::ostream& out, const std::string& prefix, std::span<const Topic> topics);
  void publish(Topic topic, TimeNs t, std::string payload) override;  // ignores topics not recorded
  bool wants(Topic topic) const override { return channels_.at(static_cast<std::size_t>(topic)) != 0; }
  void finish() { writer_.finish(); }
  std::uint64_t message_count() const { return writer_.message_count(); }

 private:
  McapWriter writer_;
  std::array<std::uint16_t, 16> channels_{};  // by Topic; 0: not recorded
};

}  // namespace drift::foxglove
