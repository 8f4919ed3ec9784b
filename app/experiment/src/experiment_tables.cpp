/// \file
/// \brief `sensei experiment`: tables (CSV, JSON, Markdown) from a run's header and rows.

#include "sensei/app/experiment/experiment_tables.hpp"

#include "experiment_internal.hpp"

#include <stdexcept>

namespace sensei::app::experiment {

// ---------------------------------------------------------------------------------------------
// A table's cells, written to the CSV and the JSON at once.

void TableBuilder::cell(const std::string& csv, const std::string& pointer, const json& value) {
  if (!pointer.empty()) row_[json::json_pointer(pointer)] = value;
  if (csv.empty()) return;
  if (first_row_) {
    headers_.push_back(csv);
  } else if (cells_ >= headers_.size() || headers_[cells_] != csv) {
    throw std::logic_error("table row: column \"" + csv + "\" out of order");
  }
  std::string text;
  if (value.is_string()) {
    text = value.get<std::string>();
  } else if (value.is_boolean()) {
    text = value.get<bool>() ? "true" : "false";
  } else if (value.is_number_integer()) {
    text = value.dump();
  } else if (value.is_number()) {
    text = format_number(value.get<double>());
  }
  line_ += (cells_ ? "," : "") + text;
  ++cells_;
}

void TableBuilder::end_row() {
  if (!first_row_ && cells_ != headers_.size()) {
    throw std::logic_error("table row: " + std::to_string(cells_) + " cells, expected " +
                           std::to_string(headers_.size()));
  }
  first_row_ = false;
  lines_ += line_ + "\n";
  line_.clear();
  cells_ = 0;
  rows_.push_back(std::move(row_));
  row_ = json::object();
}

std::string TableBuilder::key(const std::string& name) {
  std::string out;
  for (char c : name)
    out += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
  return out;
}

std::string TableBuilder::csv() const {
  if (headers_.empty()) return "";
  std::string header;
  for (const auto& h : headers_) header += (header.empty() ? "" : ",") + h;
  return header + "\n" + lines_;
}

// ---------------------------------------------------------------------------------------------
// Tables from the header and the trial rows (the same code for a run and for a merge).

std::vector<Variant> variants_of(const json& header) {
  std::vector<Variant> out;
  for (const auto& v : header["variants"]) out.push_back({v["id"], v["label"]});
  return out;
}

// The solved rows of (variant, task).
std::vector<const json*> rows_of(const json& rows, const std::string& variant,
                                 const std::string& task) {
  std::vector<const json*> out;
  for (const auto& r : rows) {
    if (r["variant"] == variant && r["task"] == task && r["status"] == "solved") out.push_back(&r);
  }
  return out;
}

std::vector<double> column(const std::vector<const json*>& rows, const std::string& group,
                           const std::string& key) {
  std::vector<double> v;
  for (const json* r : rows) v.push_back((*r)[group][key].get<double>());
  return v;
}

std::vector<double> totals(const std::vector<const json*>& rows) {
  std::vector<double> v;
  for (const json* r : rows) v.push_back((*r)["evaluation"]["total"].get<double>());
  return v;
}

std::size_t count_rows(const json& rows, const std::string& variant, const std::string& task) {
  std::size_t n = 0;
  for (const auto& r : rows) n += r["variant"] == variant && r["task"] == task;
  return n;
}

// Table 1: per task the demonstrated per-class cost, per variant (budget) the planned per-class
// mean [std] and the error E = C_S(demo) - C_S(plan).
Tables table1(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  Tables t;
  TableBuilder table;
  std::ostringstream md;
  md << "| task | demonstrated";
  for (const auto& v : variants) md << " | " << v.label;
  md << " |\n|---|---";
  for (std::size_t k = 0; k < variants.size(); ++k) md << "|---";
  md << "|\n";
  for (const auto& d : header["demonstrations"]) {
    const std::string task = d["task"];
    const json& demo_eval = d["evaluation"];
    table.cell("task", "/task", task);
    table.cell("pair", "", d["pair"][0].get<std::string>() + "-" + d["pair"][1].get<std::string>());
    table.cell("", "/pair", d["pair"]);
    table.cell("", "/demonstrated", demo_eval["class_cost"]);
    md << "| " << task << " |";
    for (const auto& c : labels) {
      table.cell("demo_" + c, "", demo_eval["class_cost"][c]);
      md << " " << c << " " << format_number(demo_eval["class_cost"][c]);
    }
    table.cell("demo_total", "/demonstrated_total", demo_eval["total"]);
    table.cell("", "/planned", json::object());
    for (const auto& v : variants) {
      const std::string at = "/planned/" + TableBuilder::key(v.id);
      const auto solved = rows_of(rows, v.id, task);
      const std::size_t n = count_rows(rows, v.id, task);
      table.cell(v.id + "_trials", at + "/trials", n);
      table.cell(v.id + "_solved", at + "/solved", solved.size());
      md << " |";
      table.cell("", at + "/class_cost", json::object());
      for (const auto& c : labels) {
        const auto [m, s] = mean_std(column(solved, "class_cost_flat", c));
        table.cell(v.id + "_" + c + "_mean", at + "/class_cost/" + TableBuilder::key(c) + "/mean",
                   m);
        table.cell(v.id + "_" + c + "_std", at + "/class_cost/" + TableBuilder::key(c) + "/std", s);
        md << " " << c << " " << format_number(m) << " [" << format_number(s) << "]";
      }
      const auto tot = totals(solved);
      const auto [tm, ts] = mean_std(tot);
      std::vector<double> errors;
      for (double x : tot) errors.push_back(demo_eval["total"].get<double>() - x);
      const auto [em, es] = mean_std(errors);
      // Planned over demonstrated cost under the truth, per trial (undefined for a free demo).
      std::vector<double> ratios;
      const double demo_total = demo_eval["total"].get<double>();
      if (demo_total > 0) {
        for (double x : tot) ratios.push_back(x / demo_total);
      }
      std::sort(ratios.begin(), ratios.end());
      const json ratio_median =
          ratios.empty()
              ? json(nullptr)
              : json(ratios.size() % 2
                         ? ratios[ratios.size() / 2]
                         : 0.5 * (ratios[ratios.size() / 2 - 1] + ratios[ratios.size() / 2]));
      const json ratio_max = ratios.empty() ? json(nullptr) : json(ratios.back());
      table.cell(v.id + "_total_mean", at + "/total/mean", tm);
      table.cell(v.id + "_total_std", at + "/total/std", ts);
      table.cell(v.id + "_E_mean", at + "/error/mean", em);
      table.cell(v.id + "_E_std", at + "/error/std", es);
      table.cell(v.id + "_ratio_median", at + "/ratio/median", ratio_median);
      table.cell(v.id + "_ratio_max", at + "/ratio/max", ratio_max);
      md << "; E " << format_number(em) << " [" << format_number(es) << "]";
      if (!ratios.empty()) {
        md << ", plan/demo " << format_number(ratio_median) << " (max " << format_number(ratio_max)
           << ")";
      }
      md << ", " << solved.size() << "/" << n << " solved";
    }
    table.end_row();
    md << " |\n";
  }
  const json table_rows = table.rows();
  t.csvs = {{"table1.csv", table.csv()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"}, {"version", kFormatVersion},
             {"table", "table1"},        {"units", "cost under the ground truth, S x m^3"},
             {"class_labels", labels},   {"variants", header["variants"]},
             {"rows", table_rows}};
  return t;
}

// Table 2: per object the deformation (m^3) of the uniform plan, the demonstration and the
// recovered plan (means [std] over trials for the plans), and each row's cost under the truth.
Tables table2(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> objects;
  for (const auto& o : header["objects"]) objects.push_back(o["name"]);
  const json& demo = header["demonstrations"][0];
  const std::string task = demo["task"];
  Tables t;
  TableBuilder table;
  std::ostringstream md;
  md << "| row";
  for (const auto& o : objects) md << " | " << o;
  md << " | cost under the truth |\n|---";
  for (std::size_t k = 0; k <= objects.size(); ++k) md << "|---";
  md << "|\n";
  auto emit = [&](const std::string& id, const std::string& label, std::size_t n,
                  const std::vector<const json*>& solved, const json* single) {
    table.cell("row", "/row", id);
    table.cell("trials", "/trials", n);
    table.cell("solved", "/solved", single ? 1 : solved.size());
    table.cell("", "/volumes_m3", json::object());
    md << "| " << label;
    for (const auto& o : objects) {
      double m, s;
      if (single) {
        m = (*single)["volumes_m3"][o];
        s = 0.0;
      } else {
        std::tie(m, s) = mean_std(column(solved, "volumes_flat", o));
      }
      table.cell(o + "_mean", "/volumes_m3/" + TableBuilder::key(o) + "/mean", m);
      table.cell(o + "_std", "/volumes_m3/" + TableBuilder::key(o) + "/std", s);
      md << " | " << format_number(m) << (single ? "" : " [" + format_number(s) + "]");
    }
    double m, s;
    if (single) {
      m = (*single)["total"];
      s = 0.0;
    } else {
      std::tie(m, s) = mean_std(totals(solved));
    }
    table.cell("true_cost_mean", "/true_cost/mean", m);
    table.cell("true_cost_std", "/true_cost/std", s);
    md << " | " << format_number(m) << (single ? "" : " [" + format_number(s) + "]") << " |\n";
    table.end_row();
  };
  emit(variants[0].id, variants[0].label, count_rows(rows, variants[0].id, task),
       rows_of(rows, variants[0].id, task), nullptr);
  emit("demonstration", "demonstration", 1, {}, &demo["evaluation"]);
  for (std::size_t k = 1; k < variants.size(); ++k) {
    emit(variants[k].id, variants[k].label, count_rows(rows, variants[k].id, task),
         rows_of(rows, variants[k].id, task), nullptr);
  }
  const json table_rows = table.rows();
  t.csvs = {{"table2.csv", table.csv()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"},
             {"version", kFormatVersion},
             {"table", "table2"},
             {"task", task},
             {"units", "deformation V_i in m^3 (voxel cost); cost S x m^3"},
             {"rows", table_rows}};
  return t;
}

// One row per plan. generalize (rows with a `scenario`) adds the scenario after the task and
// `valid`, `deformed_class`, `same_behaviour` after the status.
std::string trials_csv(const json& header, const json& rows) {
  std::vector<std::string> objects;
  for (const auto& o : header["objects"]) objects.push_back(o["name"]);
  std::vector<std::string> labels = header["class_labels"];
  const bool generalize = header["experiment"] == "generalize";
  std::ostringstream csv;
  csv << (generalize ? "variant,task,scenario,trial,seed,status,valid,deformed_class,same_behaviour"
                     : "variant,task,trial,seed,status");
  for (const auto& o : objects) csv << ",V_" << o;
  for (const auto& c : labels) csv << ",cost_" << c;
  csv << ",true_cost\n";
  for (const auto& r : rows) {
    const bool solved = r["status"] == "solved";
    csv << r["variant"].get<std::string>() << "," << r["task"].get<std::string>() << ",";
    if (generalize) csv << r["scenario"].get<std::string>() << ",";
    csv << r["trial"].get<int>() << "," << r["seed"].get<std::uint32_t>() << ","
        << r["status"].get<std::string>();
    if (generalize && solved) {
      csv << "," << (r["evaluation"]["valid"].get<bool>() ? "true" : "false") << ","
          << r["deformed_class"].get<std::string>() << ","
          << (r["same_behaviour"].get<bool>() ? "true" : "false");
    } else if (generalize) {
      csv << ",,,";
    }
    for (const auto& o : objects) csv << "," << (solved ? format_number(r["volumes_flat"][o]) : "");
    for (const auto& c : labels)
      csv << "," << (solved ? format_number(r["class_cost_flat"][c]) : "");
    csv << "," << (solved ? format_number(r["evaluation"]["total"]) : "") << "\n";
  }
  return csv.str();
}

// The active experiment (seed Sec. 5.2): one row per active-learning trial.

ActiveSummary summarise_active(const json& header, const json& rows) {
  ActiveSummary s;
  s.values.resize(header["objects"].size());
  for (const auto& r : rows) {
    ++s.trials;
    if (r["status"] != kTrialFinished) continue;
    ++s.finished;
    const int n = r["demonstrations"];
    s.counts.push_back(n);
    ++s.histogram[n];
    s.complete += r["ranking_complete"].get<bool>() ? 1 : 0;
    s.ordered += r["ordered_like_truth"] == true ? 1 : 0;
    for (std::size_t i = 0; i < header["objects"].size(); ++i) {
      // A trial whose learning failed has no values (an empty object, or none at all).
      const json v = r.value("sensitivities", json::object())
                         .value(header["objects"][i]["name"].get<std::string>(), json(nullptr));
      if (v.is_number()) s.values[i].push_back(v.get<double>());
    }
  }
  return s;
}

double median_of(std::vector<int> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Two tables: the distribution of demonstration counts and, per object, the recovered
// sensitivity mean [std] over the trials that identify it, beside the truth.
Tables table_active(const json& header, const json& rows) {
  const ActiveSummary s = summarise_active(header, rows);
  Tables t;
  std::ostringstream md;
  json counts = json::array();
  for (const auto& [n, k] : s.histogram) counts.push_back({{"demonstrations", n}, {"trials", k}});
  const int lo = s.counts.empty() ? 0 : *std::min_element(s.counts.begin(), s.counts.end());
  const int hi = s.counts.empty() ? 0 : *std::max_element(s.counts.begin(), s.counts.end());
  const double med = median_of(s.counts);
  TableBuilder sensitivities;
  md << "| object | class | truth | recovered mean [std] | identified in | min | max |\n"
        "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < header["objects"].size(); ++i) {
    const json& o = header["objects"][i];
    const auto& v = s.values[i];
    const auto [m, sd] = mean_std(v);
    const double mn = v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
    const double mx = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    auto or_null = [&](double x) { return v.empty() ? json(nullptr) : json(x); };
    sensitivities.cell("object", "/object", o["name"]);
    sensitivities.cell("class", "/class", o["class"]);
    sensitivities.cell("truth", "/truth", o["truth"]);
    sensitivities.cell("trials_identified", "/trials_identified", v.size());
    sensitivities.cell("mean", "/mean", or_null(m));
    sensitivities.cell("std", "/std", or_null(sd));
    sensitivities.cell("min", "/min", or_null(mn));
    sensitivities.cell("max", "/max", or_null(mx));
    sensitivities.end_row();
    md << "| " << o["name"].get<std::string>() << " | " << o["class"].get<std::string>() << " | "
       << format_number(o["truth"]) << " | "
       << (v.empty() ? std::string("-") : format_number(m) + " [" + format_number(sd) + "]")
       << " | " << v.size() << "/" << s.finished << " | " << (v.empty() ? "-" : format_number(mn))
       << " | " << (v.empty() ? "-" : format_number(mx)) << " |\n";
  }
  const json objects = sensitivities.rows();
  std::ostringstream counts_csv, counts_md;
  counts_csv << "demonstrations,trials\n";
  counts_md << "| demonstrations | trials |\n|---|---|\n";
  for (const auto& [n, k] : s.histogram) {
    counts_csv << n << "," << k << "\n";
    counts_md << "| " << n << " | " << k << " |\n";
  }
  std::ostringstream summary;
  summary << s.finished << " of " << s.trials << " trials finished; demonstrations min " << lo
          << ", median " << format_number(med) << ", max " << hi << " (adjacent pairs "
          << header["adjacent_pairs"].get<int>() << ", objects " << header["objects"].size()
          << "); ranking complete in " << s.complete << ", recovered "
          << "values ordered like the truth in " << s.ordered << ".";
  t.markdown = summary.str() + "\n\n" + counts_md.str() + "\n" + md.str();
  t.table = {
      {"format", "sensei-table"},
      {"version", kFormatVersion},
      {"table", "active"},
      {"trials", s.trials},
      {"finished", s.finished},
      {"ranking_complete", s.complete},
      {"ordered_like_truth", s.ordered},
      {"demonstrations", {{"min", lo}, {"median", med}, {"max", hi}, {"distribution", counts}}},
      {"adjacent_pairs", header["adjacent_pairs"]},
      {"sensitivities", objects}};
  t.csvs = {{"active_counts.csv", counts_csv.str()},
            {"active_sensitivities.csv", sensitivities.csv()}};
  return t;
}

std::string active_trials_csv(const json& header, const json& rows) {
  std::ostringstream csv;
  csv << "trial,seed,status,demonstrations,ranking_complete,ordered_like_truth";
  for (const auto& o : header["objects"]) csv << ",S_" << o["name"].get<std::string>();
  csv << "\n";
  for (const auto& r : rows) {
    const bool done = r["status"] == kTrialFinished;
    csv << r["trial"].get<int>() << "," << r["seed"].get<std::uint64_t>() << ","
        << r["status"].get<std::string>() << ",";
    if (done) {
      csv << r["demonstrations"].get<int>() << ","
          << (r["ranking_complete"].get<bool>() ? "true" : "false") << ","
          << (r["ordered_like_truth"].is_null() ? "" : r["ordered_like_truth"].dump());
    } else {
      csv << ",,";
    }
    for (const auto& o : header["objects"]) {
      const json v = done ? r.value("sensitivities", json::object())
                                .value(o["name"].get<std::string>(), json(nullptr))
                          : json(nullptr);
      csv << "," << (v.is_number() ? format_number(v.get<double>()) : "");
    }
    csv << "\n";
  }
  return csv.str();
}

// ---------------------------------------------------------------------------------------------
// The generalize experiment (seed Fig. 6): rows per variant (sensitivities), task, scenario
// (offset target or obstacle) and trial.

std::vector<const json*> scenario_rows(const json& rows, const std::string& variant,
                                       const std::string& task, const std::string& scenario,
                                       bool solved_only) {
  std::vector<const json*> out;
  for (const auto& r : rows) {
    if (r["variant"] == variant && r["task"] == task && r["scenario"] == scenario &&
        (!solved_only || r["status"] == "solved"))
      out.push_back(&r);
  }
  return out;
}

Tables table_generalize(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  Tables t;
  TableBuilder table;
  std::ostringstream md;
  md << "| task | scenario | demonstration";
  for (const auto& v : variants) md << " | " << v.label;
  md << " |\n|---|---|---";
  for (std::size_t k = 0; k < variants.size(); ++k) md << "|---";
  md << "|\n";
  for (const auto& d : header["demonstrations"]) {
    const std::string task = d["task"];
    const json& g = header["generalize"][task];
    for (const auto& sc : header["scenarios"]) {
      const std::string id = sc["id"];
      const json& info = g[id];
      const bool available = info["available"];
      table.cell("task", "/task", task);
      table.cell("scenario", "/scenario", id);
      table.cell("available", "/available", available);
      table.cell("demo_class", "/demonstrated_class", d["deformed_class"]);
      table.cell("", "/demonstrated", d["evaluation"]["class_cost"]);
      for (const auto& c : labels) table.cell("demo_" + c, "", d["evaluation"]["class_cost"][c]);
      md << "| " << task << " | " << id << " | deforms " << d["deformed_class"].get<std::string>();
      for (const auto& c : labels)
        md << ", " << c << " " << format_number(d["evaluation"]["class_cost"][c]);
      if (!available) table.cell("", "/note", info["note"]);
      table.cell("", "/planned", json::object());
      for (const auto& v : variants) {
        const std::string at = "/planned/" + TableBuilder::key(v.id);
        const auto all = scenario_rows(rows, v.id, task, id, false);
        const auto solved = scenario_rows(rows, v.id, task, id, true);
        int valid = 0, same = 0;
        std::map<std::string, int> deformed;
        for (const json* r : solved) {
          valid += (*r)["evaluation"]["valid"].get<bool>() ? 1 : 0;
          same += (*r)["same_behaviour"].get<bool>() ? 1 : 0;
          ++deformed[(*r)["deformed_class"].get<std::string>()];
        }
        std::string deformed_text;
        for (const auto& [c, n] : deformed)
          deformed_text += (deformed_text.empty() ? "" : " ") + c + ":" + std::to_string(n);
        table.cell(v.id + "_trials", at + "/trials", all.size());
        table.cell(v.id + "_solved", at + "/solved", solved.size());
        table.cell(v.id + "_valid", at + "/valid", valid);
        table.cell(v.id + "_same_behaviour", at + "/same_behaviour", same);
        table.cell(v.id + "_deformed", "", deformed_text);
        table.cell("", at + "/deformed_class", deformed);
        md << " | ";
        if (!available) {
          md << "n/a";
        } else {
          md << solved.size() << "/" << all.size() << " solved, " << valid << " valid, " << same
             << " same behaviour; deforms " << (deformed_text.empty() ? "-" : deformed_text);
        }
        table.cell("", at + "/class_cost", json::object());
        for (const auto& c : labels) {
          const auto [m, s] = mean_std(column(solved, "class_cost_flat", c));
          const std::string cost_at = at + "/class_cost/" + TableBuilder::key(c);
          table.cell(v.id + "_" + c + "_mean", cost_at + "/mean", m);
          table.cell(v.id + "_" + c + "_std", cost_at + "/std", s);
          if (!solved.empty())
            md << "; " << c << " " << format_number(m) << " [" << format_number(s) << "]";
        }
        const auto [tm, ts] = mean_std(totals(solved));
        table.cell(v.id + "_total_mean", at + "/total/mean", tm);
        table.cell(v.id + "_total_std", at + "/total/std", ts);
      }
      table.end_row();
      md << " |\n";
    }
  }
  const json table_rows = table.rows();
  t.csvs = {{"generalize.csv", table.csv()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"},
             {"version", kFormatVersion},
             {"table", "generalize"},
             {"units", "cost under the ground truth, S x m^3"},
             {"class_labels", labels},
             {"variants", header["variants"]},
             {"scenarios", header["scenarios"]},
             {"rows", table_rows}};
  return t;
}

}  // namespace sensei::app::experiment
