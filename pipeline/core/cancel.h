// Cooperative cancellation and progress reporting passed down into long stages.
#pragma once
#include <algorithm>
#include <atomic>
#include <functional>
#include <string>

#include "core/errors.h"

namespace dupin {

//! Set by the caller (client disconnect, deadline, shutdown); stages poll it in long loops.
struct CancelToken {
  std::atomic<bool> cancelled{false};
  void cancel() { cancelled.store(true, std::memory_order_relaxed); }
  bool is_cancelled() const { return cancelled.load(std::memory_order_relaxed); }
};

//! Throws Cancelled if the token (may be null) has fired; `where` names the stage.
inline void check_cancel(const CancelToken* token, const char* where) {
  if (token && token->is_cancelled()) throw Cancelled(std::string(where) + ": cancelled");
}

//! Progress callback: stage name and fraction in [0, 1] of that stage. The driver calls it with
//! exactly 0 when a stage starts and exactly 1 when it ends; long stages call it in between
//! (through StageProgress) with fractions strictly inside (0, 1), never decreasing.
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

//! A long stage's own fractions, throttled: a call passes on only once the stage has advanced by
//! `step` since the last one passed on, so a stage reports tens of fractions, not thousands.
//! Fractions are kept inside (0, 1): 0 and 1 are the driver's start and end.
class StageProgress {
 public:
  StageProgress(const ProgressCallback& callback, std::string stage, double step = 0.02)
      : callback_(callback), stage_(std::move(stage)), step_(step) {}
  //! `fraction` of the whole stage.
  void operator()(double fraction) {
    if (!callback_) return;
    fraction = std::min(fraction, kLast);
    if (!(fraction >= last_ + step_)) return;
    last_ = fraction;
    callback_(stage_, fraction);
  }
  //! `fraction` of the part of the stage that spans [from, to] of it.
  void operator()(double from, double to, double fraction) {
    (*this)(from + (to - from) * std::clamp(fraction, 0.0, 1.0));
  }

 private:
  static constexpr double kLast = 0.999;
  const ProgressCallback callback_;
  const std::string stage_;
  const double step_;
  double last_ = 0;
};

}  // namespace dupin
