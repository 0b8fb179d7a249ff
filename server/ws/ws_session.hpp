#pragma once
// A WebSocket session at /api/v1/ws (docs/ws_protocol.md): commands in, typed messages
// out. One job at a time (a plan or a simulation); a plan streams its search batches
// (binary) and smoothing steps; a simulation streams frames in real time at the client's
// speed factor and takes pause / resume / step / obstacle edits while it runs. Writes go
// one at a time through an OutgoingQueue, so a slow client costs bounded memory and never
// slows another session. Everything is cancelled when the socket closes.
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/message.hpp>

#include "server/http/server_context.hpp"

namespace drift::ws {

void start_ws_session(boost::asio::ip::tcp::socket socket,
                      boost::beast::http::request<boost::beast::http::empty_body> upgrade,
                      boost::beast::flat_buffer buffer, http::ServerContext& ctx);

}  // namespace drift::ws
