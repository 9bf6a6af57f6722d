#pragma once
// Plain-text tables for seekctl's output.

#include <ostream>
#include <string>
#include <vector>

namespace seekd::client {

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void AddRow(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& out) const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Fixed-point text with `digits` decimals.
std::string Fixed(double value, int digits);

// Lower-case ASCII, for enum names ("EXPECTED_TIME" -> "expected_time").
std::string Lower(std::string s);

}  // namespace seekd::client
