// barsim's middleware interface (runtime/transport/middleware.hpp) on Cyclone DDS: one
// domain participant with a publisher and a subscriber per partition (the
// lobby and the run's), the typed endpoints of runtime/transport/cyclone/wire.hpp, a
// waitset for the readers that wake the node's thread, and listeners for
// those read on Cyclone's delivery thread.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "runtime/transport/cyclone/entities.hpp"
#include "runtime/transport/middleware.hpp"

namespace barsim::dds::cyclone {

class CycloneParticipant;

/// A reader whose samples may be announced by a Cyclone listener.
class ListenedReader : public Reader {
 public:
  virtual dds_entity_t handle() const = 0;
  std::function<bool(Reader&)> on_data;
  CycloneParticipant* owner = nullptr;  ///< where it goes when on_data cannot run now
};

class CycloneParticipant final : public EndpointFactories<CycloneParticipant> {
 public:
  explicit CycloneParticipant(const ParticipantConfig& config);
  ~CycloneParticipant() override;

  void join_run(const std::string& partition) override;

  std::vector<Reader*> wait(double timeout_seconds) override;
  void wake() override;
  void stop_listeners() override;
  /// A listener's reader whose handler could not run now: wait() returns it.
  void hand_over(Reader* reader);

 private:
  friend class EndpointFactories<CycloneParticipant>;
  template <typename T>
  std::unique_ptr<Writer<T>> make_writer(const TopicSpec<T>& topic, double liveliness_lease);
  template <typename T>
  std::unique_ptr<Reader> make_reader(const TopicSpec<T>& topic, ReaderOptions options, SampleHandler<T> handler);
  const Partition& partition(Scope scope) const;
  void listen(ListenedReader& reader);

  DomainParticipant participant_;
  GuardCondition wake_;
  WaitSet waitset_;
  Partition lobby_;
  std::optional<Partition> run_;
  std::vector<Reader*> waking_;  ///< by waitset token
  struct Listener {
    dds_entity_t reader;
    dds_listener_t* listener;
  };
  std::vector<Listener> listeners_;
  std::mutex handed_over_mutex_;
  std::vector<Reader*> handed_over_;  ///< listeners' readers for the next wait()
};

}  // namespace barsim::dds::cyclone
