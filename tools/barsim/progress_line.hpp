// One updating progress line on a terminal; periodic plain lines otherwise.
#pragma once

#include <chrono>
#include <string>

namespace barsim::cli {

class ProgressLine {
 public:
  ProgressLine();
  /// Shows the progress text (redrawn in place on a terminal, printed every
  /// few seconds otherwise).
  void update(const std::string& text);
  /// Prints a line of output without garbling the progress line.
  void print(const std::string& line);
  /// Ends the progress line.
  void finish();

 private:
  bool terminal_;
  std::string current_;
  std::string last_plain_text_;
  std::chrono::steady_clock::time_point last_plain_{};
};

}  // namespace barsim::cli
