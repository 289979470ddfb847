#include "clearway/gfx/query_pool.hpp"

#include <epoxy/gl.h>

namespace cw::gfx {
namespace {
GLenum target_of(QueryKind kind) {
  switch (kind) {
    case QueryKind::samples_passed:
      return GL_SAMPLES_PASSED;
    case QueryKind::any_samples_passed:
      return GL_ANY_SAMPLES_PASSED;
    case QueryKind::time_elapsed:
      return GL_TIME_ELAPSED;
  }
  return GL_SAMPLES_PASSED;
}
}  // namespace

QueryPool::~QueryPool() {
  slots_.for_each([](Slot& s) { glDeleteQueries(1, &s.name); });
  for (auto& spare : spare_) {
    if (!spare.empty()) glDeleteQueries(static_cast<GLsizei>(spare.size()), spare.data());
  }
}

QueryId QueryPool::acquire(QueryKind kind) {
  std::vector<unsigned>& spare = spare_[static_cast<int>(kind)];
  Slot s;
  s.kind = kind;
  if (!spare.empty()) {
    s.name = spare.back();
    spare.pop_back();
  } else {
    glCreateQueries(target_of(kind), 1, &s.name);
    ++created_;
  }
  return slots_.insert(s);
}

bool QueryPool::begin(QueryId id) {
  Slot* s = slots_.get(id);
  if (!s || s->active) return false;
  glBeginQuery(target_of(s->kind), s->name);
  s->active = true;
  s->ended = false;
  return true;
}

bool QueryPool::end(QueryId id) {
  Slot* s = slots_.get(id);
  if (!s || !s->active) return false;
  glEndQuery(target_of(s->kind));
  s->active = false;
  s->ended = true;
  return true;
}

bool QueryPool::poll(QueryId id, std::uint64_t& result) {
  Slot* s = slots_.get(id);
  if (!s || !s->ended) return false;
  GLint available = 0;
  glGetQueryObjectiv(s->name, GL_QUERY_RESULT_AVAILABLE, &available);
  if (!available) return false;
  GLuint64 value = 0;
  glGetQueryObjectui64v(s->name, GL_QUERY_RESULT, &value);
  result = value;
  return true;
}

bool QueryPool::wait(QueryId id, std::uint64_t& result) {
  Slot* s = slots_.get(id);
  if (!s || !s->ended) return false;
  GLuint64 value = 0;
  glGetQueryObjectui64v(s->name, GL_QUERY_RESULT, &value);  // blocks until the GPU has the answer
  result = value;
  return true;
}

bool QueryPool::release(QueryId id) {
  Slot* s = slots_.get(id);
  if (!s) return false;
  if (s->active) glEndQuery(target_of(s->kind));
  spare_[static_cast<int>(s->kind)].push_back(s->name);
  return slots_.erase(id);
}

}  // namespace cw::gfx
