#include "sensei/app/method/experts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/seeding.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/learning/smooth_noise.hpp"
#include "sensei/planning/planner.hpp"

namespace sensei::app::method {
using capture::apply_command;
using capture::Demonstration;
using capture::record_demonstration;
using capture::ScriptDevice;

using engine::InputError;
using nlohmann::json;

std::uint64_t question_seed(std::uint64_t seed, int question) {
  // splitmix64's output number `question` + 1 of the stream that starts at `seed`.
  const std::uint64_t z =
      engine::splitmix64(seed + engine::kSplitmixIncrement * static_cast<std::uint64_t>(question));
  return z == 0 ? 1 : z;
}

bool Expert::reuses(const Demonstration& demo) const {
  return demo.device.rfind("person", 0) != 0;
}

namespace {

double lever_of(const engine::Scene& scene) {
  if (const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe)) return 0.5 * c->length;
  return engine::probe_bounding_radius(scene.probe, 0.0);
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// Steps whose recorded pose is not where the command would have taken the probe: the simulation
// cut the step short at a collision plane.
int blocked_steps(const engine::Scene& scene, const engine::DemonstrationTask& task,
                  const Demonstration& demo) {
  int blocked = 0;
  engine::Pose previous = task.start;
  for (const auto& step : demo.steps) {
    const engine::Pose expected =
        apply_command(previous, step.command, demo.time_step, scene.probe_kind());
    if ((expected.position - step.pose.position).norm() > 1e-9) ++blocked;
    previous = step.pose;
  }
  return blocked;
}

}  // namespace

json path_to_input_script(const engine::Scene& scene, const std::vector<engine::Pose>& poses,
                          const std::string& description) {
  const double dt = scene.simulation.time_step;
  const double step_length = scene.simulation.probe_speed * dt;
  const double lever = lever_of(scene);
  const bool planar = scene.probe_kind() == engine::ProbeKind::kPlanar;
  json commands = json::array();
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const engine::Pose& a = poses[k - 1];
    const engine::Pose& b = poses[k];
    const Eigen::Vector3d move = b.position - a.position;
    Eigen::Vector3d turn = Eigen::Vector3d::Zero();  // axis * angle, world frame
    if (planar) {
      double d = yaw_of(b.rotation) - yaw_of(a.rotation);
      d = std::remainder(d, 2.0 * M_PI);
      turn = Eigen::Vector3d(0, 0, d);
    } else {
      const Eigen::Vector3d from = a.rotation * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d to = b.rotation * Eigen::Vector3d::UnitZ();
      const Eigen::AngleAxisd aa(Eigen::Quaterniond::FromTwoVectors(from, to));
      if (aa.angle() > 1e-12) turn = aa.axis() * aa.angle();
    }
    const double travel = move.norm() + lever * turn.norm();
    if (travel < 1e-12) continue;
    const int steps = std::max(1, static_cast<int>(std::ceil(travel / step_length - 1e-9)));
    const double duration = steps * dt;
    commands.push_back({{"duration", duration},
                        {"velocity", vec(move / duration)},
                        {"angular", vec(turn / duration)}});
  }
  commands.push_back({{"event", "finish"}});
  return {{"format", "sensei-input-script"},
          {"version", 1},
          {"description", description},
          {"commands", commands}};
}

MarginPlanningModel::MarginPlanningModel(const engine::DeformationCost& cost, double margin,
                                         const std::string& run, const std::string& option)
    : cost_(cost) {
  const engine::Scene& scene = cost.model().scene();
  margin_ = margin < 0 ? scene.voxel_size : margin;
  if (!std::isfinite(margin_)) throw OptionError(run, option, "expected metres");
  if (margin_ > 0) {
    if (std::get_if<engine::CylinderProbe>(&scene.probe) == nullptr) {
      margin_ = 0;  // planar probes: no margin
    } else {
      thick_scene_ = std::make_unique<engine::Scene>(scene);
      std::get<engine::CylinderProbe>(thick_scene_->probe).radius += margin_;
      thick_model_ = std::make_unique<engine::VoxelModel>(*thick_scene_);
      thick_cost_ = std::make_unique<engine::DeformationCost>(*thick_model_);
    }
  }
  planning_ = std::make_unique<planning::PlanningModel>(this->cost());
}

OracleExpert::OracleExpert(const engine::DeformationCost& cost, OracleSettings settings)
    : cost_(cost),
      settings_(settings),
      planning_(cost, settings.margin, "active", "oracle_margin") {
  const engine::Scene& scene = cost.model().scene();
  const auto truth = engine::ground_truth_sensitivities(scene);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (!truth[i]) {
      throw InputError(scene.source_file, "objects." + scene.objects[i].name + ".sensitivity",
                       "the oracle expert plans under the scene's ground truth, and this object "
                       "has none");
    }
    truth_.push_back(*truth[i]);
  }
  // The commands check their flags first; these guard the settings of any other caller.
  if (!(settings_.time_limit > 0) || !std::isfinite(settings_.time_limit)) {
    throw std::invalid_argument("oracle expert: time_limit must be a number of seconds > 0");
  }
  if (settings_.restarts < 1) {
    throw std::invalid_argument("oracle expert: restarts must be at least 1");
  }
  if (!(settings_.plateau_relative >= 0 && settings_.plateau_relative < 1)) {
    throw std::invalid_argument("oracle expert: plateau_relative must be in [0, 1)");
  }
  if (!(settings_.noise >= 0) || !std::isfinite(settings_.noise)) {
    throw std::invalid_argument("oracle expert: noise must be a number >= 0");
  }
}

