/// \file
/// \brief `sensei experiment selectors`, `coverage` and `uncertainty` (beyond the seed): question
/// selectors over random environments, the bootstrap intervals' coverage on synthetic problems,
/// and plans across the bootstrap draws of an active run.

#include <plplot/plstream.h>
#include <tbb/parallel_for.h>

#include "experiment_internal.hpp"
#include "sensei/app/html_report.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/bootstrap_coverage.hpp"
#include "sensei/learning/selector_comparison.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::app::experiment {
namespace {

std::string fmt(double x, const char* f = "%.4g") {
  return format_number(x, f);
}

// Writes DIR/report.md and DIR/report.html.
void write_report(const fs::path& dir, const std::string& markdown, const std::string& title) {
  engine::write_file_atomically((dir / "report.md").string(), markdown);
  write_html_report(dir.string(), title);
}

// ---- selectors ----------------------------------------------------------------------------

struct FamilyRuns {
  std::string family;
  std::vector<int> heuristic, information, objects;
  int incorrect = 0;
};

double mean(const std::vector<int>& v) {
  double s = 0.0;
  for (int x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double percentile(const std::vector<int>& v, double q) {
  return learning::quantile(std::vector<double>(v.begin(), v.end()), q);
}

// Runs both selectors on `environments` (seeded by index), in parallel, deterministic.
FamilyRuns run_family(const std::string& family,
                      const std::vector<learning::SelectorEnvironment>& environments,
                      std::uint64_t seed) {
  FamilyRuns out;
  out.family = family;
  const std::size_t n = environments.size();
  out.heuristic.resize(n);
  out.information.resize(n);
  out.objects.resize(n);
  std::vector<char> wrong(n, 0);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t e) {
    const auto& env = environments[e];
    const auto h = learning::run_selector(env, learning::QuestionSelector::kHeuristic, seed + e);
    const auto i = learning::run_selector(env, learning::QuestionSelector::kInformation, seed + e);
    out.heuristic[e] = h.questions;
    out.information[e] = i.questions;
    out.objects[e] = env.adjacency.size();
    wrong[e] = !(h.correct && i.correct);
  });
  for (char w : wrong) out.incorrect += w;
  return out;
}

Plot selectors_plot(const std::vector<FamilyRuns>& families) {
  Plot plot;
  plot.name = "selectors";
  plot.width = 760;
  plot.height = 420;
  plot.draw = [families](plstream& pls) {
    double top = 1.0;
    for (const auto& f : families) {
      top = std::max(top, percentile(f.heuristic, 0.9));
      top = std::max(top, percentile(f.information, 0.9));
    }
    const double width = static_cast<double>(families.size());
    pls.adv(0);
    pls.vpor(0.1, 0.98, 0.2, 0.9);
    pls.wind(0.0, width, 0.0, 1.1 * top);
    pls.col0(1);
    pls.box("bc", 0.0, 0, "bcnstv", 0.0, 0);
    pls.lab("", "questions", "questions to a complete ranking: mean (bar) and 10-90 % (line)");
    pls.scmap0n(16);
    pls.scol0(2, 150, 150, 150);
    pls.scol0(3, 60, 110, 220);
    for (std::size_t k = 0; k < families.size(); ++k) {
      for (int s = 0; s < 2; ++s) {
        const std::vector<int>& v = s == 0 ? families[k].heuristic : families[k].information;
        const double x0 = static_cast<double>(k) + 0.12 + 0.38 * s, x1 = x0 + 0.36;
        PLFLT rx[] = {x0, x1, x1, x0}, ry[] = {0.0, 0.0, mean(v), mean(v)};
        pls.col0(2 + s);
        pls.fill(4, rx, ry);
        pls.col0(1);
        const double xm = 0.5 * (x0 + x1);
        pls.join(xm, percentile(v, 0.1), xm, percentile(v, 0.9));
      }
      pls.mtex("b", 1.2, (static_cast<double>(k) + 0.5) / width, 0.5, families[k].family.c_str());
    }
    pls.col0(2);
    pls.mtex("b", 3.2, 0.3, 0.5, "grey: heuristic (Algorithm 1)");
    pls.col0(3);
    pls.mtex("b", 3.2, 0.7, 0.5, "blue: information");
  };
  return plot;
}

// The bundled scenes' adjacency graphs with random orders, and with their own truth.
void add_scene_families(std::vector<FamilyRuns>& families, int environments, std::uint64_t seed,
                        json& scene_truth) {
  for (const std::string name : {"cube6", "planar5"}) {
    const engine::Scene scene = engine::load_scene(resolve_asset(name, "scenes", ".json", "scene"));
    const engine::VoxelModel model(scene);
    const learning::AdjacencyGraph adjacency = learning::adjacency_graph(model);
    std::vector<learning::SelectorEnvironment> envs;
    for (int e = 0; e < environments; ++e)
      envs.push_back(learning::with_random_truth(name, adjacency, seed + 104729 + 7919 * e));
    families.push_back(run_family(name, envs, seed));
    learning::SelectorEnvironment own{name, adjacency, truth_sensitivities(scene)};
    json row = {{"scene", name}, {"pairs", adjacency.pairs().size()}};
    for (auto s :
         {learning::QuestionSelector::kHeuristic, learning::QuestionSelector::kInformation}) {
      const auto r = learning::run_selector(own, s, seed);
      row[learning::selector_name(s)] = r.questions;
      row[std::string(learning::selector_name(s)) + "_correct"] = r.complete && r.correct;
    }
    scene_truth.push_back(row);
  }
}

// ---- coverage -----------------------------------------------------------------------------

struct CoverageConfig {
  int objects, demos;
  double bound_margin;  // 0: bounds far off (1e-3 to 1e5); >= 1: around the truth
};

// One markdown row and one JSON row per interval method of `c`.
void coverage_rows(const CoverageConfig& c, const ExperimentOptions& o,
                   const learning::RecoverySettings& recovery, std::ostringstream& md, json& rows) {
  learning::SyntheticSettings s;
  s.objects = c.objects;
  s.demos = c.demos;
  s.candidates = 30;
  s.bound_margin = c.bound_margin;
  // Bounded problems check the values too, so every draw must be in the same units.
  if (c.bound_margin > 0.0) s.volume_cap = 3.0;
  learning::BootstrapSettings b;
  b.draws = o.draws;
  b.level = o.level;
  b.seed = o.seed;
  const std::vector<learning::IntervalMethod> methods = {learning::IntervalMethod::kBasic,
                                                         learning::IntervalMethod::kPercentile,
                                                         learning::IntervalMethod::kBoundAware};
  const auto results = learning::measure_coverage(s, recovery, b, methods, o.problems, o.seed);
  const std::string bounds = c.bound_margin > 0.0 ? "x " + fmt(c.bound_margin) : "far";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const learning::CoverageResult& r = results[m];
    const std::string name = learning::method_name(methods[m]);
    md << "| " << c.objects << " | " << c.demos << " | " << bounds << " | " << name << " | "
       << r.intervals << " | " << fmt(100 * r.share(), "%.1f") << " % | "
       << (r.value_intervals > 0
               ? fmt(100 * r.value_share(), "%.1f") + " % of " + std::to_string(r.value_intervals)
               : std::string("-"))
       << " | " << fmt(r.median_width_ratio) << " |\n";
    rows.push_back({{"objects", c.objects},
                    {"demonstrations", c.demos},
                    {"candidates", s.candidates},
                    {"bound_margin", c.bound_margin},
                    {"method", name},
                    {"problems", r.problems},
                    {"intervals", r.intervals},
                    {"covered", r.covered},
                    {"share", r.share()},
                    {"value_intervals", r.value_intervals},
                    {"value_covered", r.value_covered},
                    {"value_share", r.value_share()},
                    {"median_width_ratio", r.median_width_ratio}});
    progress("coverage: " + std::to_string(c.objects) + " objects, " + std::to_string(c.demos) +
             " demonstrations, bounds " + bounds + ", " + name + ": ratios " +
             fmt(100 * r.share(), "%.1f") + " %" +
             (r.value_intervals > 0 ? ", values " + fmt(100 * r.value_share(), "%.1f") + " %"
                                    : std::string()));
  }
}

}  // namespace

