// gtest's view of a cw::Status or cw::Result: `ASSERT_TRUE(succeeded(load(...)))` reports the failure's
// code and message, where a bare ASSERT_TRUE on the Status would only say "false".
#pragma once

#include <gtest/gtest.h>

#include "clearway/platform/status.hpp"

namespace cw::test {

inline ::testing::AssertionResult succeeded(const Status& st) {
  if (st) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << to_string(st.code()) << ": " << st.message();
}

template <class T>
::testing::AssertionResult succeeded(const Result<T>& r) {
  return succeeded(r.status());
}

// The value of a call that must succeed. A failure is a test failure that reports the Status, and gives
// T's default (a null pointer), which the caller may ASSERT on.
template <class T>
T value_of(Result<T> r) {
  EXPECT_TRUE(succeeded(r));
  return std::move(r).value();
}

// For a call that must fail: the failure itself (its code and message), and a test failure where it
// succeeded. `const Status st = refused(load(...)); EXPECT_EQ(st.code(), Errc::bad_value);`
inline Status refused(Status st) {
  EXPECT_FALSE(st) << "expected a failure, got success";
  return st;
}
template <class T>
Status refused(const Result<T>& r) {
  return refused(r.status());
}

}  // namespace cw::test
