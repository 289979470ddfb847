#include "clearway/ecs/sparse_set.hpp"

#include <gtest/gtest.h>

using cw::ecs::Entity;
using cw::ecs::SparseSet;

TEST(SparseSet, push_then_find_returns_dense_position) {
  SparseSet s;
  EXPECT_EQ(s.push(Entity::make(7, 0)), 0u);
  EXPECT_EQ(s.push(Entity::make(3, 0)), 1u);
  EXPECT_EQ(s.find(Entity::make(7, 0)), 0u);
  EXPECT_EQ(s.find(Entity::make(3, 0)), 1u);
  EXPECT_EQ(s.size(), 2u);
}

TEST(SparseSet, stale_generation_is_not_contained) {
  SparseSet s;
  s.push(Entity::make(7, 2));
  EXPECT_TRUE(s.contains(Entity::make(7, 2)));
  EXPECT_FALSE(s.contains(Entity::make(7, 1)));
  EXPECT_FALSE(s.contains(Entity::make(7, 3)));
}

TEST(SparseSet, indices_on_untouched_pages_are_absent) {
  SparseSet s;
  s.push(Entity::make(1'000'000, 0));  // page 244
  EXPECT_TRUE(s.contains(Entity::make(1'000'000, 0)));
  EXPECT_FALSE(s.contains(Entity::make(5, 0)));          // page 0 was never allocated
  EXPECT_FALSE(s.contains(Entity::make(1'040'000, 0)));  // beyond the last page
}

TEST(SparseSet, swap_and_pop_moves_last_entity_into_the_hole) {
  SparseSet s;
  for (std::uint32_t i = 0; i < 4; ++i) s.push(Entity::make(i, 0));
  EXPECT_EQ(s.swap_and_pop(1), 3u);
  EXPECT_EQ(s.size(), 3u);
  EXPECT_FALSE(s.contains(Entity::make(1, 0)));
  EXPECT_EQ(s.at(1), Entity::make(3, 0));
  EXPECT_EQ(s.find(Entity::make(3, 0)), 1u);
}

TEST(SparseSet, swap_and_pop_of_the_last_entity_just_pops) {
  SparseSet s;
  s.push(Entity::make(0, 0));
  s.push(Entity::make(1, 0));
  EXPECT_EQ(s.swap_and_pop(1), 1u);
  EXPECT_EQ(s.size(), 1u);
  EXPECT_TRUE(s.contains(Entity::make(0, 0)));
  EXPECT_FALSE(s.contains(Entity::make(1, 0)));
}

TEST(SparseSet, swap_positions_keeps_lookup_consistent) {
  SparseSet s;
  for (std::uint32_t i = 0; i < 3; ++i) s.push(Entity::make(i * 5000, 0));
  s.swap_positions(0, 2);
  EXPECT_EQ(s.at(0), Entity::make(10000, 0));
  EXPECT_EQ(s.find(Entity::make(10000, 0)), 0u);
  EXPECT_EQ(s.find(Entity::make(0, 0)), 2u);
}

TEST(SparseSet, clear_removes_everything) {
  SparseSet s;
  for (std::uint32_t i = 0; i < 100; ++i) s.push(Entity::make(i, 0));
  s.clear();
  EXPECT_TRUE(s.empty());
  for (std::uint32_t i = 0; i < 100; ++i) EXPECT_FALSE(s.contains(Entity::make(i, 0)));
}
