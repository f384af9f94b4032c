// What the plant knows of the recorder (docs/reliability.md, "Stalled and
// frozen processes"): which incarnation takes part, whether it is away (its
// liveliness lapsed: the plant keeps the states it has not confirmed and
// sends them again when it is back), whether it holds the run at the
// recording window, and which states were dropped before it confirmed them.
// No middleware: it speaks through the PlantTransport.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant_transport.hpp"
#include "runtime/protocol/recording_buffer.hpp"

namespace barsim::plant {

class RecorderWatch {
 public:
  using Buffer = dds::RecordingBuffer<dds::PlantSample>;
  /// Writes an incident at the plant's current step and time.
  using IncidentSink = std::function<void(dds::IncidentKind kind, const std::string& message)>;

  struct Settings {
    bool lockstep = true;
    double rejoin_timeout = 60.0;  ///< [s] how long it may be away (lockstep: the pause)
    double step_timeout = 10.0;    ///< [s] how long the hand-over may see no confirmation
    double h = 0.01;               ///< [s] the control period, for the time of a lost row
    /// How long the present recorder may confirm nothing before it gets the kept states again.
    Buffer::Clock::duration silence{};
  };

  RecorderWatch(Buffer& buffer, PlantTransport& transport, const Settings& settings, IncidentSink incident);

  /// A recorder takes part (the run info says so).
  void set_recording(bool recording) { recording_ = recording; }
  bool recording() const { return recording_; }
  /// The incarnation of the recorder that takes part; 0 before one is heard.
  std::uint32_t incarnation() const { return incarnation_.value_or(0); }
  /// Its confirmation; false if it came from another recorder than the run's.
  bool on_recorded(const dds::Recorded& m);
  /// Notices the recorder going away and coming back (then hands the kept
  /// states out again), at step k. Throws if another recorder replaced it.
  void watch(std::int64_t k);
  /// Lockstep: whether the run is held at the recording window now (the recorder is alive but behind).
  void note_lag(bool held_at_the_window);
  /// Held at the recording window for more than a second: a pause, bounded by --rejoin-timeout.
  bool behind() const;
  bool away() const { return away_; }
  /// The recorder reported FAILED: it confirms nothing more.
  bool failed() const;
  /// What the run waits for of the recorder, for the PAUSED status (nothing, or one entry).
  std::vector<std::string> paused_for() const;
  /// Throws WatchdogExpired when the pause it causes at step k has lasted out --rejoin-timeout.
  void fail_if_waited_out(std::int64_t k, bool expired) const;
  /// Tells the recorder (an incident) of states dropped before it confirmed them.
  void report_lost_rows();
  /// After the hand-over: why the recording is not complete (rows 0 ..
  /// rows_closed-1 were published), if it is not.
  std::optional<std::string> incomplete(std::int64_t rows_closed) const;

 private:
  /// Sends the kept states again when the present recorder's confirmations stop (recording_buffer.hpp).
  void resend_unconfirmed_rows(std::int64_t k);

  Buffer& buffer_;
  PlantTransport& transport_;
  Settings settings_;
  IncidentSink incident_;
  bool recording_ = false;
  std::optional<std::uint32_t> incarnation_;  ///< the one that takes part
  bool away_ = false;                         ///< its liveliness lapsed; the rows from acknowledged() are kept
  std::int64_t away_at_step_ = 0;
  bool lapsed_ = false;                   ///< its status is lost (noted once per lapse)
  std::int64_t confirmed_when_lost_ = 0;  ///< rows it had confirmed when it went away
  /// Lockstep: since when the run has been held at the recording window.
  std::optional<PlantTransport::Clock::time_point> held_since_;
  std::size_t lost_reported_ = 0;         ///< ranges of buffer_.lost() reported
  std::int64_t last_lost_reported_ = -1;  ///< the end of the newest range as reported
};

}  // namespace barsim::plant
