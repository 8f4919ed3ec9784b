#include "sensei/app/render_options.hpp"

#include <cstdio>
#include <stdexcept>

#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/png.hpp"

namespace sensei::app {

cv::Size parse_frame_size(const std::string& text, const std::string& flag) {
  // Digits only (no sign, no overflow: sscanf's %d would wrap 4294967312 to 16).
  auto side = [](const std::string& digits) {
    if (digits.empty() || digits.size() > 5 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      return -1;
    return std::stoi(digits);
  };
  const std::size_t x = text.find('x');
  const int w = x == std::string::npos ? -1 : side(text.substr(0, x));
  const int h = x == std::string::npos ? -1 : side(text.substr(x + 1));
  if (w < 16 || h < 16 || w > 4096 || h > 4096) {
    throw engine::InputError(flag, "",
                             "expected WxH with 16..4096 pixels per side, got \"" + text + "\"");
  }
  return {w, h};
}

void write_png(const std::string& file, const cv::Mat& image) {
  std::string bytes;
  try {
    bytes = engine::encode_png(image);
  } catch (const std::exception& e) {
    throw std::runtime_error(file + ": PNG encoding failed (" + e.what() + ")");
  }
  engine::write_file_atomically(file, bytes);
}

void print_video_note(const engine::VideoRecorder& recorder) {
  if (!recorder.note().empty()) std::fprintf(stderr, "sensei: note: %s\n", recorder.note().c_str());
}

}  // namespace sensei::app
