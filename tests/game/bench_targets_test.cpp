// The culling targets as `clearway bench culling` judges them (game/clearway/game/bench_targets.hpp), on synthetic runs
// whose figures are worked out by hand: a value pairs runs of one round and speed, a figure at a speed
// is the median over the rounds, and the verdict is taken on the worst speed.
#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "clearway/game/bench_targets.hpp"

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

struct Errors {
  double pixel_mean = 0.0, pixel_p95 = 0.0, ssim = 1.0;
};

// One round at speeds 30, 90 and 150 km/h with these p50 frame times (ms) per speed; p95 is p50 + 5.
void add_round(std::vector<TargetRun>& runs, int round, const std::string& alg, std::vector<double> p50,
               Errors e = {}, double queries = 0.0, bool primary = true, double budget_ms = -1.0) {
  const double speeds[] = {30.0, 90.0, 150.0};
  for (std::size_t i = 0; i < p50.size(); ++i)
    runs.push_back(TargetRun{alg, round, speeds[i], p50[i], p50[i] + 5.0, e.pixel_mean, e.pixel_p95, e.ssim,
                             queries, primary, budget_ms});
}

}  // namespace

TEST(BenchTargets, RatiosPairRunsOfOneSpeedAndTheVerdictTakesTheWorstSpeed) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "none", {60, 50, 40});
  add_round(runs, 0, "oracle", {10, 10, 10});
  add_round(runs, 0, "chc", {20, 20, 20}, {}, 100.0);
  add_round(runs, 0, "chc++", {10, 11, 12}, {}, 25.0);
  add_round(runs, 0, "adaptive", {8, 8.8, 10.8}, {0.0004, 0.002, 0.999});
  const auto rows = evaluate_targets(runs, 1);
  // adaptive / chc++ per speed: 0.8, 0.8, 0.9 -> worst 0.9, not met (at most 0.85).
  const TargetRow& speed = row(rows, "frame time (p50) at most 0.85x", "adaptive");
  ASSERT_EQ(speed.figures.size(), 3u);
  EXPECT_DOUBLE_EQ(speed.figures[0], 0.8);
  EXPECT_DOUBLE_EQ(speed.figures[2], 0.9);
  EXPECT_DOUBLE_EQ(speed.worst, 0.9);
  EXPECT_FALSE(speed.met());
  // chc++ / oracle: 1.0, 1.1, 1.2 -> 1.2, not met; queries 25 / 100 = 0.25, met (at most 0.3).
  EXPECT_DOUBLE_EQ(row(rows, "frame time (p50) at most 1.1x", "chc++").worst, 1.2);
  EXPECT_FALSE(row(rows, "frame time (p50) at most 1.1x", "chc++").met());
  EXPECT_DOUBLE_EQ(row(rows, "queries per frame", "chc++").worst, 0.25);
  EXPECT_TRUE(row(rows, "queries per frame", "chc++").met());
  // The errors: 0.04 % mean and 0.2 % p95 (met), SSIM 0.999 (met); 1000 / 10.8 ms = 92.6 fps at worst.
  EXPECT_DOUBLE_EQ(row(rows, "mean pixel_error", "adaptive").worst, 0.04);
  EXPECT_TRUE(row(rows, "mean pixel_error", "adaptive").met());
  EXPECT_DOUBLE_EQ(row(rows, "p95 pixel_error", "adaptive").worst, 0.2);
  EXPECT_TRUE(row(rows, "p95 pixel_error", "adaptive").met());
  EXPECT_DOUBLE_EQ(row(rows, "mean SSIM", "adaptive").worst, 0.999);
  EXPECT_TRUE(row(rows, "mean SSIM", "adaptive").met());
  EXPECT_NEAR(row(rows, "frame rate", "adaptive").worst, 1000.0 / 10.8, 1e-9);
  // The bound: none / oracle = 6, 5, 4 -> the least, 4; shown, not judged.
  const TargetRow& bound = row(rows, "bound", "oracle");
  EXPECT_DOUBLE_EQ(bound.worst, 4.0);
  EXPECT_TRUE(bound.informative);
}

