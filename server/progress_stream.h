// The streamed answer of POST /v1/remesh (Accept: application/x-ndjson or text/event-stream):
// the job's stage starts, fractions and ends as they happen, one JSON object a line (or a server-
// sent event's `data:` line), then the result or the error as the last one. Nothing is kept on
// the server: the stream is the request's own answer, and a client that leaves cancels its job.
#pragma once
#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "context.h"
#include "core/cancel.h"
#include "http.h"
#include "pipeline_runner.h"

namespace dupin::server {

//! One job's events, from its worker (the progress callback) to its connection thread.
class ProgressEvents {
 public:
  //! For the worker: a stage's 0 becomes {"event":"stage","status":"start"}, its 1 a "done" with
  //! the stage's seconds, anything between a {"event":"progress","fraction"}. A fraction that
  //! finds the previous one of its stage still unsent replaces it.
  ProgressCallback callback();
  //! Moves out the events so far, oldest first.
  std::vector<nlohmann::json> take();

 private:
  void push(nlohmann::json event);

  std::mutex mutex_;
  std::vector<nlohmann::json> queue_;
  std::map<std::string, std::chrono::steady_clock::time_point> started_;  //!< by stage
};

//! A line of the stream: `event` as one NDJSON line, or as an SSE `data:` line.
std::string stream_line(const nlohmann::json& event, bool sse);
//! The last line's event: the normal JSON result with "event":"result" first.
std::string result_event(const nlohmann::json& result, bool sse);

//! Answers 200 with a chunked stream: a "queued" event while the job waits for a worker, its
//! events as they come, {"event":"alive"} after 5 s without any, and the result (or the error,
//! with its HTTP status) last. A failed write or a closed connection cancels the job, which frees
//! its worker; `guard` (the request's in-flight count) is held until the stream ends.
void stream_progress(ServerContext& ctx, const httplib::Request& req, httplib::Response& res,
                     PipelineRunner::Submission submission, std::shared_ptr<ProgressEvents> events,
                     std::shared_ptr<InFlight> guard, bool sse);

}  // namespace dupin::server
