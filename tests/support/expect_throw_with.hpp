#pragma once
// The messages of the exceptions tests expect (the errors say what was
// expected and what came): EXPECT_THROW_WITH checks one exactly,
// messageOf returns it for a test to look into.
#include <exception>
#include <string>

#include <gtest/gtest.h>

#define EXPECT_THROW_WITH(statement, type, message) \
  try {                                               \
    statement;                                        \
    ADD_FAILURE() << "expected " #type;               \
  } catch (const type& e) {                           \
    EXPECT_STREQ(e.what(), message);                  \
  }

namespace fv::test {

/// Runs `action`, expects exception E, and returns its message (a failure,
/// and "", for another exception or none).
template <class E, class Action>
std::string messageOf(Action&& action) {
  try {
    action();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

}  // namespace fv::test
