#pragma once
// The console's HTTP server (Boost.Beast, one I/O thread): the page's files from a folder, the JSON API through
// a handler, and a WebSocket (/ws) to which broadcast() pushes text messages. With a token set, every request
// (files, API and WebSocket) needs it (access_token.hpp); without one it answers only on a loopback address.
// Beast stays in the .cpp: this header is cheap to include.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace rivermap::console {

struct HttpReply {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
};

/// Answers a GET of `path` (without its query string) under /api/ or /tiles/; nullopt: no such resource (404).
using ApiHandler = std::function<std::optional<HttpReply>(const std::string& path)>;

struct HttpSettings {
  std::string address = "127.0.0.1";
  unsigned short port = 8088;  ///< 0: any free port (see HttpServer::port)
  std::string token;           ///< empty: no token asked (only allowed on a loopback address)
  std::filesystem::path web_root;
};

class HttpServer {
 public:
  /// Listens at once; throws std::runtime_error naming the address when it cannot, or when a non-loopback
  /// address is asked for without a token.
  HttpServer(HttpSettings settings, ApiHandler api);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  unsigned short port() const;
  /// Sends `text` to every open WebSocket (any thread). A client more than kMaxQueued messages behind is closed.
  void broadcast(std::string text);
  std::size_t webSocketClients() const;
  static constexpr std::size_t kMaxQueued = 64;

  struct Impl;  ///< defined in the .cpp (the sessions there use it)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rivermap::console
