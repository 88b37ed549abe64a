// Helpers for the server tests: an in-process dupin-server on an ephemeral loopback port, a
// minimal reader for api/openapi.yaml's YAML subset, Prometheus text lookups.
#pragma once
#include <nlohmann/json.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dupin::test {

// Reads the block-style YAML subset api/openapi.yaml is written in: mappings, "- " sequences,
// one-line scalars (plain, "double" or 'single' quoted), [a, b] lists and {} — nothing else.
class MiniYaml {
 public:
  static nlohmann::json parse(const std::string& text) {
    MiniYaml y;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      std::string s = strip_comment(line);
      size_t ind = s.find_first_not_of(' ');
      if (ind == std::string::npos) continue;
      y.lines_.push_back({static_cast<int>(ind), s.substr(ind)});
    }
    size_t i = 0;
    return y.block(i, 0);
  }

 private:
  struct Line {
    int indent;
    std::string text;
  };
  std::vector<Line> lines_;

  static std::string strip_comment(const std::string& s) {
    bool sq = false, dq = false;
    for (size_t i = 0; i < s.size(); ++i) {
      char c = s[i];
      if (c == '\\' && dq) {
        ++i;
        continue;
      }
      if (c == '"' && !sq) dq = !dq;
      if (c == '\'' && !dq) sq = !sq;
      if (c == '#' && !sq && !dq && (i == 0 || s[i - 1] == ' ')) return rtrim(s.substr(0, i));
    }
    return rtrim(s);
  }
  static std::string rtrim(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
  }
  static std::string trim(const std::string& s) {
    size_t b = s.find_first_not_of(' ');
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(' ') - b + 1);
  }
  static nlohmann::json scalar(const std::string& raw) {
    std::string s = trim(raw);
    if (s.empty()) return nullptr;
    if (s == "{}") return nlohmann::json::object();
    if (s.front() == '"') return nlohmann::json::parse(s);  // JSON-compatible double quotes
    if (s.front() == '\'') return s.substr(1, s.size() - 2);
    if (s.front() == '[') {
      nlohmann::json a = nlohmann::json::array();
      std::string inner = s.substr(1, s.size() - 2);
      std::stringstream ss(inner);
      std::string item;
      while (std::getline(ss, item, ','))
        if (!trim(item).empty()) a.push_back(scalar(item));
      return a;
    }
    if (s == "true") return true;
    if (s == "false") return false;
    if (s == "null") return nullptr;
    char* end = nullptr;
    double d = std::strtod(s.c_str(), &end);
    if (end == s.c_str() + s.size()) return d;
    return s;
  }
  // Position of the ':' that ends a mapping key (outside quotes), or npos.
  static size_t key_colon(const std::string& s) {
    bool dq = false, sq = false;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '"' && !sq) dq = !dq;
      if (s[i] == '\'' && !dq) sq = !sq;
      if (s[i] == ':' && !dq && !sq && (i + 1 == s.size() || s[i + 1] == ' ')) return i;
    }
    return std::string::npos;
  }
  static std::string key_of(const std::string& s) {
    nlohmann::json k = scalar(s);
    return k.is_string() ? k.get<std::string>() : s;
  }
  nlohmann::json block(size_t& i, int indent) {
    if (i >= lines_.size()) return nullptr;
    if (lines_[i].text.rfind("- ", 0) == 0 || lines_[i].text == "-") {
      nlohmann::json arr = nlohmann::json::array();
      while (i < lines_.size() && lines_[i].indent == indent && lines_[i].text.rfind("-", 0) == 0) {
        std::string rest = trim(lines_[i].text.substr(1));
        if (rest.empty()) {
          ++i;
          arr.push_back(block(i, lines_[i].indent));
        } else if (key_colon(rest) != std::string::npos) {
          // "- key: value" starts a mapping whose further keys sit at indent + 2
          lines_[i].indent = indent + 2;
          lines_[i].text = rest;
          arr.push_back(block(i, indent + 2));
        } else {
          arr.push_back(scalar(rest));
          ++i;
        }
      }
      return arr;
    }
    nlohmann::json obj = nlohmann::json::object();
    while (i < lines_.size() && lines_[i].indent == indent) {
      const std::string& t = lines_[i].text;
      size_t c = key_colon(t);
      if (c == std::string::npos) throw std::runtime_error("yaml: expected 'key:' in: " + t);
      std::string key = key_of(t.substr(0, c));
      std::string value = trim(t.substr(c + 1));
      ++i;
      if (!value.empty()) {
        obj[key] = scalar(value);
      } else if (i < lines_.size() && (lines_[i].indent > indent ||
                                       (lines_[i].indent == indent && lines_[i].text.rfind("- ", 0) == 0))) {
        obj[key] = block(i, lines_[i].indent);
      } else {
        obj[key] = nullptr;
      }
    }
    return obj;
  }
};

inline std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

//! Value of the first sample line starting with `series` (name{labels} exactly), or -1.
inline double prom_value(const std::string& text, const std::string& series) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(series + " ", 0) == 0) return std::stod(line.substr(series.size() + 1));
  return -1;
}

}  // namespace dupin::test
