// The message of the exception a piece of code throws, for tests of what a
// node's logic refuses to survive and how it says so.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace barsim::test {

/// The what() of the Error that f throws ("" and a test failure if it throws none).
template <typename Error, typename F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

}  // namespace barsim::test
