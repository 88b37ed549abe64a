// Internal to io/: appends numbers to an output buffer for the writers (shortest round-trip
// decimal for text, little endian for binary).
#pragma once
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <string>

#include "core/mesh.h"

namespace dupin::io {

inline void put_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip representation
  out.append(buf, r.ptr);
}
inline void put_int(std::string& out, long long v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
inline void put_vec(std::string& out, const Vec3& p) {
  put_double(out, p.x());
  out += ' ';
  put_double(out, p.y());
  out += ' ';
  put_double(out, p.z());
}
template <class T>
void put_bin(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace dupin::io
