// Fuzz bodies for the JSON request parser/validator and the Hops parser.
// The bodies of the libFuzzer targets, shared with the regression tests that replay saved
// crash inputs (tests/fuzz_regressions/): each returns normally or lets a non-dupin exception
// escape (a crash for libFuzzer, a failure for the test).
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include "fuzz_util.h"
#include "hops.h"
#include "io/validate.h"
#include "request.h"

namespace dupin::fuzz {

// libFuzzer target: the JSON request parser and validator (api/request.h): parse_json_request,
// params_from_query on a query made of the input's lines, options validation. The mesh is also
// validated (small face limit) as the server would before running the pipeline.
inline void json_request(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  expect_clean([&] {
    dupin::api::RemeshRequest r = dupin::api::parse_json_request(body);
    dupin::validate_options(r.options);
    if (r.mesh.F.size() > 4000) return;
    dupin::ValidateOptions vo = r.options.validate;
    vo.max_faces = 2000;
    dupin::validate_mesh(r.mesh, vo);
  });
  // The same bytes as a query string: "k=v" lines.
  expect_clean([&] {
    std::multimap<std::string, std::string> q;
    size_t start = 0;
    while (start < body.size() && q.size() < 64) {
      size_t end = body.find('\n', start);
      if (end == std::string::npos) end = body.size();
      std::string line = body.substr(start, end - start);
      size_t eq = line.find('=');
      q.emplace(line.substr(0, eq), eq == std::string::npos ? "" : line.substr(eq + 1));
      start = end + 1;
    }
    nlohmann::json p = dupin::api::params_from_query(q);
    dupin::api::RemeshRequest r;
    dupin::api::apply_params(r, p);
    dupin::validate_options(r.options);
  });
  (void)dupin::api::media_type(body);
  (void)dupin::api::response_format(body);
  return;
}

// libFuzzer target: the Grasshopper Hops solve parser (api/hops.h) on fuzzed JSON.
inline void hops(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  nlohmann::json j = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return;
  expect_clean([&] {
    (void)dupin::api::hops::pointer_is_remesh(j.is_object() && j.contains("pointer") && j["pointer"].is_string()
                                                  ? j["pointer"].get<std::string>() : body);
    dupin::api::RemeshRequest r = dupin::api::hops::parse_solve(j);
    dupin::validate_options(r.options);
    if (r.mesh.F.size() > 4000) return;
    dupin::ValidateOptions vo = r.options.validate;
    vo.max_faces = 2000;
    dupin::validate_mesh(r.mesh, vo);
  });
  expect_clean([&] { (void)dupin::api::hops::parse_path(body, "fuzz"); });
  return;
}

// libFuzzer target: the Hops `data` decoder on the input as one item's data string, then what
// the solve does with such values: a whole solve whose HexSize and first vertex carry it (the
// decoded value is dumped and copied, which recursed without bound on a deep one).
inline void hops_data(const uint8_t* data, size_t size) {
  const std::string s(reinterpret_cast<const char*>(data), size);
  expect_clean([&] {
    nlohmann::json v = dupin::api::hops::decode_item({{"type", "System.Double"}, {"data", s}}, "HexSize");
    nlohmann::json copy = v;
    (void)copy.dump();
  });
  expect_clean([&] {
    nlohmann::json item = {{"type", "System.Double"}, {"data", s}};
    nlohmann::json body = {
        {"values",
         {{{"ParamName", "Vertices"}, {"InnerTree", {{"{0}", {item, {{"data", "{\"X\":1,\"Y\":0,\"Z\":0}"}}, {{"data", "{\"X\":0,\"Y\":1,\"Z\":0}"}}}}}}},
          {{"ParamName", "Faces"}, {"InnerTree", {{"{0}", {{{"data", "0"}}, {{"data", "1"}}, {{"data", "2"}}}}}}},
          {{"ParamName", "HexSize"}, {"InnerTree", {{"{0}", {item}}}}},
          {{"ParamName", "Method"}, {"InnerTree", {{"{0}", {item}}}}}}}};
    dupin::api::RemeshRequest r = dupin::api::hops::parse_solve(body);
    dupin::validate_options(r.options);
  });
}

}  // namespace dupin::fuzz
