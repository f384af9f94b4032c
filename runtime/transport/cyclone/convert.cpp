#include "runtime/transport/cyclone/convert.hpp"

#include <string>
#include <vector>

#include "runtime/transport/field_codec.hpp"

#define BARSIM_WIRE_CONSTANT(name) barsim_msg_##name
BARSIM_CHECK_WIRE_CONSTANTS()
#undef BARSIM_WIRE_CONSTANT

namespace barsim::dds::fields {

/// The C API's strings are not const; Cyclone only reads what is written.
template <typename Scratch>
void put(Text, char*& w, const std::string& value, Scratch&) {
  w = const_cast<char*>(value.c_str());
}
inline void get(Text, char* const& w, std::string& dest) { dest = w != nullptr ? w : ""; }

/// The elements go to the scratch, which the sequence points into.
template <typename V>
void encode_sequence(dds_sequence_barsim_msg_SystemState& w, const std::vector<V>& value, std::size_t bound,
                     cyclone::Scratch& scratch) {
  scratch.states.assign(value.size(), barsim_msg_SystemState{});
  for (std::size_t k = 0; k < value.size(); ++k) put(Nested{}, scratch.states[k], value[k], scratch);
  w._maximum = static_cast<std::uint32_t>(bound);
  w._length = static_cast<std::uint32_t>(scratch.states.size());
  w._buffer = scratch.states.data();
  w._release = false;
}
template <typename V>
void decode_sequence(const dds_sequence_barsim_msg_SystemState& w, std::vector<V>& dest) {
  dest.resize(w._length);
  for (std::uint32_t k = 0; k < w._length; ++k) get(Nested{}, w._buffer[k], dest[k]);
}

#define BARSIM_WIRE_TYPE(idl) barsim_msg_##idl
#define BARSIM_WIRE_FIELD(m, field) m.field
BARSIM_FIELD_TABLES()
#undef BARSIM_WIRE_FIELD
#undef BARSIM_WIRE_TYPE

}  // namespace barsim::dds::fields

namespace barsim::dds::cyclone {

#define BARSIM_CYCLONE_CONVERT(type, idl)                        \
  barsim_msg_##idl to_msg(const type& value, Scratch& scratch) { \
    barsim_msg_##idl m{};                                        \
    fields::Table<barsim_msg_##idl>::encode(value, m, scratch);  \
    return m;                                                    \
  }                                                              \
  void from_msg(const barsim_msg_##idl& m, type& value) { fields::Table<barsim_msg_##idl>::decode(m, value); }
BARSIM_MESSAGE_TYPES(BARSIM_CYCLONE_CONVERT)
#undef BARSIM_CYCLONE_CONVERT

SampleInfo info_of(const dds_sample_info_t& info) {
  return SampleInfo{info.valid_data, info.instance_state == DDS_IST_ALIVE, info.source_timestamp};
}

}  // namespace barsim::dds::cyclone
