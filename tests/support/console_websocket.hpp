#pragma once
// A WebSocket client of rivermap-console's /ws on loopback (Boost.Beast, blocking), for the console's tests and
// its benchmark.
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <string>

namespace rivermap::test {

class ConsoleWebSocket {
 public:
  explicit ConsoleWebSocket(unsigned short port) : resolver_(io_), ws_(io_) {
    boost::asio::connect(ws_.next_layer(), resolver_.resolve("127.0.0.1", std::to_string(port)));
    ws_.handshake("127.0.0.1", "/ws");
  }
  /// The next text message (blocks).
  std::string read() {
    buffer_.clear();
    ws_.read(buffer_);
    return boost::beast::buffers_to_string(buffer_.data());
  }
  void close() { ws_.close(boost::beast::websocket::close_code::normal); }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::resolver resolver_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_;
  boost::beast::flat_buffer buffer_;
};

}  // namespace rivermap::test
