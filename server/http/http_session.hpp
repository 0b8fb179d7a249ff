#pragma once
// One HTTP connection: reads requests (headers under a deadline, JSON bodies in memory up
// to a limit, uploads streamed to a file), checks the token, hands them to RestApi, writes
// the answers, keeps the connection alive, and hands a WebSocket upgrade to server/ws.
#include <boost/asio/ip/tcp.hpp>

#include "server/http/server_context.hpp"

namespace drift::http {

void start_http_session(boost::asio::ip::tcp::socket socket, ServerContext& ctx);

// Constant-time comparison of a presented token with the configured one.
bool token_matches(const std::string& presented, const std::string& expected);

}  // namespace drift::http
