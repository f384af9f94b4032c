#include "tools/barsim/progress_line.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <cstdio>

namespace barsim::cli {

ProgressLine::ProgressLine() : terminal_(isatty(STDERR_FILENO) != 0) {}

void ProgressLine::update(const std::string& text) {
  current_ = text;
  if (terminal_) {
    fmt::print(stderr, "\r\033[K{}", text);
    std::fflush(stderr);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_plain_ >= std::chrono::seconds(2)) {
    last_plain_ = now;
    last_plain_text_ = text;
    fmt::print(stderr, "{}\n", text);
  }
}

void ProgressLine::print(const std::string& line) {
  if (terminal_) {
    fmt::print(stderr, "\r\033[K{}\n{}", line, current_);
    std::fflush(stderr);
  } else {
    fmt::print(stderr, "{}\n", line);
  }
}

void ProgressLine::finish() {
  if (terminal_ && !current_.empty()) fmt::print(stderr, "\r\033[K{}\n", current_);
  if (!terminal_ && !current_.empty() && current_ != last_plain_text_) fmt::print(stderr, "{}\n", current_);
  current_.clear();
}

}  // namespace barsim::cli
