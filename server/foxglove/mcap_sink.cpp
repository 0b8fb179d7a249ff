#include "server/foxglove/mcap_sink.hpp"


namespace drift::foxglove {

McapSink::McapSink(std::ostream& out, const std::string& prefix, std::span<const Topic> topics)
    : writer_(out, "", "drift") {
  std::array<std::uint16_t, 8> schemas{};  // by Schema
  for (const Topic topic : topics) {
    const Schema s = topic_info(topic).schema;
    std::uint16_t& id = schemas.at(static_cast<std::size_t>(s));
    if (id == 0) id = writer_.add_schema(schema_name(s), "jsonschema", schema_text(s));
    channels_.at(static_cast<std::size_t>(topic)) = writer_.add_channel(id, topic_name(prefix, topic), "json");
  }
}

void McapSink::publish(Topic topic, TimeNs t, std::string payload) {
  const std::uint16_t channel = channels_.at(static_cast<std::size_t>(topic));
  if (channel != 0) writer_.write(channel, t, payload);
}

}  // namespace drift::foxglove
