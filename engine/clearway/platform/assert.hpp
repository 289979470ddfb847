// Contract checks, the first of Clearway's two tiers of errors (STYLE.md §6).
//
// CW_ASSERT(cond, msg) checks a programmer contract. It is compiled in when CW_ASSERTS_ENABLED is defined
// (Debug and sanitizer builds) and compiles to nothing otherwise. CW_VERIFY(expr, msg) is the same check
// on a call that must run in every build (it has effects), such as a removal that cannot fail. A failing assert calls the installed
// handler; the default one prints "file:line: assertion 'cond' failed: msg" to stderr and aborts. Tests
// install a throwing handler to observe that a contract fires without a death test.
//
// Run-time failures (bad files, missing devices, stale ids in release builds) are the second tier: they
// are reported as error values, never through this macro.
#pragma once

namespace cw {

struct AssertInfo {
  const char* file;
  int line;
  const char* condition;
  const char* message;
};

using AssertHandler = void (*)(const AssertInfo&);

// Installs `handler` and returns the previous one. Passing nullptr restores the default (print + abort).
AssertHandler set_assert_handler(AssertHandler handler);

// Calls the installed handler. The default handler does not return.
void assert_failed(const char* file, int line, const char* condition, const char* message);

#if defined(CW_ASSERTS_ENABLED)
inline constexpr bool kAssertsEnabled = true;
#else
inline constexpr bool kAssertsEnabled = false;
#endif

}  // namespace cw

#if defined(CW_ASSERTS_ENABLED)
#define CW_ASSERT(cond, msg)                                          \
  do {                                                                \
    if (!(cond)) ::cw::assert_failed(__FILE__, __LINE__, #cond, msg); \
  } while (0)
#else
#define CW_ASSERT(cond, msg) \
  do {                       \
  } while (0)
#endif

// `expr` runs in every build; its result is checked like CW_ASSERT's condition.
#define CW_VERIFY(expr, msg)                               \
  do {                                                     \
    [[maybe_unused]] const bool cw_verified_ = static_cast<bool>(expr); \
    CW_ASSERT(cw_verified_, msg);                          \
  } while (0)
