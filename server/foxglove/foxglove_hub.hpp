#pragma once
// FoxgloveHub: the channels of every live run of one server, and the Foxglove clients
// subscribed to them (foxglove.websocket.v1). Runs advertise their topics as channels and
// publish; the hub forwards each message to the clients subscribed to its channel, and
// keeps the newest message of a latched topic (the map, the routes) for clients that
// subscribe later. Sending never waits on a client: each client's queue is its own.
// Thread-safe.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "server/foxglove/run_publisher.hpp"

namespace drift::foxglove {

// The side of a client connection the hub talks to.
class HubClient {
 public:
  virtual ~HubClient() = default;
  virtual void send_text(std::string json_text) = 0;  // an op: advertise, unadvertise, status
  virtual void send_binary(std::string bytes) = 0;    // a message data frame
};

// Opcode 0x01, u32 subscription id, u64 time stamp [ns], the payload (little-endian).
std::string message_data_frame(std::uint32_t subscription, TimeNs t, std::string_view payload);

class FoxgloveHub {
 public:
  std::string next_session_id();

  // Clients. attach() advertises every live channel to the client.
  void attach(const std::shared_ptr<HubClient>& client);
  void detach(const HubClient* client);
  // Each problem (an unknown channel, a subscription id in use) as a message for a status op.
  std::vector<std::string> subscribe(const HubClient* client,
                                     std::span<const std::pair<std::uint32_t, std::uint32_t>> subscription_to_channel);
  std::vector<std::string> unsubscribe(const HubClient* client, std::span<const std::uint32_t> subscriptions);

  // Runs.
  std::vector<std::uint32_t> advertise(const std::string& prefix, std::span<const Topic> topics);
  void unadvertise(std::span<const std::uint32_t> channels);
  void publish(std::uint32_t channel, TimeNs t, std::string_view payload);
  bool has_subscribers(std::uint32_t channel) const;

  std::size_t channel_count() const;
  std::size_t client_count() const;

 private:
  struct Channel {
    std::string topic;
    Topic kind;
    std::vector<std::pair<const HubClient*, std::uint32_t>> subscribers;  // client, its subscription id
    bool has_latest = false;
    TimeNs latest_time = 0;
    std::string latest;  // latched topics only
  };
  struct Client {
    std::weak_ptr<HubClient> link;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
  };

  mutable std::mutex mutex_;
  std::map<std::uint32_t, Channel> channels_;
  std::map<const HubClient*, Client> clients_;
  std::uint32_t next_channel_ = 1;
  std::uint64_t next_session_ = 1;
};

// A run's channels on the hub for as long as it lives: advertised when made, unadvertised
// when destroyed.
class HubSink : public TopicSink {
 public:
  HubSink(FoxgloveHub& hub, const std::string& session_id, std::span<const Topic> topics);
  ~HubSink() override;
  HubSink(const HubSink&) = delete;
  HubSink& operator=(const HubSink&) = delete;
  void publish(Topic topic, TimeNs t, std::string payload) override;
  bool wants(Topic topic) const override;

 private:
  FoxgloveHub& hub_;
  std::vector<std::uint32_t> ids_;
  std::array<std::uint32_t, 16> by_topic_{};  // 0: not advertised
};

}  // namespace drift::foxglove
