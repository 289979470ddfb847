#include "clearway/ecs/command_buffer.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "contract.hpp"
#include "clearway/ecs/world.hpp"

using namespace cw::ecs;

namespace {
struct Health {
  int hp = 0;
};
struct Dead {};
struct Label {
  std::string text;
};
struct Big {
  char bytes[40000];
};
}  // namespace

TEST(CommandBuffer, changes_recorded_during_iteration_apply_at_flush) {
  World w;
  for (int i = 0; i < 10; ++i) w.add<Health>(w.create(), i);
  cw::test::ThrowingAsserts guard;  // a direct structural change would throw in debug builds
  w.view<Health>().each([&](Entity e, Health& h) {
    if (h.hp % 2 == 0) w.commands().destroy(e);
    if (h.hp == 5) w.commands().add<Dead>(e, Dead{});
    if (h.hp == 7) w.commands().remove<Health>(e);
  });
  EXPECT_EQ(w.count<Health>(), 10u);  // nothing applied yet
  const FlushResult r = w.flush();
  EXPECT_EQ(r.applied, 7u);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_EQ(w.count<Health>(), 4u);  // 1, 3, 5, 9
  EXPECT_EQ(w.count<Dead>(), 1u);
  EXPECT_EQ(w.alive_count(), 5u);
  EXPECT_TRUE(w.commands().empty());
}

TEST(CommandBuffer, applies_in_recording_order) {
  World w;
  const Entity e = w.create();
  w.commands().add<Health>(e, Health{1});
  w.commands().add<Health>(e, Health{2});  // replaces
  w.commands().remove<Health>(e);
  w.commands().add<Health>(e, Health{3});
  (void)w.flush();
  EXPECT_EQ(w.get<Health>(e).hp, 3);
}

TEST(CommandBuffer, commands_on_an_entity_destroyed_earlier_are_skipped) {
  World w;
  const Entity e = w.create();
  w.commands().destroy(e);
  w.commands().destroy(e);
  w.commands().add<Health>(e, Health{1});
  w.commands().remove<Health>(e);
  const FlushResult r = w.flush();
  EXPECT_EQ(r.applied, 1u);
  EXPECT_EQ(r.skipped, 3u);
  EXPECT_EQ(w.alive_count(), 0u);
  EXPECT_EQ(w.count<Health>(), 0u);
}

TEST(CommandBuffer, owning_payloads_are_moved_in_and_destroyed) {
  World w;
  const Entity e = w.create();
  w.commands().add<Label>(e, Label{std::string(100, 'x')});
  (void)w.flush();
  EXPECT_EQ(w.get<Label>(e).text, std::string(100, 'x'));
  // Payloads recorded and then discarded are destroyed too (the sanitizer build checks for leaks).
  w.commands().add<Label>(e, Label{std::string(100, 'y')});
  w.commands().clear();
  EXPECT_EQ(w.get<Label>(e).text, std::string(100, 'x'));
}

TEST(CommandBuffer, thousands_of_commands_span_several_blocks_and_large_payloads) {
  World w;
  std::vector<Entity> es;
  for (int i = 0; i < 20000; ++i) {
    es.push_back(w.create());
    w.commands().add<Health>(es.back(), Health{i});
  }
  w.commands().add<Big>(es[0], Big{});
  EXPECT_EQ(w.flush().applied, 20001u);
  for (int i = 0; i < 20000; i += 997) EXPECT_EQ(w.get<Health>(es[static_cast<std::size_t>(i)]).hp, i);
  EXPECT_TRUE(w.has<Big>(es[0]));
  // A second round reuses the blocks.
  for (Entity e : es) w.commands().add<Health>(e, Health{-1});
  EXPECT_EQ(w.flush().applied, 20000u);
  EXPECT_EQ(w.get<Health>(es.back()).hp, -1);
}
