#pragma once
// The interface between the engine and its video module, libsensei_video.so (video_module.cpp,
// a shared library of its own that links OpenCV's video module): VideoRecorder loads it with
// dlopen on first use. Both sides are built from this header by the same build, so C++ types
// cross it; kVersion guards against a module left over from another build.

#include <opencv2/core.hpp>
#include <string>

namespace sensei::engine::video_module {

/// Bumped whenever this interface changes.
constexpr int kVersion = 1;

/// The file name the engine loads.
constexpr const char* kFileName = "libsensei_video.so";

/// An encoder: cv::VideoWriter behind a virtual interface (the module defines it).
class Writer {
 public:
  virtual ~Writer() = default;
  /// cv::VideoWriter::open(file, api, fourcc, fps, size); `ffmpeg` picks cv::CAP_FFMPEG as the
  /// API, else OpenCV chooses (cv::CAP_ANY). True when it opened.
  virtual bool open(const std::string& file, bool ffmpeg, const char fourcc[4], double fps,
                    cv::Size size) = 0;
  /// cv::VideoWriter::write.
  virtual void write(const cv::Mat& frame) = 0;
  /// cv::VideoWriter::release: closes the file.
  virtual void release() = 0;
};

/// What the module exports (extern "C", so dlsym finds them by these names).
using VersionFunction = int (*)();
using NewWriterFunction = Writer* (*)();
using InfoFunction = bool (*)(const char* file, int* frames, int* width, int* height,
                              char fourcc[4]);
constexpr const char* kVersionSymbol = "sensei_video_module_version";
constexpr const char* kNewWriterSymbol = "sensei_video_new_writer";
constexpr const char* kInfoSymbol = "sensei_video_file_info";

}  // namespace sensei::engine::video_module