int run_selectors(const ExperimentOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  const fs::path dir(o.out);
  fs::create_directories(dir);
  std::vector<FamilyRuns> families;
  for (const auto& family : learning::graph_families()) {
    std::vector<learning::SelectorEnvironment> envs;
    for (int e = 0; e < o.environments; ++e)
      envs.push_back(learning::random_environment(family, o.seed + 7919ull * e));
    families.push_back(run_family(family, envs, o.seed));
    progress("selectors: " + family + " done");
  }
  json scene_truth = json::array();
  add_scene_families(families, o.environments, o.seed, scene_truth);

  std::ostringstream md;
  md << "# Question selectors\n\nQuestions asked until every adjacent pair is ranked (for a "
        "connected adjacency graph: the ranking is complete), Algorithm 1's heuristics against "
        "the information selector, with a ground-truth oracle; wrong: a collection that ended "
        "with an adjacent pair unranked or ranked against the truth; "
     << o.environments << " random environments per family (seed " << o.seed
     << "; every order of sensitivities equally likely).\n\n"
     << "| family | objects | heuristic: mean (10 / 50 / 90 %) | information: mean (10 / 50 / "
        "90 %) | change | fewer / same / more | wrong |\n|---|---|---|---|---|---|---|\n";
  json rows = json::array();
  int total = 0;
  double sum_h = 0.0, sum_i = 0.0;
  for (const auto& f : families) {
    const double h = mean(f.heuristic), i = mean(f.information);
    int fewer = 0, same = 0, more = 0;
    for (std::size_t e = 0; e < f.heuristic.size(); ++e) {
      fewer += f.information[e] < f.heuristic[e];
      same += f.information[e] == f.heuristic[e];
      more += f.information[e] > f.heuristic[e];
    }
    auto spread = [](const std::vector<int>& v) {
      return fmt(mean(v), "%.2f") + " (" + fmt(percentile(v, 0.1)) + " / " +
             fmt(percentile(v, 0.5)) + " / " + fmt(percentile(v, 0.9)) + ")";
    };
    md << "| " << f.family << " | " << *std::min_element(f.objects.begin(), f.objects.end()) << "-"
       << *std::max_element(f.objects.begin(), f.objects.end()) << " | " << spread(f.heuristic)
       << " | " << spread(f.information) << " | " << fmt(100.0 * (i - h) / h, "%+.1f") << " % | "
       << fewer << " / " << same << " / " << more << " | " << f.incorrect << " |\n";
    rows.push_back({{"family", f.family},
                    {"heuristic", f.heuristic},
                    {"information", f.information},
                    {"objects", f.objects},
                    {"wrong", f.incorrect}});
    total += static_cast<int>(f.heuristic.size());
    sum_h += h * f.heuristic.size();
    sum_i += i * f.information.size();
  }
  md << "\nAll " << total << " environments: heuristic " << fmt(sum_h / total, "%.3f")
     << ", information " << fmt(sum_i / total, "%.3f") << " questions on average ("
     << fmt(100.0 * (sum_i - sum_h) / sum_h, "%+.1f")
     << " %).\n\nThe scenes with their own "
        "ground truth:";
  for (const auto& r : scene_truth) {
    md << " " << r["scene"].get<std::string>() << " " << r["heuristic"].get<int>()
       << " (heuristic) and " << r["information"].get<int>() << " (information) of "
       << r["pairs"].get<std::size_t>() << " adjacent pairs;";
  }
  md << "\n\n![selectors](selectors.png)\n";
  write_plot(dir, selectors_plot(families));
  write_json(dir / "selectors.json", {{"format", "sensei-selectors"},
                                      {"version", 1},
                                      {"seed", o.seed},
                                      {"environments_per_family", o.environments},
                                      {"families", rows},
                                      {"scene_truth", scene_truth},
                                      {"software_version", kVersion}});
  write_report(dir, md.str(), "sensei experiment selectors");
  progress("selectors: " + std::to_string(total) + " environments in " +
           fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
           " s; wrote " + (dir / "report.md").string());
  return kExitOk;
}

