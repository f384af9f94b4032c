// A file's whole text, as the tools that read a run's or a campaign's
// directory take it (summary.json, trajectory.csv, the campaign's parts).
// No equation.
#pragma once

#include <filesystem>
#include <string>

namespace barsim {

/// The bytes of the file at path; throws std::runtime_error ("cannot read PATH") when it cannot be read.
std::string file_text(const std::filesystem::path& path);

}  // namespace barsim
