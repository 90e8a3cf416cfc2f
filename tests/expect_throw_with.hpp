#pragma once
// EXPECT_THROW with the message: `statement` throws `type` whose what() is
// `message`, exactly (the errors say what was expected and what came).
#include <gtest/gtest.h>

#define EXPECT_THROW_WITH(statement, type, message) \
  try {                                               \
    statement;                                        \
    ADD_FAILURE() << "expected " #type;               \
  } catch (const type& e) {                           \
    EXPECT_STREQ(e.what(), message);                  \
  }
