// The progress stream of POST /v1/remesh (Accept: application/x-ndjson or text/event-stream),
// against an in-process server: events well-formed and in order, the same result as a plain
// request last, errors as the last line, plain 4xx before the job starts, and a client that
// leaves mid-stream freeing its worker.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <thread>

#include "generate/generators.h"
#include "io/mesh_io.h"
#include "server.h"
#include "server_test_util.h"
// After Eigen: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

using namespace dupin;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// A dome of 2 n² triangles: at n = 40 a few hundred milliseconds of work in every stage.
PolyMesh dome(int n = 40) {
  PolyMesh p;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = 10.0 * i / n - 5, y = 10.0 * j / n - 5;
      p.V.push_back({x, y, std::sqrt(144.0 - x * x - y * y) - 12});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      p.F.push_back({a, b, d});
      p.F.push_back({a, d, c});
    }
  return p;
}

std::string body_of(const PolyMesh& m, json params = json::object()) {
  return json{{"mesh", mesh_to_json(m)}, {"params", params}}.dump();
}

server::ServerConfig config(int workers, int queue) {
  server::ServerConfig cfg;
  cfg.host = "127.0.0.1";
  cfg.port = 0;
  cfg.workers = workers;
  cfg.queue = queue;
  cfg.timeout_s = 120;
  cfg.log_format = "none";
  cfg.test_hooks = true;
  return cfg;
}

struct Streamed {
  int status = -1;
  std::string content_type, body;
};

// POST /v1/remesh asking for `accept`; httplib's client undoes the chunking.
Streamed post(int port, const std::string& body, const std::string& accept) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(120, 0);
  auto r = c.Post("/v1/remesh", {{"Accept", accept}}, body, "application/json");
  if (!r) return {};
  return {r->status, r->get_header_value("Content-Type"), r->body};
}

// The stream's lines as JSON; SSE lines lose their "data: " and the blank line after them.
std::vector<json> events_of(const std::string& body, bool sse = false) {
  std::vector<json> out;
  std::istringstream in(body);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (sse) {
      EXPECT_EQ(line.rfind("data: ", 0), 0u) << line;
      line = line.substr(6);
    }
    out.push_back(json::parse(line, nullptr, false));
    EXPECT_FALSE(out.back().is_discarded()) << line;
  }
  return out;
}

// What a run produces, without its timings.
json without_times(json j) {
  j.erase("times");
  j.erase("event");
  if (j.contains("statistics")) j["statistics"].erase("times");
  return j;
}

// Stage starts and ends pair up in order; fractions lie strictly inside (0, 1), belong to the open
// stage and never decrease within it.
void expect_well_formed(const std::vector<json>& events) {
  std::string open;
  double last = 0;
  int stages = 0, fractions = 0;
  for (size_t i = 0; i + 1 < events.size(); ++i) {
    const json& e = events[i];
    ASSERT_TRUE(e.contains("event")) << e.dump();
    const std::string kind = e["event"];
    if (kind == "stage") {
      if (e["status"] == "start") {
        EXPECT_EQ(open, "") << "stage " << e["stage"] << " starts inside " << open;
        open = e["stage"];
        last = 0;
      } else {
        EXPECT_EQ(e["status"], "done");
        EXPECT_EQ(e["stage"], open);
        EXPECT_GE(e["seconds"].get<double>(), 0.0);
        open.clear();
        ++stages;
      }
    } else if (kind == "progress") {
      EXPECT_EQ(e["stage"], open) << e.dump();
      const double f = e["fraction"];
      EXPECT_GT(f, 0.0);
      EXPECT_LT(f, 1.0);
      EXPECT_GE(f, last) << e.dump();
      last = f;
      ++fractions;
    } else {
      EXPECT_TRUE(kind == "queued" || kind == "alive") << e.dump();
    }
  }
  EXPECT_EQ(open, "");
  EXPECT_EQ(stages, 11);  // validate, features .. measure, one component
  EXPECT_GT(fractions, 5) << "long stages report fractions";
}

TEST(ServerProgress, StreamsStagesThenTheSameResultAsAPlainRequest) {
  server::Server srv(config(1, 2));
  const int port = srv.start();
  const std::string body = body_of(dome());
  const Streamed s = post(port, body, "application/x-ndjson");
  ASSERT_EQ(s.status, 200) << s.body.substr(0, 400);
  EXPECT_EQ(s.content_type, "application/x-ndjson");
  const std::vector<json> events = events_of(s.body);
  ASSERT_GT(events.size(), 20u);
  expect_well_formed(events);
  std::map<std::string, int> fractions;
  for (const json& e : events)
    if (e["event"] == "progress") ++fractions[e["stage"]];
  for (const char* stage : {"extract", "planarize", "measure"}) EXPECT_GT(fractions[stage], 0) << stage;
  for (const auto& [stage, n] : fractions) EXPECT_LE(n, 60) << stage << ": throttled";

  const json& last = events.back();
  ASSERT_EQ(last["event"], "result") << last.dump().substr(0, 400);
  // The event's name leads its line, for clients that look before they parse.
  EXPECT_NE(s.body.find("\n{\"event\":\"result\","), std::string::npos);
  const Streamed plain = post(port, body, "application/json");
  ASSERT_EQ(plain.status, 200);
  EXPECT_EQ(without_times(last), without_times(json::parse(plain.body)));
}

