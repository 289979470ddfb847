// Costly invariant checks in debug builds only (STYLE.md §6, Box2D's B2_VALIDATE): after every
// structural change (a proxy created, destroyed or re-inserted, a refit, a rebuild, a static build) the
// structure runs its own validate() when CW_ASSERTS_ENABLED is defined (Debug and sanitizer builds),
// and a broken invariant fails CW_ASSERT with validate()'s message. Release builds compile it out.
// validate() is O(nodes), so this makes each such change O(nodes) in debug builds.
#pragma once

#include "clearway/platform/assert.hpp"
#include "clearway/platform/status.hpp"

#if defined(CW_ASSERTS_ENABLED)
#define CW_SPATIAL_VALIDATE(structure)                         \
  do {                                                         \
    const ::cw::Status cw_validated_ = (structure).validate(); \
    CW_ASSERT(cw_validated_, cw_validated_.message().c_str()); \
  } while (0)
#else
#define CW_SPATIAL_VALIDATE(structure) \
  do {                                 \
  } while (0)
#endif
