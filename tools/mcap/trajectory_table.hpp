// trajectory.csv read back into memory (the columns of
// core/run/trajectory_csv.hpp, by name): one array of doubles, row after
// row. No equation.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace barsim::mcap {

class TrajectoryTable {
 public:
  /// Reads the file; throws std::runtime_error naming the file and line for
  /// a file that is missing, has no header, or a field that is no number.
  /// A last line cut short (a recorder killed mid-row) is left out, with a
  /// warning in `warnings`.
  static TrajectoryTable read(const std::filesystem::path& path, std::vector<std::string>& warnings);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  std::span<const double> row(std::size_t k) const { return {values_.data() + k * columns_.size(), columns_.size()}; }
  /// The index of a column; throws std::runtime_error naming the file when it has none of that name.
  std::size_t column(std::string_view name) const;
  /// The index of a column, or columns().size() when it has none of that name.
  std::size_t find(std::string_view name) const;

 private:
  std::string source_;
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

}  // namespace barsim::mcap
