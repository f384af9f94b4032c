#include "runtime/transport/cyclone/qos.hpp"

namespace barsim::dds::cyclone {

void apply_delivery(Qos& qos, Delivery delivery, Endpoint endpoint, bool newest_only) {
  qos.reliable(10.0);
  switch (delivery) {
    case Delivery::kStream:
      qos.durability_volatile();
      if (endpoint == Endpoint::kWriter) {
        qos.keep_last(kStreamDepth);
      } else if (newest_only) {
        qos.keep_last(1);
      } else {
        qos.keep_all();
      }
      break;
    case Delivery::kRecording:
      qos.durability_volatile().keep_all();
      break;
    case Delivery::kEvents:
      qos.transient_local().keep_all().late_joiners_get_all();
      break;
    case Delivery::kLatest:
      qos.transient_local().keep_last(1);
      break;
  }
}

}  // namespace barsim::dds::cyclone
