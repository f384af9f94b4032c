#include "plant/recorder_watch.hpp"

#include <fmt/format.h>

#include "runtime/protocol/watchdog.hpp"

namespace barsim::plant {
namespace {

constexpr auto kLagBeforePause = std::chrono::seconds(1);

}  // namespace

RecorderWatch::RecorderWatch(Buffer& buffer, PlantTransport& transport, const Settings& settings, IncidentSink incident)
    : buffer_(buffer), transport_(transport), settings_(settings), incident_(std::move(incident)) {}

bool RecorderWatch::on_recorded(const dds::Recorded& m) {
  if (incarnation_ && m.incarnation != *incarnation_) return false;  // not the run's recorder
  buffer_.acknowledge(m.rows);
  return true;
}

void RecorderWatch::watch(std::int64_t k) {
  if (!recording_) return;
  const dds::PeerStatus* r = transport_.peers().find(dds::Role::kRecorder, 0);
  if (r == nullptr) return;
  if (!incarnation_) incarnation_ = r->incarnation;
  if (r->incarnation != *incarnation_) {
    throw std::runtime_error(
        fmt::format("plant: the recorder was replaced by {} at step {}: a run keeps one recorder "
                    "(the rows before {} are in the first one's directory)",
                    r->origin, k, buffer_.acknowledged()));
  }
  const auto kept = [&] {
    return fmt::format("keeping the rows from {} for it (at most {} states)", buffer_.acknowledged(),
                       buffer_.capacity());
  };
  // Away once its status lapses; back once its status is, or once it
  // confirms rows again (its status may come back later).
  const bool lapsed = r->phase == dds::Phase::kLost;
  const bool new_lapse = lapsed && !lapsed_;
  lapsed_ = lapsed;
  const bool heard = !lapsed || buffer_.acknowledged() > confirmed_when_lost_;
  if (new_lapse && !away_) {
    away_ = true;
    away_at_step_ = k;
    confirmed_when_lost_ = buffer_.acknowledged();
    incident_(dds::IncidentKind::kLost,
              fmt::format("the recorder {} was lost at step {}: its liveliness lapsed; {}{}", r->origin, k, kept(),
                          settings_.lockstep ? fmt::format(", paused for up to {} s", settings_.rejoin_timeout) : ""));
  } else if (heard && away_ && transport_.recorder_matched()) {
    away_ = false;
    report_lost_rows();
    buffer_.resend();
    incident_(dds::IncidentKind::kRejoined, fmt::format("the recorder {} is back at step {}: sending it the rows "
                                                        "from {} again",
                                                        r->origin, k, buffer_.acknowledged()));
  }
  if (!away_) resend_unconfirmed_rows(k);
}

void RecorderWatch::resend_unconfirmed_rows(std::int64_t k) {
  // A lapse the plant saw is handled above; one it did not see (the
  // recorder's reader dropped and matched again between two looks at its
  // status) shows only as confirmations that stop. Twice the lease: a lapse
  // that does show has been seen by then.
  const auto silent = buffer_.resend_if_unconfirmed(transport_.now(), settings_.silence);
  if (!silent) return;
  transport_.log(fmt::format(
      "the recorder confirmed no row after {} for {:.1f} s, at step {}: sending it the rows "
      "from {} again",
      buffer_.acknowledged() - 1, std::chrono::duration<double>(*silent).count(), k, buffer_.acknowledged()));
}

void RecorderWatch::note_lag(bool held_at_the_window) {
  // Called a pause only after a second, so that a recorder that keeps up
  // just behind the window does not make the status flap.
  if (!held_at_the_window) {
    held_since_.reset();
  } else if (!held_since_) {
    held_since_ = transport_.now();
  }
}

bool RecorderWatch::behind() const { return held_since_ && transport_.now() - *held_since_ > kLagBeforePause; }

bool RecorderWatch::failed() const {
  return transport_.peers().in_phase(dds::Role::kRecorder, 0, {dds::Phase::kFailed});
}

std::vector<std::string> RecorderWatch::paused_for() const {
  std::vector<std::string> waiting;
  if (away_) waiting.emplace_back("the recorder");
  if (behind())
    waiting.push_back(fmt::format("the recorder (it confirmed the rows up to {})", buffer_.acknowledged() - 1));
  return waiting;
}

void RecorderWatch::fail_if_waited_out(std::int64_t k, bool expired) const {
  if (!expired) return;
  if (away_) {
    throw dds::WatchdogExpired(
        fmt::format("plant: the recorder was lost at step {} and did not come back within {} s "
                    "(--rejoin-timeout): rows from {} on are not recorded",
                    away_at_step_, settings_.rejoin_timeout, buffer_.acknowledged()));
  }
  if (behind()) {
    throw dds::WatchdogExpired(
        fmt::format("plant: the recorder confirmed no row after {} within {} s "
                    "(--rejoin-timeout), and the run waits for it at step {}",
                    buffer_.acknowledged() - 1, settings_.rejoin_timeout, k));
  }
}

void RecorderWatch::report_lost_rows() {
  // The recorder learns which states will never come, so that it records
  // the rest (and says which rows are missing) instead of waiting for them:
  // when it is back (the ranges are final for that absence) and at the end.
  const std::vector<dds::StepRange>& lost = buffer_.lost();
  if (lost.empty() || (lost.size() == lost_reported_ && lost.back().last == last_lost_reported_)) return;
  for (size_t k = lost_reported_ == 0 ? 0 : lost_reported_ - 1; k < lost.size(); ++k) {
    const dds::StepRange& r = lost[k];
    const std::string message = fmt::format(
        "the recorder was away longer than the {} states the plant keeps (--recording-buffer): states {} "
        "to {} were dropped before it confirmed them; the rows that need them are lost",
        buffer_.capacity(), r.first, r.last);
    transport_.publish_incident(dds::Incident{r.first, static_cast<double>(r.first) * settings_.h,
                                              dds::IncidentKind::kRowsLost, 0, 0.0, message, r.last});
    transport_.log(message);
  }
  lost_reported_ = lost.size();
  last_lost_reported_ = lost.back().last;
}

std::optional<std::string> RecorderWatch::incomplete(std::int64_t rows_closed) const {
  if (!buffer_.lost().empty()) {
    return fmt::format(
        "the recording is not complete: the plant dropped states of steps {} to {} before the "
        "recorder confirmed them (it was away longer than the {} states the plant keeps, "
        "--recording-buffer)",
        buffer_.lost().front().first, buffer_.lost().back().last, buffer_.capacity());
  }
  if (buffer_.acknowledged() >= rows_closed) return std::nullopt;
  const std::string why =
      away_      ? fmt::format(" and did not come back within {} s (--rejoin-timeout)", settings_.rejoin_timeout)
      : failed() ? std::string(" and failed")
                 : fmt::format(" and no more within {} s", settings_.step_timeout);
  return fmt::format("the recorder confirmed rows 0 to {} of {}{}", buffer_.acknowledged() - 1, rows_closed, why);
}

}  // namespace barsim::plant
