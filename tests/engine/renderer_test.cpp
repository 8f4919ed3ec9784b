#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sensei/engine/error.hpp"
#include "sensei/engine/png.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/video_recorder.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::unsetenv("DISPLAY"); }  // rendering needs no display
  RendererTest() : scene_(load_scene(testing::bundled("scenes/cube6.json"))) {}

  cv::Vec3b pixel_at(const cv::Mat& frame, const Camera& camera, const Eigen::Vector3d& p) const {
    Eigen::Vector2d px;
    EXPECT_TRUE(camera.project(p, frame.cols, frame.rows, &px));
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    EXPECT_TRUE(x >= 0 && y >= 0 && x < frame.cols && y < frame.rows) << px.transpose();
    return frame.at<cv::Vec3b>(std::clamp(y, 0, frame.rows - 1), std::clamp(x, 0, frame.cols - 1));
  }
  Scene scene_;
};

// The dominant channels of a BGR pixel.
bool bluish(const cv::Vec3b& p) {
  return p[0] > p[1] + 30 && p[0] > p[2] + 30;
}
bool greenish(const cv::Vec3b& p) {
  return p[1] > p[0] + 30 && p[1] > p[2] + 30;
}
bool yellowish(const cv::Vec3b& p) {
  return p[2] > p[0] + 60 && p[1] > p[0] + 60;
}
bool reddish(const cv::Vec3b& p) {
  return p[2] > p[0] + 60 && p[2] > p[1] + 60;
}
bool magentaish(const cv::Vec3b& p) {
  return p[2] > p[1] + 60 && p[0] > p[1] + 60;
}

TEST_F(RendererTest, Cube6ShowsEachClassColourWhereItsFacesProject) {
  OffscreenRenderer renderer(640, 480);
  const Camera camera = make_camera(scene_, "iso");
  const cv::Mat frame = renderer.render(scene_meshes(scene_), camera);
  ASSERT_EQ(frame.cols, 640);
  ASSERT_EQ(frame.rows, 480);
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);  // not blank
  // The iso camera looks from (+x, +y, +z): L1, M1 and H1 face it (seed Fig. 2's colours).
  EXPECT_TRUE(bluish(pixel_at(frame, camera, {0.61, 0.0, 0.0})));
  EXPECT_TRUE(greenish(pixel_at(frame, camera, {0.0, 0.61, 0.0})));
  EXPECT_TRUE(yellowish(pixel_at(frame, camera, {0.0, 0.0, 0.61})));
}

TEST_F(RendererTest, ProbeAndTargetAreWhereTheirPosesSay) {
  OffscreenRenderer renderer(640, 480);
  const Camera camera = make_camera(scene_, "iso");
  const Pose probe = pose_from_axis({0.9, 0.2, 0.3}, {0, 0, 1});  // between the camera and L1
  const Eigen::Vector3d target(0.3, 0.9, -0.3);                   // between the camera and M1
  std::vector<RenderMesh> meshes = scene_meshes(scene_);
  meshes.push_back(probe_mesh(scene_, probe));
  meshes.push_back(marker_mesh(target, 0.03, kTargetColor));
  const cv::Mat frame = renderer.render(meshes, camera);
  EXPECT_TRUE(reddish(pixel_at(frame, camera, probe.position)));
  EXPECT_TRUE(magentaish(pixel_at(frame, camera, target)));
  // Elsewhere on that line of sight there is no probe: the same pixel without it is not red.
  const cv::Mat without = renderer.render(scene_meshes(scene_), camera);
  EXPECT_FALSE(reddish(pixel_at(without, camera, probe.position)));
}

TEST_F(RendererTest, SameSceneAndCameraGiveIdenticalPngs) {
  std::string a;
  {
    OffscreenRenderer renderer(320, 240);
    a = encode_png(renderer.render(scene_meshes(scene_), make_camera(scene_, "front")));
  }
  OffscreenRenderer other(320, 240);
  EXPECT_EQ(a, encode_png(other.render(scene_meshes(scene_), make_camera(scene_, "front"))));
}

