#include "clearway/ecs/entity.hpp"

#include <gtest/gtest.h>

using cw::ecs::Entity;

TEST(Entity, packs_index_and_generation_into_32_bits) {
  const Entity e = Entity::make(123456, 789);
  EXPECT_EQ(e.index(), 123456u);
  EXPECT_EQ(e.generation(), 789u);
  EXPECT_EQ(e.id, (789u << 20) | 123456u);
}

TEST(Entity, largest_index_and_generation_round_trip) {
  const Entity e = Entity::make(Entity::kMaxIndex, Entity::kMaxGeneration);
  EXPECT_EQ(e.index(), Entity::kMaxIndex);
  EXPECT_EQ(e.generation(), Entity::kMaxGeneration);
  EXPECT_FALSE(e.is_null());
}

TEST(Entity, default_is_null_and_distinct_from_every_real_id) {
  EXPECT_TRUE(Entity{}.is_null());
  EXPECT_TRUE(cw::ecs::kNullEntity.is_null());
  EXPECT_FALSE(Entity::make(0, 0).is_null());
}

TEST(Entity, ids_differing_only_in_generation_are_different) {
  EXPECT_FALSE(Entity::make(5, 1) == Entity::make(5, 2));
  EXPECT_TRUE(Entity::make(5, 2) == Entity::make(5, 2));
}