std::vector<double> OracleExpert::planning_sensitivities(int question) const {
  std::vector<double> s = truth_;
  if (settings_.noise <= 0) return s;
  // learning::standard_normal draws its two uniforms in sequence from the raw 64-bit output, so
  // the noise is the same on every platform and compiler.
  std::mt19937_64 rng(question_seed(settings_.seed ^ 0x6f7261636c65ULL, question));
  for (double& v : s) v *= std::exp(settings_.noise * learning::standard_normal(rng));
  return s;
}

OraclePlan OracleExpert::plan_task(const engine::DemonstrationTask& task, int question) const {
  planning::PlanSettings plan_settings;
  plan_settings.time_limit = settings_.time_limit;
  plan_settings.max_iterations = settings_.max_iterations;
  plan_settings.plateau_iterations = settings_.plateau_iterations;
  plan_settings.plateau_relative = settings_.plateau_relative;
  plan_settings.refine_iterations = settings_.refine_iterations;
  plan_settings.length_weight = settings_.length_weight;
  OraclePlan result;
  result.sensitivities = planning_sensitivities(question);
  const std::vector<double>& s = result.sensitivities;
  // Independent converged plans; the cheapest under the sensitivities planned with is the answer.
  planning::PlanResult& plan = result.plan;
  json& attempts = result.attempts;
  const std::uint64_t first_seed = question_seed(settings_.seed, question);
  for (int r = 0; r < settings_.restarts; ++r) {
    plan_settings.seed =
        static_cast<std::uint32_t>(r == 0 ? first_seed : question_seed(first_seed, r + 1));
    planning::PlanResult attempt = planning::plan(planning_.planning(), task, s, plan_settings);
    attempts.push_back(
        {{"seed", plan_settings.seed},
         {"status", planning::to_string(attempt.status)},
         {"iterations", attempt.iterations},
         {"converged", attempt.converged},
         {"seconds", attempt.time},
         {"cost",
          attempt.status == planning::PlanStatus::kSolved ? json(attempt.cost) : json(nullptr)}});
    const bool better = attempt.status == planning::PlanStatus::kSolved &&
                        (plan.status != planning::PlanStatus::kSolved || attempt.cost < plan.cost);
    if (r == 0 || better) plan = std::move(attempt);
  }
  if (plan.status != planning::PlanStatus::kSolved) {
    throw InputError(task.name, "",
                     std::string("the oracle found no plan (") + planning::to_string(plan.status) +
                         (plan.failure.empty() ? "" : ": " + plan.failure) + ") after " +
                         std::to_string(plan.iterations) +
                         " iterations; give it more with --plan-iterations or --plan-time");
  }
  return result;
}

ExpertResult OracleExpert::demonstrate(const engine::DemonstrationTask& task,
                                       const std::string& out, const std::string& work_dir,
                                       int question) {
  const engine::Scene& scene = cost_.model().scene();
  const OraclePlan planned_task = plan_task(task, question);
  const planning::PlanResult& plan = planned_task.plan;
  const std::vector<double>& s = planned_task.sensitivities;
  const json& attempts = planned_task.attempts;
  const std::string stem = std::filesystem::path(out).stem().string();
  const std::string plan_file = (std::filesystem::path(work_dir) / (stem + ".plan.csv")).string();
  const std::string script_file =
      (std::filesystem::path(work_dir) / (stem + ".input.json")).string();
  engine::write_file_atomically(plan_file, engine::format_path(plan.path));
  std::ostringstream description;
  description << "oracle plan of task " << task.name << " (question " << question << ", seed "
              << plan.seed << ", " << plan.iterations << " RRT* iterations)";
  const json script = path_to_input_script(scene, plan.path.poses, description.str());
  engine::write_file_atomically(script_file, script.dump(2) + "\n");

  ScriptDevice device(script_file);
  ExpertResult result;
  result.demo_file = out;
  result.demo = record_demonstration(scene, task, device, out, true,
                                     std::max(120.0, device.duration() + 10.0));
  const engine::Pose last = result.demo.steps.empty() ? task.start : result.demo.steps.back().pose;
  result.distance_to_target = engine::distance_to_target(scene, task, last);
  const int blocked = blocked_steps(scene, task, result.demo);
  if (!result.demo.reached) {
    std::ostringstream note;
    note << "stopped short: the tip ended " << result.distance_to_target
         << " m from the target (tolerance " << task.tolerance << " m)";
    if (blocked > 0) note << "; the funnel's planes cut " << blocked << " steps short";
    result.notes.push_back(note.str());
  } else if (blocked > 0) {
    result.notes.push_back("the funnel's planes cut " + std::to_string(blocked) +
                           " steps short, but the tip reached the target");
  }
  json planned = json::object();
  json used = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    planned[scene.objects[i].name] = plan.features[i];
    used[scene.objects[i].name] = s[i];
  }
  result.details = {{"plan_file", plan_file},
                    {"input_script", script_file},
                    {"plan_status", planning::to_string(plan.status)},
                    {"plan_seed", plan.seed},
                    {"plan_iterations", plan.iterations},
                    {"plan_converged", plan.converged},
                    {"plan_attempts", attempts},
                    {"plan_seconds", plan.time},
                    {"plan_cost", plan.cost},
                    {"plan_poses", plan.path.poses.size()},
                    {"planned_features", planned},
                    {"planning_sensitivities", used},
                    {"blocked_steps", blocked},
                    {"planning_margin", planning_.margin()}};
  return result;
}

bool is_answer(const Demonstration& demo, bool accept_short) {
  const bool scripted = demo.device.rfind("script:", 0) == 0;
  return demo.complete && demo.status == capture::TakeStatus::kFinished &&
         (demo.reached || demo.confirmed_short || accept_short || scripted);
}

}  // namespace sensei::app::method
