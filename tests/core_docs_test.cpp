// The documentation stays true to the code: every `docs/<file>.md "<section>"` a comment or a
// document cites exists, and the files and names docs/*.md refer to in backticks exist in the
// tree (docs/architecture.md "Function sizes" is checked by scripts/function_sizes.py instead).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = DUPIN_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Text files of the project that may cite documentation (not build trees, not data).
std::vector<fs::path> project_files() {
  static const std::set<std::string> ext = {".h", ".cpp", ".py", ".sh", ".yaml", ".md", ".js"};
  std::vector<fs::path> out = {kRoot / "README.md"};
  for (const char* dir : {"pipeline", "api", "server", "cli", "tests", "bench", "fuzz", "scripts", "docs"}) {
    if (!fs::exists(kRoot / dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(kRoot / dir))
      if (e.is_regular_file() && ext.count(e.path().extension().string())) out.push_back(e.path());
  }
  return out;
}

// The headings of a markdown file, without their leading #s.
std::set<std::string> headings(const fs::path& md) {
  std::set<std::string> out;
  std::istringstream in(read(md));
  for (std::string line; std::getline(in, line);) {
    const size_t k = line.find_first_not_of('#');
    if (k > 0 && k != std::string::npos && line[k] == ' ') out.insert(line.substr(k + 1));
  }
  return out;
}

// A comment wrapped over lines reads as one line: newline plus comment leader → space.
std::string unwrap(const std::string& text) {
  static const std::regex leader("\\n[ \\t]*(//!?|#|\\*)?[ \\t]*");
  return std::regex_replace(text, leader, " ");
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool contains_word(const std::string& text, const std::string& word) {
  for (size_t p = text.find(word); p != std::string::npos; p = text.find(word, p + 1)) {
    const bool left = p == 0 || !is_word_char(text[p - 1]);
    const bool right = p + word.size() >= text.size() || !is_word_char(text[p + word.size()]);
    if (left && right) return true;
  }
  return false;
}

TEST(Docs, CitedSectionsExist) {
  static const std::regex cite("docs/([A-Za-z0-9_]+)\\.md((?:\\s*\"[^\"]{1,80}\"\\s*,?)*)");
  static const std::regex quoted("\"([^\"]+)\"");
  int citations = 0;
  for (const fs::path& file : project_files()) {
    const std::string text = unwrap(read(file));
    for (std::sregex_iterator it(text.begin(), text.end(), cite), end; it != end; ++it) {
      const fs::path doc = kRoot / "docs" / ((*it)[1].str() + ".md");
      ASSERT_TRUE(fs::exists(doc)) << file << " cites " << doc << ", which does not exist";
      const std::set<std::string> sections = headings(doc);
      const std::string list = (*it)[2].str();
      for (std::sregex_iterator q(list.begin(), list.end(), quoted); q != end; ++q) {
        ++citations;
        EXPECT_TRUE(sections.count((*q)[1].str()))
            << file << " cites section \"" << (*q)[1] << "\" of " << doc << ", which has no such heading";
      }
    }
  }
  EXPECT_GT(citations, 20);  // the scan sees the comments at all
}

TEST(Docs, PathsInDocsExist) {
  static const std::regex path("`([a-z_]+/[A-Za-z0-9_./-]*\\.(h|cpp|md|py|sh|yaml|txt))`");
  for (const auto& e : fs::directory_iterator(kRoot / "docs")) {
    if (e.path().extension() != ".md") continue;
    const std::string text = read(e.path());
    for (std::sregex_iterator it(text.begin(), text.end(), path), end; it != end; ++it) {
      const std::string p = (*it)[1].str();
      EXPECT_TRUE(fs::exists(kRoot / p) || fs::exists(kRoot / "pipeline" / p))
          << e.path().filename() << " refers to `" << p << "`, which is not in the tree";
    }
  }
}

// Functions, types and options a document names in backticks occur in the code.
TEST(Docs, NamesInDocsExistInTheCode) {
  std::string code;
  for (const fs::path& file : project_files()) {
    const std::string top = fs::relative(file, kRoot).begin()->string();
    if (top == "pipeline" || top == "api" || top == "server" || top == "cli") code += read(file) + "\n";
  }
  // The build names targets, options and tests the documents mention too.
  auto is_cmake = [](const fs::path& p) { return p.filename() == "CMakeLists.txt" || p.extension() == ".cmake"; };
  code += read(kRoot / "CMakeLists.txt") + "\n";
  for (const char* dir : {"pipeline", "api", "server", "cli", "tests", "bench", "fuzz", "examples", "cmake"}) {
    if (!fs::exists(kRoot / dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(kRoot / dir))
      if (e.is_regular_file() && is_cmake(e.path())) code += read(e.path()) + "\n";
  }
  ASSERT_GT(code.size(), 100000u);
  static const std::regex name("`([A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)*)`");
  for (const char* doc : {"method.md", "architecture.md", "planarization.md"}) {
    const std::string text = read(kRoot / "docs" / doc);
    for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) {
      const std::string full = (*it)[1].str();
      const size_t colon = full.rfind("::");
      const std::string last = colon == std::string::npos ? full : full.substr(colon + 2);
      EXPECT_TRUE(contains_word(code, last))
          << doc << " names `" << full << "`, which the code does not have";
    }
  }
}

}  // namespace
