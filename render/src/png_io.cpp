// SPDX-License-Identifier: MIT
// PNG files with libpng. Writing uses the low-level API for control of filters and zlib;
// reading uses libpng's simplified API, which converts any PNG to 8-bit RGBA.
#include <png.h>
#include <zlib.h>

#include <atomic>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <unistd.h>

#include "bristle/render/render.h"

namespace bristle::render {
namespace {

struct ErrorText {
  char message[256] = {0};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* error = static_cast<ErrorText*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof(error->message), "%s", message);
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

void AppendToVector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void WriteToFile(png_structp png, png_bytep data, png_size_t length) {
  auto* file = static_cast<std::FILE*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, length, file) != length) png_error(png, "write failed");
}

void FlushNothing(png_structp) {}

/// Encodes with libpng; only plain data lives in this frame, because libpng errors longjmp out of it.
/// Returns false with `error` set on failure.
bool Encode(const Image& image, int level, png_rw_ptr write, void* io, ErrorText& error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(error.message, sizeof(error.message), "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, io, write, FlushNothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  if (level <= 3) {
    // Frames are flat colour with thin anti-aliased edges: the Sub filter turns flat runs into
    // zeros and run-length zlib packs them, several times faster than adaptive filtering.
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_set_compression_strategy(png, Z_RLE);
  }
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 4);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

void CheckImage(const Image& image, int level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
    throw RenderError("PNG: image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                      " does not hold width*height*4 bytes");
  if (level < 0 || level > 9) throw RenderError("PNG: compression level must be 0 .. 9, got " + std::to_string(level));
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image, int compression_level) {
  CheckImage(image, compression_level);
  std::vector<std::uint8_t> out;
  out.reserve(image.pixels.size() / 16);
  ErrorText error;
  if (!Encode(image, compression_level, AppendToVector, &out, error))
    throw RenderError(std::string("PNG encoding failed: ") + error.message);
  return out;
}

void WritePng(const std::filesystem::path& path, const Image& image, int compression_level) {
  CheckImage(image, compression_level);
  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) throw RenderError("cannot create folder " + path.parent_path().string() + ": " + ec.message());
  }
  // A name unique to this process and call: two writers of one path never share a temporary.
  static std::atomic<unsigned long> counter{0};
  std::filesystem::path temp = path;
  temp += ".tmp" + std::to_string(::getpid()) + "." + std::to_string(counter++);
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) throw RenderError("cannot write " + path.string() + ": " + std::strerror(errno));
  ErrorText error;
  const bool encoded = Encode(image, compression_level, WriteToFile, file, error);
  const bool closed = std::fclose(file) == 0;
  if (!encoded || !closed) {
    std::filesystem::remove(temp, ec);
    throw RenderError("cannot write " + path.string() + ": " + (encoded ? std::strerror(errno) : error.message));
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw RenderError("cannot rename the temporary file to " + path.string() + ": " + ec.message());
  }
}

Image ReadPng(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw RenderError("cannot read PNG " + path.string() + ": " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw RenderError("cannot read PNG " + path.string() + ": " + message);
  }
  return image;
}

}  // namespace bristle::render
