// 100,000 random operations on a World and on a reference model (std::map per component type), compared
// after every step: every entity's liveness and components, and every pool's size.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

#include "contract.hpp"
#include "clearway/ecs/world.hpp"

using namespace cw::ecs;

namespace {
struct A {
  std::uint32_t v = 0;
};
struct B {
  std::uint64_t v = 0;
};
struct C {
  float v = 0;
};

struct Model {
  std::map<std::uint32_t, A> a;
  std::map<std::uint32_t, B> b;
  std::map<std::uint32_t, C> c;
  std::map<std::uint32_t, bool> alive;  // live ids, and the most recently destroyed ones
};

void expect_same(World& w, const Model& m, int step) {
  ASSERT_EQ(w.count<A>(), m.a.size()) << "step " << step;
  ASSERT_EQ(w.count<B>(), m.b.size()) << "step " << step;
  ASSERT_EQ(w.count<C>(), m.c.size()) << "step " << step;
  std::uint32_t alive = 0;
  for (const auto& [id, is_alive] : m.alive) {
    const Entity e{id};
    ASSERT_EQ(w.alive(e), is_alive) << "step " << step << " entity " << id;
    alive += is_alive;
    const auto a = m.a.find(id);
    const auto b = m.b.find(id);
    const auto c = m.c.find(id);
    ASSERT_EQ(w.has<A>(e), a != m.a.end()) << "step " << step;
    ASSERT_EQ(w.has<B>(e), b != m.b.end()) << "step " << step;
    ASSERT_EQ(w.has<C>(e), c != m.c.end()) << "step " << step;
    if (a != m.a.end()) {
      ASSERT_EQ(w.get<A>(e).v, a->second.v) << "step " << step;
    }
    if (b != m.b.end()) {
      ASSERT_EQ(w.get<B>(e).v, b->second.v) << "step " << step;
    }
    if (c != m.c.end()) {
      ASSERT_EQ(w.get<C>(e).v, c->second.v) << "step " << step;
    }
  }
  ASSERT_EQ(w.alive_count(), alive) << "step " << step;
}

// Runs the mixed operations, optionally with a group over A and B (which reorders pools).
void run(bool grouped, std::uint32_t seed) {
  World w;
  if (grouped) {
    ASSERT_TRUE((w.group<A, B>()));
  }
  Model m;
  std::vector<Entity> live;
  std::vector<Entity> dead;  // stale ids to throw at the World
  std::mt19937_64 rng(seed);
  constexpr int kSteps = 100'000;
  for (int step = 0; step < kSteps; ++step) {
    const std::uint64_t r = rng();
    const int op = static_cast<int>(r % 100);
    // Keep the population around 150 so that every-step comparison stays cheap.
    if (live.empty() || (op < 12 && live.size() < 300)) {
      const Entity e = w.create();
      live.push_back(e);
      m.alive[e.id] = true;
    } else {
      const std::size_t k = (r >> 8) % live.size();
      const Entity e = live[k];
      const auto value = static_cast<std::uint32_t>(r >> 32);
      if (op < 22) {
        ASSERT_TRUE(w.destroy(e));
        m.alive[e.id] = false;
        // Forget the oldest dead ids so the per-step comparison stays O(population).
        if (dead.size() >= 64) {
          m.alive.erase(dead.front().id);
          dead.erase(dead.begin());
        }
        m.a.erase(e.id);
        m.b.erase(e.id);
        m.c.erase(e.id);
        live[k] = live.back();
        live.pop_back();
        dead.push_back(e);
      } else if (op < 36) {
        const bool had = m.a.count(e.id) != 0;
        if (had) {
          CW_EXPECT_REJECTED(w.add<A>(e, value), ASSERT_EQ(w.add<A>(e, value), nullptr));
        } else {
          ASSERT_NE(w.add<A>(e, value), nullptr);
          m.a[e.id] = A{value};
        }
      } else if (op < 48) {
        w.set<B>(e, B{value * 3ull});
        m.b[e.id] = B{value * 3ull};
      } else if (op < 58) {
        w.set<C>(e, C{static_cast<float>(value % 1000)});
        m.c[e.id] = C{static_cast<float>(value % 1000)};
      } else if (op < 68) {
        const bool had = m.a.erase(e.id) != 0;
        if (had) {
          ASSERT_TRUE(w.remove<A>(e));
        } else {
          CW_EXPECT_REJECTED(w.remove<A>(e), ASSERT_EQ(w.remove<A>(e).code(), Errc::missing_component));
        }
      } else if (op < 76) {
        const bool had = m.b.erase(e.id) != 0;
        if (had) {
          ASSERT_TRUE(w.remove<B>(e));
        } else {
          CW_EXPECT_REJECTED(w.remove<B>(e), ASSERT_EQ(w.remove<B>(e).code(), Errc::missing_component));
        }
      } else if (op < 82) {
        const bool had = m.c.erase(e.id) != 0;
        if (had) {
          ASSERT_TRUE(w.remove<C>(e));
        } else {
          CW_EXPECT_REJECTED(w.remove<C>(e), ASSERT_EQ(w.remove<C>(e).code(), Errc::missing_component));
        }
      } else if (op < 92) {
        if (A* p = w.try_get<A>(e)) {
          p->v += 1;
          m.a[e.id].v += 1;
        }
      } else if (!dead.empty()) {
        // Stale ids: rejected with an error value, and the World stays as the model says.
        const Entity s = dead[(r >> 16) % dead.size()];
        CW_EXPECT_REJECTED(w.destroy(s), ASSERT_EQ(w.destroy(s).code(), Errc::stale_entity));
        CW_EXPECT_REJECTED(w.add<A>(s), ASSERT_EQ(w.add<A>(s), nullptr));
        CW_EXPECT_REJECTED(w.remove<B>(s), ASSERT_EQ(w.remove<B>(s).code(), Errc::stale_entity));
        ASSERT_EQ(w.try_get<C>(s), nullptr);
      }
    }
    expect_same(w, m, step);
    if (::testing::Test::HasFatalFailure()) return;
    // The view agrees with the model too.
    if (step % 1000 == 0) {
      std::size_t both = 0;
      for (const auto& [id, a] : m.a) both += m.b.count(id);
      ASSERT_EQ((w.view<A, B>().count()), both);
      ASSERT_EQ((w.view<A, B>().grouped()), grouped);
      std::size_t a_not_c = 0;
      for (const auto& [id, a] : m.a) a_not_c += m.c.count(id) == 0;
      ASSERT_EQ((w.view<A>(exclude<C>).count()), a_not_c);
    }
  }
}
}  // namespace

TEST(WorldRandomized, agrees_with_a_map_model_after_every_one_of_100k_operations) {
  run(false, 12345);
}

TEST(WorldRandomized, agrees_with_the_model_when_a_group_reorders_pools) {
  run(true, 678);
}
