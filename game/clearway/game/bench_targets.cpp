#include "clearway/game/bench_targets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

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

// One kind of run (an algorithm, or its budget variant) by (round, speed).
using Runs = std::map<std::pair<int, double>, const TargetRun*>;

Runs select(const std::vector<TargetRun>& runs, int rounds,
            const std::function<bool(const TargetRun&)>& keep) {
  Runs out;
  for (const TargetRun& r : runs) {
    if (r.round < 0 || r.round >= rounds || !keep(r)) continue;
    out[{r.round, r.speed_kmh}] = &r;
  }
  return out;
}

Runs primary(const std::vector<TargetRun>& runs, int rounds, const std::string& alg) {
  return select(runs, rounds, [&](const TargetRun& r) { return r.primary && r.algorithm == alg; });
}

// Per speed, the median over the rounds of value(run, reference run of the same round and speed); a
// round without both runs gives nothing.
using Value = std::function<double(const TargetRun&, const TargetRun&)>;
std::map<double, double> per_speed(const Runs& a, const Runs& ref, const Value& value) {
  std::map<double, std::vector<double>> values;
  for (const auto& [key, run] : a) {
    const auto other = ref.find(key);
    if (other == ref.end()) continue;
    const double v = value(*run, *other->second);
    if (std::isfinite(v)) values[key.second].push_back(v);
  }
  std::map<double, double> out;
  for (const auto& [speed, v] : values) out[speed] = median(v);
  return out;
}

// Of one run alone.
std::map<double, double> per_speed(const Runs& a, const std::function<double(const TargetRun&)>& value) {
  return per_speed(a, a, [&](const TargetRun& r, const TargetRun&) { return value(r); });
}

TargetRow make_row(std::string target, std::string algorithm, std::string unit, double goal, bool at_least,
                   bool informative = false) {
  TargetRow r;
  r.target = std::move(target);
  r.algorithm = std::move(algorithm);
  r.unit = std::move(unit);
  r.goal = goal;
  r.at_least = at_least;
  r.informative = informative;
  return r;
}

}  // namespace

bool TargetRow::met() const {
  if (!std::isfinite(worst) || !std::isfinite(goal)) return false;
  return at_least ? worst >= goal : worst <= goal;
}

