// libFuzzer target: the Grasshopper Hops solve parser (api/hops.h) on fuzzed JSON.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "hops.h"
#include "io/validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  nlohmann::json j = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  dupin::fuzz::expect_clean([&] {
    (void)dupin::api::hops::pointer_is_remesh(j.is_object() && j.contains("pointer") && j["pointer"].is_string()
                                                  ? j["pointer"].get<std::string>() : body);
    dupin::api::RemeshRequest r = dupin::api::hops::parse_solve(j);
    dupin::validate_options(r.options);
    if (r.mesh.F.size() > 4000) return;
    dupin::ValidateOptions vo = r.options.validate;
    vo.max_faces = 2000;
    dupin::validate_mesh(r.mesh, vo);
  });
  dupin::fuzz::expect_clean([&] { (void)dupin::api::hops::parse_path(body, "fuzz"); });
  return 0;
}
