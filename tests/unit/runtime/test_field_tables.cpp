// Every message type through both middlewares' converters (made from
// runtime/transport/message_fields.hpp) and back, with the edge values of each kind of
// field: each value comes back bit for bit, signed zeros, denormals, NaN
// payloads and integer extremes included; and what the protocol refuses (a
// non-finite command or event) is still refused after the round trip. The
// fields are walked here from barsim's own types, not from the tables, so
// that a field the tables miss comes back changed. A message type without a
// MessageWalk does not compile.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/sim/event_limits.hpp"
#include "runtime/protocol/command_admission.hpp"
#include "runtime/protocol/topics.hpp"
#include "runtime/transport/cyclone/convert.hpp"
#include "runtime/transport/fastdds/convert.hpp"
#include "tests/unit/runtime/message_walks.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim::dds {
namespace {

using barsim::test::MessageWalk;

// clang-format off
constexpr std::array<std::uint64_t, 11> kDoubleBits{
    0x0000000000000000,  // +0
    0x8000000000000000,  // -0
    0x0000000000000001,  // the smallest denormal
    0x800fffffffffffff,  // the largest negative denormal
    0x7fefffffffffffff,  // +max
    0xffefffffffffffff,  // -max
    0x7ff0000000000000,  // +inf
    0xfff0000000000000,  // -inf
    0x7ff8000000000123,  // a quiet NaN with a payload
    0xfff4000000000001,  // a negative signalling NaN (not quieted on the way)
    0x3ff0000000000001,  // 1 + ulp
};
// clang-format on
constexpr std::size_t kTurns = kDoubleBits.size();

/// A long string of every byte but NUL (Cyclone's strings end at one).
std::string long_text() {
  std::string s;
  for (int k = 0; k < 5000; ++k) s += static_cast<char>(1 + k % 255);
  return s;
}

/// Gives the k-th field walked its kind's edge value k + turn (modulo their
/// number): over the turns every field gets every edge value of its kind,
/// and two consecutive turns differ in every field.
class Edges {
 public:
  explicit Edges(std::size_t turn) : k_(turn) {}
  template <typename T>
  void operator()(T& field) {
    field = next<T>();
    ++k_;
  }

 private:
  template <typename T>
  T next() const {
    if constexpr (std::is_same_v<T, double>) {
      return std::bit_cast<double>(kDoubleBits[k_ % kDoubleBits.size()]);
    } else if constexpr (std::is_same_v<T, bool>) {
      return k_ % 2 == 0;
    } else if constexpr (std::is_same_v<T, ClockMode>) {  // the wire knows two values
      return k_ % 2 == 0 ? ClockMode::kRealtime : ClockMode::kLockstep;
    } else if constexpr (std::is_enum_v<T>) {
      return static_cast<T>(next<std::underlying_type_t<T>>());
    } else if constexpr (std::is_integral_v<T>) {
      const std::array<T, 4> values{std::numeric_limits<T>::min(), std::numeric_limits<T>::max(), T{1},
                                    static_cast<T>(std::numeric_limits<T>::max() / 3)};
      return values[k_ % values.size()];
    } else {
      static_assert(std::is_same_v<T, std::string>);
      const std::array<std::string, 3> values{"", long_text(), "9@h\xc3\xa9"};
      return values[k_ % values.size()];
    }
  }
  std::size_t k_;
};

/// Each field's bytes, in the order walked.
struct Bits {
  template <typename T>
  void operator()(const T& field) {
    if constexpr (std::is_same_v<T, std::string>) {
      fields.push_back(field);
    } else {
      static_assert(std::has_unique_object_representations_v<T> || std::is_floating_point_v<T>);
      std::string bytes(sizeof field, '\0');
      std::memcpy(bytes.data(), &field, sizeof field);
      fields.push_back(bytes);
    }
  }
  std::vector<std::string> fields;
};

template <typename T>
T filled(std::size_t turn) {
  T value;
  Edges edges(turn);
  MessageWalk<T>::each(value, edges);
  return value;
}

template <typename T>
std::vector<std::string> bits(const T& value) {
  Bits b;
  MessageWalk<T>::each(value, b);
  return b.fields;
}

/// Decoded into a value that held other values, so that a field the decoder
/// leaves alone shows.
template <typename T>
T through_cyclone(const T& value, std::size_t turn) {
  cyclone::Scratch scratch;
  const auto m = cyclone::to_msg(value, scratch);
  T back = filled<T>(turn + 1);
  cyclone::from_msg(m, back);
  return back;
}

template <typename T>
T through_fastdds(const T& value) {
  return fastdds::from_msg(fastdds::to_msg(value));
}

template <typename T>
void expect_same_bits(const T& back, const T& sent, const char* path) {
  const std::vector<std::string> got = bits(back), expected = bits(sent);
  ASSERT_EQ(got.size(), expected.size()) << path;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_TRUE(got[k] == expected[k]) << path << ": field " << k << " of " << got.size() << " changed";
  }
}

template <typename T>
void expect_every_field_differs(const T& a, const T& b) {
  const std::vector<std::string> bits_a = bits(a), bits_b = bits(b);
  ASSERT_EQ(bits_a.size(), bits_b.size());
  for (std::size_t k = 0; k < bits_a.size(); ++k) EXPECT_NE(bits_a[k], bits_b[k]) << "field " << k;
}

template <typename First, typename... Rest>
struct AllButFirst {
  using Types = testing::Types<Rest...>;
};
#define BARSIM_AFTER_A_COMMA(type, idl) , type
using MessageTypes = AllButFirst<void BARSIM_MESSAGE_TYPES(BARSIM_AFTER_A_COMMA)>::Types;
#undef BARSIM_AFTER_A_COMMA

