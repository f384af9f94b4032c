// What barsim needs of a middleware, and nothing more: a participant in a
// domain with a lease, in the lobby and in its run's partition; typed
// writers and readers of barsim's own message types for the four delivery
// kinds of topics.hpp; whether a peer's writer is alive; waiting for
// acknowledgements; and a wake-up that any thread (a signal's) may call.
// The nodes speak only these types. An implementation is one folder
// (runtime/transport/cyclone/, runtime/transport/fastdds/) that maps each message type to its
// wire type, each delivery kind to its QoS, and opens its participant
// (runtime/transport/middlewares.hpp); open_participant() picks the one configured.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/topics.hpp"
#include "runtime/transport/security.hpp"

namespace barsim::dds {

/// What a middleware reports when it fails (with its own error text).
class MiddlewareError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes one topic's samples.
template <typename T>
class Writer {
 public:
  virtual ~Writer() = default;
  virtual void write(const T& sample) = 0;
  /// Number of readers currently matched.
  virtual std::int32_t matched() const = 0;
  /// Blocks until every matched reader acknowledged what was written; false
  /// on timeout. Never call it from a listener: the acknowledgements arrive
  /// on the middleware's delivery thread.
  virtual bool wait_for_acks(double seconds) = 0;
};

/// Handles one decoded sample (or, for a reader that asks for them, an
/// instance change: info.valid_data false, only the key fields set).
template <typename T>
using SampleHandler = std::function<void(const T&, const SampleInfo&)>;

/// Reads one topic and hands its samples to the handler it was made with.
class Reader {
 public:
  virtual ~Reader() = default;
  /// Takes every available sample and hands each to the handler; returns how many.
  virtual int take() = 0;
  /// Number of writers currently matched.
  virtual std::int32_t matched() const = 0;
};

/// How a reader's samples reach its handler.
enum class Wake {
  kOnData,    ///< Participant::wait() returns as soon as a sample arrives, naming the reader
  kBatch,     ///< nothing wakes: the owner calls take() when it pleases (a passive consumer)
  kListener,  ///< on_data runs as soon as a sample arrives, on the middleware's delivery thread (for a writer in
              ///< the same process, possibly the writer's thread): the hot path. When on_data cannot run
              ///< now (it returns false), the reader is handed to wait() as a kOnData one is.
};

struct ReaderOptions {
  Wake wake = Wake::kOnData;
  bool newest_only = false;    ///< a stream reader keeps only the latest sample
  bool state_changes = false;  ///< the handler also sees instance changes (info.valid_data false)
  /// For Wake::kListener: called with the reader that has data; it calls
  /// take() itself, or returns false at once when it cannot now (its owner
  /// is busy): it never waits, because a middleware may hold the reader's
  /// own lock while it calls (Fast DDS does), and the owner may be waiting
  /// for that lock.
  std::function<bool(Reader&)> on_data = nullptr;
};

/// A participant, its partitions, its endpoints and its wake-up.
class Participant {
 public:
  virtual ~Participant() = default;

  /// Joins the run's partition (run_partition()); the endpoints of
  /// Scope::kRun topics are created in it. Once, before any of them.
  virtual void join_run(const std::string& partition) = 0;

  /// The endpoint factories, one pair per topic type. liveliness_lease > 0:
  /// the writer's liveliness is automatic with that lease, so readers see
  /// its instances go not-alive within about the lease when the process dies.
#define BARSIM_ENDPOINT_FACTORIES(type, idl)                                                                      \
  virtual std::unique_ptr<Writer<type>> create_writer(const TopicSpec<type>& topic, double liveliness_lease) = 0; \
  virtual std::unique_ptr<Reader> create_reader(const TopicSpec<type>& topic, ReaderOptions options,              \
                                                SampleHandler<type> handler) = 0;
  BARSIM_MESSAGE_TYPES(BARSIM_ENDPOINT_FACTORIES)
#undef BARSIM_ENDPOINT_FACTORIES

  /// Blocks until a Wake::kOnData reader has data, wake() was called or the
  /// timeout passed; returns the readers that have data (empty otherwise).
  virtual std::vector<Reader*> wait(double timeout_seconds) = 0;
  /// Makes wait() return; callable from any thread.
  virtual void wake() = 0;
  /// Stops every listener and returns once none is running. Call it with no
  /// lock held that a listener takes.
  virtual void stop_listeners() = 0;
  /// This process has just run again after a freeze (runtime/process/freeze_watch.hpp),
  /// long enough for its peers to have dropped it: whatever the middleware
  /// needs for them to discover every endpoint of it again. Nothing by
  /// default (Cyclone DDS).
  virtual void resumed() {}
};

/// The endpoint factories of Participant for an implementation Impl, each
/// forwarded to Impl's templates make_writer<T>(topic, lease) and
/// make_reader<T>(topic, options, handler): one pair written once for every
/// topic type.
template <typename Impl>
class EndpointFactories : public Participant {
 public:
#define BARSIM_ENDPOINT_FACTORIES(type, idl)                                                                 \
  std::unique_ptr<Writer<type>> create_writer(const TopicSpec<type>& topic, double liveliness_lease) final { \
    return static_cast<Impl&>(*this).make_writer(topic, liveliness_lease);                                   \
  }                                                                                                          \
  std::unique_ptr<Reader> create_reader(const TopicSpec<type>& topic, ReaderOptions options,                 \
                                        SampleHandler<type> handler) final {                                 \
    return static_cast<Impl&>(*this).make_reader(topic, std::move(options), std::move(handler));             \
  }
  BARSIM_MESSAGE_TYPES(BARSIM_ENDPOINT_FACTORIES)
#undef BARSIM_ENDPOINT_FACTORIES
};

/// The middlewares barsim is built with (every program's --dds).
enum class Middleware { kCyclone, kFastdds };
inline constexpr std::array kMiddlewares{Middleware::kCyclone, Middleware::kFastdds};
/// "cyclone", "fastdds".
const char* middleware_name(Middleware middleware);
/// The middleware of that name, if there is one.
std::optional<Middleware> middleware_named(std::string_view name);

/// One host of a run across hosts (barsim dds-config, docs/deployment.md).
struct HostConfig {
  std::string interface;           ///< this host's IPv4 address
  std::vector<std::string> peers;  ///< the other hosts' addresses
  int max_participant_index = 20;  ///< participants per host
};
/// The middleware's configuration file for that host: it uses the interface
/// only, multicast off, discovery by unicast to the peers (and itself).
std::string host_config(Middleware middleware, const HostConfig& host);

/// How to open a participant.
struct ParticipantConfig {
  int domain = 0;
  std::string config_text;     ///< the middleware's configuration (barsim never runs on a vendor's defaults)
  double lease_seconds = 0.0;  ///< > 0: the others drop this participant after this long without hearing it
  Middleware middleware = Middleware::kCyclone;
  std::optional<SecurityFiles> security;  ///< DDS Security with this role's files (runtime/transport/security.hpp)
};

/// A participant of the middleware the configuration names.
std::unique_ptr<Participant> open_participant(const ParticipantConfig& config);

/// A writer made for a topic, as a node member.
template <typename T>
class Publication {
 public:
  Publication(Participant& participant, const TopicSpec<T>& topic, double liveliness_lease = 0.0)
      : writer_(participant.create_writer(topic, liveliness_lease)) {}
  void write(const T& sample) { writer_->write(sample); }
  Writer<T>& writer() { return *writer_; }
  const Writer<T>& writer() const { return *writer_; }

 private:
  std::unique_ptr<Writer<T>> writer_;
};

}  // namespace barsim::dds
