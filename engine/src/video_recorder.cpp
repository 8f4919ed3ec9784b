#include "sensei/engine/video_recorder.hpp"

#include <dlfcn.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "sensei/engine/path.hpp"
#include "video_module.hpp"

namespace sensei::engine {
namespace {

namespace fs = std::filesystem;

struct LoadedVideoModule {
  video_module::NewWriterFunction new_writer = nullptr;
  video_module::InfoFunction file_info = nullptr;
};

// Where the module may be: beside an installed binary (<prefix>/bin/sensei finds
// <prefix>/<libdir>/sensei/libsensei_video.so), else where this build wrote it.
std::vector<std::string> module_candidates() {
  std::vector<std::string> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / ".." / SENSEI_INSTALL_VIDEO_MODULE_RELATIVE;
    if (fs::is_regular_file(installed, ec)) candidates.push_back(installed.string());
  }
  candidates.push_back(SENSEI_BUILD_VIDEO_MODULE);
  return candidates;
}

LoadedVideoModule load_video_module() {
  std::string tried;
  for (const std::string& file : module_candidates()) {
    void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (library == nullptr) {
      const char* why = dlerror();
      tried += (tried.empty() ? "" : "; ") + (why != nullptr ? std::string(why) : file);
      continue;
    }
    auto version = reinterpret_cast<video_module::VersionFunction>(
        dlsym(library, video_module::kVersionSymbol));
    LoadedVideoModule m;
    m.new_writer = reinterpret_cast<video_module::NewWriterFunction>(
        dlsym(library, video_module::kNewWriterSymbol));
    m.file_info =
        reinterpret_cast<video_module::InfoFunction>(dlsym(library, video_module::kInfoSymbol));
    if (version == nullptr || m.new_writer == nullptr || m.file_info == nullptr ||
        version() != video_module::kVersion) {
      tried += (tried.empty() ? "" : "; ") + file + ": not this build's video module";
      dlclose(library);
      continue;
    }
    return m;  // never closed: writers it made live in it
  }
  throw std::runtime_error(std::string("cannot load Sensei's video module ") +
                           video_module::kFileName + " (" + tried + ")");
}

// Loaded once, on first use; a failed load is retried by the next caller.
const LoadedVideoModule& video_module_functions() {
  static std::mutex mutex;
  static LoadedVideoModule loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.new_writer == nullptr) loaded = load_video_module();
  return loaded;
}

const char* fourcc_of(VideoCodec codec) {
  return codec == VideoCodec::kH264 ? "avc1" : "mp4v";
}

void remove_private_folder(const std::string& temporary) {
  std::error_code ignored;
  fs::remove_all(fs::path(temporary).parent_path(), ignored);
}

}  // namespace

const char* codec_name(VideoCodec codec) {
  return codec == VideoCodec::kH264 ? "H.264" : "MPEG-4 Part 2 (mp4v)";
}

VideoFileInfo read_video_info(const std::string& file) {
  VideoFileInfo info;
  char fourcc[4] = {0, 0, 0, 0};
  info.opened = video_module_functions().file_info(file.c_str(), &info.frames, &info.width,
                                                   &info.height, fourcc);
  if (info.opened) info.fourcc.assign(fourcc, 4);
  return info;
}

VideoRecorder::VideoRecorder(const std::string& file, double fps, cv::Size size,
                             VideoCodec preferred)
    : file_(file), size_(size), codec_(preferred) {
  check_output_path(file);
  writer_.reset(video_module_functions().new_writer());
  // OpenCV writes by name: into a private folder beside the file, moved into place by finish().
  temporary_ = private_folder_beside(file) + "/video.mp4";
  // H.264 in 4:2:0 needs even sizes.
  const cv::Size even(size.width & ~1, size.height & ~1);
  if (preferred == VideoCodec::kH264 &&
      writer_->open(temporary_, true, fourcc_of(VideoCodec::kH264), fps, even)) {
    size_ = even;
    return;
  }
  if (preferred == VideoCodec::kH264) {
    note_ = file +
            ": no H.264 encoder in OpenCV's FFmpeg, written as MPEG-4 Part 2 (mp4v), "
            "which browsers do not play";
    std::remove(temporary_.c_str());
  }
  codec_ = VideoCodec::kMpeg4Part2;
  size_ = size;
  if (!writer_->open(temporary_, false, fourcc_of(codec_), fps, size)) {
    remove_private_folder(temporary_);
    throw std::runtime_error(file + ": cannot open the video for writing (OpenCV, " +
                             std::string(codec_name(codec_)) + ")");
  }
}

VideoRecorder::~VideoRecorder() {
  if (!finished_) {
    writer_->release();
    remove_private_folder(temporary_);
  }
}

void VideoRecorder::write(const cv::Mat& frame) {
  if (frame.cols == size_.width && frame.rows == size_.height) {
    writer_->write(frame);
  } else {
    writer_->write(frame(cv::Rect(0, 0, size_.width, size_.height)));  // an odd size, cut to even
  }
  ++frames_;
}

int VideoRecorder::finish() {
  writer_->release();
  finished_ = true;  // from here on, move_into_place cleans up
  // OpenCV reports no write errors: a full disk leaves an MP4 without its index. Count the frames
  // it decodes to before it replaces anything.
  const int decoded = read_video_info(temporary_).frames;
  if (decoded < frames_) {
    remove_private_folder(temporary_);
    throw std::runtime_error(file_ + ": the video was not written completely (" +
                             std::to_string(decoded) + " of " + std::to_string(frames_) +
                             " frames decode; is the disk full?)");
  }
  move_into_place(temporary_, file_);
  return frames_;
}

}  // namespace sensei::engine
