#include "clearway/game/bench_report.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <tuple>
#include <unistd.h>

#include "clearway/game/bench_targets.hpp"
#include "clearway/gfx/gl_context.hpp"
#include "clearway/input/recording.hpp"
#include "clearway/platform/json_text.hpp"
#include "clearway/platform/process.hpp"
#include "clearway/render/shading.hpp"
#include "clearway/game/replay.hpp"
#include "clearway/game/road_scene.hpp"
#include "clearway/visibility/culler.hpp"
#include "clearway/visibility/metrics.hpp"

namespace cw::game::bench {
namespace {

// `v` with `digits` after the point (for CSV fields).
std::string number(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// The q-quantile by the nearest-rank method.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

Spread spread(const std::vector<double>& v, bool low_is_bad = false) {
  Spread s;
  if (v.empty()) return s;
  s.mean = mean_of(v);
  s.p95 = quantile(v, low_is_bad ? 0.05 : 0.95);
  s.max = low_is_bad ? *std::min_element(v.begin(), v.end()) : *std::max_element(v.begin(), v.end());
  return s;
}

}  // namespace

Summary summarise(const Run& r) {
  Summary s;
  std::vector<double> ft, cull, wait, depth, gpu, q, ren, tri, vis, rc, vc, pe, ie, mae, ssim, pop, popx;
  for (const visibility::FrameMetrics& m : r.frames) {
    ft.push_back(m.frame_ms);
    cull.push_back(m.cull_ms);
    wait.push_back(m.wait_ms);
    depth.push_back(m.depth_pass_ms);
    if (m.gpu_ms >= 0) gpu.push_back(m.gpu_ms);
    q.push_back(m.queries);
    ren.push_back(m.rendered_objects);
    tri.push_back(static_cast<double>(m.rendered_triangles));
    rc.push_back(m.rendered_cars);
    if (m.has_truth) {
      vis.push_back(m.visible_objects);
      vc.push_back(m.visible_cars);
      pe.push_back(m.pixel_error);
      ie.push_back(m.id_error);
      mae.push_back(m.colour_mae);
      if (std::isfinite(m.ssim)) ssim.push_back(m.ssim);
      pop.push_back(m.popping_events);
      popx.push_back(static_cast<double>(m.popping_pixels));
      s.popping_events_total += m.popping_events;
      s.popping_pixels_total += m.popping_pixels;
    }
  }
  s.frame_mean = mean_of(ft);
  s.frame_p50 = quantile(ft, 0.5);
  s.frame_p95 = quantile(ft, 0.95);
  s.frame_max = ft.empty() ? 0 : *std::max_element(ft.begin(), ft.end());
  s.cull = mean_of(cull);
  s.wait = mean_of(wait);
  s.depth = mean_of(depth);
  s.gpu = gpu.empty() ? -1.0 : mean_of(gpu);
  s.queries = mean_of(q);
  s.rendered = mean_of(ren);
  s.triangles = mean_of(tri);
  s.rendered_cars = mean_of(rc);
  s.visible = mean_of(vis);
  s.visible_cars = mean_of(vc);
  s.pixel = spread(pe);
  s.id = spread(ie);
  s.mae = spread(mae);
  s.ssim = ssim.empty() ? Spread{1.0, 1.0, 1.0} : spread(ssim, true);
  s.popping_events = spread(pop);
  s.popping_pixels = spread(popx);
  s.truth_frames = pe.size();
  return s;
}

void write_outputs(const BenchCullingOptions& o, const SceneDesc& desc, const std::string& gl_renderer,
                   const std::vector<Run>& runs, const std::vector<Summary>& sums,
                   const std::vector<TargetRow>& targets) {
  namespace fs = std::filesystem;
  nlohmann::json j;
  j["scene"] = desc.name;
  j["resolution"] = {o.width, o.height};
  j["frames"] = o.frames;
  j["warmup_frames"] = o.warmup;
  j["truth_every"] = o.truth_every;
  j["seed"] = o.seed >= 0 ? static_cast<std::int64_t>(o.seed) : static_cast<std::int64_t>(desc.traffic_seed);
  j["gl_renderer"] = gl_renderer;
  j["shading"] = render::to_string(o.shading);
  j["rounds"] = o.repeat;
  j["runs"] = nlohmann::json::array();
  std::ofstream csv(fs::path(o.out) / "frames.csv");
  csv << "run,round,algorithm,threshold_level,lookahead,budget_ms,speed_kmh,frame,frame_ms,cull_ms,wait_ms,"
         "depth_pass_ms,gpu_ms,queries,nodes_traversed,rendered_objects,rendered_cars,rendered_triangles,"
         "visible_objects,visible_cars,id_error,pixel_error,ssim,colour_mae,popping_events,popping_pixels\n";
  for (std::size_t ri = 0; ri < runs.size(); ++ri) {
    const Run& r = runs[ri];
    const Summary& s = sums[ri];
    nlohmann::json run;
    run["algorithm"] = visibility::to_string(r.algorithm);
    nlohmann::json params;
    const bool adaptive = r.algorithm == visibility::Algorithm::adaptive;
    params["threshold_level"] = adaptive ? nlohmann::json(r.level) : nlohmann::json(nullptr);
    params["lookahead"] = adaptive && r.lookahead;
    params["budget_ms"] = adaptive && r.budget_ms > 0 ? nlohmann::json(r.budget_ms) : nlohmann::json(nullptr);
    run["params"] = params;
    run["speed_kmh"] = r.speed_kmh;
    run["round"] = r.round + 1;
    run["measured_frames"] = r.frames.size();
    run["frame_ms"] = {
        {"mean", s.frame_mean}, {"p50", s.frame_p50}, {"p95", s.frame_p95}, {"max", s.frame_max}};
    run["cull_ms"] = {{"mean", s.cull}};
    run["wait_ms"] = {{"mean", s.wait}};
    run["depth_pass_ms"] = {{"mean", s.depth}};
    run["gpu_ms"] = {{"mean", s.gpu >= 0 ? nlohmann::json(s.gpu) : nlohmann::json(nullptr)}};
    run["queries"] = {{"mean", s.queries}};
    run["rendered_objects"] = {{"mean", s.rendered}};
    run["rendered_cars"] = {{"mean", s.rendered_cars}};
    run["rendered_triangles"] = {{"mean", s.triangles}};
    run["visible_objects"] = {{"mean", s.visible}};
    run["visible_cars"] = {{"mean", s.visible_cars}};
    auto spread_json = [](const Spread& v) {
      return nlohmann::json{{"mean", v.mean}, {"p95", v.p95}, {"max", v.max}};
    };
    run["pixel_error"] = spread_json(s.pixel);
    run["id_error"] = spread_json(s.id);
    run["colour_mae"] = spread_json(s.mae);
    run["ssim"] = {{"mean", s.ssim.mean}, {"p5", s.ssim.p95}, {"min", s.ssim.max}};
    run["popping"] = {{"events", s.popping_events_total},
                      {"pixels", s.popping_pixels_total},
                      {"events_per_frame", spread_json(s.popping_events)},
                      {"pixels_per_frame", spread_json(s.popping_pixels)}};
    run["truth_frames"] = s.truth_frames;
    run["renderables"] = r.frames.empty() ? 0u : r.frames.front().candidates;
    j["runs"].push_back(run);
    for (std::size_t k = 0; k < r.frames.size(); ++k) {
      const visibility::FrameMetrics& m = r.frames[k];
      char line[640];
      std::snprintf(
          line, sizeof line,
          "%zu,%d,%s,%d,%d,%g,%g,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%u,%u,%u,%u,%llu,%s,%s,%s,%s,%s,%s,%s,%s\n", ri,
          r.round + 1, visibility::to_string(r.algorithm), adaptive ? r.level : 0,
          adaptive && r.lookahead ? 1 : 0, adaptive && r.budget_ms > 0 ? r.budget_ms : 0.0, r.speed_kmh, k,
          m.frame_ms, m.cull_ms, m.wait_ms, m.depth_pass_ms, m.gpu_ms, m.queries, m.nodes_traversed,
          m.rendered_objects, m.rendered_cars, static_cast<unsigned long long>(m.rendered_triangles),
          m.has_truth ? std::to_string(m.visible_objects).c_str() : "",
          m.has_truth ? std::to_string(m.visible_cars).c_str() : "",
          m.has_truth ? std::to_string(m.id_error).c_str() : "",
          m.has_truth ? std::to_string(m.pixel_error).c_str() : "",
          m.has_truth && std::isfinite(m.ssim) ? number(m.ssim, 7).c_str() : "",
          m.has_truth ? number(m.colour_mae, 5).c_str() : "",
          m.has_truth ? std::to_string(m.popping_events).c_str() : "",
          m.has_truth ? std::to_string(m.popping_pixels).c_str() : "");
      csv << line;
    }
  }
  // NaN (a figure whose runs are missing) is written as null.
  auto figure = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["targets"] = nlohmann::json::array();
  for (const TargetRow& t : targets) {
    nlohmann::json row;
    row["target"] = t.target;
    row["algorithm"] = t.algorithm;
    row["unit"] = t.unit;
    row["goal"] = t.informative ? nlohmann::json(nullptr) : figure(t.goal);
    row["at_least"] = t.at_least;
    row["informative"] = t.informative;
    row["speeds_kmh"] = t.speeds;
    row["figures"] = nlohmann::json::array();
    for (double v : t.figures) row["figures"].push_back(figure(v));
    row["worst"] = figure(t.worst);
    row["met"] = t.informative ? nlohmann::json(nullptr) : nlohmann::json(t.met());
    j["targets"].push_back(row);
  }
  std::ofstream(fs::path(o.out) / "results.json") << platform::dump_json(j, 2) << "\n";
}

// The markdown table: one row per run, its frame time, its error against the reference, and its
// ratios (median frame times) to none, chc++ and the oracle at the same round and speed; > 1 means
// faster than the reference.
void print_table(const std::vector<Run>& runs, const std::vector<Summary>& sums, int rounds) {
  std::map<std::tuple<int, double, visibility::Algorithm>, double> ref;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    if (r.primary &&
        (r.algorithm == visibility::Algorithm::none || r.algorithm == visibility::Algorithm::chcpp ||
         r.algorithm == visibility::Algorithm::oracle))
      ref[{r.round, r.speed_kmh, r.algorithm}] = sums[i].frame_p50;
  }
  auto ratio = [&](int round, double speed, visibility::Algorithm a, double p50) -> std::string {
    const auto it = ref.find({round, speed, a});
    if (it == ref.end() || p50 <= 0) return "–";
    char b[32];
    std::snprintf(b, sizeof b, "%.2f×", it->second / p50);
    return b;
  };
  std::printf(
      "\n| algorithm | km/h | frame ms p50 | p95 | fps (p50) | cull ms | queries | rendered | visible | "
      "pixel err %% mean | p95 | SSIM mean | popping /frame | vs none | vs chc++ | vs oracle |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    const Summary& s = sums[i];
    std::string label = r.label();
    if (rounds > 1) label += " (round " + std::to_string(r.round + 1) + ")";
    std::printf(
        "| %s | %.0f | %.2f | %.2f | %.1f | %.3f | %.0f | %.0f | %.0f | %.4f | %.4f | %.5f | %.2f | %s | %s "
        "| %s "
        "|\n",
        label.c_str(), r.speed_kmh, s.frame_p50, s.frame_p95, s.frame_p50 > 0 ? 1000.0 / s.frame_p50 : 0.0,
        s.cull, s.queries, s.rendered, s.visible, 100.0 * s.pixel.mean, 100.0 * s.pixel.p95, s.ssim.mean,
        s.popping_events.mean, ratio(r.round, r.speed_kmh, visibility::Algorithm::none, s.frame_p50).c_str(),
        ratio(r.round, r.speed_kmh, visibility::Algorithm::chcpp, s.frame_p50).c_str(),
        ratio(r.round, r.speed_kmh, visibility::Algorithm::oracle, s.frame_p50).c_str());
  }
}

// Text that is safe inside a single-quoted gnuplot string: a scene's name comes from its file, and
// gnuplot would expand backquotes or end the string at a quote.
static std::string plot_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == ' ' || c == '_' || c == '-' || c == '.' || c == ',' || c == '+' || c == '(' ||
                      c == ')' || c == '/';
    out += safe ? c : '?';
  }
  return out;
}

