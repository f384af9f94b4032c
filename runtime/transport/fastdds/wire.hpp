// barsim's message types on Fast DDS's wire: the class fastddsgen generates
// for each (the idl column of BARSIM_MESSAGE_TYPES) and its TopicDataType.
#pragma once

#include "barsimPubSubTypes.h"
#include "runtime/protocol/topics.hpp"

namespace barsim::dds::fastdds {

template <typename T>
struct Wire;

#define BARSIM_WIRE_TRAITS(type, idl)                  \
  template <>                                          \
  struct Wire<type> {                                  \
    using Type = ::barsim::msg::idl;                   \
    using PubSubType = ::barsim::msg::idl##PubSubType; \
  };
BARSIM_MESSAGE_TYPES(BARSIM_WIRE_TRAITS)
#undef BARSIM_WIRE_TRAITS

}  // namespace barsim::dds::fastdds
