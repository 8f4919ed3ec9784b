// The action view (engine/action_view.hpp) on a closed box of the test's own: where it looks
// from, what its cutaway hides, the displacement colours and the trail.

#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgproc.hpp>

#include "sensei/engine/action_view.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

class ActionViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::unsetenv("DISPLAY"); }
  // A 0.5 m hollow box (10 cm faces, 2 mm seams): XP's outer face is at x = 0.35.
  ActionViewTest()
      : scene_(testing::load_scene_json(
            testing::closed_box_json(
                {0.25, 0.25, 0.25}, 0.1, 0.002,
                {{"A", 0.1}, {"A", 0.1}, {"B", 0.5}, {"B", 0.5}, {"C", 1.0}, {"C", 1.0}}),
            "action-box.json")) {}
  // The probe along -x with its tip at x = `tip_x`, y = z = 0.
  Pose probe_at(double tip_x) const {
    const double half = 0.5 * std::get<CylinderProbe>(scene_.probe).length;
    return pose_from_axis({tip_x + half, 0, 0}, {-1, 0, 0});
  }
  Scene scene_;
};

TEST_F(ActionViewTest, LooksAtTheTipAndTargetFromTheCutAwaySide) {
  const Pose probe = probe_at(0.3);  // 5 cm into XP
  const Eigen::Vector3d target(0.0, 0.0, 0.0), tip = probe_tip(scene_, probe);
  const ActionView view = action_view(scene_, probe, target);
  Eigen::Vector2d px;
  for (const Eigen::Vector3d& p : {tip, target}) {
    ASSERT_TRUE(view.camera.project(p, 640, 480, &px));
    EXPECT_TRUE(px.x() > 0 && px.x() < 640 && px.y() > 0 && px.y() < 480) << px.transpose();
  }
  const Eigen::Vector3f n = view.cut.head<3>();
  auto side = [&](const Eigen::Vector3d& p) { return n.dot(p.cast<float>()) + view.cut[3]; };
  EXPECT_NEAR(side(tip), 0.0f, 1e-5f);                               // through the tip
  EXPECT_NEAR(side(tip + Eigen::Vector3d(0.2, 0, 0)), 0.0f, 1e-5f);  // and along the axis
  EXPECT_LT(side(view.camera.eye), 0.0f);  // the camera's side is cut away
  // The probe's axis points up the image: the tail projects below the tip.
  Eigen::Vector2d tail;
  ASSERT_TRUE(view.camera.project(tip + Eigen::Vector3d(0.1, 0, 0), 640, 480, &tail));
  ASSERT_TRUE(view.camera.project(tip, 640, 480, &px));
  EXPECT_GT(tail.y(), px.y());
}

TEST_F(ActionViewTest, ClosesInAsTheTipNearsTheTarget) {
  const Eigen::Vector3d target(-0.2, 0.0, 0.0);
  const double far = (action_view(scene_, probe_at(0.6), target).camera.eye - target).norm();
  const double near = (action_view(scene_, probe_at(-0.15), target).camera.eye - target).norm();
  EXPECT_LT(near, 0.8 * far);
}

TEST_F(ActionViewTest, TheCutawayShowsTheProbeInsideTheMaterial) {
  const Pose probe = probe_at(0.3);  // tip 5 cm deep in XP, the shaft inside it from x = 0.35
  const ActionView view = action_view(scene_, probe, {0, 0, 0});
  OffscreenRenderer renderer(320, 240);
  const std::vector<RenderMesh> material = scene_meshes(scene_);
  auto render = [&](bool cut) {
    std::vector<RenderMesh> meshes = material;
    if (cut) {
      for (auto& m : meshes) m.cut = view.cut;
    }
    meshes.push_back(probe_mesh(scene_, probe));
    return renderer.render(meshes, view.camera);
  };
  // A point of the shaft 2 cm behind the tip, inside XP: hidden without the cut, seen with it.
  const Eigen::Vector3d inside = probe_tip(scene_, probe) + Eigen::Vector3d(0.02, 0, 0);
  Eigen::Vector2d px;
  ASSERT_TRUE(view.camera.project(inside, 320, 240, &px));
  auto red_at = [&](const cv::Mat& frame) {
    const cv::Vec3b p = frame.at<cv::Vec3b>(static_cast<int>(px.y()), static_cast<int>(px.x()));
    return p[2] > p[0] + 60 && p[2] > p[1] + 60;
  };
  EXPECT_FALSE(red_at(render(false)));
  EXPECT_TRUE(red_at(render(true)));
}

