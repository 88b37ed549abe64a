// The streamed progress answer of POST /v1/remesh (see progress_stream.h).
#include "progress_stream.h"

#include "api.h"
#include "peer.h"

namespace dupin::server {

using Clock = std::chrono::steady_clock;

ProgressCallback ProgressEvents::callback() {
  return [this](const std::string& stage, double fraction) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fraction == 0.0) {
      started_[stage] = Clock::now();
      queue_.push_back({{"event", "stage"}, {"stage", stage}, {"status", "start"}});
    } else if (fraction == 1.0) {
      const auto it = started_.find(stage);
      const double s = it == started_.end() ? 0.0 : std::chrono::duration<double>(Clock::now() - it->second).count();
      queue_.push_back({{"event", "stage"}, {"stage", stage}, {"status", "done"}, {"seconds", s}});
    } else {
      nlohmann::json e = {{"event", "progress"}, {"stage", stage}, {"fraction", fraction}};
      if (!queue_.empty() && queue_.back()["event"] == "progress" && queue_.back()["stage"] == stage)
        queue_.back() = std::move(e);
      else
        queue_.push_back(std::move(e));
    }
  };
}

std::vector<nlohmann::json> ProgressEvents::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<nlohmann::json> out;
  out.swap(queue_);
  return out;
}

std::string stream_line(const nlohmann::json& event, bool sse) {
  return (sse ? "data: " : "") + safe_dump(event) + (sse ? "\n\n" : "\n");
}

std::string result_event(const nlohmann::json& result, bool sse) {
  std::string body = safe_dump(result);
  body = body.size() > 2 ? "{\"event\":\"result\"," + body.substr(1) : "{\"event\":\"result\"}";
  return (sse ? "data: " : "") + body + (sse ? "\n\n" : "\n");
}

namespace {

constexpr auto kKeepAlive = std::chrono::seconds(5);

// What the provider and the releaser share; it lives as long as the response.
struct StreamState {
  ServerContext& ctx;
  const httplib::Request* req;  //!< valid while httplib writes this request's response
  PipelineRunner::Submission submission;
  std::shared_ptr<ProgressEvents> events;
  std::shared_ptr<InFlight> guard;
  bool sse;
  bool finished = false;  //!< the last line went out, or the job's end was seen
};

// Writes lines to the sink; false once a write failed (the client is gone).
class LineWriter {
 public:
  explicit LineWriter(httplib::DataSink& sink) : sink_(sink) {}
  bool write(const std::string& line) {
    ok_ = ok_ && (!sink_.is_writable || sink_.is_writable()) && sink_.write(line.data(), line.size());
    last_ = Clock::now();
    return ok_;
  }
  bool ok() const { return ok_; }
  bool idle() const { return Clock::now() - last_ >= kKeepAlive; }

 private:
  httplib::DataSink& sink_;
  bool ok_ = true;
  Clock::time_point last_ = Clock::now();
};

// The last line: the result, or the error body with its status.
std::string last_line(StreamState& st, PipelineRunner::Outcome& out) {
  if (out.result) {
    try {
      return result_event(api::answer_to_json(*out.result, out.more, out.seed), st.sse);
    } catch (const Error& e) {
      out.failure = failure_from(e);
    } catch (const std::exception& e) {
      out.failure = Failure(ErrorCode::Internal, std::string("response: ") + e.what());
    }
  }
  bool internal = false;
  Failure f = st.ctx.replies.record(out.failure, &internal);
  if (internal) f.field.clear();
  nlohmann::json e = api::error_json(f.code, f.message, f.field);
  e["event"] = "error";
  e["status"] = f.status;
  return stream_line(e, st.sse);
}

bool provide(StreamState& st, httplib::DataSink& sink) {
  LineWriter w(sink);
  PipelineRunner::Job& job = *st.submission.job;
  if (!PipelineRunner::started(job)) {
    const WorkerPool& pool = st.ctx.runner.pool();
    w.write(stream_line({{"event", "queued"}, {"workers_busy", pool.busy()}, {"queue_depth", pool.queued()}}, st.sse));
  }
  int fd = -2;  // looked up on the first tick, as the plain answer does
  auto client_there = [&] {
    for (const auto& e : st.events->take()) w.write(stream_line(e, st.sse));
    if (w.idle()) w.write(stream_line({{"event", "alive"}}, st.sse));
    if (fd == -2) fd = find_connection_fd(*st.req);
    return w.ok() && !peer_gone(fd);
  };
  PipelineRunner::Outcome out = st.ctx.runner.finish(job, st.submission.timeout, client_there);
  st.finished = true;
  if (!w.ok() || out.failure.status == 499) {
    request_log().error_code = api::wire_name(ErrorCode::Cancelled);
    return false;  // nobody reads on: httplib drops the connection
  }
  for (const auto& e : st.events->take()) w.write(stream_line(e, st.sse));
  if (!w.write(last_line(st, out))) return false;
  sink.done();
  return true;
}

}  // namespace

void stream_progress(ServerContext& ctx, const httplib::Request& req, httplib::Response& res,
                     PipelineRunner::Submission submission, std::shared_ptr<ProgressEvents> events,
                     std::shared_ptr<InFlight> guard, bool sse) {
  auto st = std::make_shared<StreamState>(
      StreamState{ctx, &req, std::move(submission), std::move(events), std::move(guard), sse});
  res.status = 200;
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");  // nginx: pass each line on as it comes
  res.set_chunked_content_provider(
      sse ? "text/event-stream" : "application/x-ndjson",
      [st](size_t, httplib::DataSink& sink) { return provide(*st, sink); },
      // Also when the provider never ran (the client left before the headers went out).
      [st](bool) {
        if (!st->finished) st->ctx.runner.abandon(*st->submission.job);
      });
}

}  // namespace dupin::server
