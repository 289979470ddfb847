#include "clearway/spatial/dynamic_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "brute_force.hpp"
#include "query_check.hpp"
#include "clearway/spatial/static_bvh.hpp"

using namespace cw::spatial;
using cw::Errc;
using cw::Status;
using namespace cw::spatial::test;

namespace {

// A dynamic tree mirrored by a plain list of objects, moved together.
struct Mirror {
  DynamicTree tree;
  std::vector<Object> objs;
  std::vector<ProxyId> ids;

  void add(const Aabb& b, std::uint32_t user) {
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy(b, user, id));
    objs.push_back({b, user});
    ids.push_back(id);
  }
  // Moves every object: most a few metres (cars), a few teleport.
  void move_all(SceneGen& gen) {
    for (std::size_t i = 0; i < objs.size(); ++i) {
      Aabb b = objs[i].box;
      if (gen.integer(0, 99) == 0) {
        b = gen.box();
      } else {
        const float dx = gen.uniform(-3, 3), dy = gen.uniform(-3, 3);
        b.min.x += dx, b.max.x += dx, b.min.y += dy, b.max.y += dy;
      }
      ASSERT_TRUE(tree.move_proxy(ids[i], b));
      objs[i].box = b;
    }
    tree.refit();
  }
};

void run_query_test(Query q, std::uint32_t seed) {
  SceneGen gen(seed);
  Mirror m;
  for (std::uint32_t i = 0; i < 500; ++i) m.add(gen.box(), 1000 + 3 * i);
  m.tree.refit();
  int nonempty = 0;
  constexpr int kRounds = 20, kPerRound = 500;  // 10,000 cases, the tree moved between rounds
  for (int round = 0; round < kRounds; ++round) {
    ASSERT_TRUE(m.tree.validate()) << m.tree.validate().message();
    const std::string err = check_query(m.tree, m.objs, gen, q, kPerRound, nonempty);
    ASSERT_TRUE(err.empty()) << err << " (round " << round << ")";
    m.move_all(gen);
  }
  EXPECT_GT(nonempty, kRounds * kPerRound / 10) << "too few non-empty answers to mean anything";
}

}  // namespace

TEST(DynamicTree, frustum_query_matches_brute_force) {
  run_query_test(Query::frustum, 1);
}
TEST(DynamicTree, aabb_query_matches_brute_force) {
  run_query_test(Query::aabb, 2);
}
TEST(DynamicTree, sphere_query_matches_brute_force) {
  run_query_test(Query::sphere, 3);
}
TEST(DynamicTree, closest_ray_hit_matches_brute_force) {
  run_query_test(Query::ray_closest, 4);
}
TEST(DynamicTree, all_ray_hits_match_brute_force) {
  run_query_test(Query::ray_all, 5);
}
TEST(DynamicTree, nearest_k_matches_brute_force_in_order) {
  run_query_test(Query::nearest_k, 6);
}

// Random create / move / destroy sequences, with validate() after every operation and the leaves
// compared with a reference map after every refit.
TEST(DynamicTree, random_operations_keep_every_invariant) {
  SceneGen gen(7);
  DynamicTree tree;
  std::map<std::uint32_t, std::pair<ProxyId, Aabb>> live;  // user → (proxy, box)
  std::uint32_t next_user = 1;
  int reinserts = 0;
  for (int op = 0; op < 6000; ++op) {
    const int kind = gen.integer(0, 9);
    if (kind <= 2 || live.size() < 8) {
      ProxyId id;
      const Aabb b = gen.box();
      ASSERT_TRUE(tree.create_proxy(b, next_user, id));
      live[next_user++] = {id, b};
    } else if (kind == 3) {
      auto it = live.begin();
      std::advance(it, gen.integer(0, static_cast<int>(live.size()) - 1));
      ASSERT_TRUE(tree.destroy_proxy(it->second.first));
      EXPECT_FALSE(tree.valid(it->second.first));
      live.erase(it);
    } else {
      auto it = live.begin();
      std::advance(it, gen.integer(0, static_cast<int>(live.size()) - 1));
      Aabb b = it->second.second;
      const float d = kind == 9 ? gen.uniform(-200, 200) : gen.uniform(-2, 2);
      b.min.x += d, b.max.x += d;
      bool reinserted = false;
      ASSERT_TRUE(tree.move_proxy(it->second.first, b, &reinserted));
      reinserts += reinserted ? 1 : 0;
      it->second.second = b;
    }
    const Status v = tree.validate();
    ASSERT_TRUE(v) << "after op " << op << ": " << v.message();
    if (op % 50 == 0) {
      tree.refit();
      ASSERT_TRUE(tree.validate()) << tree.validate().message();
      ASSERT_EQ(tree.proxy_count(), live.size());
      for (const auto& [user, pb] : live) {
        ASSERT_TRUE(tree.valid(pb.first));
        EXPECT_EQ(tree.user(pb.first.index), user);
        EXPECT_EQ(tree.box(pb.first.index), pb.second);
      }
    }
  }
  EXPECT_GT(reinserts, 100);
  EXPECT_LT(reinserts, 4000) << "small moves should mostly stay inside their fat boxes";
}

