// Writes trajectory.csv, one row per recorded step in the shortest form that
// reads back the same double: no equation.

#include "core/run/trajectory_csv.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <cerrno>
#include <cstring>
#include <iterator>
#include <stdexcept>

#include "core/run/shortest_number.hpp"

namespace barsim {
namespace {

constexpr std::size_t kFileBuffer = std::size_t{1} << 20;  // [bytes] rows reach the file in large writes

// The same text as fmt's "{}" (the shortest form that reads back to the same
// double), by the direct writer of shortest_number.hpp.
void append_number(fmt::memory_buffer& out, double value) {
  out.push_back(',');
  append_shortest(out, value);
}

void append_vector(fmt::memory_buffer& out, const Vector3& v) {
  for (Eigen::Index k = 0; k < 3; ++k) append_number(out, v(k));
}

}  // namespace

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::filesystem::path& path, bool measured)
    : file_buffer_(std::make_unique_for_overwrite<char[]>(kFileBuffer)),
      file_(std::fopen(path.c_str(), "w")),
      path_(path),
      measured_(measured) {
  if (file_ == nullptr) {
    throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), std::strerror(errno)));
  }
  std::setvbuf(file_, file_buffer_.get(), _IOFBF, kFileBuffer);
  const std::string h = header(measured_);
  std::fwrite(h.data(), 1, h.size(), file_);
}

TrajectoryCsvWriter::~TrajectoryCsvWriter() { std::fclose(file_); }

std::string TrajectoryCsvWriter::header(bool measured) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "t");
  for (const std::string& name : state_names()) fmt::format_to(std::back_inserter(out), ",{}", name);
  fmt::format_to(std::back_inserter(out), ",T1,T2");
  for (int j = 1; j <= kVehicles; ++j) {
    fmt::format_to(std::back_inserter(out), ",u{0}_x,u{0}_y,u{0}_z,thrust{0}_x,thrust{0}_y,thrust{0}_z", j);
  }
  fmt::format_to(std::back_inserter(out), ",residual,sat1,sat2,step,taut1,taut2,impulse1,impulse2");
  for (int j = 1; measured && j <= kVehicles; ++j) {
    fmt::format_to(
        std::back_inserter(out),
        ",meas{0}_px,meas{0}_py,meas{0}_pz,meas{0}_vx,meas{0}_vy,meas{0}_vz,meas{0}_nx,meas{0}_ny,meas{0}_nz,"
        "meas{0}_wz",
        j);
  }
  out.push_back('\n');
  return fmt::to_string(out);
}

void TrajectoryCsvWriter::append_row(fmt::memory_buffer& out, const StepRecord& r, bool measured) {
  append_row(out, r, r.cables.impulse, measured);
}

void TrajectoryCsvWriter::append_row(fmt::memory_buffer& out, const StepRecord& r,
                                     const std::array<double, kVehicles>& impulse, bool measured) {
  append_shortest(out, r.t);
  for (Eigen::Index k = 0; k < r.x.x.size(); ++k) append_number(out, r.x.x(k));
  for (const VehicleCommand& c : r.command) append_vector(out, c.r);
  for (const double value : {r.command[0].xi, r.command[1].xi, r.tension[0], r.tension[1]}) append_number(out, value);
  for (const VehicleCommand& c : r.command) {
    append_vector(out, c.u);
    append_vector(out, c.thrust);
  }
  append_number(out, r.residual);
  fmt::format_to(std::back_inserter(out), FMT_COMPILE(",{},{},{},{:d},{:d}"), r.command[0].saturated,
                 r.command[1].saturated, r.step, static_cast<int>(r.cables.taut[0]),
                 static_cast<int>(r.cables.taut[1]));
  for (const double value : impulse) append_number(out, value);
  for (size_t j = 0; measured && j < r.command.size(); ++j) {
    const Measurement& m = r.command[j].measured;
    append_vector(out, m.p_vehicle);
    append_vector(out, m.v_vehicle);
    append_vector(out, m.n);
    append_number(out, m.yaw_rate);
  }
  out.push_back('\n');
}

std::string TrajectoryCsvWriter::row(const StepRecord& record, bool measured) {
  fmt::memory_buffer out;
  append_row(out, record, measured);
  return fmt::to_string(out);
}

void TrajectoryCsvWriter::write(const StepRecord& record) { write(record, record.cables.impulse); }

void TrajectoryCsvWriter::write(const StepRecord& record, const std::array<double, kVehicles>& impulse) {
  line_.clear();
  append_row(line_, record, impulse, measured_);
  write_row(std::string_view(line_.data(), line_.size()));
}

void TrajectoryCsvWriter::write_row(std::string_view line) {
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
  ++rows_;
}

void TrajectoryCsvWriter::flush() {
  // A failed write (a full disk) sets the stream's error flag whenever it
  // happened: in this flush or in a write that filled the buffer.
  if (std::fflush(file_) != 0 || std::ferror(file_) != 0) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

bool is_recorded_step(std::int64_t k, std::int64_t last, int record_every) {
  return k % record_every == 0 || k == last;
}

}  // namespace barsim
