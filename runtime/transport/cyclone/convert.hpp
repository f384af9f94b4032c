// Conversions between the generated C types of idl/barsim.idl and barsim's
// message types (runtime/protocol/messages.hpp), made from the field tables of
// runtime/transport/message_fields.hpp. Every value is copied bit for bit, so a
// distributed lockstep run computes with exactly the numbers of the
// in-process loop. A message made by to_msg points into the value's strings
// and into the scratch (a sequence's elements): write it while both live.
// from_msg reads null strings as empty (an instance change carries only the
// key fields).
#pragma once

#include <dds/dds.h>

#include <vector>

#include "core/sim/timeline.hpp"
#include "idl/barsim.h"
#include "runtime/protocol/messages.hpp"
#include "runtime/protocol/topics.hpp"

namespace barsim::dds::cyclone {

/// Where an encoded message's sequences keep their elements (no allocation
/// once it has grown to a batch).
struct Scratch {
  std::vector<barsim_msg_SystemState> states;
};

#define BARSIM_CYCLONE_CONVERT(type, idl)                                \
  barsim_msg_##idl to_msg(const type& value, Scratch& scratch);          \
  /** Overwrites every field of value, so that its storage is reused. */ \
  void from_msg(const barsim_msg_##idl& m, type& value);
BARSIM_MESSAGE_TYPES(BARSIM_CYCLONE_CONVERT)
#undef BARSIM_CYCLONE_CONVERT

SampleInfo info_of(const dds_sample_info_t& info);

}  // namespace barsim::dds::cyclone
