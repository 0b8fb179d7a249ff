#include "server/foxglove/foxglove_hub.hpp"

#include <cstring>
#include <nlohmann/json.hpp>

namespace drift::foxglove {

using nlohmann::json;

namespace {

json channel_json(std::uint32_t id, const std::string& topic, Topic kind) {
  const Schema s = topic_info(kind).schema;
  return {{"id", id},
          {"topic", topic},
          {"encoding", "json"},
          {"schemaName", schema_name(s)},
          {"schema", schema_text(s)},
          {"schemaEncoding", "jsonschema"}};
}

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace

std::string message_data_frame(std::uint32_t subscription, TimeNs t, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back('\x01');
  put_le(out, subscription, 4);
  put_le(out, t, 8);
  out.append(payload);
  return out;
}

std::string FoxgloveHub::next_session_id() {
  std::lock_guard lock(mutex_);
  return std::to_string(next_session_++);
}

void FoxgloveHub::attach(const std::shared_ptr<HubClient>& client) {
  std::lock_guard lock(mutex_);
  clients_[client.get()].link = client;
  json channels = json::array();
  for (const auto& [id, c] : channels_) channels.push_back(channel_json(id, c.topic, c.kind));
  if (!channels.empty()) client->send_text(json{{"op", "advertise"}, {"channels", std::move(channels)}}.dump());
}

void FoxgloveHub::detach(const HubClient* client) {
  std::lock_guard lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  for (const auto& [sub, channel] : it->second.subscriptions) {
    if (auto c = channels_.find(channel); c != channels_.end()) {
      std::erase_if(c->second.subscribers, [&](const auto& s) { return s.first == client; });
    }
  }
  clients_.erase(it);
}

std::vector<std::string> FoxgloveHub::subscribe(const HubClient* client,
                                                std::span<const std::pair<std::uint32_t, std::uint32_t>> wanted) {
  std::vector<std::string> problems;
  std::lock_guard lock(mutex_);
  const auto cl = clients_.find(client);
  if (cl == clients_.end()) return problems;
  const auto link = cl->second.link.lock();
  for (const auto& [sub, channel] : wanted) {
    if (cl->second.subscriptions.contains(sub)) {
      problems.push_back("subscription id " + std::to_string(sub) + " is already in use");
      continue;
    }
    const auto ch = channels_.find(channel);
    if (ch == channels_.end()) {
      problems.push_back("no channel " + std::to_string(channel) + " (it ended, or it never was)");
      continue;
    }
    cl->second.subscriptions[sub] = channel;
    ch->second.subscribers.emplace_back(client, sub);
    if (ch->second.has_latest && link) link->send_binary(message_data_frame(sub, ch->second.latest_time, ch->second.latest));
  }
  return problems;
}

std::vector<std::string> FoxgloveHub::unsubscribe(const HubClient* client, std::span<const std::uint32_t> subs) {
  std::vector<std::string> problems;
  std::lock_guard lock(mutex_);
  const auto cl = clients_.find(client);
  if (cl == clients_.end()) return problems;
  for (const std::uint32_t sub : subs) {
    const auto it = cl->second.subscriptions.find(sub);
    if (it == cl->second.subscriptions.end()) {
      problems.push_back("no subscription " + std::to_string(sub));
      continue;
    }
    if (auto ch = channels_.find(it->second); ch != channels_.end()) {
      std::erase_if(ch->second.subscribers, [&](const auto& s) { return s.first == client && s.second == sub; });
    }
    cl->second.subscriptions.erase(it);
  }
  return problems;
}

std::vector<std::uint32_t> FoxgloveHub::advertise(const std::string& prefix, std::span<const Topic> topics) {
  std::vector<std::uint32_t> ids;
  json channels = json::array();
  std::lock_guard lock(mutex_);
  for (const Topic t : topics) {
    const std::uint32_t id = next_channel_++;
    Channel c{topic_name(prefix, t), t, {}, false, 0, {}};
    channels.push_back(channel_json(id, c.topic, t));
    channels_.emplace(id, std::move(c));
    ids.push_back(id);
  }
  const std::string text = json{{"op", "advertise"}, {"channels", std::move(channels)}}.dump();
  for (auto& [ptr, cl] : clients_) {
    if (auto link = cl.link.lock()) link->send_text(text);
  }
  return ids;
}

void FoxgloveHub::unadvertise(std::span<const std::uint32_t> ids) {
  std::lock_guard lock(mutex_);
  for (const std::uint32_t id : ids) {
    channels_.erase(id);
    // A subscription to a channel that is gone is gone with it.
    for (auto& [ptr, cl] : clients_) std::erase_if(cl.subscriptions, [&](const auto& s) { return s.second == id; });
  }
  const std::string text = json{{"op", "unadvertise"}, {"channelIds", ids}}.dump();
  for (auto& [ptr, cl] : clients_) {
    if (auto link = cl.link.lock()) link->send_text(text);
  }
}

void FoxgloveHub::publish(std::uint32_t channel, TimeNs t, std::string_view payload) {
  std::lock_guard lock(mutex_);
  const auto ch = channels_.find(channel);
  if (ch == channels_.end()) return;
  if (topic_info(ch->second.kind).latched) {
    ch->second.has_latest = true;
    ch->second.latest_time = t;
    ch->second.latest.assign(payload);
  }
  for (const auto& [client, sub] : ch->second.subscribers) {
    const auto cl = clients_.find(client);
    if (cl == clients_.end()) continue;
    if (auto link = cl->second.link.lock()) link->send_binary(message_data_frame(sub, t, payload));
  }
}

bool FoxgloveHub::has_subscribers(std::uint32_t channel) const {
  std::lock_guard lock(mutex_);
  const auto ch = channels_.find(channel);
  return ch != channels_.end() && !ch->second.subscribers.empty();
}

std::size_t FoxgloveHub::channel_count() const {
  std::lock_guard lock(mutex_);
  return channels_.size();
}

std::size_t FoxgloveHub::client_count() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

HubSink::HubSink(FoxgloveHub& hub, const std::string& session_id, std::span<const Topic> topics)
    : hub_(hub), ids_(hub.advertise(session_prefix(session_id), topics)) {
  for (std::size_t i = 0; i < topics.size(); ++i) by_topic_.at(static_cast<std::size_t>(topics[i])) = ids_[i];
}

HubSink::~HubSink() { hub_.unadvertise(ids_); }

void HubSink::publish(Topic topic, TimeNs t, std::string payload) {
  if (const std::uint32_t id = by_topic_.at(static_cast<std::size_t>(topic))) hub_.publish(id, t, payload);
}

bool HubSink::wants(Topic topic) const {
  const std::uint32_t id = by_topic_.at(static_cast<std::size_t>(topic));
  // Latched topics are kept for later subscribers even when nobody listens yet.
  return id != 0 && (topic_info(topic).latched || hub_.has_subscribers(id));
}

}  // namespace drift::foxglove
