#include "sensei/planning/planner_registry.hpp"

#include <stdexcept>

#include "planners/planner_entry.hpp"
#include "sensei/engine/name_list.hpp"

namespace sensei::planning {
namespace detail {

void PlannerRegistry::add(PlannerEntry entry) {
  if (entry.info.name.empty() || entry.info.help.empty() || !entry.make) {
    throw std::logic_error("planner registry: an entry needs a name, a help and a factory");
  }
  for (const PlannerEntry& e : entries_) {
    if (e.info.name == entry.info.name) {
      throw std::logic_error("planner registry: planner '" + entry.info.name +
                             "' registered twice");
    }
  }
  entries_.push_back(std::move(entry));
}

const PlannerRegistry& planner_registry() {
  static const PlannerRegistry registry = [] {
    PlannerRegistry r;
    register_all_planners(r);
    return r;
  }();
  return registry;
}

const PlannerEntry& planner_entry(const std::string& name) {
  for (const PlannerEntry& e : planner_registry().entries()) {
    if (e.info.name == name) return e;
  }
  throw std::invalid_argument("unknown planner '" + name + "' (known: " + planner_name_list() +
                              ")");
}

}  // namespace detail

const std::vector<PlannerInfo>& registered_planners() {
  static const std::vector<PlannerInfo> infos = [] {
    std::vector<PlannerInfo> out;
    for (const detail::PlannerEntry& e : detail::planner_registry().entries()) {
      out.push_back(e.info);
    }
    return out;
  }();
  return infos;
}

std::vector<std::string> planner_names() {
  std::vector<std::string> out;
  for (const PlannerInfo& p : registered_planners()) out.push_back(p.name);
  return out;
}

std::string planner_name_list() {
  return engine::join_names(planner_names());
}

const PlannerInfo* find_planner(const std::string& name) {
  for (const PlannerInfo& p : registered_planners()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const PlannerInfo& planner_info(const std::string& name) {
  if (const PlannerInfo* p = find_planner(name)) return *p;
  return detail::planner_entry(name).info;  // throws, naming the registered planners
}

}  // namespace sensei::planning
