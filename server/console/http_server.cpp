#include "server/console/http_server.hpp"

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "server/console/access_token.hpp"

namespace rivermap::console {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

constexpr std::uint32_t kHeaderLimitBytes = 8 * 1024;
constexpr std::uint64_t kBodyLimitBytes = 16 * 1024;  // the console takes GETs only
constexpr auto kRequestTimeout = std::chrono::seconds(30);

const char* mimeType(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".woff2") return "font/woff2";
  return "application/octet-stream";
}

std::optional<std::string> readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string_view view(beast::string_view text) { return {text.data(), text.size()}; }

HttpReply errorReply(unsigned status, const std::string& message) {
  return {status, "application/json", nlohmann::json{{"error", message}}.dump()};
}

}  // namespace

class WebSocketSession;

struct HttpServer::Impl {
  HttpSettings settings;
  ApiHandler api;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::set<std::shared_ptr<WebSocketSession>> sockets;  ///< touched on the I/O thread only
  std::atomic<std::size_t> socket_count{0};
  unsigned short bound_port = 0;
  std::thread thread;

  void accept();
  HttpReply answer(const std::string& path);
  HttpReply staticFile(const std::string& path);
};

// One WebSocket client: the page. It only listens; what it sends is read and ignored, so that a close is seen.
class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket&& socket, HttpServer::Impl& server) : ws_(std::move(socket)), server_(server) {}

  void accept(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) {
      if (error) return;
      self->server_.sockets.insert(self);
      self->server_.socket_count = self->server_.sockets.size();
      self->read();
    });
  }

  void send(const std::shared_ptr<const std::string>& message) {
    if (closing_) return;
    if (queue_.size() >= HttpServer::kMaxQueued) {  // too slow to follow: it reconnects and loads a fresh snapshot
      close();
      return;
    }
    queue_.push_back(message);
    if (queue_.size() == 1) writeNext();
  }

  void close() {
    if (closing_) return;
    closing_ = true;
    forget();
    ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
  }

 private:
  void read() {
    ws_.async_read(incoming_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) {
        self->forget();
        return;
      }
      self->incoming_.clear();
      self->read();
    });
  }

  void writeNext() {
    ws_.text(true);
    ws_.async_write(asio::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) {
        self->forget();
        return;
      }
      self->queue_.pop_front();
      if (!self->queue_.empty() && !self->closing_) self->writeNext();
    });
  }

  void forget() {
    server_.sockets.erase(shared_from_this());
    server_.socket_count = server_.sockets.size();
  }

  websocket::stream<beast::tcp_stream> ws_;
  HttpServer::Impl& server_;
  beast::flat_buffer incoming_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool closing_ = false;
};

// One HTTP connection: reads requests one after another (keep-alive), answers each, or hands the connection to
// a WebSocketSession on an upgrade.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, HttpServer::Impl& server) : stream_(std::move(socket)), server_(server) {}

  void read() {
    parser_.emplace();
    parser_->header_limit(kHeaderLimitBytes);
    parser_->body_limit(kBodyLimitBytes);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->onRead(error);
    });
  }

 private:
  void onRead(beast::error_code error) {
    if (error == http::error::end_of_stream) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, error);
      return;
    }
    if (error) {
      if (error != beast::error::timeout && error != asio::error::operation_aborted)
        reply(errorReply(400, "malformed request"), false, {});
      return;
    }
    http::request<http::string_body> request = parser_->release();
    const std::string target(request.target());
    const std::size_t question = target.find('?');
    const std::string path = target.substr(0, question);
    const std::string query = question == std::string::npos ? "" : target.substr(question + 1);
    const auto token = requestToken(view(request[http::field::authorization]), view(request[http::field::cookie]), query);
    const std::string& expected = server_.settings.token;
    if (!expected.empty() && (!token || !tokenMatches(expected, *token))) {
      reply(errorReply(401, token ? "wrong access token" : "this console needs an access token"), false, {});
      return;
    }
    // A token that came in the URL becomes a cookie, so that the page's own requests carry it.
    const bool set_cookie = !expected.empty() && request[http::field::authorization].empty() &&
                            request[http::field::cookie].find(kTokenCookie) == beast::string_view::npos;
    if (websocket::is_upgrade(request)) {
      if (path != "/ws") {
        reply(errorReply(404, "the WebSocket is at /ws"), false, {});
        return;
      }
      stream_.expires_never();
      std::make_shared<WebSocketSession>(stream_.release_socket(), server_)->accept(std::move(request));
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      reply(errorReply(405, "the console answers GET only"), false, {});
      return;
    }
    HttpReply answer = server_.answer(path);
    if (request.method() == http::verb::head) answer.body.clear();
    reply(std::move(answer), request.keep_alive(), set_cookie ? *token : std::string());
  }

  void reply(HttpReply answer, bool keep_alive, const std::string& cookie_token) {
    auto response = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(answer.status), 11);
    response->set(http::field::server, "rivermap-console");
    response->set(http::field::content_type, answer.content_type);
    response->set(http::field::cache_control, "no-store");
    response->set("X-Content-Type-Options", "nosniff");
    if (answer.status == 401) response->set(http::field::www_authenticate, "Bearer realm=\"rivermap-console\"");
    if (!cookie_token.empty())
      response->set(http::field::set_cookie, std::string(kTokenCookie) + "=" + cookie_token + "; Path=/; HttpOnly; SameSite=Strict");
    response->keep_alive(keep_alive);
    response->body() = std::move(answer.body);
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code error, std::size_t) {
      if (error) return;
      if (response->keep_alive()) {
        self->read();
      } else {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      }
    });
  }

  beast::tcp_stream stream_;
  HttpServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void HttpServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
    if (error == asio::error::operation_aborted) return;
    if (!error) {
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);  // live messages go out at once, not after the peer's delayed ACK
      std::make_shared<HttpSession>(std::move(socket), *this)->read();
    }
    accept();
  });
}

