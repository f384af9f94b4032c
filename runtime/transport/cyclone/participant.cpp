#include "runtime/transport/cyclone/participant.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <tuple>

#include "runtime/transport/cyclone/qos.hpp"
#include "runtime/transport/cyclone/wire.hpp"
#include "runtime/transport/middlewares.hpp"

namespace barsim::dds::cyclone {
namespace {

constexpr dds_attach_t kWakeToken = -1;

Qos qos_of(Delivery delivery, Endpoint endpoint, bool newest_only = false) {
  Qos q;
  apply_delivery(q, delivery, endpoint, newest_only);
  return q;
}

template <typename T>
class CycloneWriter final : public Writer<T> {
 public:
  using W = typename Wire<T>::Type;
  CycloneWriter(const Partition& partition, const TopicSpec<T>& spec, double liveliness_lease)
      : topic_(partition, spec.name, qos_of(spec.delivery, Endpoint::kReader)),
        writer_(partition, topic_, writer_qos(spec, liveliness_lease)) {}

  void write(const T& sample) override { writer_.write(codec_.encode(sample)); }
  std::int32_t matched() const override { return writer_.matched(); }
  bool wait_for_acks(double seconds) override { return writer_.wait_for_acks(seconds); }

 private:
  static Qos writer_qos(const TopicSpec<T>& spec, double liveliness_lease) {
    Qos q = qos_of(spec.delivery, Endpoint::kWriter);
    if (liveliness_lease > 0.0) q.liveliness_automatic(liveliness_lease);
    return q;
  }
  WireTopic<W> topic_;
  WireWriter<W> writer_;
  Codec<T> codec_;
};

template <typename T>
class CycloneReader final : public ListenedReader {
 public:
  using W = typename Wire<T>::Type;
  CycloneReader(const Partition& partition, const TopicSpec<T>& spec, const ReaderOptions& options,
                SampleHandler<T> handler)
      : topic_(partition, spec.name, qos_of(spec.delivery, Endpoint::kReader)),
        reader_(partition, topic_, qos_of(spec.delivery, Endpoint::kReader, options.newest_only)),
        handler_(std::move(handler)),
        state_changes_(options.state_changes) {}

  int take() override {
    return reader_.take_each(
        [this](const W& m, const dds_sample_info_t& info) {
          codec_.decode(m, sample_);
          handler_(sample_, info_of(info));
        },
        state_changes_);
  }
  std::int32_t matched() const override { return reader_.matched(); }
  dds_entity_t handle() const override { return reader_.handle(); }

 private:
  WireTopic<W> topic_;
  WireReader<W> reader_;
  SampleHandler<T> handler_;
  bool state_changes_;
  Codec<T> codec_;
  T sample_{};  ///< decoded into, so that a sample's strings and vectors reuse their storage
};

/// A reader with its read condition, for the waitset.
template <typename T>
class WakingReader final : public Reader {
 public:
  explicit WakingReader(std::unique_ptr<CycloneReader<T>> reader)
      : reader_(std::move(reader)), condition_(reader_->handle()) {}
  int take() override { return reader_->take(); }
  std::int32_t matched() const override { return reader_->matched(); }
  dds_entity_t condition() const { return condition_.handle(); }

