#include "server/service/upload_throttle.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

namespace rivermap::service {

void UploadThrottle::forgetIdle(double now_s) {
  for (auto it = buckets_.begin(); it != buckets_.end();)
    it = now_s - it->second.updated_s > kForget_s ? buckets_.erase(it) : std::next(it);
}

bool UploadThrottle::admit(const std::string& boat_id, double now_s) {
  auto found = buckets_.find(boat_id);
  if (found == buckets_.end()) {
    if (buckets_.size() >= kMaxBoats) forgetIdle(now_s);
    if (buckets_.size() >= kMaxBoats) {  // thousands of boat ids at once: not a fleet, refuse the newcomers
      ++refused_;
      return false;
    }
    found = buckets_.emplace(boat_id, Bucket{config_.burst, now_s}).first;
  }
  Bucket& bucket = found->second;
  bucket.tokens = std::min(config_.burst, bucket.tokens + (now_s - bucket.updated_s) * config_.max_rate_hz);
  bucket.updated_s = now_s;
  if (bucket.tokens >= 1.0) {
    bucket.tokens -= 1.0;
    return true;
  }
  ++bucket.refused_unnoticed;
  ++refused_;
  return false;
}

std::uint64_t UploadThrottle::refusedSinceLastNotice(const std::string& boat_id, double now_s, double notice_period_s) {
  const auto found = buckets_.find(boat_id);
  if (found == buckets_.end() || now_s - found->second.noticed_s < notice_period_s) return 0;
  found->second.noticed_s = now_s;
  return std::exchange(found->second.refused_unnoticed, 0);
}

}  // namespace rivermap::service