TEST(DynamicTree, height_stays_within_the_avl_bound_for_sorted_inserts) {
  DynamicTree tree;
  for (std::uint32_t i = 0; i < 4096; ++i) {
    const float x = 5.0f * static_cast<float>(i);  // a lane of cars inserted in order: the naive worst case
    ProxyId id;
    ASSERT_TRUE(tree.create_proxy({{x, 0, 0}, {x + 4.6f, 1.8f, 1.45f}}, i, id));
  }
  tree.refit();
  ASSERT_TRUE(tree.validate()) << tree.validate().message();
  EXPECT_LE(tree.height(), DynamicTree::height_bound(4096));
  EXPECT_LE(DynamicTree::height_bound(4096), 17);  // ≈ 1.44·log2(4096)
  EXPECT_GE(tree.height(), 12);                    // log2(4096): the bound is not vacuous
}

TEST(DynamicTree, height_bound_is_the_fibonacci_bound) {
  EXPECT_EQ(DynamicTree::height_bound(1), 0);
  EXPECT_EQ(DynamicTree::height_bound(2), 1);
  EXPECT_EQ(DynamicTree::height_bound(3), 2);
  EXPECT_EQ(DynamicTree::height_bound(4), 2);
  EXPECT_EQ(DynamicTree::height_bound(5), 3);
  EXPECT_EQ(DynamicTree::height_bound(8), 4);
}

TEST(DynamicTree, leaf_ids_stay_the_same_while_cars_move) {
  SceneGen gen(8);
  Mirror m;
  for (std::uint32_t i = 0; i < 300; ++i) m.add(gen.box(), i);
  m.tree.refit();
  const std::vector<ProxyId> before = m.ids;
  for (int frame = 0; frame < 200; ++frame) m.move_all(gen);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_TRUE(m.tree.valid(before[i]));
    EXPECT_EQ(m.tree.proxy_of(before[i].index), before[i]);
    EXPECT_EQ(m.tree.user(before[i].index), m.objs[i].user);
    EXPECT_EQ(m.tree.box(before[i].index), m.objs[i].box);
  }
}

TEST(DynamicTree, stale_ids_are_detected_after_destroy_and_reuse) {
  DynamicTree tree;
  ProxyId a, b;
  ASSERT_TRUE(tree.create_proxy({{0, 0, 0}, {1, 1, 1}}, 1, a));
  ASSERT_TRUE(tree.destroy_proxy(a));
  ASSERT_TRUE(tree.create_proxy({{5, 0, 0}, {6, 1, 1}}, 2, b));
  EXPECT_EQ(a.index, b.index) << "the freed node is reused first";
  EXPECT_NE(a.generation, b.generation);
  const Status moved = tree.move_proxy(a, {{0, 0, 0}, {2, 2, 2}});
  EXPECT_EQ(moved.code(), Errc::stale_proxy);
  EXPECT_NE(moved.message().find("stale"), std::string::npos);
  EXPECT_EQ(tree.destroy_proxy(a).code(), Errc::stale_proxy);
  EXPECT_EQ(tree.destroy_proxy(ProxyId{}).code(), Errc::stale_proxy);
  EXPECT_EQ(tree.move_proxy(ProxyId{12345, 0}, {{0, 0, 0}, {1, 1, 1}}).code(), Errc::stale_proxy);
  tree.refit();
  EXPECT_EQ(tree.proxy_count(), 1u);
  EXPECT_EQ(tree.box(b.index), (Aabb{{5, 0, 0}, {6, 1, 1}}));
  EXPECT_TRUE(tree.validate());
}

