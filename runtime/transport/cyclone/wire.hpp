// barsim's message types on Cyclone's wire: the generated C type of each
// (idl/barsim.idl), its topic descriptor, and the codec that copies between
// the two (runtime/transport/cyclone/convert.hpp, bit for bit).
#pragma once

#include "idl/barsim.h"
#include "runtime/protocol/topics.hpp"
#include "runtime/transport/cyclone/convert.hpp"
#include "runtime/transport/cyclone/entities.hpp"

namespace barsim::dds::cyclone {

/// The generated C type of a message type (the idl column of BARSIM_MESSAGE_TYPES).
template <typename T>
struct Wire;

#define BARSIM_WIRE_TRAITS(type, idl)                                                      \
  template <>                                                                              \
  struct Wire<type> {                                                                      \
    using Type = barsim_msg_##idl;                                                         \
  };                                                                                       \
  template <>                                                                              \
  struct TopicTraits<barsim_msg_##idl> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_##idl##_desc; } \
  };
BARSIM_MESSAGE_TYPES(BARSIM_WIRE_TRAITS)
#undef BARSIM_WIRE_TRAITS

/// Copies a message type to its wire type and back. An encoded message may
/// point into the value's strings and the codec's scratch: write it while
/// both live.
template <typename T>
struct Codec {
  using W = typename Wire<T>::Type;
  W encode(const T& value) { return to_msg(value, scratch); }
  void decode(const W& m, T& out) { from_msg(m, out); }
  Scratch scratch;
};

}  // namespace barsim::dds::cyclone
