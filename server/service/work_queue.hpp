#pragma once
// A bounded queue drained by a fixed pool of worker threads. Relocalization requests are independent and
// CPU-bound: one worker per core answers them; a full queue refuses new work at once (the boat is told
// "busy" and sends its next scan) instead of letting latency grow without bound.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rivermap::service {

template <typename Job>
class WorkQueue {
 public:
  /// `handler(job, worker)` runs on worker thread `worker` (0 .. workers - 1), e.g. to use that worker's
  /// own relocalizer and buffers.
  WorkQueue(std::size_t workers, std::size_t capacity, std::function<void(Job&, std::size_t)> handler)
      : capacity_(capacity), handler_(std::move(handler)) {
    for (std::size_t i = 0; i < workers; ++i) threads_.emplace_back([this, i] { drain(i); });
  }
  ~WorkQueue() { stop(); }
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  /// False when the queue is full or stopping (the job is not taken).
  bool push(Job job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_ || jobs_.size() >= capacity_) return false;
      jobs_.push_back(std::move(job));
    }
    ready_.notify_one();
    return true;
  }

  /// Finishes the jobs being handled, drops the queued ones, joins the workers. Idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      jobs_.clear();
    }
    ready_.notify_all();
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }

  std::size_t depth() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return jobs_.size();
  }
  std::size_t workers() const { return threads_.size(); }

 private:
  void drain(std::size_t worker) {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      handler_(job, worker);
    }
  }

  const std::size_t capacity_;
  std::function<void(Job&, std::size_t)> handler_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace rivermap::service
