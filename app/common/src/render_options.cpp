#include "sensei/app/render_options.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"

namespace sensei::app {

cv::Size parse_frame_size(const std::string& text, const std::string& flag) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 4096 ||
      h > 4096) {
    throw engine::InputError(flag, "",
                             "expected WxH with 16..4096 pixels per side, got \"" + text + "\"");
  }
  return {w, h};
}

void write_png(const std::string& file, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error(file + ": PNG encoding failed");
  engine::write_file_atomically(file, std::string(bytes.begin(), bytes.end()));
}

void print_video_note(const engine::VideoRecorder& recorder) {
  if (!recorder.note().empty()) std::fprintf(stderr, "sensei: note: %s\n", recorder.note().c_str());
}

}  // namespace sensei::app
