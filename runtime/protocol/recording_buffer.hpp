// The plant's side of the recording stream (barsim/trajectory), without DDS:
// states collected into batches, and every batch kept until the recorder
// confirms that it holds those rows (barsim/recorded). A recorder that was
// away (frozen, cut off, dropped for an expired lease) gets the kept batches
// again when it comes back, so no row is lost while it stalls.
//
// A batch closes when full, when its oldest state is older than max_age (so
// a slow or realtime run still streams) or on close(). At most `capacity`
// states are kept; beyond that the oldest batch is dropped, and the rows it
// held are lost (lost() says which): the run can then no longer succeed.
// A lost state s also takes row s-1 with it (row k needs states k and k+1).
//
// The middleware resends what a matched reader missed, not what was written
// while the reader was not matched. A recorder dropped for a lapsed lease and
// matched again before the plant saw its status lapse (seen with a freeze as
// long as the lease) misses those rows, and nobody would send them again:
// resend_if_unconfirmed() is the plant's own retransmission timer for that.
// State is any type with an integer member `step`.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace barsim::dds {

/// Steps first..last (inclusive).
struct StepRange {
  std::int64_t first = 0;
  std::int64_t last = 0;
};

template <typename State>
class RecordingBuffer {
 public:
  using Clock = std::chrono::steady_clock;
  using Batch = std::vector<State>;
  using SharedBatch = std::shared_ptr<const Batch>;

  RecordingBuffer(std::size_t batch_size, Clock::duration max_age, std::size_t capacity)
      : batch_size_(batch_size), max_age_(max_age), capacity_(capacity) {
    open_.reserve(batch_size_);
  }

  /// Adds a state; returns true when this closed a batch (there is something to send).
  bool add(const State& state, Clock::time_point now) {
    if (open_.empty()) oldest_ = now;
    open_.push_back(state);
    if (open_.size() < batch_size_ && now - oldest_ < max_age_) return false;
    close();
    return true;
  }

  /// Closes the open batch, if it holds anything.
  void close() {
    if (open_.empty()) return;
    kept_states_ += open_.size();
    kept_.push_back(std::make_shared<const Batch>(std::move(open_)));
    open_ = Batch();
    open_.reserve(batch_size_);
    drop_beyond_capacity();
  }

  bool has_unsent() const { return unsent_ < kept_.size(); }

  /// The closed batches not handed out yet (after resend(), every kept one), oldest first.
  std::vector<SharedBatch> take_unsent() {
    std::vector<SharedBatch> out(kept_.begin() + static_cast<std::ptrdiff_t>(unsent_), kept_.end());
    unsent_ = kept_.size();
    if (!out.empty()) sent_up_to_ = std::max(sent_up_to_, out.back()->back().step);
    return out;
  }

  /// The recorder holds every row before `rows`: drops the batches it no
  /// longer needs (row k needs states k and k+1).
  void acknowledge(std::int64_t rows) {
    if (rows > acknowledged_) silent_since_.reset();  // a confirmation: the retransmission timer starts over
    acknowledged_ = std::max(acknowledged_, rows);
    while (!kept_.empty() && kept_.front()->back().step < acknowledged_) pop_front();
  }
  std::int64_t acknowledged() const { return acknowledged_; }

  /// Hands every kept batch out again (the recorder came back).
  void resend() { unsent_ = 0; }

  /// The retransmission timer: when the recorder, sent the states up to s,
  /// has confirmed no row for `silence` although it could confirm every row
  /// before s, hands every kept batch out again and returns how long it had
  /// been silent. The next wait is twice as long (at most 8 x silence), until
  /// a confirmation comes. Call it only while the recorder is present.
  std::optional<Clock::duration> resend_if_unconfirmed(Clock::time_point now, Clock::duration silence) {
    if (acknowledged_ >= sent_up_to_ || !silent_since_) {
      silent_since_ = now;
      retries_ = 0;
      return std::nullopt;
    }
    const Clock::duration silent = now - *silent_since_;
    if (silent < silence * (1 << std::min(retries_, 3))) return std::nullopt;
    resend();
    silent_since_ = now;
    ++retries_;
    return silent;
  }

  /// The steps dropped before the recorder confirmed them, oldest first.
  const std::vector<StepRange>& lost() const { return lost_; }
  std::size_t kept_states() const { return kept_states_; }
  std::size_t capacity() const { return capacity_; }

 private:
  void pop_front() {
    kept_states_ -= kept_.front()->size();
    kept_.pop_front();
    if (unsent_ > 0) --unsent_;
  }

  void drop_beyond_capacity() {
    while (kept_states_ > capacity_ && !kept_.empty()) {
      for (const State& s : *kept_.front()) {
        if (s.step < acknowledged_) continue;
        const std::int64_t step = s.step;
        if (!lost_.empty() && lost_.back().last + 1 >= step) {
          lost_.back().last = std::max(lost_.back().last, step);
        } else {
          lost_.push_back(StepRange{step, step});
        }
      }
      pop_front();
    }
  }

  std::size_t batch_size_;
  Clock::duration max_age_;
  std::size_t capacity_;
  Batch open_;
  Clock::time_point oldest_{};
  std::deque<SharedBatch> kept_;
  std::size_t kept_states_ = 0;
  std::size_t unsent_ = 0;  ///< kept_[0 .. unsent_) have been handed out
  std::int64_t acknowledged_ = 0;
  std::vector<StepRange> lost_;
  std::int64_t sent_up_to_ = 0;  ///< the last step handed out: the recorder can confirm every row before it
  std::optional<Clock::time_point> silent_since_;  ///< since when no row was confirmed
  int retries_ = 0;                                ///< resends since the last confirmation
};

}  // namespace barsim::dds
