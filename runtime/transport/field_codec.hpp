// The converters of runtime/transport/message_fields.hpp's tables, for any middleware:
// Table<W> copies a value to its wire struct W and back, field by field, bit
// for bit. A middleware (runtime/transport/cyclone/convert.cpp, runtime/transport/fastdds/
// convert.cpp) supplies only what differs on its wire:
//   BARSIM_WIRE_TYPE(idl)     its type of an IDL struct
//   BARSIM_WIRE_FIELD(m, f)   field f of a wire struct m, as an lvalue
//   put/get(Text, ...)        a string, and encode/decode_sequence a sequence
// and expands BARSIM_FIELD_TABLES() in namespace barsim::dds::fields. The
// element conversions that are the same on every wire are here: a number, an
// enumerator, the clock, a nested struct, a fixed array, a flat list.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "runtime/transport/message_fields.hpp"

namespace barsim::dds::fields {

/// The element kinds of the tables.
struct Number {};
struct Enum {};
struct Clock {};
struct Text {};
struct Nested {};

/// The converter of a wire struct W (specialised for every IDL struct by BARSIM_FIELD_TABLES).
template <typename W>
struct Table;

template <typename W, typename V, typename Scratch>
void put(Number, W& w, const V& value, Scratch&) {
  static_assert(std::is_same_v<W, V>, "a number travels as the type it has");
  w = value;
}
template <typename W, typename Dest>
void get(Number, const W& w, Dest&& dest) {
  dest = w;
}

/// An enumerator travels as its underlying integer, so that nothing narrows
/// on the way back: what a reader checks is what was on the wire.
template <typename W, typename V, typename Scratch>
void put(Enum, W& w, const V& value, Scratch&) {
  static_assert(std::is_same_v<W, std::underlying_type_t<V>>, "an enumerator travels as its underlying type");
  w = static_cast<W>(value);
}
template <typename W, typename Dest>
void get(Enum, const W& w, Dest&& dest) {
  using V = std::remove_cvref_t<Dest>;
  static_assert(std::is_same_v<W, std::underlying_type_t<V>>, "an enumerator travels as its underlying type");
  dest = static_cast<V>(w);
}

/// RUN_CLOCK_REALTIME is realtime; any other value lockstep.
template <typename Scratch>
void put(Clock, std::int32_t& w, ClockMode value, Scratch&) {
  w = static_cast<std::int32_t>(value);
}
inline void get(Clock, const std::int32_t& w, ClockMode& dest) {
  dest = w == static_cast<std::int32_t>(ClockMode::kRealtime) ? ClockMode::kRealtime : ClockMode::kLockstep;
}

template <typename W, typename V, typename Scratch>
void put(Nested, W& w, const V& value, Scratch& scratch) {
  Table<W>::encode(value, w, scratch);
}
template <typename W, typename Dest>
void get(Nested, const W& w, Dest&& dest) {
  Table<W>::decode(w, std::forward<Dest>(dest));
}

/// How many elements a fixed array on the wire has (a C array or a std::array).
template <typename T>
constexpr std::size_t extent_of() {
  using A = std::remove_cvref_t<T>;
  if constexpr (std::is_array_v<A>) {
    return std::extent_v<A>;
  } else {
    return std::tuple_size_v<A>;
  }
}

/// A sequence of more elements than its bound is a programming error.
inline void check_bound(const char* field, std::size_t size, std::size_t bound) {
  if (size > bound) {
    throw std::logic_error(std::string("a sequence ") + field + " of " + std::to_string(size) +
                           " elements, more than the wire's " + std::to_string(bound));
  }
}

}  // namespace barsim::dds::fields

#define BARSIM_ENCODE_FIELD(kind, field, value) put(kind{}, BARSIM_WIRE_FIELD(m, field), value, scratch);
#define BARSIM_DECODE_FIELD(kind, field, value) get(kind{}, BARSIM_WIRE_FIELD(m, field), value);

