#include "clearway/ecs/state_hash.hpp"

#include <gtest/gtest.h>

#include <random>

#include "clearway/ecs/world.hpp"

using namespace cw::ecs;

namespace {
struct Pos {
  float x = 0, y = 0;
};
struct Vel {
  float v = 0;
};
struct Padded {  // 1 + 3 padding + 4 bytes: hashed through hash_append, field by field
  std::uint8_t a = 0;
  float b = 0;
};
void hash_append(StateHasher& h, const Padded& p) {
  h.value(p.a);
  h.value(p.b);
}

std::uint64_t simulate(std::uint64_t seed, int steps) {
  World w;
  std::mt19937_64 rng(seed);
  std::vector<Entity> es;
  for (int i = 0; i < 200; ++i) {
    es.push_back(w.create());
    w.add<Pos>(es.back(), static_cast<float>(rng() % 100), 0.0f);
    w.add<Vel>(es.back(), static_cast<float>(rng() % 7));
  }
  for (int s = 0; s < steps; ++s) {
    w.view<Pos, Vel>().each([](Pos& p, const Vel& v) { p.x += v.v * 0.01f; });
    const std::size_t k = rng() % es.size();
    EXPECT_TRUE(w.destroy(es[k]));
    es[k] = es.back();
    es.pop_back();
  }
  return w.state_hash<Pos, Vel>();
}
}  // namespace

TEST(StateHash, same_seed_gives_same_hash) {
  EXPECT_EQ(simulate(3, 100), simulate(3, 100));
  EXPECT_NE(simulate(3, 100), simulate(4, 100));
  EXPECT_NE(simulate(3, 100), simulate(3, 101));
}

TEST(StateHash, changes_when_one_value_changes) {
  World w;
  const Entity e = w.create();
  w.add<Pos>(e, 1.0f, 2.0f);
  const std::uint64_t before = w.state_hash<Pos>();
  w.get<Pos>(e).y = 2.5f;
  EXPECT_NE(w.state_hash<Pos>(), before);
  w.get<Pos>(e).y = 2.0f;
  EXPECT_EQ(w.state_hash<Pos>(), before);
}

TEST(StateHash, does_not_depend_on_pool_order) {
  // Same content, reached through different histories (hence different dense orders).
  World a, b;
  const Entity a0 = a.create(), a1 = a.create();
  const Entity b0 = b.create(), b1 = b.create();
  a.add<Pos>(a0, 1.0f, 0.0f);
  a.add<Pos>(a1, 2.0f, 0.0f);
  b.add<Pos>(b1, 2.0f, 0.0f);
  b.add<Pos>(b0, 1.0f, 0.0f);
  ASSERT_EQ(a0, b0);
  EXPECT_EQ(a.state_hash<Pos>(), b.state_hash<Pos>());
}

TEST(StateHash, depends_on_which_entity_holds_the_value) {
  World a, b;
  const Entity a0 = a.create(), a1 = a.create();
  const Entity b0 = b.create(), b1 = b.create();
  a.add<Pos>(a0, 1.0f, 0.0f);
  a.add<Pos>(a1, 2.0f, 0.0f);
  b.add<Pos>(b0, 2.0f, 0.0f);
  b.add<Pos>(b1, 1.0f, 0.0f);
  EXPECT_NE(a.state_hash<Pos>(), b.state_hash<Pos>());
}

TEST(StateHash, types_with_padding_hash_through_hash_append) {
  World w;
  const Entity e = w.create();
  w.add<Padded>(e, Padded{3, 1.5f});
  const std::uint64_t h = w.state_hash<Padded>();
  w.get<Padded>(e).b = 1.25f;
  EXPECT_NE(w.state_hash<Padded>(), h);
}

TEST(StateHash, negative_zero_hashes_like_zero) {
  StateHasher a, b;
  a.value(0.0f);
  b.value(-0.0f);
  EXPECT_EQ(a.state(), b.state());
}
