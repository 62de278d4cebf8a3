#include "client/link/tile_cache.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/json_file.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::link {

namespace {
constexpr const char* kIndexFile = "held.json";
}

TileCache::TileCache(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::filesystem::create_directories(folder_ / "tiles");
  const auto index = folder_ / kIndexFile;
  if (!std::filesystem::exists(index)) return;
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(io::readFile(index));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(index.string() + ": not JSON: " + e.what());
  }
  if (!json.contains("tiles") || !json["tiles"].is_array()) throw InputError(index.string() + ": field tiles: missing");
  bool dropped = false;
  for (const auto& t : json["tiles"]) {
    try {
      const map::TileId id{t.at("ix").get<int>(), t.at("iy").get<int>()};
      HeldTile held{t.at("version").get<std::uint32_t>(), t.at("pcd_sha256").get<std::string>(),
                    t.at("bt_sha256").get<std::string>()};
      const auto pcd = filePath(id, rivermap_msg_TILE_PCD), bt = filePath(id, rivermap_msg_TILE_OCTOMAP);
      if (std::filesystem::exists(pcd) && std::filesystem::exists(bt) && map::sha256FileHex(pcd) == held.pcd_sha256 &&
          map::sha256FileHex(bt) == held.bt_sha256) {
        held_[id] = held.version;
        files_[id] = held;
      } else {
        dropped = true;
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(index.string() + ": field tiles[]: " + e.what());
    }
  }
  if (dropped) writeIndex();
}

std::filesystem::path TileCache::filePath(map::TileId id, rivermap_msg_TileFile file) const {
  return folder_ / "tiles" / (map::tileStem(id) + (file == rivermap_msg_TILE_PCD ? ".pcd" : ".bt"));
}

void TileCache::writeIndex() const {
  nlohmann::json tiles = nlohmann::json::array();
  for (const auto& [id, held] : files_)
    tiles.push_back({{"ix", id.ix}, {"iy", id.iy}, {"version", held.version}, {"pcd_sha256", held.pcd_sha256},
                     {"bt_sha256", held.bt_sha256}});
  io::writeFileAtomically(folder_ / kIndexFile, nlohmann::json{{"tiles", tiles}}.dump(1) + "\n");
}

std::vector<std::string> TileCache::takeErrors() {
  std::vector<std::string> out;
  out.swap(errors_);
  return out;
}

// Why a chunk's header cannot be right (empty when it can): its size and chunk count must agree, within bounds.
std::string TileCache::headerProblem(const rivermap_msg_TileChunk& chunk, bool in_flight) const {
  if (chunk.total_bytes > kMaxFileBytes)
    return "chunk claims a file of " + std::to_string(chunk.total_bytes) + " bytes, more than " + std::to_string(kMaxFileBytes);
  const std::uint64_t expected_chunks =
      (static_cast<std::uint64_t>(chunk.total_bytes) + rivermap_msg_kMaxChunkBytes - 1) / rivermap_msg_kMaxChunkBytes;
  if (chunk.chunk_count != std::max<std::uint64_t>(1, expected_chunks))
    return "chunk_count " + std::to_string(chunk.chunk_count) + " does not fit total_bytes " + std::to_string(chunk.total_bytes);
  if (!in_flight && assembling_.size() >= kMaxInFlight)
    return "more than " + std::to_string(kMaxInFlight) + " files in flight";
  return {};
}

void TileCache::accept(const rivermap_msg_TileChunk& chunk) {
  if (chunk.chunk_count == 0) {
    ++stats_.up_to_date_replies;
    return;
  }
  ++stats_.chunks_received;
  stats_.bytes_received += chunk.data._length;
  const map::TileId id{chunk.tile.ix, chunk.tile.iy};
  const auto key = std::make_pair(id, static_cast<int>(chunk.file));
  if (const std::string why = headerProblem(chunk, assembling_.count(key) > 0); !why.empty()) {
    ++stats_.rejected_files;
    errors_.push_back(map::tileStem(id) + ": " + why);
    return;
  }
  Assembly& a = assembling_[key];
  if (a.version != chunk.tile.version || a.chunk_count != chunk.chunk_count || a.total_bytes != chunk.total_bytes) {
    a = Assembly{};  // a new version (or a restarted transfer) replaces what was assembled
    a.version = chunk.tile.version;
    a.chunk_count = chunk.chunk_count;
    a.total_bytes = chunk.total_bytes;
    a.sha256 = chunk.sha256;
    a.bytes.assign(chunk.total_bytes, 0);
    a.have.assign(chunk.chunk_count, false);
  }
  const std::size_t begin = static_cast<std::size_t>(chunk.chunk_index) * rivermap_msg_kMaxChunkBytes;
  if (chunk.chunk_index >= a.chunk_count || begin + chunk.data._length > a.bytes.size()) {
    ++stats_.rejected_files;
    errors_.push_back(map::tileStem(id) + ": chunk " + std::to_string(chunk.chunk_index) + " outside the file");
    assembling_.erase(key);
    return;
  }
  if (!a.have[chunk.chunk_index]) {
    std::copy(chunk.data._buffer, chunk.data._buffer + chunk.data._length, a.bytes.begin() + static_cast<std::ptrdiff_t>(begin));
    a.have[chunk.chunk_index] = true;
    ++a.received;
  }
  if (a.received < a.chunk_count) return;

  const std::string_view bytes(reinterpret_cast<const char*>(a.bytes.data()), a.bytes.size());
  const std::string actual = map::sha256Hex(bytes);
  if (actual != a.sha256) {
    ++stats_.rejected_files;
    errors_.push_back(map::tileStem(id) + ": checksum mismatch after reassembly (" + actual + " instead of " + a.sha256 + ")");
    assembling_.erase(key);
    return;
  }
  io::writeFileAtomically(filePath(id, chunk.file), bytes);
  ++stats_.files_received;
  // A tile counts as held once both of its files of the same version are in.
  auto& done = completed_files_[id];
  if (done.first != a.version) done = {a.version, 0};
  done.second |= chunk.file == rivermap_msg_TILE_PCD ? 1 : 2;
  HeldTile& pending = pending_[id];
  pending.version = a.version;
  (chunk.file == rivermap_msg_TILE_PCD ? pending.pcd_sha256 : pending.bt_sha256) = a.sha256;
  assembling_.erase(key);
  if (done.second == 3) {
    held_[id] = done.first;
    files_[id] = pending;
    pending_.erase(id);
    completed_files_.erase(id);
    ++stats_.tiles_received;
    writeIndex();
  }
}

}  // namespace rivermap::link