#define BARSIM_CHECK_EXTENT(field, count)                                                              \
  static_assert(extent_of<decltype(BARSIM_WIRE_FIELD(m, field))>() == static_cast<std::size_t>(count), \
                #field " has as many elements on the wire as in barsim");
#define BARSIM_ENCODE_ARRAY(kind, field, count, value) \
  BARSIM_CHECK_EXTENT(field, count)                    \
  for (int i = 0; i < static_cast<int>(count); ++i) put(kind{}, BARSIM_WIRE_FIELD(m, field)[i], value, scratch);
#define BARSIM_DECODE_ARRAY(kind, field, count, value) \
  BARSIM_CHECK_EXTENT(field, count)                    \
  for (int i = 0; i < static_cast<int>(count); ++i) get(kind{}, BARSIM_WIRE_FIELD(m, field)[i], value);

#define BARSIM_ENCODE_SEQUENCE(field, bound, value) \
  check_bound(#field, (value).size(), bound);       \
  encode_sequence(BARSIM_WIRE_FIELD(m, field), value, bound, scratch);
#define BARSIM_DECODE_SEQUENCE(field, bound, value) decode_sequence(BARSIM_WIRE_FIELD(m, field), value);

#define BARSIM_ENCODE_FLAT_FIELD(name, ...) put(Number{}, BARSIM_WIRE_FIELD(m, name), flat.name, scratch);
#define BARSIM_DECODE_FLAT_FIELD(name, ...) get(Number{}, BARSIM_WIRE_FIELD(m, name), flat.name);
#define BARSIM_ENCODE_FLAT(list, value) \
  {                                     \
    const auto& flat = value;           \
    list(BARSIM_ENCODE_FLAT_FIELD)      \
  }
#define BARSIM_DECODE_FLAT(list, value) \
  {                                     \
    auto& flat = value;                 \
    list(BARSIM_DECODE_FLAT_FIELD)      \
  }

/// Table<W> of one IDL struct: encode(value, m, scratch) and decode(m, value).
#define BARSIM_FIELD_TABLE(type, idl)                                                                           \
  template <>                                                                                                   \
  struct Table<BARSIM_WIRE_TYPE(idl)> {                                                                         \
    using W = BARSIM_WIRE_TYPE(idl);                                                                            \
    template <typename V, typename Scratch>                                                                     \
    static void encode(const V& v, W& m, Scratch& scratch) {                                                    \
      BARSIM_FIELDS_##idl(BARSIM_ENCODE_FIELD, BARSIM_ENCODE_ARRAY, BARSIM_ENCODE_SEQUENCE, BARSIM_ENCODE_FLAT) \
    }                                                                                                           \
    template <typename V>                                                                                       \
    static void decode(const W& m, V&& v) {                                                                     \
      BARSIM_FIELDS_##idl(BARSIM_DECODE_FIELD, BARSIM_DECODE_ARRAY, BARSIM_DECODE_SEQUENCE, BARSIM_DECODE_FLAT) \
    }                                                                                                           \
  };

/// Every IDL struct's Table.
#define BARSIM_FIELD_TABLES()             \
  BARSIM_NESTED_TYPES(BARSIM_FIELD_TABLE) \
  BARSIM_MESSAGE_TYPES(BARSIM_FIELD_TABLE)

/// static_asserts that every IDL constant, BARSIM_WIRE_CONSTANT(name) on a
/// middleware's wire, is barsim's value for it.
#define BARSIM_CHECK_WIRE_CONSTANT(name, value)                                                            \
  static_assert(static_cast<std::int64_t>(BARSIM_WIRE_CONSTANT(name)) == static_cast<std::int64_t>(value), \
                "idl/barsim.idl's " #name " is barsim's " #value);
#define BARSIM_CHECK_WIRE_CONSTANTS() BARSIM_WIRE_CONSTANTS(BARSIM_CHECK_WIRE_CONSTANT)
