#include "clearway/ecs/world.hpp"

#include <gtest/gtest.h>

#include <string>

#include "contract.hpp"

using namespace cw::ecs;

namespace {
struct Position {
  float x = 0, y = 0;
};
struct Velocity {
  float dx = 0, dy = 0;
};
struct Name {
  std::string value;
};
}  // namespace

TEST(World, create_gives_alive_distinct_entities) {
  World w;
  const Entity a = w.create(), b = w.create();
  EXPECT_TRUE(w.alive(a));
  EXPECT_TRUE(w.alive(b));
  EXPECT_FALSE(a == b);
  EXPECT_EQ(w.alive_count(), 2u);
}

TEST(World, destroyed_slot_is_reused_with_the_next_generation) {
  World w;
  const Entity a = w.create();
  ASSERT_TRUE(w.destroy(a));
  const Entity b = w.create();
  EXPECT_EQ(b.index(), a.index());
  EXPECT_EQ(b.generation(), a.generation() + 1);
  EXPECT_FALSE(w.alive(a));
  EXPECT_TRUE(w.alive(b));
}

TEST(World, add_get_has_try_get_remove_round_trip) {
  World w;
  const Entity e = w.create();
  Position* p = w.add<Position>(e, 1.0f, 2.0f);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(w.has<Position>(e));
  EXPECT_FALSE(w.has<Velocity>(e));
  EXPECT_EQ(w.get<Position>(e).y, 2.0f);
  EXPECT_EQ(w.try_get<Position>(e), p);
  EXPECT_EQ(w.try_get<Velocity>(e), nullptr);
  w.get<Position>(e).x = 5.0f;
  EXPECT_EQ(w.try_get<Position>(e)->x, 5.0f);
  EXPECT_TRUE(w.remove<Position>(e));
  EXPECT_FALSE(w.has<Position>(e));
  EXPECT_EQ(w.count<Position>(), 0u);
}

TEST(World, set_adds_or_replaces) {
  World w;
  const Entity e = w.create();
  w.set<Position>(e, {1, 1});
  w.set<Position>(e, {2, 3});
  EXPECT_EQ(w.count<Position>(), 1u);
  EXPECT_EQ(w.get<Position>(e).x, 2.0f);
}

TEST(World, components_with_owning_members_survive_swap_and_pop) {
  World w;
  Entity e[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = w.create();
    w.add<Name>(e[i], std::string(40, static_cast<char>('a' + i)));  // beyond the small-string buffer
  }
  ASSERT_TRUE(w.remove<Name>(e[0]));
  EXPECT_EQ(w.get<Name>(e[2]).value, std::string(40, 'c'));
  EXPECT_EQ(w.get<Name>(e[1]).value, std::string(40, 'b'));
}

TEST(World, destroy_removes_every_component) {
  World w;
  const Entity e = w.create();
  const Entity keep = w.create();
  w.add<Position>(e);
  w.add<Velocity>(e);
  w.add<Position>(keep, 9.0f, 9.0f);
  ASSERT_TRUE(w.destroy(e));
  EXPECT_EQ(w.count<Position>(), 1u);
  EXPECT_EQ(w.count<Velocity>(), 0u);
  EXPECT_EQ(w.get<Position>(keep).x, 9.0f);
  // The slot's next entity starts with no components.
  const Entity reused = w.create();
  EXPECT_EQ(reused.index(), e.index());
  EXPECT_FALSE(w.has<Position>(reused));
}

TEST(World, stale_entity_is_rejected_everywhere_and_world_is_unchanged) {
  World w;
  const Entity stale = w.create();
  w.add<Position>(stale, 1.0f, 1.0f);
  ASSERT_TRUE(w.destroy(stale));
  const Entity live = w.create();  // reuses the slot with a new generation
  w.add<Position>(live, 7.0f, 7.0f);
  ASSERT_EQ(live.index(), stale.index());

  CW_EXPECT_REJECTED(w.destroy(stale), EXPECT_EQ(w.destroy(stale).code(), Errc::stale_entity));
  CW_EXPECT_REJECTED(w.add<Velocity>(stale), EXPECT_EQ(w.add<Velocity>(stale), nullptr));
  CW_EXPECT_REJECTED(w.remove<Position>(stale),
                     EXPECT_EQ(w.remove<Position>(stale).code(), Errc::stale_entity));
  CW_EXPECT_REJECTED(w.set<Position>(stale, {}), EXPECT_EQ(w.set<Position>(stale, {}), nullptr));
  CW_EXPECT_REJECTED(w.get<Position>(stale), EXPECT_THROW(w.get<Position>(stale), Error));
  EXPECT_FALSE(w.has<Position>(stale));
  EXPECT_EQ(w.try_get<Position>(stale), nullptr);
  EXPECT_NE(w.last_error().find("is stale"), std::string::npos) << w.last_error();

  EXPECT_TRUE(w.alive(live));
  EXPECT_EQ(w.alive_count(), 1u);
  EXPECT_EQ(w.count<Position>(), 1u);
  EXPECT_EQ(w.count<Velocity>(), 0u);
  EXPECT_EQ(w.get<Position>(live).x, 7.0f);
}

TEST(World, never_created_and_null_entities_are_stale) {
  World w;
  CW_EXPECT_REJECTED(w.destroy(Entity::make(42, 0)),
                     EXPECT_EQ(w.destroy(Entity::make(42, 0)).code(), Errc::stale_entity));
  EXPECT_NE(w.last_error().find("never created"), std::string::npos) << w.last_error();
  CW_EXPECT_REJECTED(w.add<Position>(kNullEntity), EXPECT_EQ(w.add<Position>(kNullEntity), nullptr));
  EXPECT_NE(w.last_error().find("null entity"), std::string::npos) << w.last_error();
  EXPECT_EQ(w.alive_count(), 0u);
}

