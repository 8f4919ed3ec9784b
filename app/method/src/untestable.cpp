#include "sensei/app/method/untestable.hpp"

namespace sensei::app::method {

nlohmann::json untestable_json(const std::vector<UntestablePair>& untestable,
                               const std::vector<std::string>& names) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& u : untestable) {
    out.push_back({{"a", names.at(u.a)}, {"b", names.at(u.b)}, {"reason", u.reason}});
  }
  return out;
}

std::string untestable_text(const nlohmann::json& active) {
  if (!active.is_object() || !active.contains("untestable") || !active["untestable"].is_array() ||
      active["untestable"].empty())
    return "";
  std::string text = " Untestable (no task, not ranked):";
  bool first = true;
  for (const auto& u : active["untestable"]) {
    text += (first ? " " : "; ") + u.value("a", std::string("?")) + "-" +
            u.value("b", std::string("?")) + " (" + u.value("reason", std::string("")) + ")";
    first = false;
  }
  return text + ".";
}

}  // namespace sensei::app::method