TEST_F(ActionViewTest, DisplacedTrianglesTurnRedAndRestingOnesKeepTheirColour) {
  const SoftBodySimulation sim(scene_);
  const TetMesh& mesh = sim.rest_mesh(0);
  const Eigen::Vector4f blue(0.1f, 0.2f, 0.9f, 1.0f), none(0, 0, 0, 1);
  const auto resting = displacement_meshes(mesh, mesh.nodes, blue, 0.05, none);
  ASSERT_EQ(resting.size(), 1u);
  EXPECT_EQ(resting[0].triangles.size(), mesh.boundary_faces.size());
  EXPECT_TRUE(resting[0].color.isApprox(blue));
  std::vector<Eigen::Vector3d> moved = mesh.nodes;
  const int node = mesh.boundary_faces.front()[0];
  moved[node] += Eigen::Vector3d(0.1, 0, 0);  // twice the full scale
  const auto dented = displacement_meshes(mesh, moved, blue, 0.05, none);
  ASSERT_EQ(dented.size(), 2u);
  std::size_t triangles = 0;
  for (const auto& m : dented) triangles += m.triangles.size();
  EXPECT_EQ(triangles, mesh.boundary_faces.size());
  EXPECT_GT(dented[1].color[0], 0.8f);  // red
  EXPECT_LT(dented[1].color[2], 0.1f);
}

TEST_F(ActionViewTest, TheTrailIsDrawnWhereItsPointsProject) {
  const ActionView view = action_view(scene_, probe_at(0.3), {0, 0, 0});
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(255, 255, 255));
  const Eigen::Vector3d a = probe_tip(scene_, probe_at(0.45)), b = probe_tip(scene_, probe_at(0.3));
  draw_trail(frame, view.camera, {a, b}, cv::Scalar(0, 0, 0), 3);
  Eigen::Vector2d mid;
  ASSERT_TRUE(view.camera.project(0.5 * (a + b), 320, 240, &mid));
  EXPECT_LT(frame.at<cv::Vec3b>(static_cast<int>(std::lround(mid.y())),
                                static_cast<int>(std::lround(mid.x())))[0],
            100);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey < 128), 10);
}

}  // namespace
}  // namespace sensei::engine

namespace sensei::engine {
namespace {

// The live window's task camera sees the probe come in on the near side, whichever side of the
// box that is, and keeps the entry and the target in the picture.
TEST_F(ActionViewTest, TheTaskCameraLooksFromTheSideTheProbeEnters) {
  for (const double side : {1.0, -1.0}) {
    const Pose start = pose_from_axis({side * 0.9, 0.05, -0.05}, {-side, 0, 0});
    const Eigen::Vector3d target(0.0, 0.05, -0.05);
    const Camera camera = task_camera(scene_, start, target);
    EXPECT_GT(side * (camera.eye.x() - camera.target.x()), 0.0) << "entering from x " << side;
    for (const Eigen::Vector3d& p : {probe_tip(scene_, start), target}) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.project(p, 640, 480, &pixel));
      EXPECT_GT(pixel.x(), 0);
      EXPECT_LT(pixel.x(), 640);
      EXPECT_GT(pixel.y(), 0);
      EXPECT_LT(pixel.y(), 480);
    }
  }
}

}  // namespace
}  // namespace sensei::engine
