#include <gtest/gtest.h>

#include <random>
#include <set>
#include <span>
#include <vector>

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

std::set<std::uint32_t> view_ids(World& w) {
  std::set<std::uint32_t> out;
  w.view<A, B>().each([&](Entity e, A& a, B& b) {
    EXPECT_EQ(a.v, static_cast<int>(e.id));
    EXPECT_EQ(b.v, -static_cast<int>(e.id));
    out.insert(e.id);
  });
  return out;
}
}  // namespace

TEST(Group, view_over_exactly_the_grouped_types_is_grouped) {
  World w;
  ASSERT_TRUE((w.group<A, B>()));
  EXPECT_TRUE((w.view<A, B>().grouped()));
  EXPECT_TRUE((w.view<B, A>().grouped()));
  EXPECT_FALSE((w.view<A>().grouped()));
}

TEST(Group, declared_over_existing_entities_collects_them) {
  World w;
  std::set<std::uint32_t> expected;
  for (int i = 0; i < 40; ++i) {
    const Entity e = w.create();
    if (i % 2) w.add<A>(e, static_cast<int>(e.id));
    if (i % 3) w.add<B>(e, -static_cast<int>(e.id));
    if (i % 2 && i % 3) expected.insert(e.id);
  }
  ASSERT_TRUE((w.group<A, B>()));
  EXPECT_EQ(view_ids(w), expected);
}

TEST(Group, stays_consistent_under_random_adds_removes_and_destroys) {
  World w;
  ASSERT_TRUE((w.group<A, B>()));
  std::mt19937 rng(7);
  std::vector<Entity> live;
  std::set<std::uint32_t> expected;
  for (int step = 0; step < 20000; ++step) {
    const int op = static_cast<int>(rng() % 6);
    if (live.empty() || op == 0) {
      live.push_back(w.create());
      continue;
    }
    const std::size_t k = rng() % live.size();
    const Entity e = live[k];
    switch (op) {
      case 1:
        if (!w.has<A>(e)) w.add<A>(e, static_cast<int>(e.id));
        break;
      case 2:
        if (!w.has<B>(e)) w.add<B>(e, -static_cast<int>(e.id));
        break;
      case 3:
        if (w.has<A>(e)) (void)w.remove<A>(e);
        break;
      case 4:
        if (w.has<B>(e)) (void)w.remove<B>(e);
        break;
      case 5:
        (void)w.destroy(e);
        live[k] = live.back();
        live.pop_back();
        break;
    }
    if (step % 97 == 0) {
      expected.clear();
      for (Entity x : live) {
        if (w.has<A>(x) && w.has<B>(x)) expected.insert(x.id);
      }
      ASSERT_EQ(view_ids(w), expected) << "step " << step;
    }
  }
}

TEST(Group, a_type_in_two_different_groups_is_a_conflict) {
  World w;
  ASSERT_TRUE((w.group<A, B>()));
  const Status s = w.group<B, C>();
  EXPECT_EQ(s.code(), Errc::group_conflict);
  EXPECT_NE(s.message().find("already owned"), std::string::npos) << s.message();
  EXPECT_TRUE((w.view<A, B>().grouped()));
}

TEST(Group, declaring_the_same_group_twice_is_a_no_op) {
  World w;
  ASSERT_TRUE((w.group<A, B>()));
  EXPECT_TRUE((w.group<B, A>()));
}

TEST(Group, components_are_contiguous_arrays_aligned_across_the_group) {
  // components<T>() is what a system walks; with a group its first rows are the same entities in every
  // grouped pool, through adds, destroys (a row moves into the hole) and entities with only one type.
  World w;
  ASSERT_TRUE((w.group<A, B>()));
  std::mt19937 rng(3);
  std::vector<Entity> alive;
  for (int round = 0; round < 400; ++round) {
    if (alive.empty() || rng() % 3) {
      const Entity e = w.create();
      w.add<A>(e, A{static_cast<int>(e.id)});
      if (rng() % 4) w.add<B>(e, B{-static_cast<int>(e.id)});  // some have A alone: outside the group
      alive.push_back(e);
    } else {
      const std::size_t i = rng() % alive.size();
      ASSERT_TRUE(w.destroy(alive[i]));
      alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(i));
    }
    const std::span<A> a = w.components<A>();
    const std::span<B> b = w.components<B>();
    const std::span<const Entity> ea = w.entities<A>(), eb = w.entities<B>();
    ASSERT_EQ(a.size(), w.count<A>());
    ASSERT_EQ(ea.size(), a.size());
    ASSERT_EQ(b.size(), w.count<B>());
    // Every entity with B has A too, so the group is all of B's pool: row i is one entity in both.
    for (std::size_t i = 0; i < b.size(); ++i) {
      ASSERT_EQ(ea[i], eb[i]);
      ASSERT_EQ(a[i].v, static_cast<int>(ea[i].id));
      ASSERT_EQ(b[i].v, -static_cast<int>(eb[i].id));
    }
    for (std::size_t i = b.size(); i < a.size(); ++i) ASSERT_FALSE(w.has<B>(ea[i]));
  }
  EXPECT_TRUE(w.components<C>().empty());  // no pool yet
}
