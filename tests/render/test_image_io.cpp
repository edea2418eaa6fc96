// PNG and JPEG through libpng and libjpeg-turbo (render/src/png_file.h,
// jpeg_file.h) against OpenImageIO, which read and wrote them before and still
// reads every other format (the plugin, render/src/image_plugin.h).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "image_io.h"
#include "image_plugin.h"
#include "test_util.h"

namespace {

using namespace beeview::render;

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A 37 x 23 image with smooth and sharp parts (filters and DCT both matter).
Image test_image() {
  Image img(37, 23);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      img.at(x, y, 0) = x / 36.0f;
      img.at(x, y, 1) = ((x / 4 + y / 3) % 2) ? 0.9f : 0.1f;
      img.at(x, y, 2) = static_cast<float>((x * 7919 + y * 104729) % 251) / 250.0f;
    }
  return img;
}

std::vector<std::uint8_t> rgb_bytes(const Image& img) {
  std::vector<std::uint8_t> b(img.data().size());
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = to_byte(img.data()[i]);
  return b;
}

}  // namespace

// The PNG writer gives the bytes OpenImageIO 2.4 wrote for the same pixels, so
// outputs (and their checksums) did not change when libpng took over.
TEST(ImageIo, PngFilesAreTheBytesOpenImageIOWrote) {
  beeview::test::TempDir dir;
  const Image img = test_image();
  const std::string ours = dir.path() + "/ours.png", theirs = dir.path() + "/theirs.png";
  write_image(img, ours);
  const std::vector<std::uint8_t> rgb = rgb_bytes(img);
  const auto& oiio = detail::image_plugin("test");
  ASSERT_EQ(oiio.write(theirs, "png", img.width(), img.height(), rgb.data()), "");
  const std::string a = bytes_of(ours), b = bytes_of(theirs);
  ASSERT_GT(a.size(), 100u);
  EXPECT_TRUE(a == b) << "sizes " << a.size() << " and " << b.size();
}

// JPEG: the same encoder settings (quality 98, 4:2:0), so OpenImageIO decodes
// the same pixels from both files; and our decoder gives OpenImageIO's pixels.
TEST(ImageIo, JpegPixelsAreOpenImageIOs) {
  beeview::test::TempDir dir;
  const Image img = test_image();
  const std::string ours = dir.path() + "/ours.jpg", theirs = dir.path() + "/theirs.jpg";
  write_image(img, ours);
  const std::vector<std::uint8_t> rgb = rgb_bytes(img);
  const auto& oiio = detail::image_plugin("test");
  ASSERT_EQ(oiio.write(theirs, "jpg", img.width(), img.height(), rgb.data()), "");
  auto decode = [&](const std::string& path) {
    int w = 0, h = 0, c = 0;
    std::vector<std::uint8_t> px;
    EXPECT_EQ(oiio.read(path, 1e8, &w, &h, &c, &px), "");
    EXPECT_EQ(w, img.width());
    EXPECT_EQ(h, img.height());
    EXPECT_EQ(c, 3);
    return px;
  };
  const std::vector<std::uint8_t> from_ours = decode(ours), from_theirs = decode(theirs);
  EXPECT_TRUE(from_ours == from_theirs);
  // Lossy: chroma is subsampled (4:2:0), luma is kept to about a level at quality 98.
  auto luma = [](const std::vector<std::uint8_t>& p, std::size_t i) {
    return 0.299 * p[i] + 0.587 * p[i + 1] + 0.114 * p[i + 2];
  };
  double luma_error = 0;
  for (std::size_t i = 0; i < rgb.size(); i += 3) luma_error += std::abs(luma(from_ours, i) - luma(rgb, i));
  luma_error /= static_cast<double>(rgb.size() / 3);
  EXPECT_LT(luma_error, 3.0);
  EXPECT_GT(luma_error, 0.0);
  const detail::Pixels px = detail::read_pixels(theirs, "image", 1e8);
  EXPECT_EQ(px.channels, 3);
  EXPECT_TRUE(px.bytes == from_theirs);
}

// Every committed PNG (plots, the test canvas) reads as OpenImageIO read it.
TEST(ImageIo, CommittedPngsReadAsOpenImageIOReadThem) {
  const auto& oiio = detail::image_plugin("test");
  int files = 0;
  for (const char* rel : {"docs/accuracy/accuracy.png", "docs/eye_honeybee_linear.png",
                          "docs/validation-overlap.png"}) {
    const std::string path = std::string(BEEVIEW_SOURCE_DIR) + "/" + rel;
    if (!std::filesystem::exists(path)) continue;
    ++files;
    SCOPED_TRACE(rel);
    int w = 0, h = 0, c = 0;
    std::vector<std::uint8_t> theirs;
    ASSERT_EQ(oiio.read(path, 1e8, &w, &h, &c, &theirs), "");
    const detail::Pixels ours = detail::read_pixels(path, "image", 1e8);
    ASSERT_EQ(ours.width, w);
    ASSERT_EQ(ours.height, h);
    const int keep = c >= 3 ? 3 : 1;
    ASSERT_EQ(ours.channels, keep);
    std::size_t differing = 0;
    for (std::size_t p = 0; p < static_cast<std::size_t>(w) * h; ++p)
      for (int k = 0; k < keep; ++k) differing += ours.bytes[p * keep + k] != theirs[p * c + k];
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(detail::pixel_size(path), std::make_pair(w, h));
  }
  EXPECT_GE(files, 2);
}

// Formats other than PNG and JPEG go through the plugin: a TIFF round trip.
TEST(ImageIo, OtherFormatsGoThroughThePlugin) {
  beeview::test::TempDir dir;
  const Image img = test_image();
  const std::string tif = dir.path() + "/x.tif";
  check_image_path(tif);
  write_image(img, tif);
  const Image back = read_image(tif);
  ASSERT_EQ(back.width(), img.width());
  EXPECT_TRUE(rgb_bytes(back) == rgb_bytes(img));
  EXPECT_EQ(image_size(tif), std::make_pair(37, 23));
  EXPECT_THROW(check_image_path(dir.path() + "/x.notaformat"), std::exception);
}

// A truncated JPEG is an error naming what libjpeg found, not a texture with
// grey filler rows (libjpeg only warns).
TEST(ImageIo, TruncatedJpegIsAnErrorNotFillerRows) {
  beeview::test::TempDir dir;
  const std::string path = dir.path() + "/cut.jpg";
  write_image(test_image(), path);
  std::string bytes = bytes_of(path);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    detail::read_pixels(path, "image", 1e8);
    FAIL() << "a truncated JPEG was read";
  } catch (const beeview::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot decode image: Premature end of JPEG file"), std::string::npos)
        << e.what();
  }
}

// The format is what the file's first bytes say: a PNG named .jpg still reads.
TEST(ImageIo, FormatComesFromTheContentNotTheName) {
  beeview::test::TempDir dir;
  const Image img = test_image();
  write_image(img, dir.path() + "/real.png");
  std::filesystem::copy_file(dir.path() + "/real.png", dir.path() + "/named.jpg");
  const detail::Pixels px = detail::read_pixels(dir.path() + "/named.jpg", "image", 1e8);
  EXPECT_EQ(px.width, img.width());
  EXPECT_TRUE(px.bytes == rgb_bytes(img));
  EXPECT_EQ(detail::pixel_size(dir.path() + "/named.jpg"), std::make_pair(37, 23));
}
