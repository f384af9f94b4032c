#include "runtime/topics.hpp"

namespace barsim::dds {

void apply_delivery(Qos& qos, Delivery delivery, bool newest_only) {
  qos.reliable(10.0);
  switch (delivery) {
    case Delivery::kStream:
      qos.durability_volatile();
      if (newest_only) {
        qos.keep_last(1);
      } else {
        qos.keep_all();
      }
      break;
    case Delivery::kEvents:
      qos.transient_local().keep_all();
      break;
    case Delivery::kLatest:
      qos.transient_local().keep_last(1);
      break;
  }
}

}  // namespace barsim::dds
