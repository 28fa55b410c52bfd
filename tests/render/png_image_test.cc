// PNG files: what is written reads back exactly; files that cannot be written or read give an
// error naming them.

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>

#include "tests/test_support.h"
#include "tools/render/png_image.h"

namespace haystack::tools::render {
namespace {

Image noise(int width, int height, int channels, std::uint32_t seed) {
  Image image(width, height, channels);
  std::mt19937 random(seed);
  for (auto& byte : image.bytes()) byte = static_cast<std::uint8_t>(random() & 0xFF);
  return image;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const PngError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PngImageTest, WriteThenReadIsExact) {
  const std::string dir = haystack::testing::scratchDir("png_round_trip");
  for (int channels : {3, 4}) {
    const Image image = noise(37, 23, channels, 7 + channels);
    const std::string file = dir + "/noise" + std::to_string(channels) + ".png";
    writePng(image, file);
    const Image back = readPng(file);
    EXPECT_EQ(back.width(), 37);
    EXPECT_EQ(back.height(), 23);
    EXPECT_EQ(back.channels(), channels);
    EXPECT_TRUE(back == image) << channels << " channels";
  }
}

TEST(PngImageTest, PixelsAndRectangles) {
  Image image(4, 3, 3, Rgb{1, 2, 3});
  image.fillRect(1, 1, 10, 10, Rgb{9, 8, 7});
  EXPECT_EQ(image.pixel(0, 0), (Rgb{1, 2, 3}));
  EXPECT_EQ(image.pixel(0, 1), (Rgb{1, 2, 3}));
  EXPECT_EQ(image.pixel(3, 2), (Rgb{9, 8, 7}));
  EXPECT_EQ(image.alpha(3, 2), 255);
}

TEST(PngImageTest, FilesThatCannotBeWrittenOrReadAreNamed) {
  const std::string dir = haystack::testing::scratchDir("png_errors");
  const Image image(2, 2);
  const std::string unwritable = dir + "/no/such/folder/a.png";
  EXPECT_NE(errorOf([&] {
              writePng(image, unwritable);
            }).find("cannot write the PNG file \"" + unwritable + "\""),
            std::string::npos);
  const std::string missing = dir + "/missing.png";
  EXPECT_NE(errorOf([&] { readPng(missing); }).find("cannot read the PNG file \"" + missing + "\""),
            std::string::npos);
  const std::string text = dir + "/text.png";
  std::ofstream(text) << "not a picture";
  const std::string message = errorOf([&] { readPng(text); });
  EXPECT_NE(message.find("cannot read the PNG file \"" + text + "\""), std::string::npos)
      << message;
}

}  // namespace
}  // namespace haystack::tools::render
