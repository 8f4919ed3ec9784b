#include "sensei/app/live/person_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "sensei/app/live/probe_controls.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::app::live {
using capture::InputCommand;
using capture::record_demonstration;
using method::check_person_settings;
using method::ExpertResult;
using method::OraclePlan;
using method::OracleSettings;
using method::person_device_name;
using method::PersonModelSettings;
using method::question_seed;
using nlohmann::json;

namespace {

// "person" in ASCII: keeps the person's draws apart from the oracle's and the tasks'.
constexpr std::uint64_t kPersonSalt = 0x706572736f6eULL;

bool is_linear(int component) {
  return component < 3;
}

// A uniform draw in [0, 1) from 53 raw bits: the same on every platform and standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

PersonModelDevice::PersonModelDevice(const engine::Scene& scene,
                                     const engine::DemonstrationTask& task,
                                     std::vector<engine::Pose> plan, PersonModelSettings settings,
                                     int question)
    : scene_(scene),
      task_(task),
      settings_(settings),
      config_(live::InputConfig::defaults(live::ControlFrame::kProbe)),
      mapping_(config_),
      planar_(scene.probe_kind() == engine::ProbeKind::kPlanar),
      rng_(question_seed(settings.seed ^ kPersonSalt, question)) {
  check_person_settings(settings_);
  if (plan.size() < 2) throw std::invalid_argument("person model: the plan needs two poses");
  // The start (index 0, where the first segment begins), the plan's poses, then the target.
  for (const engine::Pose& p : plan) {
    Waypoint w;
    w.tip = engine::probe_tip(scene_, p);
    w.axis = p.rotation * (planar_ ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ());
    waypoints_.push_back(w);
  }
  Waypoint target = waypoints_.back();
  target.tip = task_.target;
  if (planar_) target.tip.z() = waypoints_.back().tip.z();
  waypoints_.push_back(target);
  components_ = planar_ ? std::vector<int>{0, 2, 5} : std::vector<int>{0, 1, 2, 3, 4};
  const double dt = scene_.simulation.time_step;
  delay_steps_ = static_cast<int>(std::lround(settings_.delay / dt));
  move_limit_steps_ = std::max(1, static_cast<int>(std::lround(settings_.move_limit / dt)));
  give_up_steps_ = std::max(1, static_cast<int>(std::lround(settings_.give_up / dt)));
  stats_.waypoints = static_cast<int>(waypoints_.size()) - 1;
}

void PersonModelDevice::on_start(const engine::SoftBodySimulation& simulation,
                                 double /*max_seconds*/) {
  seen_.assign(1, simulation.probe_pose());
}

std::string PersonModelDevice::after_step(const engine::SoftBodySimulation& simulation,
                                          const engine::StepReport& /*report*/) {
  seen_.push_back(simulation.probe_pose());
  return "";
}

double PersonModelDevice::tolerance(int component) const {
  if (!is_linear(component)) return settings_.angle_tolerance;
  if (current_ + 1 == waypoints_.size())  // the target itself
    return std::min(settings_.position_tolerance, 0.5 * task_.tolerance);
  return settings_.position_tolerance;
}

// The signed error of every component at the seen pose (m or rad), in the seen probe frame; 0
// for components the person does not use. Sideways: the tip's offset from the segment that ends
// at the current waypoint; along the shaft: the distance to the waypoint; turns: to its axis.
std::array<double, 6> PersonModelDevice::errors(const engine::Pose& seen) const {
  std::array<double, 6> e{};
  const Waypoint& w = waypoints_[current_];
  const Eigen::Vector3d& from = waypoints_[current_ - 1].tip;
  const Eigen::Matrix3d axes = seen.rotation.toRotationMatrix();
  const Eigen::Vector3d tip = engine::probe_tip(scene_, seen);
  Eigen::Vector3d ahead = w.tip - tip;
  const Eigen::Vector3d segment = w.tip - from;
  Eigen::Vector3d across = ahead;
  if (segment.squaredNorm() > 1e-24) {
    const double t = std::clamp((tip - from).dot(segment) / segment.squaredNorm(), 0.0, 1.0);
    across = from + t * segment - tip;
  }
  if (planar_) {
    ahead.z() = across.z() = 0.0;
    Eigen::Vector3d heading = axes.col(0), right = -axes.col(1);
    heading.z() = right.z() = 0.0;
    e[2] = ahead.dot(heading);
    e[0] = across.dot(right);
    const double have = std::atan2(heading.y(), heading.x());
    e[5] = std::remainder(std::atan2(w.axis.y(), w.axis.x()) - have, 2.0 * M_PI);
    return e;
  }
  const Eigen::Vector3d x = axes.col(0), y = axes.col(1), shaft = axes.col(2);
  e[0] = across.dot(x);
  e[1] = across.dot(y);
  e[2] = ahead.dot(shaft);
  // The turn taking the shaft onto the waypoint's axis, as a rotation vector.
  const Eigen::Vector3d c = shaft.cross(w.axis);
  const double s = c.norm();
  if (s > 1e-12) {
    const Eigen::Vector3d turn = c / s * std::atan2(s, shaft.dot(w.axis));
    e[3] = turn.dot(x);
    e[4] = turn.dot(y);
  }
  return e;
}

// Moves on while the current waypoint is done: every error within tolerance, or (but for the
// target) the seen tip beyond the plane through the waypoint perpendicular to its segment.
void PersonModelDevice::advance_waypoints(const engine::Pose& seen) {
  while (current_ + 1 < waypoints_.size()) {
    const std::array<double, 6> e = errors(seen);
    bool within = true;
    for (int c : components_) within = within && std::abs(e[c]) <= tolerance(c);
    Eigen::Vector3d along = waypoints_[current_].tip - waypoints_[current_ - 1].tip;
    Eigen::Vector3d beyond = engine::probe_tip(scene_, seen) - waypoints_[current_].tip;
    if (planar_) along.z() = beyond.z() = 0.0;
    const bool passed = along.norm() > 1e-12 && beyond.dot(along) > 0.0;
    if (!within && !passed) break;
    ++current_;
  }
  stats_.waypoints_done = static_cast<int>(current_) - 1;
}

// Ends finished moves and starts new ones on idle components whose error exceeds the tolerance,
// the largest relative error first, up to max_keys at once.
void PersonModelDevice::start_moves(const std::array<double, 6>& error, int step) {
  int active = 0;
  std::vector<int> candidates;
  for (int c : components_) {
    Move& m = moves_[c];
    if (m.sign != 0 && step >= m.end_step) m.sign = 0;
    if (m.sign != 0) {
      ++active;
    } else if (step >= m.judge_step && std::abs(error[c]) > tolerance(c)) {
      candidates.push_back(c);
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
    return std::abs(error[a]) / tolerance(a) > std::abs(error[b]) / tolerance(b);
  });
  const double dt = scene_.simulation.time_step;
  for (int c : candidates) {
    if (active >= settings_.max_keys) break;
    const double gain = is_linear(c) ? config_.linear_gain : config_.angular_gain;
    const long want = std::lround(std::abs(error[c]) / (gain * dt));
    const int steps = static_cast<int>(std::clamp<long>(want, 1, move_limit_steps_));
    moves_[c] = {error[c] > 0 ? 1 : -1, step + steps, step + steps + delay_steps_};
    ++active;
    ++stats_.moves;
  }
}

// One uniform draw and one key draw every step; the key flips when the draw is below tremor.
void PersonModelDevice::apply_tremor() {
  const double u = uniform01(rng_);
  const std::uint64_t pick = rng_();
  if (!(u < settings_.tremor)) return;
  const int index = static_cast<int>(pick % (2 * components_.size()));
  const int key = mapping_.key(components_[index / 2], index % 2 == 0 ? 1 : -1);
  if (key == 0) return;
  const auto it = std::find(held_.begin(), held_.end(), key);
  if (it != held_.end()) {
    held_.erase(it);
  } else {
    held_.push_back(key);
  }
  ++stats_.slips;
}

InputCommand PersonModelDevice::poll(double /*time*/, double /*dt*/) {
  if (seen_.empty()) seen_.assign(1, task_.start);
  const int k = step_++;
  ++stats_.steps;
  const engine::Pose& seen = seen_[static_cast<std::size_t>(std::max(0, k - delay_steps_))];
  const engine::Pose& now = seen_.back();
  held_.clear();
  InputCommand command;
  if (k >= give_up_steps_ || engine::target_reached(scene_, task_, seen)) {
    stats_.gave_up = k >= give_up_steps_ && !engine::target_reached(scene_, task_, now);
    command.finish = true;
    return command;
  }
  advance_waypoints(seen);
  start_moves(errors(seen), k);
  for (int c : components_)
    if (moves_[c].sign != 0) held_.push_back(mapping_.key(c, moves_[c].sign));
  apply_tremor();
  if (!held_.empty()) ++stats_.key_steps;
  const live::Deflection d = mapping_.deflection([&](int scancode) {
    return scancode != 0 && std::find(held_.begin(), held_.end(), scancode) != held_.end();
  });
  command = live::command_from_deflection(scene_, now, d, config_.linear_gain, config_.angular_gain,
                                          live::ControlFrame::kProbe);
  return command;
}

PersonModelExpert::PersonModelExpert(const engine::DeformationCost& cost, OracleSettings oracle,
                                     PersonModelSettings person)
    : oracle_(cost, oracle), person_(person) {
  check_person_settings(person_);
}

bool PersonModelExpert::reuses(const capture::Demonstration& demo) const {
  return demo.device == person_device_name(person_);
}

ExpertResult PersonModelExpert::demonstrate(const engine::DemonstrationTask& task,
                                            const std::string& out, const std::string& work_dir,
                                            int question) {
  const engine::Scene& scene = oracle_.cost().model().scene();
  const OraclePlan planned = oracle_.plan_task(task, question);
  const planning::PlanResult& plan = planned.plan;
  const std::string stem = std::filesystem::path(out).stem().string();
  const std::string plan_file = (std::filesystem::path(work_dir) / (stem + ".plan.csv")).string();
  engine::write_file_atomically(plan_file, engine::format_path(plan.path));

  PersonModelDevice device(scene, task, plan.path.poses, person_, question);
  ExpertResult result;
  result.demo_file = out;
  result.demo = record_demonstration(scene, task, device, out, true, person_.give_up + 1.0);
  const engine::Pose last = result.demo.steps.empty() ? task.start : result.demo.steps.back().pose;
  result.distance_to_target = engine::distance_to_target(scene, task, last);
  const PersonTakeStats& st = device.stats();
  const double seconds = static_cast<double>(result.demo.steps.size()) * scene.simulation.time_step;
  if (!result.demo.reached) {
    std::ostringstream note;
    note << "did not reach the target: the tip ended " << result.distance_to_target
         << " m from it (tolerance " << task.tolerance << " m) after " << seconds << " s"
         << (st.gave_up ? ", when the person gave up" : "") << "; " << st.waypoints_done << " of "
         << st.waypoints << " waypoints done";
    result.notes.push_back(note.str());
  }
  int blocked = 0;
  for (const auto& step : result.demo.steps) blocked += step.blocked ? 1 : 0;
  json planned_features = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    planned_features[scene.objects[i].name] = plan.features[i];
  result.details = {{"plan_file", plan_file},
                    {"plan_status", planning::to_string(plan.status)},
                    {"plan_seed", plan.seed},
                    {"plan_iterations", plan.iterations},
                    {"plan_converged", plan.converged},
                    {"plan_attempts", planned.attempts},
                    {"plan_seconds", plan.time},
                    {"plan_cost", plan.cost},
                    {"plan_poses", plan.path.poses.size()},
                    {"planned_features", planned_features},
                    {"person",
                     {{"device", device.name()},
                      {"seconds", seconds},
                      {"moves", st.moves},
                      {"key_steps", st.key_steps},
                      {"slips", st.slips},
                      {"waypoints", st.waypoints},
                      {"waypoints_done", st.waypoints_done},
                      {"gave_up", st.gave_up}}},
                    {"blocked_steps", blocked}};
  return result;
}

}  // namespace sensei::app::live
