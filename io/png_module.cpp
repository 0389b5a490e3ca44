// liblenswave_png.so: io/png_reader.h's reader, with libpng. Loaded on the
// first PNG by io/png_reader.cpp; nothing else in Lenswave includes png.h
// but io/quiet_png.cpp (part of the OpenImageIO module).
#include <png.h>

#include <cerrno>
#include <climits>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "common/io_error.h"
#include "io/native_samples.h"
#include "io/png_reader.h"

namespace lw {
namespace {

// libpng reports an error by calling the error function, which must not
// return: it keeps the message and longjmps back to the setjmp of the call
// that failed (guarded(), below). Warnings are dropped, as OpenImageIO does.
struct Failure {
  char why[256];
};
void keep_error(png_structp png, png_const_charp msg) {
  auto* f = static_cast<Failure*>(png_get_error_ptr(png));
  std::snprintf(f->why, sizeof f->why, "%s", msg ? msg : "unknown error");
  png_longjmp(png, 1);
}
void drop_warning(png_structp, png_const_charp) {}

// One libpng file: the structs, the FILE and what its header says. It
// stays where it was made: libpng holds the address of its `failure`.
struct PngFile {
  PngFile() = default;
  PngFile(const PngFile&) = delete;
  PngFile& operator=(const PngFile&) = delete;
  FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  Failure failure{};
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
  bool has_trns = false;
};

// Runs fn(f, arg) with libpng's errors caught: false, with the reason in
// f->failure.why, when libpng called the error function. fn calls only
// libpng and holds no object with a destructor, so the longjmp skips
// nothing C++ must unwind.
bool guarded(PngFile* f, void (*fn)(PngFile*, void*), void* arg) {
  f->failure.why[0] = '\0';
  if (setjmp(png_jmpbuf(f->png))) return false;
  fn(f, arg);
  return true;
}

void read_header(PngFile* f, void*) {
  png_init_io(f->png, f->file);
  png_read_info(f->png, f->info);
  png_get_IHDR(f->png, f->info, &f->width, &f->height, &f->bit_depth, &f->color_type, &f->interlace, nullptr, nullptr);
  f->has_trns = png_get_valid(f->png, f->info, PNG_INFO_tRNS) != 0;
  // 16-bit samples are big-endian in the file: native order, as OpenImageIO.
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (f->bit_depth == 16) png_set_swap(f->png);
#endif
  png_read_update_info(f->png, f->info);
}

struct RowsCall {
  int rows;
  unsigned char* out;  // rows x row_bytes, or nullptr to skip the rows into `scratch`
  size_t row_bytes;
  unsigned char* scratch;
};
void read_rows_into(PngFile* f, void* p) {
  auto* c = static_cast<RowsCall*>(p);
  for (int y = 0; y < c->rows; ++y)
    png_read_row(f->png, c->out ? c->out + static_cast<size_t>(y) * c->row_bytes : c->scratch, nullptr);
}

// Opens `path` into f (a new FILE and libpng structs). Throws IoError.
void open_file(const std::string& path, PngFile* f) {
  f->file = std::fopen(path.c_str(), "rb");
  if (!f->file) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  f->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &f->failure, keep_error, drop_warning);
  if (f->png) f->info = png_create_info_struct(f->png);
  if (!f->png || !f->info) throw IoError(path, "cannot read: libpng could not start");
  // Metadata chunks that libpng holds whole, sized by their declared length,
  // are skipped unread: none is used, and a text chunk declaring 2 GB in a
  // 700-byte file took that much memory before the read failed.
  static const png_byte kSkipped[] = "tEXt\0zTXt\0iTXt\0iCCP\0sPLT\0pCAL\0sCAL\0eXIf\0";
  png_set_keep_unknown_chunks(f->png, PNG_HANDLE_CHUNK_NEVER, kSkipped, 8);
  if (!guarded(f, read_header, nullptr))
    throw IoError(path, std::string("not a PNG libpng can read: libpng: ") + f->failure.why);
}

void close_file(PngFile* f) {
  if (f->png) png_destroy_read_struct(&f->png, f->info ? &f->info : nullptr, nullptr);
  if (f->file) std::fclose(f->file);
  f->png = nullptr;
  f->info = nullptr;
  f->file = nullptr;
}

class PngReader : public ImageFileReader {
 public:
  PngReader(std::string path, std::unique_ptr<PngFile> file) : path_(std::move(path)), file_(std::move(file)) {
    const bool grey = f_.color_type == PNG_COLOR_TYPE_GRAY;
    channels_ = grey ? 1 : 3;
    info_.width = static_cast<int>(f_.width);
    info_.height = static_cast<int>(f_.height);
    info_.channel_names = grey ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
    info_.pixel_type = f_.bit_depth == 16 ? PixelType::kUInt16 : PixelType::kUInt8;
    row_bytes_ = static_cast<size_t>(f_.width) * channels_ * (f_.bit_depth / 8);
    info_.declared_bytes = static_cast<double>(row_bytes_) * f_.height;
  }
  ~PngReader() override { close_file(&f_); }
  const ImageFileInfo& info() const override { return info_; }
  int subimages() override { return 1; }
  void seek(int subimage) override {
    if (subimage != 0) throw IoError(path_, "has no page " + std::to_string(subimage) + " (a PNG holds one image)");
  }
  GeoReference georef() const override { return {}; }

