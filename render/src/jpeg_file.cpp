#include "jpeg_file.h"

#include <csetjmp>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

// jpeglib.h needs <cstdio> first.
#include <jpeglib.h>

#include "beeview/core/input_error.h"

namespace beeview::render::detail {
namespace {

// libjpeg reports errors through error_exit, which must not return: it jumps
// back to the setjmp of the function that called libjpeg (plain data only in
// those frames), which returns false with the message.
struct ErrorManager {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "unknown libjpeg error";
  char warning[JMSG_LENGTH_MAX] = "";  // the first warning
};

void on_error(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}
// A warning (a truncated file, corrupt data libjpeg papered over) makes the
// decode fail afterwards, with its text: such a texture is not what was stored.
void on_message(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  if (!err->warning[0]) (*cinfo->err->format_message)(cinfo, err->warning);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// jpeg_create_decompress may fail too (out of memory): under its own setjmp.
bool create(jpeg_decompress_struct* cinfo, ErrorManager* err) {
  if (setjmp(err->jump)) return false;
  jpeg_create_decompress(cinfo);
  return true;
}

struct Decoder {
  jpeg_decompress_struct cinfo{};
  ErrorManager err;
  bool created = false;
  Decoder() {
    cinfo.err = jpeg_std_error(&err.pub);
    err.pub.error_exit = on_error;
    err.pub.output_message = on_message;
    created = create(&cinfo, &err);
  }
  ~Decoder() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;
};

// Reads the header; false on error. *supported: grey, YCbCr or RGB.
bool read_header(Decoder* d, std::FILE* fp, bool* supported) {
  if (setjmp(d->err.jump)) return false;
  jpeg_stdio_src(&d->cinfo, fp);
  jpeg_read_header(&d->cinfo, TRUE);
  const J_COLOR_SPACE cs = d->cinfo.jpeg_color_space;
  *supported = cs == JCS_GRAYSCALE || cs == JCS_YCbCr || cs == JCS_RGB;
  if (*supported) d->cinfo.out_color_space = cs == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
  return true;
}

bool decode(Decoder* d, std::uint8_t* pixels, std::size_t row_bytes) {
  if (setjmp(d->err.jump)) return false;
  jpeg_start_decompress(&d->cinfo);
  while (d->cinfo.output_scanline < d->cinfo.output_height) {
    JSAMPROW row = pixels + static_cast<std::size_t>(d->cinfo.output_scanline) * row_bytes;
    jpeg_read_scanlines(&d->cinfo, &row, 1);
  }
  jpeg_finish_decompress(&d->cinfo);
  return true;
}

bool encode(jpeg_compress_struct* cinfo, ErrorManager* err, std::FILE* fp, int width, int height,
            const std::uint8_t* rgb) {
  if (setjmp(err->jump)) return false;
  jpeg_create_compress(cinfo);
  jpeg_stdio_dest(cinfo, fp);
  cinfo->image_width = static_cast<JDIMENSION>(width);
  cinfo->image_height = static_cast<JDIMENSION>(height);
  cinfo->input_components = 3;
  cinfo->in_color_space = JCS_RGB;
  jpeg_set_defaults(cinfo);
  jpeg_set_quality(cinfo, 98, TRUE);
  jpeg_start_compress(cinfo, TRUE);
  while (cinfo->next_scanline < cinfo->image_height) {
    // libjpeg does not write to the rows.
    JSAMPROW row = const_cast<std::uint8_t*>(rgb + static_cast<std::size_t>(cinfo->next_scanline) * width * 3);
    jpeg_write_scanlines(cinfo, &row, 1);
  }
  jpeg_finish_compress(cinfo);
  return true;
}

}  // namespace

bool read_jpeg(const std::string& path, const std::string& what, double max_pixels, Pixels* out) {
  File fp(std::fopen(path.c_str(), "rb"));
  if (!fp) throw InputError(path, 0, "", "cannot read " + what + ": Could not open file \"" + path + "\"");
  return read_jpeg_stream(fp.get(), path, what, max_pixels, out);
}

bool read_jpeg_stream(std::FILE* fp, const std::string& path, const std::string& what, double max_pixels,
                      Pixels* out) {
  Decoder d;
  if (!d.created) throw std::runtime_error(path + ": libjpeg could not start: " + d.err.message);
  bool supported = false;
  if (!read_header(&d, fp, &supported)) throw InputError(path, 0, "", "cannot read " + what + ": " + d.err.message);
  if (!supported) return false;
  const int w = static_cast<int>(d.cinfo.image_width), h = static_cast<int>(d.cinfo.image_height);
  const int channels = d.cinfo.out_color_space == JCS_GRAYSCALE ? 1 : 3;
  if (w < 1 || h < 1) throw InputError(path, 0, "", what + " has no pixels");
  if (static_cast<double>(w) * h > max_pixels)
    throw InputError(path, 0, "", what + " too large (" + std::to_string(w) + " x " + std::to_string(h) + ")");
  out->width = w;
  out->height = h;
  out->channels = channels;
  out->bytes.assign(static_cast<std::size_t>(w) * h * channels, 0);
  if (!decode(&d, out->bytes.data(), static_cast<std::size_t>(w) * channels))
    throw InputError(path, 0, "", "cannot decode " + what + ": " + d.err.message);
  if (d.err.warning[0]) throw InputError(path, 0, "", "cannot decode " + what + ": " + d.err.warning);
  return true;
}

std::pair<int, int> jpeg_size(const std::string& path) {
  File fp(std::fopen(path.c_str(), "rb"));
  if (!fp) return {0, 0};
  Decoder d;
  bool supported = false;
  if (!d.created || !read_header(&d, fp.get(), &supported)) return {0, 0};
  return {static_cast<int>(d.cinfo.image_width), static_cast<int>(d.cinfo.image_height)};
}

void write_jpeg(const std::string& path, const std::string& shown_path, int width, int height,
                const std::uint8_t* rgb) {
  if (width < 1 || height < 1) throw std::runtime_error(shown_path + ": cannot write an empty image");
  File fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw std::runtime_error(shown_path + ": cannot open for writing");
  jpeg_compress_struct cinfo{};
  ErrorManager err;
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = on_error;
  err.pub.output_message = on_message;
  const bool ok = encode(&cinfo, &err, fp.get(), width, height, rgb);
  jpeg_destroy_compress(&cinfo);  // safe on a struct that jpeg_create_compress did not finish (zeroed)
  if (!ok) throw std::runtime_error(shown_path + ": writing failed: " + err.message);
  if (std::fflush(fp.get()) != 0 || std::ferror(fp.get()) || std::fclose(fp.release()) != 0)
    throw std::runtime_error(shown_path + ": writing failed");
}

}  // namespace beeview::render::detail
