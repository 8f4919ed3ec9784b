#include "sensei/app/pipeline/preference_picture.hpp"

#include <graphviz/gvc.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "sensei/engine/path.hpp"

namespace sensei::app::pipeline {
namespace {

namespace fs = std::filesystem;

// Graphviz keeps global state (its error level and plugin tables): one layout at a time.
std::mutex graphviz_mutex;

// One Graphviz context for the life of the process, made on first use (under graphviz_mutex)
// and never freed: Graphviz's pango plugin caches font data across contexts and reads it after
// gvFreeContext, so a process that drew twice with a fresh context each time read freed memory
// (AddressSanitizer, in an active run drawing its preference graph after every trial).
GVC_t* process_context() {
  static GVC_t* const context = gvContext();
  return context;
}

struct GraphDeleter {
  void operator()(Agraph_t* graph) const { agclose(graph); }
};

// Renders the laid-out `graph` as `format` into `file` via `file`.tmp and a rename.
void render_to(GVC_t* context, Agraph_t* graph, const char* format, const std::string& file) {
  const std::string folder = engine::private_folder_beside(file);
  const std::string tmp = folder + "/picture." + format;
  if (gvRenderFilename(context, graph, format, tmp.c_str()) != 0 || !fs::exists(tmp)) {
    std::error_code ignored;
    fs::remove_all(folder, ignored);
    throw std::runtime_error(file + ": Graphviz could not write the " + format + " picture");
  }
  engine::move_into_place(tmp, file);
}

}  // namespace

void render_dot(const std::string& dot, const std::string& png, const std::string& svg) {
  const std::lock_guard<std::mutex> lock(graphviz_mutex);
  agseterr(AGMAX);  // errors are reported by the exceptions below, not on stderr
  GVC_t* const context = process_context();
  if (context == nullptr) throw std::runtime_error(png + ": Graphviz could not start (gvContext)");
  std::unique_ptr<Agraph_t, GraphDeleter> graph(agmemread(dot.c_str()));
  if (!graph) throw std::runtime_error(png + ": Graphviz could not read the DOT text");
  if (gvLayout(context, graph.get(), "dot") != 0) {
    throw std::runtime_error(png + ": Graphviz could not lay out the graph");
  }
  try {
    render_to(context, graph.get(), "png", png);
    render_to(context, graph.get(), "svg", svg);
  } catch (...) {
    gvFreeLayout(context, graph.get());
    throw;
  }
  gvFreeLayout(context, graph.get());
}

}  // namespace sensei::app::pipeline