 private:
  std::unique_ptr<CycloneReader<T>> reader_;
  ReadCondition condition_;
};

void on_data_available(dds_entity_t, void* arg) {
  auto* reader = static_cast<ListenedReader*>(arg);
  if (!reader->on_data(*reader)) reader->owner->hand_over(reader);
}

/// The participant QoS properties that load Cyclone's three security
/// plugins with one role's files (Cyclone's "dds.sec." properties).
std::vector<std::pair<std::string, std::string>> security_properties(const std::optional<SecurityFiles>& files) {
  if (!files) return {};
  const std::string dir = BARSIM_DDS_SECURITY_PLUGIN_DIR;
  const auto file = [](const std::filesystem::path& p) { return "file:" + std::filesystem::absolute(p).string(); };
  std::vector<std::pair<std::string, std::string>> p;
  for (const auto& [plugin, library, init] : {std::tuple{"auth", "dds_security_auth", "authentication"},
                                              {"access", "dds_security_ac", "access_control"},
                                              {"crypto", "dds_security_crypto", "crypto"}}) {
    p.emplace_back(fmt::format("dds.sec.{}.library.path", plugin), fmt::format("{}/lib{}.so", dir, library));
    p.emplace_back(fmt::format("dds.sec.{}.library.init", plugin), fmt::format("init_{}", init));
    p.emplace_back(fmt::format("dds.sec.{}.library.finalize", plugin), fmt::format("finalize_{}", init));
  }
  p.emplace_back("dds.sec.auth.identity_ca", file(files->identity_ca));
  p.emplace_back("dds.sec.auth.identity_certificate", file(files->certificate));
  p.emplace_back("dds.sec.auth.private_key", file(files->private_key));
  p.emplace_back("dds.sec.access.permissions_ca", file(files->permissions_ca));
  p.emplace_back("dds.sec.access.governance", file(files->governance));
  p.emplace_back("dds.sec.access.permissions", file(files->permissions));
  return p;
}

}  // namespace

CycloneParticipant::CycloneParticipant(const ParticipantConfig& config)
    : participant_(config.domain, config.config_text, config.lease_seconds, security_properties(config.security)),
      wake_(participant_),
      waitset_(participant_),
      lobby_(participant_, kLobbyPartition) {
  waitset_.attach(wake_.handle(), kWakeToken);
}

CycloneParticipant::~CycloneParticipant() { stop_listeners(); }

void CycloneParticipant::join_run(const std::string& partition) {
  if (run_) throw std::logic_error("a participant joins one run only");
  run_.emplace(participant_, partition);
}

const Partition& CycloneParticipant::partition(Scope scope) const {
  if (scope == Scope::kLobby) return lobby_;
  if (!run_) throw std::logic_error("a topic of the run before the participant joined it");
  return *run_;
}

template <typename T>
std::unique_ptr<Writer<T>> CycloneParticipant::make_writer(const TopicSpec<T>& topic, double liveliness_lease) {
  return std::make_unique<CycloneWriter<T>>(partition(topic.scope), topic, liveliness_lease);
}

template <typename T>
std::unique_ptr<Reader> CycloneParticipant::make_reader(const TopicSpec<T>& topic, ReaderOptions options,
                                                        SampleHandler<T> handler) {
  auto reader = std::make_unique<CycloneReader<T>>(partition(topic.scope), topic, options, std::move(handler));
  switch (options.wake) {
    case Wake::kOnData: {
      auto waking = std::make_unique<WakingReader<T>>(std::move(reader));
      waitset_.attach(waking->condition(), static_cast<dds_attach_t>(waking_.size()));
      waking_.push_back(waking.get());
      return waking;
    }
    case Wake::kBatch:
      return reader;
    case Wake::kListener:
      reader->on_data = std::move(options.on_data);
      reader->owner = this;
      listen(*reader);
      return reader;
  }
  throw std::logic_error("unknown wake");
}

void CycloneParticipant::listen(ListenedReader& reader) {
  dds_listener_t* listener = dds_create_listener(nullptr);
  if (listener == nullptr) throw DdsError("dds_create_listener: out of memory");
  dds_lset_data_available_arg(listener, &on_data_available, &reader, false);
  listeners_.push_back(Listener{reader.handle(), listener});
  check(dds_set_listener(reader.handle(), listener), "set listener");
}

void CycloneParticipant::stop_listeners() {
  for (const Listener& l : listeners_) {
    dds_set_listener(l.reader, nullptr);  // waits for a callback in flight; fails only for a reader already deleted
    dds_delete_listener(l.listener);
  }
  listeners_.clear();
}

std::vector<Reader*> CycloneParticipant::wait(double timeout_seconds) {
  std::vector<Reader*> ready;
  for (dds_attach_t token : waitset_.wait(timeout_seconds)) {
    if (token == kWakeToken) {
      check(dds_set_guardcondition(wake_.handle(), false), "reset guard condition");
    } else {
      ready.push_back(waking_.at(static_cast<std::size_t>(token)));
    }
  }
  std::lock_guard lock(handed_over_mutex_);
  for (Reader* r : handed_over_) {
    if (std::find(ready.begin(), ready.end(), r) == ready.end()) ready.push_back(r);
  }
  handed_over_.clear();
  return ready;
}

void CycloneParticipant::hand_over(Reader* reader) {
  {
    std::lock_guard lock(handed_over_mutex_);
    handed_over_.push_back(reader);
  }
  wake_.trigger();
}

void CycloneParticipant::wake() { wake_.trigger(); }

std::unique_ptr<Participant> open_participant(const ParticipantConfig& config) {
  return std::make_unique<CycloneParticipant>(config);
}

}  // namespace barsim::dds::cyclone
