// Shared helpers for the libFuzzer targets: which exceptions count as a correct
// rejection. Everything the server maps to a 4xx (dupin::Error, nlohmann::json errors, bad_alloc
// of an absurd claim is NOT one: readers must not trust counts) is caught; any other exception
// escapes and libFuzzer reports it as a crash, which over HTTP would be a 500.
#pragma once
#include <nlohmann/json.hpp>
#include <cstdint>
#include <string>

#include "core/errors.h"

namespace dupin::fuzz {

template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const dupin::Error&) {
  } catch (const nlohmann::json::exception&) {
  }
}

}  // namespace dupin::fuzz
