#include "runtime/transport/fastdds/convert.hpp"

#include <string>
#include <vector>

#include "runtime/transport/field_codec.hpp"

#define BARSIM_WIRE_CONSTANT(name) ::barsim::msg::name
BARSIM_CHECK_WIRE_CONSTANTS()
#undef BARSIM_WIRE_CONSTANT

namespace barsim::dds::fields {

/// Fast DDS's messages own their strings and sequences: encoding needs no scratch.
struct NoScratch {};

template <typename Scratch>
void put(Text, std::string& w, const std::string& value, Scratch&) {
  w = value;
}
inline void get(Text, const std::string& w, std::string& dest) { dest = w; }

template <typename WireElement, typename V>
void encode_sequence(std::vector<WireElement>& w, const std::vector<V>& value, std::size_t, NoScratch& scratch) {
  w.resize(value.size());
  for (std::size_t k = 0; k < value.size(); ++k) put(Nested{}, w[k], value[k], scratch);
}
template <typename WireElement, typename V>
void decode_sequence(const std::vector<WireElement>& w, std::vector<V>& dest) {
  dest.resize(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) get(Nested{}, w[k], dest[k]);
}

#define BARSIM_WIRE_TYPE(idl) ::barsim::msg::idl
#define BARSIM_WIRE_FIELD(m, field) m.field()
BARSIM_FIELD_TABLES()
#undef BARSIM_WIRE_FIELD
#undef BARSIM_WIRE_TYPE

}  // namespace barsim::dds::fields

namespace barsim::dds::fastdds {

#define BARSIM_FASTDDS_CONVERT(type, idl)             \
  wire::idl to_msg(const type& value) {               \
    wire::idl m;                                      \
    fields::NoScratch none;                           \
    fields::Table<wire::idl>::encode(value, m, none); \
    return m;                                         \
  }                                                   \
  type from_msg(const wire::idl& m) {                 \
    type value;                                       \
    fields::Table<wire::idl>::decode(m, value);       \
    return value;                                     \
  }
BARSIM_MESSAGE_TYPES(BARSIM_FASTDDS_CONVERT)
#undef BARSIM_FASTDDS_CONVERT

}  // namespace barsim::dds::fastdds