int run_coverage(const ExperimentOptions& o) {
  const fs::path dir(o.out);
  fs::create_directories(dir);
  const std::vector<CoverageConfig> configs = {
      {3, 50, 0.0}, {4, 20, 0.0}, {4, 50, 0.0},  {4, 100, 0.0}, {6, 50, 0.0},
      {4, 20, 1.0}, {4, 50, 1.0}, {4, 100, 1.0}, {6, 50, 1.0},  {4, 50, 1.5}};
  learning::RecoverySettings recovery;
  recovery.form = learning::RecoveryForm::kLogLikelihood;
  recovery.algorithm = "LD_LBFGS";
  recovery.lower = 1e-3;
  recovery.upper = 1e5;
  recovery.start = 1.0;
  std::ostringstream md;
  md << "# Coverage of the bootstrap intervals\n\nSynthetic problems with known sensitivities "
        "(learning/bootstrap_coverage.hpp): per demonstration 30 candidate paths, the expert "
        "picking one as PIIRL's model assumes; recovered with the loglik form (LD_LBFGS), "
     << o.draws << " bootstrap draws each, " << fmt(100 * o.level)
     << " % intervals of S_i / S_reference and, on bounded problems, of S_i. Bounds \"far\": "
     << recovery.lower << " to " << recovery.upper
     << "; \"x m\": the least sensitive true value / m to the most sensitive one x m (x 1: both "
        "on a bound; volumes capped at 3). Every method reads the same draws. "
     << o.problems << " problems per configuration (seed " << o.seed << ").\n\n"
     << "| objects | demonstrations | bounds | method | ratio intervals | holding the true ratio "
        "| value intervals holding the true value | median high / low |\n"
        "|---|---|---|---|---|---|---|---|\n";
  json rows = json::array();
  for (const CoverageConfig& c : configs) coverage_rows(c, o, recovery, md, rows);
  write_json(dir / "coverage.json", {{"format", "sensei-coverage"},
                                     {"version", 1},
                                     {"seed", o.seed},
                                     {"level", o.level},
                                     {"draws", o.draws},
                                     {"rows", rows},
                                     {"software_version", kVersion}});
  write_report(dir, md.str(), "sensei experiment coverage");
  progress("coverage: wrote " + (dir / "report.md").string());
  return kExitOk;
}

}  // namespace sensei::app::experiment
