// libFuzzer target: the JSON request parser and validator (api/request.h): parse_json_request,
// params_from_query on a query made of the input's lines, options validation. The mesh is also
// validated (small face limit) as the server would before running the pipeline.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "fuzz_util.h"
#include "io/validate.h"
#include "request.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  dupin::fuzz::expect_clean([&] {
    dupin::api::RemeshRequest r = dupin::api::parse_json_request(body);
    dupin::validate_options(r.options);
    if (r.mesh.F.size() > 4000) return;
    dupin::ValidateOptions vo = r.options.validate;
    vo.max_faces = 2000;
    dupin::validate_mesh(r.mesh, vo);
  });
  // The same bytes as a query string: "k=v" lines.
  dupin::fuzz::expect_clean([&] {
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
  return 0;
}
