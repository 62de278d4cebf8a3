#include "server/map_update/change_evidence_file.hpp"

#include "server/map_store/binary_codec.hpp"

namespace rivermap::map_update {
namespace {

constexpr char kMagic[] = "rivermap-change-evidence";
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint32_t kByteOrderMark = 0x01020304u;
constexpr std::uint64_t kMaxBoats = 1u << 20, kMaxNameBytes = 256, kMaxTracked = 1u << 28;

void putText(map_store::BinaryWriter& out, const std::string& text) { out.putVector(std::vector<char>(text.begin(), text.end())); }

std::string getText(map_store::BinaryReader& in, const char* field, std::uint64_t max_bytes) {
  const auto chars = in.getVector<char>(field, max_bytes);
  return std::string(chars.begin(), chars.end());
}

}  // namespace

std::string ChangeEvidenceFile::encode(const ChangeEvidence& evidence, long long map_version) {
  map_store::BinaryWriter out;
  putText(out, kMagic);
  out.put(kFormatVersion);
  out.put(kByteOrderMark);
  out.put<std::int64_t>(map_version);
  out.put(evidence.config_.voxel_m);
  out.put<std::int64_t>(evidence.newest_day_);
  out.put<std::uint64_t>(evidence.boat_names_.size());
  for (const auto& name : evidence.boat_names_) putText(out, name);
  out.put<std::uint64_t>(evidence.tracked_.size());
  for (const auto& [key, tracked] : evidence.tracked_) {
    out.put(key);
    out.put<std::uint8_t>(tracked.map_occupied ? 1 : 0);
    out.put<std::uint64_t>(tracked.votes.size());
    for (const auto& v : tracked.votes) {
      out.put(v.boat);
      out.put(v.day);
      out.put(v.changed);
      out.put(v.same);
      out.put(v.first_changed_s);
      out.put(v.last_changed_s);
    }
    out.putVector(tracked.points_m);
    out.put(tracked.returns.sum_m);
    out.put(tracked.returns.sum_outer_m2);
    out.put(tracked.returns.count);
  }
  return std::string(out.bytes());
}

bool ChangeEvidenceFile::decode(const std::string& bytes, const std::string& source, long long map_version,
                                ChangeEvidence& evidence) {
  map_store::BinaryReader in(bytes, source);
  if (getText(in, "magic", 64) != kMagic) in.fail("magic", "is not '" + std::string(kMagic) + "': not a change evidence file");
  if (const auto version = in.get<std::uint32_t>("format_version"); version != kFormatVersion)
    in.fail("format_version", "is " + std::to_string(version) + ", this program reads " + std::to_string(kFormatVersion));
  if (in.get<std::uint32_t>("byte_order") != kByteOrderMark) in.fail("byte_order", "is not this machine's");
  if (in.get<std::int64_t>("map_version") != map_version) return false;
  if (const double voxel_m = in.get<double>("voxel_m"); voxel_m != evidence.config_.voxel_m)
    in.fail("voxel_m", "is " + std::to_string(voxel_m) + " m, the evidence's " + std::to_string(evidence.config_.voxel_m));
  ChangeEvidence loaded(evidence.config_);
  loaded.newest_day_ = in.get<std::int64_t>("newest_day");
  const auto boats = in.get<std::uint64_t>("boats");
  if (boats > kMaxBoats) in.fail("boats", "is " + std::to_string(boats) + ", more than " + std::to_string(kMaxBoats));
  for (std::uint64_t i = 0; i < boats; ++i) loaded.boatIndex(getText(in, "boat_name", kMaxNameBytes));
  const auto tracked = in.get<std::uint64_t>("tracked");
  if (tracked > kMaxTracked) in.fail("tracked", "is " + std::to_string(tracked) + ", more than " + std::to_string(kMaxTracked));
  for (std::uint64_t i = 0; i < tracked; ++i) {
    const auto key = in.get<VoxelKey>("voxel_key");
    ChangeEvidence::Tracked& t = loaded.tracked_[key];
    t.map_occupied = in.get<std::uint8_t>("map_occupied") != 0;
    const auto votes = in.get<std::uint64_t>("votes");
    if (votes == 0 || votes > evidence.config_.max_votes_per_voxel)
      in.fail("votes", "is " + std::to_string(votes) + ", not within 1 .. " + std::to_string(evidence.config_.max_votes_per_voxel));
    for (std::uint64_t j = 0; j < votes; ++j) {
      ChangeEvidence::DayVote v;
      v.boat = in.get<std::uint32_t>("vote_boat");
      if (v.boat >= boats) in.fail("vote_boat", "is " + std::to_string(v.boat) + ", beyond the " + std::to_string(boats) + " boats");
      v.day = in.get<std::int64_t>("vote_day");
      v.changed = in.get<std::uint32_t>("vote_changed");
      v.same = in.get<std::uint32_t>("vote_same");
      v.first_changed_s = in.get<double>("vote_first_changed_s");
      v.last_changed_s = in.get<double>("vote_last_changed_s");
      t.votes.push_back(v);
    }
    t.points_m = in.getVector<Eigen::Vector3f>("points_m", evidence.config_.points_per_voxel);
    t.returns.sum_m = in.get<Eigen::Vector3d>("returns_sum_m");
    t.returns.sum_outer_m2 = in.get<Eigen::Matrix3d>("returns_sum_outer_m2");
    t.returns.count = in.get<std::uint32_t>("returns_count");
  }
  if (!in.atEnd()) in.fail("end", "has bytes after the last voxel");
  evidence.newest_day_ = loaded.newest_day_;
  evidence.boat_names_ = std::move(loaded.boat_names_);
  evidence.boat_index_ = std::move(loaded.boat_index_);
  evidence.tracked_ = std::move(loaded.tracked_);
  return true;
}

}  // namespace rivermap::map_update
