#pragma once
// The console's access token: a request is let in when it carries the token as "Authorization: Bearer <token>",
// as the cookie the console sets ("rivermap_token"), or as "?token=<token>" in its URL (how a browser opens the
// page the first time). The comparison takes the same time wherever the strings differ.
#include <optional>
#include <string>
#include <string_view>

namespace rivermap::console {

inline constexpr const char* kTokenCookie = "rivermap_token";

/// The token a request carries, from its Authorization header, its Cookie header or its query string, in that order.
std::optional<std::string> requestToken(std::string_view authorization, std::string_view cookie, std::string_view query);

/// True when `given` equals `expected`; its time depends only on the lengths.
bool tokenMatches(std::string_view expected, std::string_view given);

/// True for 127.0.0.0/8, ::1 and "localhost": addresses no other machine can reach.
bool isLoopbackAddress(const std::string& address);

/// Percent-decoding of one query-string value ('+' is a space); malformed escapes are kept as they are.
std::string decodeQueryValue(std::string_view text);

}  // namespace rivermap::console
