// Test helpers for the two tiers of errors: with CW_ASSERTS_ENABLED a violated contract calls the
// assert handler (here made to throw ContractViolation); otherwise the call returns an error value.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "clearway/platform/assert.hpp"

namespace cw::test {

struct ContractViolation : std::runtime_error {
  explicit ContractViolation(const std::string& m) : std::runtime_error(m) {}
};

inline void throwing_assert_handler(const AssertInfo& info) {
  throw ContractViolation(info.message);
}

// Installs the throwing handler for the lifetime of the object.
class ThrowingAsserts {
 public:
  ThrowingAsserts() : previous_(set_assert_handler(&throwing_assert_handler)) {}
  ~ThrowingAsserts() { set_assert_handler(previous_); }
  ThrowingAsserts(const ThrowingAsserts&) = delete;
  ThrowingAsserts& operator=(const ThrowingAsserts&) = delete;

 private:
  AssertHandler previous_;
};

}  // namespace cw::test

namespace cw::test {
// True when running `f` fires a contract assert (with the throwing handler installed meanwhile).
template <class F>
bool fires_contract(F&& f) {
  ThrowingAsserts guard;
  try {
    f();
  } catch (const ContractViolation&) {
    return true;
  }
  return false;
}
}  // namespace cw::test

// Expects `stmt` to be rejected: the contract assert fires when asserts are compiled in, otherwise the
// error value is checked by `release_check`.
#define CW_EXPECT_REJECTED(stmt, release_check)                                                   \
  do {                                                                                            \
    if constexpr (::cw::kAssertsEnabled) {                                                        \
      EXPECT_TRUE(::cw::test::fires_contract([&] { (void)(stmt); })) << #stmt " fired no assert"; \
    } else {                                                                                      \
      release_check;                                                                              \
    }                                                                                             \
  } while (0)
