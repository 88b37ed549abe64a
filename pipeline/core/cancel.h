// Cooperative cancellation and progress reporting passed down into long stages.
#pragma once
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

//! Progress callback: stage name and fraction in [0, 1] of that stage.
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

}  // namespace dupin