HttpReply HttpServer::Impl::answer(const std::string& path) {
  if (path.rfind("/api/", 0) == 0 || path.rfind("/tiles/", 0) == 0) {
    try {
      if (auto reply = api(path)) return *reply;
    } catch (const std::exception& error) {
      return errorReply(500, error.what());
    }
    return errorReply(404, "no such resource: " + path);
  }
  return staticFile(path);
}

HttpReply HttpServer::Impl::staticFile(const std::string& path) {
  // Only plain names below the web root: no "..", no hidden files, no escapes.
  if (path.empty() || path[0] != '/' || path.find("..") != std::string::npos || path.find("/.") != std::string::npos ||
      path.find('%') != std::string::npos || path.find('\\') != std::string::npos)
    return errorReply(404, "no such file");
  const std::filesystem::path file = settings.web_root / (path == "/" ? "index.html" : path.substr(1));
  const auto body = readWholeFile(file);
  if (!body || std::filesystem::is_directory(file)) return errorReply(404, "no such file: " + path);
  return {200, mimeType(file), *body};
}

HttpServer::HttpServer(HttpSettings settings, ApiHandler api) : impl_(std::make_unique<Impl>()) {
  if (settings.token.empty() && !isLoopbackAddress(settings.address))
    throw std::runtime_error("listening on " + settings.address +
                             " (not a loopback address) needs an access token: give --token-file (docs/console.md)");
  impl_->settings = std::move(settings);
  impl_->api = std::move(api);
  const std::string where = impl_->settings.address + ":" + std::to_string(impl_->settings.port);
  try {
    const std::string host = impl_->settings.address == "localhost" ? "127.0.0.1" : impl_->settings.address;
    const tcp::endpoint endpoint(asio::ip::make_address(host), impl_->settings.port);
    impl_->acceptor.open(endpoint.protocol());
    impl_->acceptor.set_option(asio::socket_base::reuse_address(true));
    impl_->acceptor.bind(endpoint);
    impl_->acceptor.listen(asio::socket_base::max_listen_connections);
    impl_->bound_port = impl_->acceptor.local_endpoint().port();
  } catch (const std::exception& error) {
    throw std::runtime_error("cannot listen on " + where + ": " + error.what());
  }
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->io.run(); });
}

HttpServer::~HttpServer() {
  asio::post(impl_->io, [impl = impl_.get()] {
    beast::error_code ignored;
    impl->acceptor.close(ignored);
    const auto sockets = impl->sockets;
    for (const auto& socket : sockets) socket->close();
  });
  // Give the closes a moment to go out, then stop whatever is still pending.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  impl_->io.stop();
  impl_->thread.join();
}

unsigned short HttpServer::port() const { return impl_->bound_port; }

void HttpServer::broadcast(std::string text) {
  auto message = std::make_shared<const std::string>(std::move(text));
  asio::post(impl_->io, [impl = impl_.get(), message] {
    const auto sockets = impl->sockets;  // a send may close a session, which erases it from the set
    for (const auto& socket : sockets) socket->send(message);
  });
}

std::size_t HttpServer::webSocketClients() const { return impl_->socket_count.load(); }

}  // namespace rivermap::console
