#include "runtime/protocol/lifecycle.hpp"

namespace barsim::dds {
namespace {

void end(LifecycleHost& host, Lifecycle& lifecycle, Phase phase, const std::exception& why, const std::string& message,
         Departure departure) {
  lifecycle.on_end(phase, why);
  host.publish_status(phase, lifecycle.step(), message);
  host.depart(departure);
}

}  // namespace

void drive(LifecycleHost& host, Lifecycle& lifecycle, const Departures& departures) {
  try {
    lifecycle.on_start();
    lifecycle.on_follow();
    const std::string report = lifecycle.on_done();
    host.publish_status(Phase::kDone, lifecycle.step(), report);
    host.depart(departures.after_done);
  } catch (const Withdrawn&) {
    throw;
  } catch (const Interrupted& e) {
    end(host, lifecycle, Phase::kInterrupted, e, e.what(), Departure::kAtOnce);
    throw;
  } catch (const Stopped& e) {
    end(host, lifecycle, Phase::kStopped, e, e.reason(), departures.after_failure);
    throw;
  } catch (const std::exception& e) {
    end(host, lifecycle, Phase::kFailed, e, e.what(), departures.after_failure);
    throw;
  }
  // Outside the handlers: this process said DONE, and says nothing more.
  host.confirm_the_run_completed();
}

}  // namespace barsim::dds
