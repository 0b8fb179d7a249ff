#pragma once
// A Foxglove WebSocket session at /api/v1/foxglove (subprotocol foxglove.websocket.v1,
// docs/foxglove.md): serverInfo, then advertise / unadvertise of every live run's channels
// as they come and go, subscribe / unsubscribe from the client, and message data frames.
// Problems get a status op and the session carries on. Writes go one at a time through a
// ClientQueue: a slow client loses messages, never memory, and never slows anyone else.
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/message.hpp>
#include <string_view>

#include "server/http/server_context.hpp"

namespace drift::ws {

inline constexpr char kFoxgloveSubprotocol[] = "foxglove.websocket.v1";

// Whether a Sec-WebSocket-Protocol header offers the Foxglove subprotocol.
bool offers_foxglove_subprotocol(std::string_view header);

void start_foxglove_session(boost::asio::ip::tcp::socket socket,
                            boost::beast::http::request<boost::beast::http::empty_body> upgrade,
                            boost::beast::flat_buffer buffer, http::ServerContext& ctx);

}  // namespace drift::ws