TEST(ServerProgress, ServerSentEventsCarryTheSameEvents) {
  server::Server srv(config(1, 2));
  const int port = srv.start();
  const Streamed s = post(port, body_of(dome(12), {{"method", "tpi"}}), "text/event-stream");
  ASSERT_EQ(s.status, 200);
  EXPECT_EQ(s.content_type, "text/event-stream");
  const std::vector<json> events = events_of(s.body, true);
  ASSERT_GE(events.size(), 7u);  // validate, tpi, measure: start and done; the result
  EXPECT_EQ(events.back()["event"], "result");
  EXPECT_TRUE(events.back().contains("mesh"));
}

TEST(ServerProgress, AFailureInAStageIsTheLastLine) {
  server::Server srv(config(1, 2));
  const int port = srv.start();
  const Streamed s = post(port, body_of(dome(12), {{"_test_fail_stage", "extract"}}), "application/x-ndjson");
  ASSERT_EQ(s.status, 200);
  const std::vector<json> events = events_of(s.body);
  ASSERT_GE(events.size(), 2u);
  const json& last = events.back();
  EXPECT_EQ(last["event"], "error") << last.dump();
  EXPECT_EQ(last["status"], 500);
  EXPECT_EQ(last["error"]["code"], "internal");
  EXPECT_NE(last["error"]["message"].get<std::string>().find("id "), std::string::npos) << last.dump();
  const json& before = events[events.size() - 2];
  EXPECT_EQ(before["event"], "stage");
  EXPECT_EQ(before["stage"], "extract");
  EXPECT_EQ(before["status"], "start");
}

TEST(ServerProgress, ErrorsKnownBeforeTheJobArePlainAnswers) {
  server::Server srv(config(1, 2));
  const int port = srv.start();
  const Streamed bad = post(port, body_of(dome(4), {{"hex_size", -1}}), "application/x-ndjson");
  EXPECT_EQ(bad.status, 400);
  EXPECT_EQ(bad.content_type, "application/json");
  EXPECT_EQ(json::parse(bad.body)["error"]["code"], "invalid_input");
  const Streamed broken = post(port, "{\"mesh\":", "application/x-ndjson");
  EXPECT_EQ(broken.status, 400);
  EXPECT_EQ(broken.content_type, "application/json");
}

// Writes a raw request and reads until `until` shows up in the answer (or the peer closes).
std::string send_and_read_until(int fd, const std::string& request, const std::string& until) {
  EXPECT_EQ(::send(fd, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
  std::string got;
  char buf[4096];
  while (got.find(until) == std::string::npos) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}

double busy_workers(int port) {
  httplib::Client c("127.0.0.1", port);
  auto m = c.Get("/metrics");
  return m ? test::prom_value(m->body, "dupin_workers_busy") : -1;
}

TEST(ServerProgress, AClientThatLeavesMidStreamFreesTheWorker) {
  server::Server srv(config(1, 0));
  const int port = srv.start();
  // The job holds its only worker for a minute (cancellably) unless the stream cancels it.
  const std::string body = body_of(dome(8), {{"_test_sleep_ms", 60000}});
  const std::string request = "POST /v1/remesh HTTP/1.1\r\nHost: x\r\nAccept: application/x-ndjson\r\n"
                              "Content-Type: application/json\r\nContent-Length: " +
                              std::to_string(body.size()) + "\r\n\r\n" + body;
  const int fd = connect_to(port);
  const std::string head = send_and_read_until(fd, request, "\r\n\r\n");
  EXPECT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << head;
  EXPECT_NE(head.find("Transfer-Encoding: chunked"), std::string::npos) << head;
  for (int w = 0; w < 400 && busy_workers(port) < 1; ++w) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(busy_workers(port), 1);
  ::close(fd);
  bool freed = false;
  for (int w = 0; w < 1000 && !freed; ++w) {  // at most 10 s of the minute
    freed = busy_workers(port) == 0;
    if (!freed) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(freed) << "the worker still runs the abandoned job";
  // And the next request (no queue: refused if the worker were taken) is served.
  const Streamed next = post(port, body_of(dome(6), {{"method", "tpi"}}), "application/x-ndjson");
  EXPECT_EQ(next.status, 200);
  EXPECT_EQ(events_of(next.body).back()["event"], "result");
}

}  // namespace