TEST(DynamicTree, tight_boxes_are_current_and_fat_boxes_contain_them) {
  DynamicTree tree;
  ProxyId id;
  const Aabb car{{0, 0, 0}, {4.6f, 1.8f, 1.45f}};
  ASSERT_TRUE(tree.create_proxy(car, 9, id));
  ProxyId other;
  ASSERT_TRUE(tree.create_proxy({{100, 0, 0}, {104.6f, 1.8f, 1.45f}}, 10, other));
  const Aabb moved{{0.1f, 0, 0}, {4.7f, 1.8f, 1.45f}};
  bool reinserted = true;
  ASSERT_TRUE(tree.move_proxy(id, moved, &reinserted));
  EXPECT_FALSE(reinserted) << "a 0.1 m move stays inside the fat box";
  tree.refit();
  EXPECT_EQ(tree.box(id.index), moved);
  EXPECT_TRUE(contains(tree.fat_box(id.index), moved));
  EXPECT_FALSE(tree.fat_box(id.index) == moved);
  EXPECT_EQ(tree.box(tree.root()), merge(moved, tree.box(other.index)));
  ASSERT_TRUE(tree.move_proxy(id, {{50, 0, 0}, {54.6f, 1.8f, 1.45f}}, &reinserted));
  EXPECT_TRUE(reinserted);
  tree.refit();
  EXPECT_TRUE(tree.validate());
}

namespace {
DynamicTree::Config guard_off() {
  DynamicTree::Config c;
  c.rebuild_ratio = 0;
  return c;
}
double sah_ratio_to_static(const DynamicTree& tree, const std::vector<Object>& objs) {
  std::vector<StaticObject> st;
  for (const Object& o : objs) st.push_back({o.box, o.user});
  StaticBvh full;
  EXPECT_TRUE(full.build(st));
  return tree.sah_cost() / full.sah_cost();
}
}  // namespace

TEST(DynamicTree, rebuild_keeps_leaf_ids_and_gives_internal_nodes_new_generations) {
  SceneGen gen(9);
  Mirror m{DynamicTree(guard_off()), {}, {}};
  for (std::uint32_t i = 0; i < 777; ++i) m.add(gen.box(), 5 * i);
  for (int frame = 0; frame < 10; ++frame) m.move_all(gen);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> internal;  // node, generation
  for (std::uint32_t n = 0; n < m.tree.node_capacity(); ++n) {
    if (m.tree.in_use(n) && !m.tree.is_leaf(n)) internal.emplace_back(n, m.tree.generation(n));
  }
  const std::uint32_t capacity = m.tree.node_capacity();
  m.tree.rebuild();
  ASSERT_TRUE(m.tree.validate()) << m.tree.validate().message();
  EXPECT_EQ(m.tree.rebuilds(), 1u);
  EXPECT_EQ(m.tree.node_capacity(), capacity) << "a rebuild reuses the freed internal nodes";
  EXPECT_EQ(m.tree.height(), 10) << "minimal height ceil(log2 777)";
  for (std::size_t i = 0; i < m.ids.size(); ++i) {
    ASSERT_TRUE(m.tree.valid(m.ids[i]));
    EXPECT_EQ(m.tree.user(m.ids[i].index), m.objs[i].user);
    EXPECT_EQ(m.tree.box(m.ids[i].index), m.objs[i].box);
  }
  for (const auto& [n, g] : internal) EXPECT_NE(m.tree.generation(n), g) << "node " << n;
  EXPECT_NEAR(m.tree.tracked_sah_cost(), m.tree.sah_cost(), 1e-5 * m.tree.sah_cost());
  for (Query q : {Query::frustum, Query::aabb, Query::nearest_k}) {
    int nonempty = 0;
    const std::string err = check_query(m.tree, m.objs, gen, q, 500, nonempty);
    EXPECT_TRUE(err.empty()) << err;
  }
  // It stays an ordinary tree: moves, inserts and removals go on from it.
  for (int frame = 0; frame < 20; ++frame) m.move_all(gen);
  ASSERT_TRUE(m.tree.validate()) << m.tree.validate().message();
}

