#pragma once
/// \file
/// \brief PNG encoding and decoding of 8-bit images, through libpng.

#include <opencv2/core.hpp>
#include <string>

namespace sensei::engine {

/// The PNG file of an 8-bit image with 1 (grey), 3 (BGR) or 4 (BGRA) channels, as bytes. Written
/// as OpenCV's encoder writes it by default (the Sub filter, zlib's fastest level and its RLE
/// strategy), so the bytes equal those of cv::imencode(".png", image). Throws
/// std::invalid_argument for an empty image or another depth or channel count, and
/// std::runtime_error when libpng fails.
std::string encode_png(const cv::Mat& image);

/// Reads a PNG file as an 8-bit BGR image (grey, palette and alpha converted; 16-bit samples
/// reduced to 8). Throws InputError naming `file` when it cannot be read or is not a PNG.
cv::Mat read_png(const std::string& file);

}  // namespace sensei::engine
