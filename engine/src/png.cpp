#include "sensei/engine/png.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <stdexcept>
#include <vector>

#include "sensei/engine/error.hpp"

namespace sensei::engine {
namespace {

void append_to_string(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}

void flush_nothing(png_structp) {}

// libpng reports errors through longjmp; the message is kept for the exception.
void keep_error(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}

void ignore_warning(png_structp, png_const_charp) {}

}  // namespace

std::string encode_png(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U ||
      (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw std::invalid_argument(
        "encode_png: expected a non-empty 8-bit image of 1, 3 or 4 channels");
  }
  std::string bytes, error;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, keep_error, ignore_warning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("encode_png: libpng could not start");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[y] = const_cast<png_bytep>(image.ptr<png_byte>(y));
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("encode_png: " + error);
  }
  png_set_write_fn(png, &bytes, append_to_string, flush_nothing);
  // OpenCV's defaults (its PNG encoder without parameters).
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  const int type = image.channels() == 1   ? PNG_COLOR_TYPE_GRAY
                   : image.channels() == 3 ? PNG_COLOR_TYPE_RGB
                                           : PNG_COLOR_TYPE_RGBA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), 8, type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_bgr(png);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

cv::Mat read_png(const std::string& file) {
  png_image decoded{};
  decoded.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&decoded, file.c_str()) == 0) {
    const std::string why = decoded.message;
    png_image_free(&decoded);
    throw InputError(file, "", "cannot read as PNG: " + why);
  }
  decoded.format = PNG_FORMAT_BGR;
  cv::Mat image(static_cast<int>(decoded.height), static_cast<int>(decoded.width), CV_8UC3);
  if (png_image_finish_read(&decoded, nullptr, image.data, static_cast<png_int_32>(image.step),
                            nullptr) == 0) {
    const std::string why = decoded.message;
    png_image_free(&decoded);
    throw InputError(file, "", "cannot read as PNG: " + why);
  }
  return image;
}

}  // namespace sensei::engine
