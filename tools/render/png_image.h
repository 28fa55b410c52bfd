#pragma once

// An 8-bit RGB or RGBA image and its PNG file (through libpng).

#include <cstdint>
#include <string>
#include <vector>

#include "framework/error.h"

namespace haystack::tools::render {

/// A PNG file that cannot be written or read; the message names the file and the problem.
class PngError : public InputError {
 public:
  using InputError::InputError;
};

/// An 8-bit colour, sRGB values 0..255.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// An image of width x height pixels, rows top to bottom, each pixel `channels` bytes (3: RGB,
/// 4: RGBA with straight, not premultiplied, alpha).
class Image {
 public:
  Image() = default;
  /// Every pixel set to `fill` (alpha 255 when channels is 4). width, height > 0; channels 3 or 4.
  Image(int width, int height, int channels = 3, Rgb fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  /// The pixels, (height x width x channels) bytes, row-major.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  Rgb pixel(int x, int y) const;
  /// Sets the colour (alpha unchanged); pixels outside the image are ignored.
  void setPixel(int x, int y, Rgb colour);
  /// Alpha of an RGBA pixel, 0..255 (255 for RGB images).
  std::uint8_t alpha(int x, int y) const;
  void setAlpha(int x, int y, std::uint8_t alpha);
  /// Fills the rectangle [x0, x0 + w) x [y0, y0 + h), clipped to the image.
  void fillRect(int x0, int y0, int w, int h, Rgb colour);

  bool operator==(const Image&) const = default;

 private:
  std::size_t offset(int x, int y) const {
    return (static_cast<std::size_t>(y) * width_ + x) * channels_;
  }
  int width_ = 0, height_ = 0, channels_ = 3;
  std::vector<std::uint8_t> bytes_;
};

/// Writes `image` as an 8-bit RGB or RGBA PNG (deterministic: no time stamp). Throws PngError
/// naming `path` when it cannot be written.
void writePng(const Image& image, const std::string& path);
/// Reads an 8-bit or 16-bit, grey, palette, RGB or RGBA PNG into 8-bit RGB (or RGBA when the
/// file has alpha). Throws PngError naming `path` when it is missing or not a valid PNG.
Image readPng(const std::string& path);

}  // namespace haystack::tools::render
