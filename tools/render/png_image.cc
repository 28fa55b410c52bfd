#include "tools/render/png_image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "framework/error.h"

namespace haystack::tools::render {

Image::Image(int width, int height, int channels, Rgb fill)
    : width_(width), height_(height), channels_(channels) {
  HAYSTACK_ASSERT(width > 0 && height > 0, "an image needs a positive size");
  HAYSTACK_ASSERT(channels == 3 || channels == 4, "an image has 3 or 4 channels");
  bytes_.resize(static_cast<std::size_t>(width) * height * channels);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      setPixel(x, y, fill);
      if (channels == 4) setAlpha(x, y, 255);
    }
}

Rgb Image::pixel(int x, int y) const {
  HAYSTACK_ASSERT(contains(x, y), "pixel outside the image");
  const std::uint8_t* p = &bytes_[offset(x, y)];
  return {p[0], p[1], p[2]};
}

void Image::setPixel(int x, int y, Rgb colour) {
  if (!contains(x, y)) return;
  std::uint8_t* p = &bytes_[offset(x, y)];
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
}

std::uint8_t Image::alpha(int x, int y) const {
  HAYSTACK_ASSERT(contains(x, y), "pixel outside the image");
  return channels_ == 4 ? bytes_[offset(x, y) + 3] : 255;
}

void Image::setAlpha(int x, int y, std::uint8_t alpha) {
  if (channels_ == 4 && contains(x, y)) bytes_[offset(x, y) + 3] = alpha;
}

void Image::fillRect(int x0, int y0, int w, int h, Rgb colour) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) setPixel(x, y, colour);
}

// libpng's simplified API reports errors in png_image::message instead of longjmp-ing through
// our frames.
void writePng(const Image& image, const std::string& path) {
  HAYSTACK_ASSERT(image.width() > 0, "writePng: an empty image");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = image.channels() == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  errno = 0;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.bytes().data(), 0, nullptr)) {
    const std::string reason = errno != 0 ? std::strerror(errno) : png.message;
    png_image_free(&png);
    throw PngError("cannot write the PNG file \"" + path + "\": " + reason);
  }
}

Image readPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  errno = 0;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string reason = errno != 0 ? std::strerror(errno) : png.message;
    png_image_free(&png);
    throw PngError("cannot read the PNG file \"" + path + "\": " + reason);
  }
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  if (png.width == 0 || png.height == 0 || png.width > 65536 || png.height > 65536) {
    png_image_free(&png);
    throw PngError("cannot read the PNG file \"" + path + "\": unsupported size");
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), alpha ? 4 : 3);
  if (!png_image_finish_read(&png, nullptr, image.bytes().data(), 0, nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw PngError("cannot read the PNG file \"" + path + "\": " + reason);
  }
  return image;
}

}  // namespace haystack::tools::render
