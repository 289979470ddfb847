#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "contract.hpp"
#include "clearway/ecs/world.hpp"

using namespace cw::ecs;

namespace {
struct A {
  int v = 0;
};
struct B {
  int v = 0;
};
struct C {
  int v = 0;
};
struct Tag {};

std::set<std::uint32_t> ids(const std::vector<Entity>& es) {
  std::set<std::uint32_t> out;
  for (Entity e : es) out.insert(e.id);
  return out;
}
}  // namespace

TEST(View, visits_exactly_the_entities_with_all_included_components) {
  World w;
  std::vector<Entity> both;
  for (int i = 0; i < 50; ++i) {
    const Entity e = w.create();
    if (i % 2 == 0) w.add<A>(e, i);
    if (i % 3 == 0) w.add<B>(e, -i);
    if (i % 2 == 0 && i % 3 == 0) both.push_back(e);
  }
  std::vector<Entity> seen;
  w.view<A, B>().each([&](Entity e, A& a, B& b) {
    EXPECT_EQ(a.v, -b.v);
    seen.push_back(e);
  });
  EXPECT_EQ(ids(seen), ids(both));
  EXPECT_EQ((w.view<A, B>().count()), both.size());
}

TEST(View, excluded_components_filter_entities_out) {
  World w;
  std::vector<Entity> expected;
  for (int i = 0; i < 30; ++i) {
    const Entity e = w.create();
    w.add<A>(e, i);
    if (i % 4 == 0) {
      w.add<Tag>(e);
    } else if (i % 5 == 0) {
      w.add<C>(e);
    } else {
      expected.push_back(e);
    }
  }
  std::vector<Entity> seen;
  w.view<A>(exclude<Tag, C>).each([&](Entity e, A&) { seen.push_back(e); });
  EXPECT_EQ(ids(seen), ids(expected));
}

TEST(View, exclude_of_a_type_no_entity_has_excludes_nothing) {
  World w;
  for (int i = 0; i < 5; ++i) w.add<A>(w.create(), i);
  EXPECT_EQ(w.view<A>(exclude<Tag>).count(), 5u);
}

TEST(View, over_a_type_never_added_is_empty) {
  World w;
  w.add<A>(w.create());
  int calls = 0;
  w.view<A, C>().each([&](A&, C&) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ((w.view<A, C>().size_hint()), 0u);
}

TEST(View, size_hint_is_the_smallest_pool) {
  World w;
  for (int i = 0; i < 100; ++i) {
    const Entity e = w.create();
    w.add<A>(e);
    if (i < 7) w.add<B>(e);
  }
  EXPECT_EQ((w.view<A, B>().size_hint()), 7u);
  EXPECT_FALSE((w.view<A, B>().grouped()));
}

TEST(View, callback_without_entity_parameter_gets_components_only) {
  World w;
  const Entity e = w.create();
  w.add<A>(e, 3);
  w.view<A>().each([](A& a) { a.v *= 2; });
  EXPECT_EQ(w.get<A>(e).v, 6);
}

TEST(View, writes_through_the_view_land_in_the_pool) {
  World w;
  std::vector<Entity> es;
  for (int i = 0; i < 10; ++i) {
    es.push_back(w.create());
    w.add<A>(es.back(), i);
    w.add<B>(es.back(), 1);
  }
  w.view<A, B>().each([](A& a, const B& b) { a.v += b.v; });
  for (int i = 0; i < 10; ++i) EXPECT_EQ(w.get<A>(es[static_cast<std::size_t>(i)]).v, i + 1);
}

TEST(View, structural_change_to_an_iterated_pool_is_a_contract_violation) {
  if constexpr (!cw::kAssertsEnabled) GTEST_SKIP() << "contract asserts are compiled out in this build";
  World w;
  for (int i = 0; i < 4; ++i) w.add<A>(w.create(), i);
  cw::test::ThrowingAsserts guard;
  EXPECT_THROW(w.view<A>().each([&](Entity e, A&) { (void)w.remove<A>(e); }), cw::test::ContractViolation);
  EXPECT_EQ(w.count<A>(), 4u);
  // After the view ends, the pool is unlocked again.
  const Entity e = w.create();
  EXPECT_NE(w.add<A>(e), nullptr);
}

TEST(View, changing_a_pool_the_view_does_not_touch_is_allowed_during_iteration) {
  World w;
  for (int i = 0; i < 4; ++i) w.add<A>(w.create(), i);
  cw::test::ThrowingAsserts guard;
  w.view<A>().each([&](Entity e, A&) { w.add<C>(e); });
  EXPECT_EQ(w.count<C>(), 4u);
}
