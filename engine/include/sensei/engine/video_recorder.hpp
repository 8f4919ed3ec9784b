#pragma once
/// \file
/// \brief MP4 writing (H.264 by default) and reading back a video's frame count and size.
///
/// The encoder is OpenCV's video module (and FFmpeg under it), about 240 shared libraries. They
/// are loaded on first use from Sensei's video module (`libsensei_video.so`), not when a program
/// starts: a command that writes no video does not pay for loading them (about 0.15 s of CPU a
/// process).

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace sensei::engine {

/// The encoder of an MP4 written by VideoRecorder.
enum class VideoCodec {
  kH264,        ///< H.264 (fourcc avc1, FFmpeg's libx264): plays in browsers and common players
  kMpeg4Part2,  ///< MPEG-4 Part 2 (fourcc mp4v, OpenCV's own): the fallback, few players take it
};

/// "H.264" or "MPEG-4 Part 2 (mp4v)".
const char* codec_name(VideoCodec codec);

/// \brief What a decoder reads from a video file.
struct VideoFileInfo {
  bool opened = false;  ///< false: no decoder opens the file (the other fields are 0 and empty)
  int frames = 0;       ///< frames decoded, reading to the end
  int width = 0;        ///< frame width, pixels
  int height = 0;       ///< frame height, pixels
  std::string fourcc;   ///< the codec's four characters as the container names them, e.g. "avc1"
};

/// Decodes `file` to its end. Throws std::runtime_error when the video module cannot be loaded.
VideoFileInfo read_video_info(const std::string& file);

namespace video_module {
class Writer;  // the module's encoder (engine/src/video_module.hpp)
}

/// \brief Writes frames to an MP4 file (OpenCV VideoWriter, H.264 by default): into a temporary
/// file that finish() renames, so an interrupted run leaves no half-written video.
class VideoRecorder {
 public:
  /// Opens `file` (written into a private folder beside it and moved into place by finish(), never
  /// through a symbolic link: check_output_path) with the `preferred`
  /// codec, or with MPEG-4 Part 2 when OpenCV's FFmpeg has no H.264 encoder (then note() says so).
  /// H.264 frames need even sizes: an odd width or height is written one pixel smaller.
  /// Throws std::runtime_error when no codec can write the file or the video module cannot be
  /// loaded.
  VideoRecorder(const std::string& file, double fps, cv::Size size,
                VideoCodec preferred = VideoCodec::kH264);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;
  /// Appends a BGR frame of the size given to the constructor.
  void write(const cv::Mat& frame);
  /// Closes the video, checks that it decodes to every frame written (OpenCV reports no write
  /// errors, so a full disk shows only there) and moves it into place; returns the number of
  /// frames written. Throws std::runtime_error, leaving nothing behind, when it does not.
  int finish();
  /// The codec the file is being written with.
  VideoCodec codec() const { return codec_; }
  /// One line when the preferred codec was unavailable and another was used; empty otherwise.
  const std::string& note() const { return note_; }

 private:
  std::string file_, temporary_;
  std::unique_ptr<video_module::Writer> writer_;
  cv::Size size_;
  VideoCodec codec_ = VideoCodec::kH264;
  std::string note_;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace sensei::engine
