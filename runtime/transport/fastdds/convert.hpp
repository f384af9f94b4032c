// Conversions between the C++ types fastddsgen generates from
// idl/barsim.idl (namespace barsim::msg) and barsim's message types
// (runtime/protocol/messages.hpp), made from the field tables of
// runtime/transport/message_fields.hpp as runtime/transport/cyclone/convert.hpp's are. Every
// value is copied bit for bit, so a run on either middleware, or on both,
// computes with the same numbers.
#pragma once

#include "barsim.h"
#include "core/sim/timeline.hpp"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/topics.hpp"

namespace barsim::dds::fastdds {

namespace wire = ::barsim::msg;

#define BARSIM_FASTDDS_CONVERT(type, idl) \
  wire::idl to_msg(const type& value);    \
  type from_msg(const wire::idl& m);
BARSIM_MESSAGE_TYPES(BARSIM_FASTDDS_CONVERT)
#undef BARSIM_FASTDDS_CONVERT

}  // namespace barsim::dds::fastdds
