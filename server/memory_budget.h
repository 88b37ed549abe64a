// Server-wide memory budget (DUPIN_MEMORY_MB): every request reserves what it is about to hold
// (its body as it arrives, its parsed mesh as it grows, its pipeline's estimate before it is
// queued) and gives it back when done; a reservation that does not fit is refused (503, or 413
// when the request alone exceeds the budget), so no mix of requests drives the process into the
// OOM killer. The estimates are upper bounds measured on the pipeline (README "Reliability").
#pragma once
#include <cstddef>
#include <mutex>

namespace dupin::server {

class MemoryBudget {
 public:
  explicit MemoryBudget(size_t capacity) : capacity_(capacity) {}
  MemoryBudget(const MemoryBudget&) = delete;
  MemoryBudget& operator=(const MemoryBudget&) = delete;

  size_t capacity() const { return capacity_; }
  size_t used() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return used_;
  }
  //! Adds `bytes` when they fit; false (nothing reserved) otherwise. Capacity 0 = unbounded.
  bool try_reserve(size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (capacity_ > 0 && (bytes > capacity_ || used_ > capacity_ - bytes)) return false;
    used_ += bytes;
    return true;
  }
  void release(size_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    used_ -= bytes < used_ ? bytes : used_;
  }

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  size_t used_ = 0;
};

//! One request's share of the budget, released when destroyed.
class Reservation {
 public:
  explicit Reservation(MemoryBudget& b) : budget_(&b) {}
  ~Reservation() { budget_->release(held_); }
  Reservation(const Reservation&) = delete;
  Reservation& operator=(const Reservation&) = delete;

  //! Grows (or shrinks) the reservation to `total` bytes; false when the growth does not fit
  //! (the reservation is then unchanged).
  bool resize(size_t total) {
    if (total <= held_) {
      budget_->release(held_ - total);
      held_ = total;
      return true;
    }
    if (!budget_->try_reserve(total - held_)) return false;
    held_ = total;
    return true;
  }
  size_t held() const { return held_; }
  //! Whether `total` bytes could ever fit (the budget's whole capacity).
  bool ever_fits(size_t total) const { return budget_->capacity() == 0 || total <= budget_->capacity(); }

 private:
  MemoryBudget* budget_;
  size_t held_ = 0;
};

}  // namespace dupin::server