// Sensei's pictures keep the bytes OpenCV's encoder gave them, and read back as written.
TEST_F(RendererTest, PngsAreOpenCvsBytesAndReadBackAsWritten) {
  OffscreenRenderer renderer(321, 239);  // odd sizes: rows not a multiple of 4 bytes
  const cv::Mat frame = renderer.render(scene_meshes(scene_), make_camera(scene_, "iso"));
  cv::Mat noise(37, 53, CV_8UC4), grey;
  cv::randu(noise, 0, 256);
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  for (const cv::Mat& image : {frame, noise, grey, cv::Mat(frame, cv::Rect(10, 20, 100, 50))}) {
    std::vector<unsigned char> expected;
    ASSERT_TRUE(cv::imencode(".png", image, expected));
    EXPECT_EQ(encode_png(image), std::string(expected.begin(), expected.end()))
        << image.cols << "x" << image.rows << "x" << image.channels();
  }
  const std::string file = testing::temp_dir() + "/frame.png";
  std::ofstream(file, std::ios::binary) << encode_png(frame);
  const cv::Mat back = read_png(file);
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(frame, back, cv::NORM_INF), 0.0);
  EXPECT_THROW(encode_png(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_32FC3)), std::invalid_argument);
  std::ofstream(file, std::ios::binary) << "not a PNG";
  try {
    read_png(file);
    ADD_FAILURE() << "read a non-PNG";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST_F(RendererTest, TranslucentPlanesAndHudChangeTheFrame) {
  OffscreenRenderer renderer(320, 240);
  const Camera camera = make_camera(scene_, "iso");
  std::vector<RenderMesh> meshes = scene_meshes(scene_);
  const cv::Mat plain = renderer.render(meshes, camera);
  meshes.push_back(
      plane_mesh({{0.7, 0.7, 0}, Eigen::Vector3d(-1, -1, 0).normalized()}, 0.4, kPlaneColor));
  cv::Mat with_plane = renderer.render(meshes, camera);
  EXPECT_GT(cv::norm(plain, with_plane, cv::NORM_L1), 0.0);
  cv::Mat with_hud = with_plane.clone();
  draw_hud(with_hud, {"t = 1.00 s"}, {{"L1", 0.5, 1.0, {0.2f, 0.4f, 0.9f}}});
  EXPECT_GT(cv::norm(with_plane, with_hud, cv::NORM_L1), 0.0);
}

// The fourcc a decoder reports for `file`, e.g. "avc1"; empty when it does not open.
std::string decoded_fourcc(const std::string& file, int* frames) {
  const VideoFileInfo info = read_video_info(file);
  *frames = info.frames;
  return info.opened ? info.fourcc : "";
}

TEST_F(RendererTest, AnMp4OfNFramesDecodesToNFramesOfH264) {
  OffscreenRenderer renderer(320, 240);
  const std::string file = testing::temp_dir() + "/frames.mp4";
  {
    VideoRecorder video(file, 30.0, cv::Size(320, 240));
    // Debian's OpenCV writes H.264 through FFmpeg's libx264 (installed with it).
    EXPECT_EQ(video.codec(), VideoCodec::kH264) << video.note();
    EXPECT_TRUE(video.note().empty());
    for (int i = 0; i < 12; ++i) {
      const Camera camera = make_camera(scene_, i % 2 ? "iso" : "front");
      video.write(renderer.render(scene_meshes(scene_), camera));
    }
    EXPECT_EQ(video.finish(), 12);
  }
  int frames = 0;
  EXPECT_EQ(decoded_fourcc(file, &frames), "avc1");
  EXPECT_EQ(frames, 12);
}

TEST_F(RendererTest, OddFrameSizesAndTheMpeg4FallbackDecodeToo) {
  const std::string h264 = testing::temp_dir() + "/odd.mp4",
                    mp4v = testing::temp_dir() + "/fallback.mp4";
  {
    VideoRecorder video(h264, 30.0, cv::Size(65, 47));  // H.264 needs even sizes: 64x46
    VideoRecorder fallback(mp4v, 30.0, cv::Size(64, 48), VideoCodec::kMpeg4Part2);
    EXPECT_EQ(fallback.codec(), VideoCodec::kMpeg4Part2);
    for (int i = 0; i < 5; ++i) {
      video.write(cv::Mat(47, 65, CV_8UC3, cv::Scalar(40 * i, 100, 200)));
      fallback.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 * i, 100, 200)));
    }
    EXPECT_EQ(video.finish(), 5);
    EXPECT_EQ(fallback.finish(), 5);
  }
  int frames = 0;
  EXPECT_EQ(decoded_fourcc(h264, &frames), "avc1");
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(decoded_fourcc(mp4v, &frames), "mp4v");
  EXPECT_EQ(frames, 5);
  EXPECT_STREQ(codec_name(VideoCodec::kH264), "H.264");
}

TEST_F(RendererTest, AnUnfinishedVideoLeavesNoFile) {
  const std::string file = testing::temp_dir() + "/abandoned.mp4";
  {
    VideoRecorder video(file, 30.0, cv::Size(64, 64));
    video.write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  }
  EXPECT_FALSE(std::ifstream(file).good());
  EXPECT_FALSE(std::ifstream(file + ".partial.mp4").good());
}

TEST(Renderer, MissingOsmesaIsAClearError) {
  ::setenv("SENSEI_OSMESA_LIBRARY", "/nonexistent/libOSMesa.so.8", 1);
  try {
    OffscreenRenderer renderer(64, 64);
    ::unsetenv("SENSEI_OSMESA_LIBRARY");
    FAIL();
  } catch (const RenderError& e) {
    ::unsetenv("SENSEI_OSMESA_LIBRARY");
    EXPECT_NE(std::string(e.what()).find("libosmesa6"), std::string::npos) << e.what();
  }
}

TEST(Renderer, BadSizesAndCamerasAreRejected) {
  EXPECT_THROW(OffscreenRenderer(8, 8), RenderError);
  const Scene scene = load_scene(testing::bundled("scenes/planar5.json"));
  EXPECT_EQ(default_camera(scene), "top");
  EXPECT_THROW(make_camera(scene, "nowhere"), InputError);
  EXPECT_THROW(make_camera(scene, "1,1,1:1,1,1"), InputError);
  EXPECT_NO_THROW(make_camera(scene, "0,0,3:0.6,0.4,0"));
}

TEST(Renderer, EarClippingCoversThePolygon) {
  const std::vector<Eigen::Vector2d> l_shape = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  const auto triangles = triangulate_polygon(l_shape);
  ASSERT_EQ(triangles.size(), 4u);
  double area = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector2d a = l_shape[t[0]], b = l_shape[t[1]], c = l_shape[t[2]];
    area += 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  }
  EXPECT_NEAR(area, 5.0, 1e-12);
}

}  // namespace
}  // namespace sensei::engine
