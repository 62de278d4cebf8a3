#pragma once
// The service manager's side of sd_notify, for the boats rivermap-fleet starts: a datagram socket in the
// abstract namespace (no file to clean up, no path-length limit) whose name a child gets as NOTIFY_SOCKET,
// and the READY=1 it sends once it is sailing.
#include <string>

namespace rivermap::fleet {

class NotifyListener {
 public:
  /// Throws std::runtime_error when the socket cannot be made.
  explicit NotifyListener(const std::string& name);
  ~NotifyListener();
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;

  /// The value for the child's NOTIFY_SOCKET ("@name").
  std::string address() const { return "@" + name_; }
  /// Reads what has arrived; true once a READY=1 has been seen.
  bool ready();

 private:
  std::string name_;
  int fd_ = -1;
  bool ready_ = false;
};

}  // namespace rivermap::fleet
