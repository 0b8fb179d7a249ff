#pragma once
// The options every server-side WebSocket of Drift's takes, in one place: a client that
// neither reads nor answers pings for a minute is dropped, messages in are capped, and the
// handshake answers with Server: drift (and the subprotocol, when the session speaks one).
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <cstddef>

namespace drift::ws {

void set_server_options(boost::beast::websocket::stream<boost::beast::tcp_stream>& ws, std::size_t max_message_bytes,
                        const char* subprotocol = nullptr);

}  // namespace drift::ws