TEST(DynamicTree, quality_guard_rebuilds_a_tree_grown_in_a_bad_order) {
  // A lane of cars inserted in order, then ten lanes that interleave with it: insertion alone leaves a
  // tree far worse than a rebuild.
  std::vector<Object> objs;
  for (std::uint32_t lane = 0; lane < 10; ++lane) {
    for (std::uint32_t i = 0; i < 300; ++i) {
      const float x = 7.0f * static_cast<float>(i), y = 3.5f * static_cast<float>(lane);
      objs.push_back({{{x, y, 0}, {x + 4.6f, y + 1.8f, 1.45f}}, lane * 1000 + i});
    }
  }
  DynamicTree plain(guard_off()), guarded;
  std::vector<ProxyId> ids;
  for (const Object& o : objs) {
    ProxyId a, b;
    ASSERT_TRUE(plain.create_proxy(o.box, o.user, a));
    ASSERT_TRUE(guarded.create_proxy(o.box, o.user, b));
    ids.push_back(b);
  }
  plain.refit();
  guarded.refit();
  ASSERT_TRUE(guarded.validate()) << guarded.validate().message();
  EXPECT_EQ(plain.rebuilds(), 0u);
  EXPECT_EQ(guarded.rebuilds(), 1u) << "the first refit of a large tree sets the reference by a rebuild";
  const double plain_ratio = sah_ratio_to_static(plain, objs),
               guarded_ratio = sah_ratio_to_static(guarded, objs);
  EXPECT_LT(guarded_ratio, 1.3);
  EXPECT_LT(guarded_ratio, plain_ratio);
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(guarded.user(ids[i].index), objs[i].user);

  // Small moves of a good tree do not trigger another rebuild.
  for (int frame = 0; frame < 30; ++frame) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      objs[i].box.min.x += 0.4f, objs[i].box.max.x += 0.4f;
      ASSERT_TRUE(guarded.move_proxy(ids[i], objs[i].box));
    }
    guarded.refit();
  }
  EXPECT_EQ(guarded.rebuilds(), 1u);
  EXPECT_NEAR(guarded.tracked_sah_cost(), guarded.sah_cost(), 1e-5 * guarded.sah_cost());
  ASSERT_TRUE(guarded.validate()) << guarded.validate().message();
}

TEST(DynamicTree, refit_of_a_few_moved_leaves_matches_a_full_refit) {
  // Most cars parked: refit() marks only the moved leaves' ancestors. The boxes must be exactly those
  // a tree that refits everything computes (validate() checks every box against its children).
  SceneGen gen(10);
  Mirror m;
  for (std::uint32_t i = 0; i < 1000; ++i) m.add(gen.box(), i);
  m.tree.refit();
  for (int frame = 0; frame < 50; ++frame) {
    for (int k = 0; k < 20; ++k) {
      const std::size_t i = static_cast<std::size_t>(gen.integer(0, 999));
      Aabb b = m.objs[i].box;
      const float d = gen.uniform(-3, 3);
      b.min.y += d, b.max.y += d;
      ASSERT_TRUE(m.tree.move_proxy(m.ids[i], b));
      m.objs[i].box = b;
    }
    m.tree.refit();
    ASSERT_TRUE(m.tree.validate()) << "frame " << frame << ": " << m.tree.validate().message();
  }
  int nonempty = 0;
  const std::string err = check_query(m.tree, m.objs, gen, Query::aabb, 1000, nonempty);
  EXPECT_TRUE(err.empty()) << err;
}
