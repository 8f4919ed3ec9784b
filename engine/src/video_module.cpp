// libsensei_video.so: OpenCV's video module behind the interface of video_module.hpp, loaded by
// the engine on first use (video_recorder.cpp).
#include "video_module.hpp"

#include <opencv2/videoio.hpp>

namespace {

using sensei::engine::video_module::Writer;

int fourcc_code(const char fourcc[4]) {
  return cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
}

class OpenCvWriter final : public Writer {
 public:
  bool open(const std::string& file, bool ffmpeg, const char fourcc[4], double fps,
            cv::Size size) override {
    return ffmpeg ? writer_.open(file, cv::CAP_FFMPEG, fourcc_code(fourcc), fps, size)
                  : writer_.open(file, fourcc_code(fourcc), fps, size);
  }
  void write(const cv::Mat& frame) override { writer_.write(frame); }
  void release() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

}  // namespace

extern "C" {

__attribute__((visibility("default"))) int sensei_video_module_version() {
  return sensei::engine::video_module::kVersion;
}

__attribute__((visibility("default"))) Writer* sensei_video_new_writer() {
  return new OpenCvWriter();
}

__attribute__((visibility("default"))) bool sensei_video_file_info(const char* file, int* frames,
                                                                   int* width, int* height,
                                                                   char fourcc[4]) {
  cv::VideoCapture capture(file);
  if (!capture.isOpened()) return false;
  *width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  *height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  const int code = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  for (int k = 0; k < 4; ++k) fourcc[k] = static_cast<char>((code >> (8 * k)) & 255);
  *frames = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++*frames;
  return true;
}

}  // extern "C"
