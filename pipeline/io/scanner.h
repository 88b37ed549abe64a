// Internal to io/: the text scanning the format readers share (numbers, tokens, '#' comments,
// line counting) and the guards every reader applies to indices and declared counts.
#pragma once
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "core/errors.h"

namespace dupin::io {

using Sv = std::string_view;

inline std::string lower(Sv s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

inline uint32_t bswap32(uint32_t v) { return __builtin_bswap32(v); }

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
inline bool is_ws(char c) { return is_space(c) || c == '\n'; }

// Parses a double at p (optional '+', "nan"/"inf" accepted so validation can name them).
// Returns the end or nullptr. Values beyond double range become ±inf, underflow becomes 0.
inline const char* parse_double(const char* p, const char* e, double& v) {
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec == std::errc::result_out_of_range) {
    std::string tmp(p, r.ptr);
    v = std::strtod(tmp.c_str(), nullptr);  // gives ±HUGE_VAL or the denormal / 0
    return r.ptr;
  }
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

inline const char* parse_int(const char* p, const char* e, long long& v) {
  if (p < e && *p == '+') ++p;
  auto r = std::from_chars(p, e, v);
  if (r.ec != std::errc()) return nullptr;
  return r.ptr;
}

//! `s` for an error message: at most 40 characters, non-printable ones as '?'.
inline std::string quote(Sv s) {
  std::string r = "'";
  for (char c : s.substr(0, 40)) r += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) r += "...";
  return r + "'";
}

// Whitespace-separated token stream with '#' comments (OFF, ascii PLY body, ascii STL).
struct Tokens {
  const char* p;
  const char* e;
  int line = 1;
  bool hash_comments = true;

  void skip() {
    while (p < e) {
      if (*p == '\n') {
        ++line;
        ++p;
      } else if (is_space(*p)) {
        ++p;
      } else if (hash_comments && *p == '#') {
        while (p < e && *p != '\n') ++p;
      } else {
        break;
      }
    }
  }
  bool at_end() {
    skip();
    return p >= e;
  }
  Sv token() {
    skip();
    const char* s = p;
    while (p < e && !is_ws(*p)) ++p;
    return Sv(s, p - s);
  }
  bool number(double& v) {
    skip();
    const char* q = parse_double(p, e, v);
    if (!q || (q < e && !is_ws(*q))) return false;
    p = q;
    return true;
  }
  bool integer(long long& v) {
    skip();
    const char* q = parse_int(p, e, v);
    if (!q || (q < e && !is_ws(*q))) return false;
    p = q;
    return true;
  }
  // Rest of the current line (for line-oriented records), advancing past its newline.
  Sv rest_of_line() {
    const char* s = p;
    while (p < e && *p != '\n') ++p;
    Sv r(s, p - s);
    if (p < e) {
      ++p;
      ++line;
    }
    return r;
  }
};

// Never trust a count from a header for allocation: cap it by what the bytes could hold.
inline size_t safe_reserve(long long declared, size_t bytes, size_t min_bytes_per_item) {
  if (declared <= 0) return 0;
  return static_cast<size_t>(std::min<long long>(declared, bytes / min_bytes_per_item + 1));
}

inline int checked_index(long long v, const std::string& what) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw IOError("io: " + what + ": vertex index " + std::to_string(v) + " does not fit in 32 bits");
  return static_cast<int>(v);
}

}  // namespace dupin::io
