#include "clearway/platform/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace cw {
namespace {

void default_handler(const AssertInfo& info) {
  std::fprintf(stderr, "%s:%d: assertion '%s' failed: %s\n", info.file, info.line, info.condition,
               info.message);
  std::fflush(stderr);
  std::abort();
}

AssertHandler g_handler = &default_handler;

}  // namespace

AssertHandler set_assert_handler(AssertHandler handler) {
  AssertHandler previous = g_handler;
  g_handler = handler ? handler : &default_handler;
  return previous;
}

void assert_failed(const char* file, int line, const char* condition, const char* message) {
  g_handler(AssertInfo{file, line, condition, message});
}

}  // namespace cw