  void read_rows(int y0, int y1, PixelType type, void* out) override {
    if (y0 < 0 || y1 > info_.height || y0 > y1)
      throw IoError(path_, "internal: rows " + std::to_string(y0) + ".." + std::to_string(y1) + " outside the image");
    const size_t n = static_cast<size_t>(y1 - y0) * info_.width * channels_;
    const bool direct = type == info_.pixel_type;
    const bool wide = info_.pixel_type == PixelType::kUInt16;
    if (!direct) scratch_.resize(n * (wide ? 2 : 1));
    row_.resize(row_bytes_);
    if (y0 < next_row_) restart();  // rows come top to bottom; going back reads from the start again
    RowsCall skip{y0 - next_row_, nullptr, row_bytes_, row_.data()};
    RowsCall read{y1 - y0, direct ? static_cast<unsigned char*>(out) : scratch_.data(), row_bytes_, row_.data()};
    if (!guarded(&f_, read_rows_into, &skip) || !guarded(&f_, read_rows_into, &read)) {
      next_row_ = INT_MAX;  // somewhere in the file: a later read starts over
      throw IoError(path_, "cannot read rows " + std::to_string(y0) + ".." + std::to_string(y1 - 1) +
                               " (truncated or corrupt): libpng: " + f_.failure.why);
    }
    next_row_ = y1;
    if (direct) return;
    convert_native_samples(scratch_.data(), wide, n, type, out);
  }

 private:
  void restart() {
    close_file(&f_);
    open_file(path_, &f_);
    next_row_ = 0;
  }

  std::string path_;
  std::unique_ptr<PngFile> file_;
  PngFile& f_ = *file_;
  int channels_ = 1;
  size_t row_bytes_ = 0;
  ImageFileInfo info_;
  int next_row_ = 0;
  std::vector<unsigned char> row_;      // rows skipped
  std::vector<unsigned char> scratch_;  // rows asked for in another type: the file's samples
};

class Opener : public PngOpener {
 public:
  std::unique_ptr<ImageFileReader> open(const std::string& path) const override {
    auto file = std::make_unique<PngFile>();
    PngFile& f = *file;
    try {
      open_file(path, &f);
    } catch (...) {
      close_file(&f);
      throw;
    }
    const bool ours = (f.bit_depth == 8 || f.bit_depth == 16) &&
                      (f.color_type == PNG_COLOR_TYPE_GRAY || f.color_type == PNG_COLOR_TYPE_RGB) &&
                      f.interlace == PNG_INTERLACE_NONE && !f.has_trns && f.width > 0 && f.height > 0 &&
                      f.width <= INT_MAX && f.height <= INT_MAX;
    if (!ours) {
      close_file(&f);
      return nullptr;
    }
    return std::make_unique<PngReader>(path, std::move(file));
  }
};

}  // namespace
}  // namespace lw

extern "C" __attribute__((visibility("default"))) const lw::PngOpener* lenswave_png_opener() {
  static const lw::Opener opener;
  return &opener;
}