TEST(World, missing_component_is_an_error_that_names_the_type) {
  World w;
  const Entity e = w.create();
  w.add<Position>(e);
  CW_EXPECT_REJECTED(w.get<Velocity>(e), EXPECT_THROW(w.get<Velocity>(e), Error));
  EXPECT_NE(w.last_error().find("has no"), std::string::npos) << w.last_error();
  EXPECT_NE(w.last_error().find("Velocity"), std::string::npos) << w.last_error();
  CW_EXPECT_REJECTED(w.remove<Velocity>(e), EXPECT_EQ(w.remove<Velocity>(e).code(), Errc::missing_component));
  EXPECT_TRUE(w.has<Position>(e));
}

TEST(World, adding_a_component_twice_is_rejected_and_keeps_the_first) {
  World w;
  const Entity e = w.create();
  w.add<Position>(e, 1.0f, 0.0f);
  CW_EXPECT_REJECTED(w.add<Position>(e, 2.0f, 0.0f), EXPECT_EQ(w.add<Position>(e, 2.0f, 0.0f), nullptr));
  EXPECT_NE(w.last_error().find("already has"), std::string::npos) << w.last_error();
  EXPECT_EQ(w.get<Position>(e).x, 1.0f);
  EXPECT_EQ(w.count<Position>(), 1u);
}

TEST(World, slot_at_last_generation_is_retired_not_reused) {
  World w;
  Entity e = w.create();
  const std::uint32_t index = e.index();
  while (e.generation() < Entity::kMaxGeneration) {
    ASSERT_TRUE(w.destroy(e));
    e = w.create();
    ASSERT_EQ(e.index(), index);
  }
  ASSERT_TRUE(w.destroy(e));
  const Entity next = w.create();
  EXPECT_NE(next.index(), index);  // the retired slot is skipped for good
  for (std::uint32_t g = 0; g <= Entity::kMaxGeneration; ++g) EXPECT_FALSE(w.alive(Entity::make(index, g)));
}

TEST(World, get_on_const_world_reads_components) {
  World w;
  const Entity e = w.create();
  w.add<Position>(e, 3.0f, 4.0f);
  const World& cw = w;
  EXPECT_EQ(cw.get<Position>(e).y, 4.0f);
  EXPECT_EQ(cw.try_get<Velocity>(e), nullptr);
}

namespace {
// Appends its tag to a shared log when destroyed, to see the order resources go in.
struct Logged {
  std::string* log;
  char tag;
  Logged(std::string* l, char t) : log(l), tag(t) {}
  Logged(const Logged&) = delete;
  Logged& operator=(const Logged&) = delete;
  ~Logged() { log->push_back(tag); }
};
struct OtherLogged : Logged {
  using Logged::Logged;
};
struct ThirdLogged : Logged {
  using Logged::Logged;
};
}  // namespace

TEST(World, a_resource_is_one_value_per_type_at_a_stable_address) {
  World w;
  EXPECT_EQ(w.try_resource<Position>(), nullptr);
  Position& p = w.emplace_resource<Position>(Position{1.0f, 2.0f});
  Velocity& v = w.emplace_resource<Velocity>(Velocity{3.0f, 4.0f});
  // Components of the same types are a different thing: entities' pools do not see resources.
  const Entity e = w.create();
  w.add<Position>(e, Position{9.0f, 9.0f});
  for (int i = 0; i < 100; ++i) w.add<Position>(w.create());
  EXPECT_EQ(&w.resource<Position>(), &p);
  EXPECT_EQ(w.try_resource<Velocity>(), &v);
  EXPECT_EQ(w.resource<Position>().x, 1.0f);
  EXPECT_EQ(w.get<Position>(e).x, 9.0f);
  const World& cw = w;
  EXPECT_EQ(cw.resource<Velocity>().dy, 4.0f);
  // Emplacing again replaces the value.
  w.emplace_resource<Position>(Position{5.0f, 6.0f});
  EXPECT_EQ(w.resource<Position>().y, 6.0f);
  EXPECT_TRUE(w.erase_resource<Position>());
  EXPECT_FALSE(w.erase_resource<Position>());
  EXPECT_EQ(w.try_resource<Position>(), nullptr);
  EXPECT_NE(w.try_resource<Velocity>(), nullptr);
}

TEST(World, a_missing_resource_is_an_error_that_names_the_type) {
  World w;
  CW_EXPECT_REJECTED(w.resource<Velocity>(), EXPECT_THROW(w.resource<Velocity>(), Error));
  EXPECT_NE(w.last_error().find("holds no"), std::string::npos) << w.last_error();
  EXPECT_NE(w.last_error().find("Velocity"), std::string::npos) << w.last_error();
}

TEST(World, resources_are_destroyed_newest_first_and_a_replaced_one_at_once) {
  std::string log;
  {
    World w;
    w.emplace_resource<Logged>(&log, 'a');
    w.emplace_resource<OtherLogged>(&log, 'b');
    w.emplace_resource<ThirdLogged>(&log, 'c');
    w.emplace_resource<OtherLogged>(&log, 'B');  // replaces b, which goes now; B is the newest
    EXPECT_EQ(log, "b");
  }
  EXPECT_EQ(log, "bBca");
}
