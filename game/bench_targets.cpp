#include "bench_targets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace cw::game {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The middle value, or the mean of the two middle values of an even count; NaN for none.
double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One round's primary runs by algorithm and speed. A second primary run of the same key (which the
// bench never makes) would replace the first.
using RoundRuns = std::map<std::string, std::map<double, const TargetRun*>>;

// One algorithm's runs of a round by speed; null when it did not run.
const std::map<double, const TargetRun*>* runs_of(const RoundRuns& rr, const std::string& alg) {
  const auto it = rr.find(alg);
  return it == rr.end() ? nullptr : &it->second;
}

// The figure of one round against a reference: `pair` maps the algorithm's and the reference's runs at
// one speed to a number, and the figure is its median over the speeds where both ran (NaN where none did).
template <class F>
double paired(const RoundRuns& rr, const std::string& alg, const std::string& ref, F pair) {
  const auto* a = runs_of(rr, alg);
  const auto* r = runs_of(rr, ref);
  if (!a || !r) return kNaN;
  std::vector<double> values;
  for (const auto& [speed, run] : *a) {
    const auto other = r->find(speed);
    if (other == r->end()) continue;
    const double v = pair(*run, *other->second);
    if (std::isfinite(v)) values.push_back(v);
  }
  return median(values);
}

}  // namespace

bool TargetRow::met() const {
  if (!std::isfinite(median)) return false;
  return at_least ? median >= goal : median <= goal;
}

std::vector<TargetRow> evaluate_targets(const std::vector<TargetRun>& runs, const std::string& scene,
                                        int rounds) {
  rounds = std::max(rounds, 1);
  std::vector<RoundRuns> by_round(static_cast<std::size_t>(rounds));
  for (const TargetRun& r : runs) {
    if (!r.primary || r.round < 0 || r.round >= rounds) continue;
    by_round[static_cast<std::size_t>(r.round)][r.algorithm][r.speed_kmh] = &r;
  }
  // ref / alg: > 1 when the algorithm is faster than the reference.
  auto speedup = [](const TargetRun& alg, const TargetRun& ref) {
    return alg.frame_p50_ms > 0 ? ref.frame_p50_ms / alg.frame_p50_ms : kNaN;
  };
  // alg / oracle: how many times the ideal's frame time the algorithm takes.
  auto slowdown = [](const TargetRun& alg, const TargetRun& oracle) {
    return oracle.frame_p50_ms > 0 ? alg.frame_p50_ms / oracle.frame_p50_ms : kNaN;
  };
  std::vector<TargetRow> rows;
  auto add = [&](TargetRow row, auto figure) {
    for (const RoundRuns& rr : by_round) row.rounds.push_back(figure(rr));
    std::vector<double> have;
    for (double v : row.rounds) {
      if (std::isfinite(v)) have.push_back(v);
    }
    row.median = median(have);
    rows.push_back(std::move(row));
  };
  for (const char* alg : {"chc++", "adaptive"}) {
    add(TargetRow{"frame time: at least 5x faster than none", alg, "x", 5.0, true, true, false, {}, 0.0},
        [&](const RoundRuns& rr) { return paired(rr, alg, "none", speedup); });
    add(TargetRow{"frame time: at least 2x faster than vfc on hills",
                  alg,
                  "x",
                  2.0,
                  true,
                  scene == "hills",
                  false,
                  {},
                  0.0},
        [&](const RoundRuns& rr) { return paired(rr, alg, "vfc", speedup); });
    add(TargetRow{"frame time: within 1.2x of oracle", alg, "x", 1.2, false, true, false, {}, 0.0},
        [&](const RoundRuns& rr) { return paired(rr, alg, "oracle", slowdown); });
  }
  add(
      TargetRow{
          "frame rate: a median of 60 fps or more", "adaptive", "fps", 60.0, true, true, false, {}, 0.0},
      [&](const RoundRuns& rr) {
        const auto* a = runs_of(rr, "adaptive");
        if (!a) return kNaN;
        std::vector<double> p50;
        for (const auto& [speed, run] : *a) p50.push_back(run->frame_p50_ms);
        const double ms = median(p50);
        return ms > 0 ? 1000.0 / ms : kNaN;
      });
  add(TargetRow{"mean pixel_error at most 0.1 %", "adaptive", "%", 0.1, false, true, false, {}, 0.0},
      [&](const RoundRuns& rr) {
        const auto* a = runs_of(rr, "adaptive");
        if (!a || a->empty()) return kNaN;
        double sum = 0.0;
        for (const auto& [speed, run] : *a) sum += run->pixel_error;
        return 100.0 * sum / static_cast<double>(a->size());
      });
  // What the ideal reaches against none: no exact algorithm can be faster than drawing exactly the
  // visible set, so a "faster than none" target above this figure cannot be met on this machine.
  add(TargetRow{"bound: oracle against none", "oracle", "x", 0.0, true, true, true, {}, 0.0},
      [&](const RoundRuns& rr) { return paired(rr, "oracle", "none", speedup); });
  return rows;
}

std::string targets_table(const std::vector<TargetRow>& rows, int rounds) {
  rounds = std::max(rounds, 1);
  auto number = [](double v, const std::string& unit) -> std::string {
    if (!std::isfinite(v)) return "–";
    char b[32];
    if (unit == "x") {
      std::snprintf(b, sizeof b, "%.2fx", v);
    } else if (unit == "%") {
      std::snprintf(b, sizeof b, "%.5f %%", v);
    } else {
      std::snprintf(b, sizeof b, "%.1f %s", v, unit.c_str());
    }
    return b;
  };
  std::ostringstream out;
  out << "\n| target | algorithm |";
  if (rounds > 1) {
    for (int r = 1; r <= rounds; ++r) out << " round " << r << " |";
    out << " median | verdict |\n|---|---|";
    for (int r = 0; r <= rounds; ++r) out << "---:|";
  } else {
    out << " figure | verdict |\n|---|---|---:|";
  }
  out << "---|\n";
  for (const TargetRow& row : rows) {
    out << "| " << row.target << " | " << row.algorithm << " |";
    if (rounds > 1) {
      for (double v : row.rounds) out << " " << number(v, row.unit) << " |";
    }
    out << " " << number(row.median, row.unit) << " | ";
    if (row.informative) {
      out << "the most any exact algorithm can reach here";
    } else if (!std::isfinite(row.median)) {
      out << "not measured (runs missing)";
    } else if (!row.applies) {
      out << (row.met() ? "(asked of hills only) met" : "(asked of hills only) not met");
    } else {
      out << (row.met() ? "met" : "**not met**");
    }
    out << " |\n";
  }
  return out.str();
}

}  // namespace cw::game
