// The message of the ScenarioError a piece of code throws, for tests of
// what the scenario reader refuses and how it says so.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/scenario/scenario.hpp"

namespace barsim::test {

/// The message of the ScenarioError that f throws ("" and a test failure if none is thrown).
template <typename F>
std::string scenario_error_of(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError";
  return "";
}

}  // namespace barsim::test
