#include "png_file.h"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "beeview/core/input_error.h"

namespace beeview::render::detail {
namespace {

// libpng reports errors by longjmp (it is C): the functions that call it keep
// only plain data in their frames between setjmp and the jump, and return
// false with the reason in `message`.
struct ErrorSink {
  char message[256] = "unknown libpng error";
};

void on_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", msg);
  png_longjmp(png, 1);
}
// Warnings (an unknown chunk, a bad colour profile) do not stop the read.
void on_warning(png_structp, png_const_charp) {}

// Reads from the FILE* of png_get_io_ptr; a short read is an error that says so.
void read_data(png_structp png, png_bytep data, png_size_t length) {
  auto* fp = static_cast<std::FILE*>(png_get_io_ptr(png));
  if (std::fread(data, 1, length, fp) != length) png_error(png, "Read error: hit end of file");
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

struct ReadHeader {
  int width = 0, height = 0, channels = 0;
  std::size_t row_bytes = 0;
};

// Reads the header and sets the expansions of png_file.h; false on error.
bool read_header(png_structp png, png_infop info, std::FILE* fp, ReadHeader* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, fp, read_data);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (depth == 16) png_set_scale_16(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = static_cast<int>(png_get_image_width(png, info));
  out->height = static_cast<int>(png_get_image_height(png, info));
  out->channels = png_get_channels(png, info);
  out->row_bytes = png_get_rowbytes(png, info);
  return true;
}

bool read_rows(png_structp png, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

bool write_rows(png_structp png, png_infop info, std::FILE* fp, int width, int height, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  png_set_compression_level(png, 6);
  png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  return true;
}

// The read structures, destroyed however the read ends.
struct Reader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ErrorSink sink;
  Reader() {
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    if (png) info = png_create_info_struct(png);
  }
  ~Reader() { png_destroy_read_struct(&png, info ? &info : nullptr, nullptr); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
};

}  // namespace

Pixels read_png(const std::string& path, const std::string& what, double max_pixels) {
  File fp(std::fopen(path.c_str(), "rb"));
  // The messages OpenImageIO gave before (tests/bad_inputs).
  if (!fp) throw InputError(path, 0, "", "cannot read " + what + ": Could not open file \"" + path + "\"");
  return read_png_stream(fp.get(), path, what, max_pixels);
}

Pixels read_png_stream(std::FILE* fp, const std::string& path, const std::string& what, double max_pixels) {
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, fp) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw InputError(path, 0, "", "cannot read " + what + ": Not a PNG file");
  Reader r;
  if (!r.png || !r.info) throw std::runtime_error(path + ": libpng could not start");
  png_set_sig_bytes(r.png, 8);
  ReadHeader h;
  if (!read_header(r.png, r.info, fp, &h))
    throw InputError(path, 0, "", "cannot read " + what + ": " + r.sink.message);
  if (h.width < 1 || h.height < 1 || h.channels < 1) throw InputError(path, 0, "", what + " has no pixels");
  if (static_cast<double>(h.width) * h.height > max_pixels)
    throw InputError(path, 0, "", what + " too large (" + std::to_string(h.width) + " x " + std::to_string(h.height) + ")");
  std::vector<std::uint8_t> rows_data(h.row_bytes * static_cast<std::size_t>(h.height));
  std::vector<png_bytep> rows(static_cast<std::size_t>(h.height));
  for (int y = 0; y < h.height; ++y) rows[y] = rows_data.data() + static_cast<std::size_t>(y) * h.row_bytes;
  if (!read_rows(r.png, rows.data())) throw InputError(path, 0, "", "cannot decode " + what + ": " + r.sink.message);
  Pixels out;
  out.width = h.width;
  out.height = h.height;
  out.channels = h.channels;
  out.bytes = std::move(rows_data);
  return out;
}

std::pair<int, int> png_size(const std::string& path) {
  File fp(std::fopen(path.c_str(), "rb"));
  if (!fp) return {0, 0};
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, fp.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) return {0, 0};
  Reader r;
  if (!r.png || !r.info) return {0, 0};
  png_set_sig_bytes(r.png, 8);
  ReadHeader h;
  if (!read_header(r.png, r.info, fp.get(), &h)) return {0, 0};
  return {h.width, h.height};
}

void write_png(const std::string& path, const std::string& shown_path, int width, int height,
               const std::uint8_t* rgb) {
  if (width < 1 || height < 1) throw std::runtime_error(shown_path + ": cannot write an empty image");
  File fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error(shown_path + ": cannot open for writing");
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));  // before the structs: nothing throws after them
  for (int y = 0; y < height; ++y)
    rows[y] = const_cast<png_bytep>(rgb + static_cast<std::size_t>(y) * width * 3);  // libpng does not write to them
  ErrorSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = png && info && write_rows(png, info, fp.get(), width, height, rows.data());
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) throw std::runtime_error(shown_path + ": writing failed: " + sink.message);
  if (std::fflush(fp.get()) != 0 || std::ferror(fp.get()) || std::fclose(fp.release()) != 0)
    throw std::runtime_error(shown_path + ": writing failed");
}

}  // namespace beeview::render::detail
