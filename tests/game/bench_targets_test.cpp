// The targets of issue 8 as `clearway bench culling` judges them (game/bench_targets.hpp), on synthetic
// runs whose figures are worked out by hand: ratios pair runs of one round and speed, a figure is the
// median over the speeds, and the verdict is taken on the median over the rounds.
#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "bench_targets.hpp"

using cw::game::evaluate_targets;
using cw::game::TargetRow;
using cw::game::TargetRun;

namespace {

const TargetRow& row(const std::vector<TargetRow>& rows, const std::string& target_start,
                     const std::string& alg) {
  for (const TargetRow& r : rows) {
    if (r.algorithm == alg && r.target.rfind(target_start, 0) == 0) return r;
  }
  ADD_FAILURE() << "no row '" << target_start << "' for " << alg;
  static const TargetRow none;
  return none;
}

// One round at speeds 30, 90 and 150 km/h with these p50 frame times (ms) per speed.
void add_round(std::vector<TargetRun>& runs, int round, const std::string& alg, std::vector<double> p50,
               double pixel_error = 0.0, bool primary = true) {
  const double speeds[] = {30.0, 90.0, 150.0};
  for (std::size_t i = 0; i < p50.size(); ++i)
    runs.push_back(TargetRun{alg, round, speeds[i], p50[i], pixel_error, primary});
}

}  // namespace

TEST(BenchTargets, RatiosAreMediansOverSpeedsOfPairedRuns) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "none", {60, 50, 40});
  add_round(runs, 0, "vfc", {30, 20, 40});
  add_round(runs, 0, "oracle", {10, 10, 10});
  add_round(runs, 0, "chc++", {12, 10, 8});
  add_round(runs, 0, "adaptive", {10, 20, 10}, 0.0004);
  const auto rows = evaluate_targets(runs, "hills", 1);
  // none / chc++ per speed: 5, 5, 5 -> 5, met (at least 5x).
  EXPECT_DOUBLE_EQ(row(rows, "frame time: at least 5x", "chc++").median, 5.0);
  EXPECT_TRUE(row(rows, "frame time: at least 5x", "chc++").met());
  // vfc / chc++: 2.5, 2, 5 -> median 2.5, not the ratio of the medians (20 / 10 = 2).
  EXPECT_DOUBLE_EQ(row(rows, "frame time: at least 2x faster than vfc", "chc++").median, 2.5);
  // chc++ / oracle: 1.2, 1.0, 0.8 -> 1.0, met (at most 1.2).
  EXPECT_DOUBLE_EQ(row(rows, "frame time: within 1.2x", "chc++").median, 1.0);
  EXPECT_TRUE(row(rows, "frame time: within 1.2x", "chc++").met());
  // adaptive / oracle: 1, 2, 1 -> 1; none / adaptive: 6, 2.5, 4 -> 4, not met.
  EXPECT_DOUBLE_EQ(row(rows, "frame time: within 1.2x", "adaptive").median, 1.0);
  EXPECT_DOUBLE_EQ(row(rows, "frame time: at least 5x", "adaptive").median, 4.0);
  EXPECT_FALSE(row(rows, "frame time: at least 5x", "adaptive").met());
  // 1000 / median(10, 20, 10) ms = 100 fps; pixel error 0.0004 of the pixels = 0.04 %.
  EXPECT_DOUBLE_EQ(row(rows, "frame rate", "adaptive").median, 100.0);
  EXPECT_DOUBLE_EQ(row(rows, "mean pixel_error", "adaptive").median, 0.04);
  EXPECT_TRUE(row(rows, "mean pixel_error", "adaptive").met());
  // The bound: none / oracle = 6, 5, 4 -> 5; it is shown, not judged.
  const TargetRow& bound = row(rows, "bound", "oracle");
  EXPECT_DOUBLE_EQ(bound.median, 5.0);
  EXPECT_TRUE(bound.informative);
}