template <typename T>
class FieldTables : public testing::Test {};
TYPED_TEST_SUITE(FieldTables, MessageTypes);

TYPED_TEST(FieldTables, EveryFieldComesBackBitForBitThroughEitherMiddlewareAndBoth) {
  for (std::size_t turn = 0; turn < kTurns; ++turn) {
    SCOPED_TRACE(testing::Message() << "turn " << turn);
    const TypeParam sent = filled<TypeParam>(turn);
    expect_every_field_differs(filled<TypeParam>(turn + 1), sent);  // through_cyclone decodes into it
    expect_same_bits(through_cyclone(sent, turn), sent, "Cyclone");
    expect_same_bits(through_fastdds(sent), sent, "Fast DDS");
    expect_same_bits(through_fastdds(through_cyclone(sent, turn)), sent, "Cyclone then Fast DDS");
  }
}

TEST(FieldTables, ABatchOfMoreStatesThanTheWireHoldsIsRefusedOnBoth) {
  StateBatch batch;
  batch.states.resize(StateBatch::kCapacity + 1);
  cyclone::Scratch scratch;
  EXPECT_THROW(cyclone::to_msg(batch, scratch), std::logic_error);
  EXPECT_THROW(fastdds::to_msg(batch), std::logic_error);
  batch.states.clear();  // an empty batch travels
  StateBatch back = filled<StateBatch>(0);
  cyclone::from_msg(cyclone::to_msg(batch, scratch), back);
  EXPECT_TRUE(back.states.empty());
  EXPECT_TRUE(through_fastdds(batch).states.empty());
}

/// Every NaN and infinity of kDoubleBits.
std::vector<double> non_finite() {
  std::vector<double> values;
  for (const std::uint64_t b : kDoubleBits) {
    if (!std::isfinite(std::bit_cast<double>(b))) values.push_back(std::bit_cast<double>(b));
  }
  return values;
}

/// Sets the target-th double field walked to x, and counts the double fields.
class SetDouble {
 public:
  SetDouble(std::size_t target, double x) : target_(target), x_(x) {}
  template <typename U>
  void operator()(U& field) {
    if constexpr (std::is_same_v<U, double>) {
      if (count_++ == target_) field = x_;
    }
  }
  std::size_t count() const { return count_; }

 private:
  std::size_t target_;
  double x_;
  std::size_t count_ = 0;
};

/// The number of double fields MessageWalk<T> walks.
template <typename T>
std::size_t doubles_of() {
  T value;
  SetDouble counter(std::numeric_limits<std::size_t>::max(), 0.0);
  MessageWalk<T>::each(value, counter);
  return counter.count();
}

/// f(value with double field k set to x, after both round trips) for every
/// double field and every non-finite x.
template <typename T, typename F>
void for_each_non_finite_field(const T& good, F check) {
  for (std::size_t k = 0; k < doubles_of<T>(); ++k) {
    for (const double x : non_finite()) {
      T bad = good;
      SetDouble set(k, x);
      MessageWalk<T>::each(bad, set);
      SCOPED_TRACE(testing::Message() << "double field " << k << " = " << x);
      check(through_cyclone(bad, 0));
      check(through_fastdds(bad));
    }
  }
}

TEST(FieldTables, ANonFiniteCommandIsStillRefusedAfterTheRoundTrip) {
  const Model model = test::experiment_model();
  VehicleRoster roster;
  roster.ready(1, VehicleRoster::Agent{11, "11@a"});
  const CommandAdmission admission(model, ClockMode::kLockstep, 10.0);
  CommandSample good{1, 5, 11, {}};
  good.command.thrust = good.command.u = Vector3(0.0, 0.0, 30.0);
  ASSERT_EQ(admission.reason_to_reject(through_fastdds(through_cyclone(good, 0)), 1, roster, 5, std::nullopt),
            std::nullopt);
  for_each_non_finite_field(good, [&](const CommandSample& c) {
    EXPECT_EQ(admission.reason_to_reject(c, 1, roster, 5, std::nullopt),
              "non-finite values: vehicle 1's command for step 5");
  });
}

TEST(FieldTables, ANonFiniteEventIsStillRefusedAfterTheRoundTrip) {
  const SetpointEvent setpoint{1, 2.0, PoseSetpoint{Vector3(0.5, 0.0, 0.4), 0.1, 0.2, 1.5}, "s"};
  ASSERT_EQ(setpoint_problem(through_fastdds(through_cyclone(setpoint, 0)), 10.0), std::nullopt);
  for_each_non_finite_field(setpoint, [](const SetpointEvent& e) {
    const std::optional<EventProblem> problem = setpoint_problem(e, 10.0);
    ASSERT_NE(problem, std::nullopt);
    if (std::isfinite(e.setpoint.normal_force)) {
      EXPECT_EQ(problem->message(), "non-finite values (expected finite numbers)");
    } else {  // its own rule, which says what it is
      EXPECT_EQ(problem->key, "normal_force");
      EXPECT_EQ(problem->expected, "a finite normal force of at most 1e+05 N");
    }
  });
  const DisturbanceEvent disturbance{1, 2.0, 0.1, DisturbanceTarget::kBar, Vector3(1.0, 0.0, 0.0), 0.2, "d"};
  ASSERT_EQ(disturbance_problem(through_fastdds(through_cyclone(disturbance, 0)), 10.0), std::nullopt);
  for_each_non_finite_field(disturbance, [](const DisturbanceEvent& e) {
    const std::optional<EventProblem> problem = disturbance_problem(e, 10.0);
    ASSERT_NE(problem, std::nullopt);
    EXPECT_EQ(problem->message(), "non-finite values (expected finite numbers)");
  });
}

}  // namespace
}  // namespace barsim::dds
