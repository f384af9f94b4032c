// The typed writer and reader of one Fast DDS topic (wire.hpp's types,
// convert.hpp's conversions), as the participant makes them.
#pragma once

#include "runtime/transport/fastdds/participant.hpp"

namespace barsim::dds::fastdds {

template <typename T>
class FastddsWriter final : public Writer<T> {
 public:
  FastddsWriter(fdds::Publisher* publisher, fdds::Topic* topic, const fdds::DataWriterQos& qos)
      : publisher_(publisher),
        topic_(topic->get_name()),
        writer_(made(publisher->create_datawriter(topic, qos), "create writer on " + topic_)) {}
  ~FastddsWriter() override { publisher_->delete_datawriter(writer_); }
  FastddsWriter(const FastddsWriter&) = delete;
  FastddsWriter& operator=(const FastddsWriter&) = delete;

  void write(const T& sample) override {
    wire_ = to_msg(sample);
    if (!writer_->write(&wire_)) {
      throw FastddsError(fmt::format("write {}: refused (its history stayed full for the max blocking time)", topic_));
    }
  }
  std::int32_t matched() const override {
    fdds::PublicationMatchedStatus status;
    check(writer_->get_publication_matched_status(status), "publication matched status of " + topic_);
    return status.current_count;
  }
  bool wait_for_acks(double seconds) override {
    const ReturnCode rc = writer_->wait_for_acknowledgments(duration_from_seconds(seconds));
    // Fast DDS 2.9 answers a wait that ran out with RETCODE_ERROR, not TIMEOUT (DataWriter.hpp:
    // "RETCODE_ERROR otherwise"): seen in CI as a bridge's final status "failing" after a
    // completed run, where Cyclone returns false.
    if (rc == ReturnCode::RETCODE_TIMEOUT || rc == ReturnCode::RETCODE_ERROR) return false;
    check(rc, "wait for acknowledgements on " + topic_);
    return true;
  }

 private:
  fdds::Publisher* publisher_;
  std::string topic_;
  fdds::DataWriter* writer_;
  typename Wire<T>::Type wire_;
};

/// Fast DDS does not hand a reader the instance changes of a writer that
/// went away (no sample without data, as Cyclone gives): a reader that asks
/// for state changes keeps each instance's last sample and writer, and when
/// that writer is unmatched or loses its liveliness, hands over the
/// instance's change itself (valid_data false, not alive).
///
/// Nor does it hand over that sample again when the same writer comes back:
/// a writer whose participant's lease lapsed (its process was frozen for
/// longer than the lease) and that is discovered again. Cyclone delivers a
/// transient-local writer's sample to the reader again and the instance is
/// alive; Fast DDS 2.9 keeps, for a writer removed by a lease
/// (RTPSReader::may_remove_history_record), the last sequence number it
/// delivered and starts the writer's new proxy there
/// (StatefulReader::matched_writer_add), so the sample never comes again
/// and the instance stays not alive until the writer writes a new one (a
/// process that was frozen mid-run, its status unchanged, looked lost for
/// ever). So when a writer whose instances went not-alive is matched again,
/// or alive again, the reader hands their last samples over again itself
/// (valid, alive), as Cyclone does; unless a newer sample came first.
template <typename T>
class FastddsReader final : public ListenedReader {
 public:
  FastddsReader(FastddsParticipant& owner, fdds::Subscriber* subscriber, fdds::Topic* topic,
                const fdds::DataReaderQos& qos, ReaderOptions options, SampleHandler<T> handler)
      : owner_(owner),
        subscriber_(subscriber),
        topic_(topic->get_name()),
        handler_(std::move(handler)),
        state_changes_(options.state_changes),
        notify_(forward(options)),
        forwarder_([this] { notify_(); },
                   [this](const fdds::InstanceHandle_t& writer, bool back) { writer_changed(writer, back); }),
        reader_(
            made(subscriber->create_datareader(topic, qos, &forwarder_, mask(options)), "create reader on " + topic_)) {
    if (options.wake == Wake::kListener) owner_.listening(this);
    forwarder_.start();
  }
  ~FastddsReader() override {
    forwarder_.stop();
    owner_.forget(this);
    subscriber_->delete_datareader(reader_);
  }
  FastddsReader(const FastddsReader&) = delete;
  FastddsReader& operator=(const FastddsReader&) = delete;