TEST(BenchTargets, GoalsAreInclusiveAndSidedByTarget) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "vfc", {24.0});
  add_round(runs, 0, "oracle", {10.0});
  add_round(runs, 0, "chc++", {12.0});  // exactly 2x vfc and exactly 1.2x oracle
  add_round(runs, 0, "adaptive", {12.5}, 0.001);
  const auto rows = evaluate_targets(runs, "hills", 1);
  EXPECT_TRUE(row(rows, "frame time: at least 2x faster than vfc", "chc++").met());
  EXPECT_TRUE(row(rows, "frame time: within 1.2x", "chc++").met());
  EXPECT_FALSE(row(rows, "frame time: at least 2x faster than vfc", "adaptive").met());  // 1.92x
  EXPECT_FALSE(row(rows, "frame time: within 1.2x", "adaptive").met());                  // 1.25x
  EXPECT_TRUE(row(rows, "mean pixel_error", "adaptive").met());                          // exactly 0.1 %
  EXPECT_TRUE(row(rows, "frame rate", "adaptive").met());                                // 80 fps
}

TEST(BenchTargets, VerdictIsOnTheMedianOverRounds) {
  std::vector<TargetRun> runs;
  // chc++ against vfc: 2.1x, 1.9x, 2.05x in three rounds -> median 2.05x, met, though round 2 missed.
  const double chc[] = {10.0, 10.0, 10.0}, vfc[] = {21.0, 19.0, 20.5};
  for (int r = 0; r < 3; ++r) {
    add_round(runs, r, "vfc", {vfc[r]});
    add_round(runs, r, "chc++", {chc[r]});
  }
  const auto rows = evaluate_targets(runs, "hills", 3);
  const TargetRow& t = row(rows, "frame time: at least 2x faster than vfc", "chc++");
  ASSERT_EQ(t.rounds.size(), 3u);
  EXPECT_DOUBLE_EQ(t.rounds[0], 2.1);
  EXPECT_DOUBLE_EQ(t.rounds[1], 1.9);
  EXPECT_DOUBLE_EQ(t.rounds[2], 2.05);
  EXPECT_DOUBLE_EQ(t.median, 2.05);
  EXPECT_TRUE(t.met());
}

TEST(BenchTargets, MissingRunsGiveNoFigureAndNoVerdict) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "chc++", {10, 10, 10});
  add_round(runs, 0, "none", {60});  // only at 30 km/h
  const auto rows = evaluate_targets(runs, "highway", 1);
  // Only the paired speed counts: 60 / 10.
  EXPECT_DOUBLE_EQ(row(rows, "frame time: at least 5x", "chc++").median, 6.0);
  const TargetRow& vfc = row(rows, "frame time: at least 2x faster than vfc", "chc++");
  EXPECT_TRUE(std::isnan(vfc.median));
  EXPECT_FALSE(vfc.met());
  EXPECT_FALSE(vfc.applies);  // asked of hills only
  EXPECT_TRUE(std::isnan(row(rows, "frame rate", "adaptive").median));
  const std::string table = cw::game::targets_table(rows, 1);
  EXPECT_NE(table.find("not measured (runs missing)"), std::string::npos) << table;
  EXPECT_NE(table.find("| 6.00x | met |"), std::string::npos) << table;
}

TEST(BenchTargets, OnlyThePrimaryAdaptiveRunCounts) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "oracle", {10.0});
  add_round(runs, 0, "adaptive", {11.0}, 0.0, true);   // level 2: the adaptive the targets ask of
  add_round(runs, 0, "adaptive", {9.0}, 0.01, false);  // level 4, or under a budget: a variant
  const auto rows = evaluate_targets(runs, "hills", 1);
  EXPECT_DOUBLE_EQ(row(rows, "frame time: within 1.2x", "adaptive").median, 1.1);
  EXPECT_DOUBLE_EQ(row(rows, "mean pixel_error", "adaptive").median, 0.0);
}

TEST(BenchTargets, TableHasAColumnPerRoundAndMarksMisses) {
  std::vector<TargetRun> runs;
  for (int r = 0; r < 2; ++r) {
    add_round(runs, r, "none", {30.0});
    add_round(runs, r, "chc++", {10.0});
  }
  const auto rows = evaluate_targets(runs, "hills", 2);
  const std::string table = cw::game::targets_table(rows, 2);
  EXPECT_NE(table.find("| target | algorithm | round 1 | round 2 | median | verdict |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| frame time: at least 5x faster than none | chc++ | 3.00x | 3.00x | 3.00x | "
                       "**not met** |"),
            std::string::npos)
      << table;
}
