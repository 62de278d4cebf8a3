#pragma once
// SHA-256 of tile files, as lowercase hex (64 characters): what map.json stores and verifyTile compares.
// OpenSSL's libcrypto does the hashing (a reviewed implementation; the header stays free of OpenSSL).
#include <filesystem>
#include <string>
#include <string_view>

namespace rivermap::map {

std::string sha256Hex(std::string_view bytes);
/// Streams the file; throws InputError naming it when it cannot be read.
std::string sha256FileHex(const std::filesystem::path& file);
/// 64 lowercase hex digits.
bool isSha256Hex(std::string_view text);

}  // namespace rivermap::map
