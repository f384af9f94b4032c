#include "core/sim/trajectory_csv.hpp"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <iterator>
#include <stdexcept>

namespace barsim {
namespace {

void append_vector(fmt::memory_buffer& out, const Vector3& v) {
  fmt::format_to(std::back_inserter(out), ",{},{},{}", v(0), v(1), v(2));
}

}  // namespace

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::filesystem::path& path)
    : file_(std::fopen(path.c_str(), "w")), path_(path) {
  if (file_ == nullptr) {
    throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), std::strerror(errno)));
  }
  const std::string h = header();
  std::fwrite(h.data(), 1, h.size(), file_);
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() { std::fclose(file_); }

std::string TrajectoryCsvWriter::header() {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "t");
  for (const std::string& name : state_names()) fmt::format_to(std::back_inserter(out), ",{}", name);
  fmt::format_to(std::back_inserter(out), ",T1,T2");
  for (int j = 1; j <= 2; ++j) {
    fmt::format_to(std::back_inserter(out), ",u{0}_x,u{0}_y,u{0}_z,thrust{0}_x,thrust{0}_y,thrust{0}_z", j);
  }
  fmt::format_to(std::back_inserter(out), ",residual,sat1,sat2,step\n");
  return fmt::to_string(out);
}

std::string TrajectoryCsvWriter::row(const StepRecord& r) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}", r.t);
  for (Eigen::Index k = 0; k < r.x.x.size(); ++k) fmt::format_to(std::back_inserter(out), ",{}", r.x.x(k));
  for (const VehicleCommand& c : r.command) append_vector(out, c.r);
  fmt::format_to(std::back_inserter(out), ",{},{},{},{}", r.command[0].xi, r.command[1].xi, r.tension[0],
                 r.tension[1]);
  for (const VehicleCommand& c : r.command) {
    append_vector(out, c.u);
    append_vector(out, c.thrust);
  }
  fmt::format_to(std::back_inserter(out), ",{},{},{},{}\n", r.residual, r.command[0].saturated,
                 r.command[1].saturated, r.step);
  return fmt::to_string(out);
}

void TrajectoryCsvWriter::write(const StepRecord& record) {
  const std::string line = row(record);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
  ++rows_;
}

void TrajectoryCsvWriter::flush() { std::fflush(file_); }

bool is_recorded_step(std::int64_t k, std::int64_t last, int record_every) {
  return k % record_every == 0 || k == last;
}

}  // namespace barsim
