// Aligned plain-text tables for terminal output.
#pragma once

#include <string>
#include <vector>

namespace barsim::cli {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header);
  void add_row(std::vector<std::string> cells);
  /// Columns padded to their widest cell; numbers right-aligned.
  std::string render(const std::string& indent = "  ") const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// A number in a fixed, readable form (%.4g-like, never exponent for moderate values).
std::string number(double value);

}  // namespace barsim::cli
