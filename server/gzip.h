// One-shot gzip for dupin-server: mesh responses compressed for clients that accept gzip (httplib
// compresses only text/* and JSON itself), and inflating in tests.
#pragma once
#include <cstddef>
#include <string>

namespace dupin::server {

//! gzip-compresses `data` (zlib, level 6).
std::string gzip_compress(const std::string& data);
//! Inflates gzip or zlib data; throws std::runtime_error on corrupt input or above `max_bytes`.
std::string gzip_decompress(const std::string& data, size_t max_bytes);

}  // namespace dupin::server
