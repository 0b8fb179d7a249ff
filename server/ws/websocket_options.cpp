#include "server/ws/websocket_options.hpp"

#include <boost/beast/websocket.hpp>
#include <chrono>

namespace drift::ws {

namespace beast = boost::beast;
namespace websocket = boost::beast::websocket;

void set_server_options(websocket::stream<beast::tcp_stream>& ws, std::size_t max_message_bytes, const char* subprotocol) {
  websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
  t.idle_timeout = std::chrono::seconds(60);
  t.keep_alive_pings = true;
  ws.set_option(t);
  ws.read_message_max(max_message_bytes);
  ws.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& res) {
    res.set(beast::http::field::server, "drift");
    if (subprotocol) res.set(beast::http::field::sec_websocket_protocol, subprotocol);
  }));
}

}  // namespace drift::ws
