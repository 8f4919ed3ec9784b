// Offscreen render rate of cube6 at 640x480, readback included.
// Run through `./run.sh bench`, which pins it to one core and writes JSON.
#include <benchmark/benchmark.h>

#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"

namespace {

using namespace sensei::engine;

void BM_Render_Cube6_640x480(benchmark::State& state) {
  const Scene scene = load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  OffscreenRenderer renderer(640, 480);
  std::vector<RenderMesh> meshes = scene_meshes(scene);
  meshes.push_back(probe_mesh(scene, scene.start));
  const Camera camera = make_camera(scene, "iso");
  for (auto _ : state) {
    cv::Mat frame = renderer.render(meshes, camera);
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(renderer.gl_renderer());
}

BENCHMARK(BM_Render_Cube6_640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
