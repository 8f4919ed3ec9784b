#pragma once
/// \file
/// \brief The tables of `sensei experiment` built from a run's header and rows, the same code
/// for a run and for a merge of shards (experiment_tables.cpp): Table 1 and Table 2 of the seed,
/// the active experiment's counts and values, the generalize table, and the CSV/JSON cell writer
/// they share. Costs are under the ground truth in S x m^3, volumes in m^3. Formats:
/// docs/formats.md, "Experiment directory".

#include <algorithm>
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace sensei::app::experiment {

using nlohmann::json;

/// Mean and sample standard deviation (0 for fewer than two values); (0, 0) when empty.
std::pair<double, double> mean_std(const std::vector<double>& v);

struct Variant {
  std::string id, label;
};

/// The header's variants in order.
std::vector<Variant> variants_of(const json& header);
/// The solved rows of (variant, task).
std::vector<const json*> rows_of(const json& rows, const std::string& variant,
                                 const std::string& task);
/// Per row: row[group][key] (a per-class cost, say).
std::vector<double> column(const std::vector<const json*>& rows, const std::string& group,
                           const std::string& key);
/// Per row: its total cost under the truth.
std::vector<double> totals(const std::vector<const json*>& rows);
/// Rows of (variant, task), solved or not.
std::size_t count_rows(const json& rows, const std::string& variant, const std::string& task);

/// \brief The rows of one table as cells, each written to the CSV and to the JSON from one call:
/// a column is added in one place. The first row fixes the columns; every later row gives the
/// same CSV headers in the same order (std::logic_error otherwise). The tables lay out their
/// Markdown, which is for reading, from the same values.
class TableBuilder {
 public:
  /// A cell of the current row: under the CSV header `csv` (empty: not in the CSV) and at the
  /// JSON pointer `pointer` of the row's object (e.g. "/planned/budget1/total/mean"; empty: not
  /// in the JSON). In the CSV, strings are written as they are, booleans as true/false, integers
  /// in full, other numbers by format_number and null as an empty field.
  void cell(const std::string& csv, const std::string& pointer, const json& value);
  /// Ends the current row.
  void end_row();
  /// `name` as one step of a JSON pointer ("/" and "~" escaped), e.g. a class label or an id.
  static std::string key(const std::string& name);
  /// The CSV: the header line, then a line per row ("" when there is no row).
  std::string csv() const;
  /// The rows' JSON objects.
  const json& rows() const { return rows_; }

 private:
  std::vector<std::string> headers_;
  std::string lines_, line_;
  std::size_t cells_ = 0;  // CSV cells of the current row
  bool first_row_ = true;
  json row_ = json::object(), rows_ = json::array();
};

struct Tables {
  std::vector<std::pair<std::string, std::string>> csvs;  // file name, text
  json table;
  std::string markdown;
};

/// Table 1: per task the demonstrated per-class cost, per variant (budget) the planned per-class
/// mean [std], the error E = C_S(demo) - C_S(plan) and the planned over demonstrated cost.
Tables table1(const json& header, const json& rows);
/// Table 2 (planar): per object the deformation of the demonstration and of each variant's plans.
Tables table2(const json& header, const json& rows);
/// One CSV line per plan (table1, planar, generalize).
std::string trials_csv(const json& header, const json& rows);

struct ActiveSummary {
  std::vector<int> counts;                  // demonstrations per finished trial
  std::map<int, int> histogram;             // count -> trials
  std::vector<std::vector<double>> values;  // per object: recovered S over trials
  int trials = 0, finished = 0, complete = 0, ordered = 0;
};

/// Demonstration counts and recovered values over the active experiment's trials.
ActiveSummary summarise_active(const json& header, const json& rows);
/// The median (0 when empty).
double median_of(std::vector<int> v);
/// The active experiment's tables: demonstration counts and per-object values over trials.
Tables table_active(const json& header, const json& rows);
/// One CSV line per active trial.
std::string active_trials_csv(const json& header, const json& rows);
/// The rows of (variant, task, scenario), only solved ones when `solved_only`.
std::vector<const json*> scenario_rows(const json& rows, const std::string& variant,
                                       const std::string& task, const std::string& scenario,
                                       bool solved_only);
/// The generalize experiment's table: per task and scenario, per variant plans that keep the
/// demonstrated behaviour.
Tables table_generalize(const json& header, const json& rows);

// Sorts rows (or timing rows) into one run's order: trial, then variant, then task, then
// scenario (generalize), each in the header's order; rows without variants or tasks (active) by
// trial alone.
template <class Rows>
void sort_rows(const json& header, Rows& rows) {
  std::vector<std::string> variant_order, task_order, scenario_order;
  if (header["settings"].contains("tasks"))
    task_order = header["settings"]["tasks"].get<std::vector<std::string>>();
  if (header.contains("variants")) {
    for (const auto& v : header["variants"]) variant_order.push_back(v["id"]);
  }
  if (header.contains("scenarios")) {
    for (const auto& v : header["scenarios"]) scenario_order.push_back(v["id"]);
  }
  auto index_in = [](const std::vector<std::string>& order, const json& r, const char* field) {
    if (!r.contains(field)) return std::ptrdiff_t{0};
    return std::find(order.begin(), order.end(), r[field].template get<std::string>()) -
           order.begin();
  };
  auto key = [&](const json& r) {
    return std::make_tuple(r["trial"].template get<int>(), index_in(variant_order, r, "variant"),
                           index_in(task_order, r, "task"),
                           index_in(scenario_order, r, "scenario"));
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const json& a, const json& b) { return key(a) < key(b); });
}

}  // namespace sensei::app::experiment