// The plots of the run, their data and a gnuplot script, all in the output folder; gnuplot runs there
// with the script as its one argument (no shell), and the script names only its own files.
// `runs` and `sums` are the first round's (a prefix of the plan: rounds are outermost), so the plots
// show one measurement per run; the tables give every round.
void write_plots(const BenchCullingOptions& o, const SceneDesc& desc, std::span<const Run> runs,
                 std::span<const Summary> sums) {
  namespace fs = std::filesystem;
  if (runs.empty()) return;
  const fs::path dir(o.out);
  // Runs by label, one data block per label (gnuplot index), sorted by speed.
  std::vector<std::string> labels;
  for (const Run& r : runs) {
    if (std::find(labels.begin(), labels.end(), r.label()) == labels.end()) labels.push_back(r.label());
  }
  auto runs_of = [&](const std::string& l) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (runs[i].label() == l) idx.push_back(i);
    }
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t a, std::size_t b) { return runs[a].speed_kmh < runs[b].speed_kmh; });
    return idx;
  };
  {
    std::ofstream f(dir / "by_speed.dat");
    f << "# speed_kmh rendered_cars fps_mean visible_cars frame_ms_mean pixel_error_mean_% "
         "pixel_error_p95_% one_minus_ssim_mean\n";
    for (const std::string& l : labels) {
      f << "\"" << l << "\"\n";
      for (std::size_t i : runs_of(l)) {
        const Summary& s = sums[i];
        f << runs[i].speed_kmh << " " << s.rendered_cars << " "
          << (s.frame_mean > 0 ? 1000.0 / s.frame_mean : 0) << " " << s.visible_cars << " " << s.frame_mean
          << " " << 100.0 * s.pixel.mean << " " << 100.0 * s.pixel.p95 << " " << 1.0 - s.ssim.mean << "\n";
      }
      f << "\n\n";
    }
  }
  // One point per setting (label): its error (the mean over the speeds of the run means) against its
  // frame time (the median over the speeds of the run p50s), and the Pareto front: the settings that no
  // other setting beats in both. The oracle and its thresholds are drawn apart, as the ideal's curve:
  // they are not cullers (their id pass runs off the clock).
  struct Point {
    std::string label;
    double pixel = 0, dssim = 0, ms = 0;
  };
  std::vector<Point> points;
  for (const std::string& l : labels) {
    Point p{l};
    std::vector<double> ms;
    for (std::size_t i : runs_of(l)) {
      p.pixel += 100.0 * sums[i].pixel.mean;
      p.dssim += 1.0 - sums[i].ssim.mean;
      ms.push_back(sums[i].frame_p50);
    }
    const double n = static_cast<double>(ms.size());
    p.pixel /= n;
    p.dssim /= n;
    p.ms = quantile(ms, 0.5);
    points.push_back(p);
  }
  auto write_front = [&](const char* name, auto error) {
    std::ofstream f(dir / name);
    std::vector<Point> sorted = points;
    std::sort(sorted.begin(), sorted.end(), [&](const Point& a, const Point& b) {
      return error(a) < error(b) || (error(a) == error(b) && a.ms < b.ms);
    });
    double best = INFINITY;
    for (const Point& p : sorted) {
      if (p.label.rfind("oracle", 0) == 0) continue;  // the ideal, whose id pass is off the clock
      if (p.ms < best) {
        best = p.ms;
        f << error(p) << " " << p.ms << " \"" << p.label << "\"\n";
      }
    }
  };
  {
    std::ofstream f(dir / "pareto.dat");
    for (const Point& p : points) {
      f << "\"" << p.label << "\"\n" << p.pixel << " " << p.ms << " " << p.dssim << "\n\n\n";
    }
  }
  write_front("front.dat", [](const Point& p) { return p.pixel; });
  write_front("front_ssim.dat", [](const Point& p) { return p.dssim; });
  {
    // The oracle and its thresholds, by error: what an ideal culler pays in time for each error.
    std::vector<Point> ideal;
    for (const Point& p : points)
      if (p.label.rfind("oracle", 0) == 0) ideal.push_back(p);
    std::sort(ideal.begin(), ideal.end(), [](const Point& a, const Point& b) { return a.pixel < b.pixel; });
    std::ofstream f(dir / "ideal.dat");
    for (const Point& p : ideal) f << p.pixel << " " << p.ms << " " << p.dssim << "\n";
  }
  // Per-frame plots at the middle speed (a replayed drive has one speed, its mean).
  const double mid = o.replay.empty() ? o.speeds[o.speeds.size() / 2] : runs.front().speed_kmh;
  {
    std::ofstream f(dir / "per_frame.dat");
    for (const std::string& l : labels) {
      for (const Run& r : runs) {
        if (r.label() != l || r.speed_kmh != mid) continue;
        f << "\"" << l << "\"\n";
        for (std::size_t k = 0; k < r.frames.size(); ++k) {
          const visibility::FrameMetrics& m = r.frames[k];
          f << k << " " << m.rendered_cars << " " << (m.frame_ms > 0 ? 1000.0 / m.frame_ms : 0) << " "
            << m.queries << "\n";
        }
        f << "\n\n";
      }
    }
  }
  // The adaptive settings' blocks in by_speed.dat, for the error-against-speed plot.
  std::vector<std::size_t> adaptive_blocks;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].rfind("adaptive", 0) == 0) adaptive_blocks.push_back(i);
  }
  const std::string title =
      plot_text(desc.name) + ", " + std::to_string(o.width) + "x" + std::to_string(o.height);
  const std::size_t last = labels.size() - 1;
  std::ofstream gp(dir / "plots.gp");
  gp << "set terminal pngcairo size 1100,700 font 'Sans,11'\nset key outside right\nset grid\n"
     << "set datafile separator whitespace\n"
     << "set output 'pareto.png'\n"
     << "set title 'Frame time against pixel error, each setting over every speed (" << title << ")'\n"
     << "set xlabel 'pixel error: mean % of pixels differing > 8/255 from the reference'\n"
     << "set ylabel 'frame time (ms, median over speeds of the p50)'\n"
     << "set logscale y\n"
     << "plot 'front.dat' using 1:2 with linespoints lw 2 pt 6 ps 3 lc rgb 'black' title 'Pareto front of "
        "the cullers', "
     << "'front.dat' using 1:2:3 with labels offset char 1,0.7 left font 'Sans,9' notitle, "
     << "'ideal.dat' using 1:2 with lines lw 1.5 dt 2 lc rgb 'gray40' title 'the oracle without small "
        "objects (ideal)', "
     << "for [i=0:" << last
     << "] 'pareto.dat' index i using 1:2 with points pt (5 + i % 5) ps 1.8 lc (i + 1) "
        "title columnheader(1)\n"
     << "set output 'pareto_ssim.png'\n"
     << "set title 'Frame time against structural dissimilarity (" << title << ")'\n"
     << "set xlabel '1 - SSIM (mean over frames and speeds; 0 = identical to the reference)'\n"
     << "plot 'front_ssim.dat' using 1:2 with linespoints lw 2 pt 6 ps 3 lc rgb 'black' title 'Pareto front "
        "of the cullers', "
     << "'front_ssim.dat' using 1:2:3 with labels offset char 1,0.7 left font 'Sans,9' notitle, "
     << "'ideal.dat' using 3:2 with lines lw 1.5 dt 2 lc rgb 'gray40' title 'the oracle without small "
        "objects (ideal)', "
     << "for [i=0:" << last
     << "] 'pareto.dat' index i using 3:2 with points pt (5 + i % 5) ps 1.8 lc (i + 1) "
        "title columnheader(1)\n"
     << "unset logscale y\n"
     << "set output 'rendered_vs_speed.png'\n"
     << "set title 'Rendered cars against car speed (" << title << ")'\n"
     << "set xlabel 'ego car speed (km/h)'\nset ylabel 'rendered cars per frame'\n"
     << "plot for [i=0:" << last
     << "] 'by_speed.dat' index i using 1:2 with linespoints lw 2 title columnheader(1)\n"
     << "set output 'fps_vs_speed.png'\n"
     << "set title 'Frame rate against car speed (" << title << ")'\n"
     << "set xlabel 'ego car speed (km/h)'\nset ylabel 'frames per second (1000 / mean frame ms)'\n"
     << "plot for [i=0:" << last
     << "] 'by_speed.dat' index i using 1:3 with linespoints lw 2 title columnheader(1)\n";
  if (!adaptive_blocks.empty()) {
    gp << "set output 'error_vs_speed.png'\nset multiplot layout 2,1\n"
       << "set title 'Adaptive: pixel error against car speed, mean (solid) and p95 (dashed) (" << title
       << ")'\n"
       << "set xlabel 'ego car speed (km/h)'\nset ylabel 'pixel error (% of pixels)'\nplot ";
    for (std::size_t k = 0; k < adaptive_blocks.size(); ++k) {
      const std::size_t i = adaptive_blocks[k];
      gp << (k ? ", " : "") << "'by_speed.dat' index " << i << " using 1:6 with linespoints lw 2 lc " << k + 1
         << " title columnheader(1), 'by_speed.dat' index " << i
         << " using 1:7 with linespoints lw 1 dt 2 lc " << k + 1 << " notitle";
    }
    gp << "\nset title 'Adaptive: 1 - SSIM against car speed'\nset ylabel '1 - mean SSIM'\nplot ";
    for (std::size_t k = 0; k < adaptive_blocks.size(); ++k) {
      gp << (k ? ", " : "") << "'by_speed.dat' index " << adaptive_blocks[k]
         << " using 1:8 with linespoints lw 2 lc " << k + 1 << " title columnheader(1)";
    }
    gp << "\nunset multiplot\n";
  }
  gp << "set output 'frames.png'\nset multiplot layout 2,1\n"
     << "set title 'Rendered cars per frame at " << mid << " km/h (" << title << ")'\n"
     << "set xlabel 'frame'\nset ylabel 'rendered cars'\n"
     << "plot for [i=0:" << last
     << "] 'per_frame.dat' index i using 1:2 with lines lw 1.5 title columnheader(1)\n"
     << "set title 'Frame rate per frame at " << mid << " km/h'\nset ylabel 'frames per second'\n"
     << "plot for [i=0:" << last
     << "] 'per_frame.dat' index i using 1:3 with lines lw 1.5 title columnheader(1)\n"
     << "unset multiplot\n"
     << "set output 'queries.png'\n"
     << "set title 'Occlusion queries per frame at " << mid << " km/h (" << title << ")'\n"
     << "set xlabel 'frame'\nset ylabel 'queries issued'\n"
     << "plot for [i=0:" << last
     << "] 'per_frame.dat' index i using 1:4 with lines lw 1.5 title columnheader(1)\n";
  gp.close();
  const platform::ProcessResult r =
      platform::run_process({"gnuplot", "plots.gp"}, dir.string(), (dir / "gnuplot.log").string());
  if (!r.started) {
    std::printf(
        "bench: gnuplot could not be run (%s), so no plots were drawn; %s has the script ('make setup' "
        "installs gnuplot-nox)\n",
        r.error.c_str(), (dir / "plots.gp").string().c_str());
  } else if (!r.ok()) {
    std::printf("bench: gnuplot failed (%s); see %s\n", r.error.c_str(),
                (dir / "gnuplot.log").string().c_str());
  } else {
    std::printf(
        "bench: plots in %s: pareto.png pareto_ssim.png%s rendered_vs_speed.png fps_vs_speed.png "
        "frames.png queries.png\n",
        o.out.c_str(), adaptive_blocks.empty() ? "" : " error_vs_speed.png");
  }
}

}  // namespace cw::game::bench