std::vector<TargetRow> evaluate_targets(const std::vector<TargetRun>& runs, int rounds) {
  rounds = std::max(rounds, 1);
  std::set<double> speed_set;
  for (const TargetRun& r : runs) speed_set.insert(r.speed_kmh);
  const std::vector<double> speeds(speed_set.begin(), speed_set.end());
  std::vector<TargetRow> rows;
  auto add = [&](TargetRow row, const std::map<double, double>& figures) {
    row.speeds = speeds;
    std::vector<double> have;
    for (double s : speeds) {
      const auto it = figures.find(s);
      row.figures.push_back(it == figures.end() ? kNaN : it->second);
      if (std::isfinite(row.figures.back())) have.push_back(row.figures.back());
    }
    row.worst = have.empty() ? kNaN
                : row.at_least ? *std::min_element(have.begin(), have.end())
                               : *std::max_element(have.begin(), have.end());
    rows.push_back(std::move(row));
  };
  auto ratio = [](const TargetRun& a, const TargetRun& ref) {
    return ref.frame_p50_ms > 0 ? a.frame_p50_ms / ref.frame_p50_ms : kNaN;
  };
  const Runs adaptive = primary(runs, rounds, "adaptive");
  const Runs chcpp = primary(runs, rounds, "chc++");
  // Accuracy of adaptive at its default level, against the true reference.
  add(make_row("mean pixel_error at most 0.1 %", "adaptive", "%", 0.1, false),
      per_speed(adaptive, [](const TargetRun& r) { return 100.0 * r.pixel_mean; }));
  add(make_row("p95 pixel_error at most 0.5 %", "adaptive", "%", 0.5, false),
      per_speed(adaptive, [](const TargetRun& r) { return 100.0 * r.pixel_p95; }));
  add(make_row("mean SSIM at least 0.995", "adaptive", "", 0.995, true),
      per_speed(adaptive, [](const TargetRun& r) { return r.ssim_mean; }));
  // Its speed at that accuracy.
  add(make_row("frame time (p50) at most 0.85x chc++'s", "adaptive", "x", 0.85, false),
      per_speed(adaptive, chcpp, ratio));
  add(make_row("frame rate (p50) 60 fps or more", "adaptive", "fps", 60.0, true),
      per_speed(adaptive, [](const TargetRun& r) { return r.frame_p50_ms > 0 ? 1000.0 / r.frame_p50_ms : kNaN; }));
  // The frame budget, and the error spent to hold it.
  const Runs budget = select(runs, rounds, [](const TargetRun& r) {
    return r.algorithm == "adaptive" && r.budget_ms > 0;
  });
  const double budget_ms = budget.empty() ? kNaN : budget.begin()->second->budget_ms;
  char text[96];
  if (std::isfinite(budget_ms)) {
    std::snprintf(text, sizeof text, "with --budget %.1f: p95 frame time at most %.1f ms", budget_ms, budget_ms);
  } else {
    std::snprintf(text, sizeof text, "with --budget: p95 frame time within the budget");
  }
  add(make_row(text, "adaptive", "ms", budget_ms, false),
      per_speed(budget, [](const TargetRun& r) { return r.frame_p95_ms; }));
  add(make_row("with --budget: the mean pixel_error it spends", "adaptive", "%", kNaN, false, true),
      per_speed(budget, [](const TargetRun& r) { return 100.0 * r.pixel_mean; }));
  add(make_row("with --budget: the mean SSIM it keeps", "adaptive", "", kNaN, true, true),
      per_speed(budget, [](const TargetRun& r) { return r.ssim_mean; }));
  // The exact algorithms, judged by their distance to the oracle (DESIGN.md §6).
  add(make_row("frame time (p50) at most 1.1x the oracle's", "chc++", "x", 1.1, false),
      per_speed(chcpp, primary(runs, rounds, "oracle"), ratio));
  add(make_row("queries per frame at most 0.3x chc's", "chc++", "x", 0.3, false),
      per_speed(chcpp, primary(runs, rounds, "chc"), [](const TargetRun& a, const TargetRun& ref) {
        return ref.queries > 0 ? a.queries / ref.queries : kNaN;
      }));
  // The bound: no exact algorithm is faster than drawing exactly the visible set.
  add(make_row("bound: none's frame time over the oracle's", "oracle", "x", kNaN, true, true),
      per_speed(primary(runs, rounds, "oracle"), primary(runs, rounds, "none"),
                [](const TargetRun& a, const TargetRun& ref) {
                  return a.frame_p50_ms > 0 ? ref.frame_p50_ms / a.frame_p50_ms : kNaN;
                }));
  return rows;
}

std::string targets_table(const std::vector<TargetRow>& rows) {
  auto number = [](double v, const std::string& unit) -> std::string {
    if (!std::isfinite(v)) return "–";
    char b[32];
    if (unit == "x") {
      std::snprintf(b, sizeof b, "%.2fx", v);
    } else if (unit == "%") {
      std::snprintf(b, sizeof b, "%.4f %%", v);
    } else if (unit.empty()) {
      std::snprintf(b, sizeof b, "%.5f", v);
    } else {
      std::snprintf(b, sizeof b, "%.1f %s", v, unit.c_str());
    }
    return b;
  };
  const std::vector<double> speeds = rows.empty() ? std::vector<double>{} : rows.front().speeds;
  std::ostringstream out;
  out << "\n| target | algorithm |";
  for (double s : speeds) {
    char b[32];
    std::snprintf(b, sizeof b, " %.0f km/h |", s);
    out << b;
  }
  out << " worst | verdict |\n|---|---|";
  for (std::size_t i = 0; i <= speeds.size(); ++i) out << "---:|";
  out << "---|\n";
  for (const TargetRow& row : rows) {
    out << "| " << row.target << " | " << row.algorithm << " |";
    for (double v : row.figures) out << " " << number(v, row.unit) << " |";
    out << " " << number(row.worst, row.unit) << " | ";
    if (row.informative) {
      out << "shown, not judged";
    } else if (!std::isfinite(row.worst) || !std::isfinite(row.goal)) {
      out << "not measured (runs missing)";
    } else {
      out << (row.met() ? "met" : "**not met**");
    }
    out << " |\n";
  }
  return out.str();
}

}  // namespace cw::game