TEST(BenchTargets, GoalsAreInclusiveAndSidedByTarget) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "chc++", {11.0});
  add_round(runs, 0, "oracle", {10.0});
  add_round(runs, 0, "adaptive", {9.35}, {0.001, 0.005, 0.995});  // exactly at every goal
  const auto rows = evaluate_targets(runs, 1);
  EXPECT_TRUE(row(rows, "mean pixel_error", "adaptive").met());
  EXPECT_TRUE(row(rows, "p95 pixel_error", "adaptive").met());
  EXPECT_TRUE(row(rows, "mean SSIM", "adaptive").met());
  EXPECT_TRUE(row(rows, "frame time (p50) at most 0.85x", "adaptive").met());
  EXPECT_TRUE(row(rows, "frame time (p50) at most 1.1x", "chc++").met());
  std::vector<TargetRun> worse;
  add_round(worse, 0, "adaptive", {17.0}, {0.0011, 0.0051, 0.9949});
  const auto bad = evaluate_targets(worse, 1);
  EXPECT_FALSE(row(bad, "mean pixel_error", "adaptive").met());
  EXPECT_FALSE(row(bad, "p95 pixel_error", "adaptive").met());
  EXPECT_FALSE(row(bad, "mean SSIM", "adaptive").met());
}

TEST(BenchTargets, AFigureIsTheMedianOverRounds) {
  std::vector<TargetRun> runs;
  // adaptive against chc++ at one speed: 0.9, 0.8, 0.84 in three rounds -> median 0.84, met, though
  // round 1 missed.
  const double adaptive[] = {9.0, 8.0, 8.4};
  for (int r = 0; r < 3; ++r) {
    add_round(runs, r, "chc++", {10.0});
    add_round(runs, r, "adaptive", {adaptive[r]});
  }
  const auto rows = evaluate_targets(runs, 3);
  const TargetRow& t = row(rows, "frame time (p50) at most 0.85x", "adaptive");
  ASSERT_EQ(t.figures.size(), 1u);
  EXPECT_DOUBLE_EQ(t.figures[0], 0.84);
  EXPECT_TRUE(t.met());
}

TEST(BenchTargets, MissingRunsGiveNoFigureAndNoVerdict) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "chc++", {10, 10, 10});
  add_round(runs, 0, "adaptive", {8});  // only at 30 km/h
  const auto rows = evaluate_targets(runs, 1);
  const TargetRow& t = row(rows, "frame time (p50) at most 0.85x", "adaptive");
  EXPECT_DOUBLE_EQ(t.figures[0], 0.8);
  EXPECT_TRUE(std::isnan(t.figures[1]));
  EXPECT_DOUBLE_EQ(t.worst, 0.8) << "judged where it ran";
  const TargetRow& oracle = row(rows, "frame time (p50) at most 1.1x", "chc++");
  EXPECT_TRUE(std::isnan(oracle.worst));
  EXPECT_FALSE(oracle.met());
  const TargetRow& budget = row(rows, "with --budget", "adaptive");
  EXPECT_TRUE(std::isnan(budget.worst));
  const std::string table = cw::game::targets_table(rows);
  EXPECT_NE(table.find("not measured (runs missing)"), std::string::npos) << table;
  EXPECT_NE(table.find("| 0.80x | – | – | 0.80x | met |"), std::string::npos) << table;
}

TEST(BenchTargets, TheBudgetRowsJudgeTheBudgetRunsAlone) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "adaptive", {10.0}, {0.0, 0.0, 1.0});                       // the default level
  add_round(runs, 0, "adaptive", {9.0}, {0.002, 0.01, 0.99}, 0.0, false);         // level 4: a variant
  add_round(runs, 0, "adaptive", {12.0}, {0.0003, 0.001, 0.998}, 0.0, false, 16.7);  // p95 = 17 ms
  const auto rows = evaluate_targets(runs, 1);
  EXPECT_DOUBLE_EQ(row(rows, "mean pixel_error", "adaptive").worst, 0.0) << "only the primary run";
  const TargetRow& b = row(rows, "with --budget 16.7: p95 frame time at most 16.7 ms", "adaptive");
  EXPECT_DOUBLE_EQ(b.goal, 16.7);
  EXPECT_DOUBLE_EQ(b.worst, 17.0);
  EXPECT_FALSE(b.met());
  EXPECT_DOUBLE_EQ(row(rows, "with --budget: the mean pixel_error", "adaptive").worst, 0.03);
  EXPECT_DOUBLE_EQ(row(rows, "with --budget: the mean SSIM", "adaptive").worst, 0.998);
}

TEST(BenchTargets, TableHasAColumnPerSpeedAndMarksMisses) {
  std::vector<TargetRun> runs;
  add_round(runs, 0, "chc++", {10.0, 10.0});
  add_round(runs, 0, "adaptive", {9.0, 8.0});
  const auto rows = evaluate_targets(runs, 1);
  const std::string table = cw::game::targets_table(rows);
  EXPECT_NE(table.find("| target | algorithm | 30 km/h | 90 km/h | worst | verdict |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| frame time (p50) at most 0.85x chc++'s | adaptive | 0.90x | 0.80x | 0.90x | "
                       "**not met** |"),
            std::string::npos)
      << table;
}