  int take() override {
    int handled = 0;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&wire_, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) {
        if (!state_changes_) continue;
        wire_ = typename Wire<T>::Type();  // an instance change carries only its key
        (void)reader_->get_key_value(&wire_, info.instance_handle);
      }
      ++handled;
      const T sample = from_msg(wire_);
      const bool alive = info.instance_state == fdds::ALIVE_INSTANCE_STATE;
      const SampleInfo given{info.valid_data, alive, info.source_timestamp.to_ns()};
      if (state_changes_) {
        const HandleKey instance = key_of(info.instance_handle);
        if (info.valid_data && alive) {
          instances_.insert_or_assign(instance, Written{key_of(info.publication_handle), sample, given});
        } else {
          instances_.erase(instance);
        }
        lapsed_.erase(instance);  // newer than what went not-alive with its writer
      }
      handler_(sample, given);
    }
    return handled + hand_over_writer_changes();
  }
  std::int32_t matched() const override {
    fdds::SubscriptionMatchedStatus status;
    check(reader_->get_subscription_matched_status(status), "subscription matched status of " + topic_);
    return status.current_count;
  }
  void stop_listening() override { forwarder_.stop(); }

 private:
  struct Written {
    HandleKey writer;
    T last;
    SampleInfo info;  ///< as last handed over with it
  };

  static fdds::StatusMask mask(const ReaderOptions& options) {
    fdds::StatusMask m = options.wake == Wake::kBatch ? fdds::StatusMask::none() : fdds::StatusMask::data_available();
    if (options.state_changes) m << fdds::StatusMask::subscription_matched() << fdds::StatusMask::liveliness_changed();
    return m;
  }

  std::function<void()> forward(ReaderOptions& options) {
    switch (options.wake) {
      case Wake::kOnData:
        return [this] { owner_.ready(this); };
      case Wake::kListener:
        return [this, on_data = std::move(options.on_data)] {
          if (!on_data(*this)) owner_.ready(this);  // its owner is busy: its next wait() takes it
        };
      case Wake::kBatch:
        break;
    }
    return [] {};
  }

  /// From Fast DDS's thread: the writer's instances change at the next take().
  void writer_changed(const fdds::InstanceHandle_t& writer, bool back) {
    if (!state_changes_) return;
    {
      std::lock_guard lock(changes_mutex_);
      changes_.push_back({key_of(writer), back});
    }
    notify_();
  }

  /// The writers that went away or came back since the last take(), in
  /// order: a writer gone takes its live instances to lapsed_ (handed over
  /// not alive), one back brings its lapsed instances back (their last
  /// samples handed over again, alive).
  int hand_over_writer_changes() {
    std::vector<std::pair<HandleKey, bool>> changes;
    {
      std::lock_guard lock(changes_mutex_);
      changes.swap(changes_);
    }
    int handled = 0;
    for (const auto& [writer, back] : changes) {
      auto& from = back ? lapsed_ : instances_;
      auto& to = back ? instances_ : lapsed_;
      for (auto it = from.begin(); it != from.end();) {
        if (it->second.writer != writer) {
          ++it;
          continue;
        }
        ++handled;
        handler_(it->second.last, back ? it->second.info : SampleInfo{false, false, 0});
        to.insert_or_assign(it->first, std::move(it->second));
        it = from.erase(it);
      }
    }
    return handled;
  }

  FastddsParticipant& owner_;
  fdds::Subscriber* subscriber_;
  std::string topic_;
  SampleHandler<T> handler_;
  bool state_changes_;
  std::function<void()> notify_;  ///< wakes the owner (kOnData), runs its handler (kListener), or nothing (kBatch)
  Forwarder forwarder_;
  fdds::DataReader* reader_;
  typename Wire<T>::Type wire_;
  std::map<HandleKey, Written> instances_;  ///< state changes: each live instance's writer and last sample
  std::map<HandleKey, Written> lapsed_;     ///< ... and each instance whose writer went away, until it is back
  std::mutex changes_mutex_;
  std::vector<std::pair<HandleKey, bool>>
      changes_;  ///< writers that went away (false) or came back, from Fast DDS's thread
};

}  // namespace barsim::dds::fastdds
