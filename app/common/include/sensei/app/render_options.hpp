#pragma once
/// \file
/// \brief Frame sizes and PNG files for pictures and videos.

#include <opencv2/core.hpp>
#include <string>

#include "sensei/engine/video_recorder.hpp"

namespace sensei::app {

/// Parses "WxH" (each 16..4096); throws InputError(flag, "", ...) otherwise, `flag` being the flag
/// or option the text came from.
cv::Size parse_frame_size(const std::string& text, const std::string& flag);

/// Writes `image` as PNG through a temporary file and a rename (never half-written). Throws
/// std::runtime_error on failure.
void write_png(const std::string& file, const cv::Mat& image);

/// Prints the recorder's note to stderr as one line ("sensei: note: ...") when it fell back to
/// another codec than H.264; prints nothing otherwise.
void print_video_note(const engine::VideoRecorder& recorder);

}  // namespace sensei::app
