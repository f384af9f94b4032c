// Parses trajectory.csv with std::from_chars: the shortest round-trip text
// the recorder writes reads back to the same doubles. No equation.

#include "tools/mcap/trajectory_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace barsim::mcap {
namespace {

std::string csv_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}: no such file", path.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> split_header(std::string_view line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    names.emplace_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) return names;
    start = comma + 1;
  }
}

}  // namespace

TrajectoryTable TrajectoryTable::read(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  TrajectoryTable table;
  table.source_ = path.string();
  const std::string text = csv_text(path);
  const std::size_t header_end = text.find('\n');
  if (text.empty() || header_end == std::string::npos) {
    throw std::runtime_error(fmt::format("{}: expected a header line of column names, found none", path.string()));
  }
  table.columns_ = split_header(std::string_view(text).substr(0, header_end));
  const std::size_t width = table.columns_.size();
  table.values_.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) * width);
  const char* p = text.data() + header_end + 1;
  const char* const end = text.data() + text.size();
  for (std::size_t line = 2; p < end; ++line) {
    const char* const line_end = std::find(p, end, '\n');
    const std::size_t at = table.values_.size();
    std::size_t fields = 0;
    const char* q = p;
    bool numbers = true;
    while (numbers && q < line_end && fields < width) {
      double v = 0.0;
      const auto [next, error] = std::from_chars(q, line_end, v);
      numbers = error == std::errc() && (next == line_end || *next == ',');
      table.values_.push_back(v);
      ++fields;
      q = next == line_end ? line_end : next + 1;
    }
    const bool whole = numbers && fields == width && q == line_end;
    if (!whole && line_end == end) {  // the last line, cut short
      table.values_.resize(at);
      warnings.push_back(fmt::format("{}:{}: the last row is cut short; left out", path.string(), line));
      break;
    }
    if (!whole) {
      throw std::runtime_error(fmt::format("{}:{}: expected {} numbers separated by commas, found '{}'", path.string(),
                                           line, width, std::string_view(p, std::min<std::size_t>(line_end - p, 80))));
    }
    p = line_end + 1;
  }
  return table;
}

std::size_t TrajectoryTable::find(std::string_view name) const {
  return static_cast<std::size_t>(std::find(columns_.begin(), columns_.end(), name) - columns_.begin());
}

std::size_t TrajectoryTable::column(std::string_view name) const {
  const std::size_t k = find(name);
  if (k == columns_.size())
    throw std::runtime_error(fmt::format("{}: expected a column '{}', found none", source_, name));
  return k;
}

}  // namespace barsim::mcap
