// The rows of a linearised least-squares problem |J δ − b|², as guided projection writes them.
#pragma once
#include <vector>

namespace dupin::planarize_detail {

//! Rows of |J δ − b|², appended one at a time (compressed rows). The same sequence of rows and
//! columns must be produced at every step: the matrix pattern is derived once from it.
struct LeastSquaresRows {
  std::vector<int> row_begin{0}, col;
  std::vector<double> val, rhs;
  void begin_row(double b) {
    if (!rhs.empty()) row_begin.push_back(int(col.size()));
    rhs.push_back(b);
  }
  void add(int c, double value) {
    col.push_back(c);
    val.push_back(value);
  }
  void finish() {
    if (!rhs.empty()) row_begin.push_back(int(col.size()));
  }
  void clear() {
    row_begin.assign(1, 0);
    col.clear();
    val.clear();
    rhs.clear();
  }
  int rows() const { return int(rhs.size()); }
};

}  // namespace dupin::planarize_detail
