#include "io/pnm_reader.h"

// Netpbm's headers are C; its errors leave by longjmp (below).
#include <netpbm/pam.h>

#include <climits>
#include <csetjmp>
#include <cstdint>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <vector>

#include "common/io_error.h"
#include "io/native_samples.h"

namespace lw {
namespace {

// libnetpbm reports an error by calling the user's message function, then
// longjmp to the one jump buffer it was given (or exit() when none): one
// buffer for the process, so every call into it holds this lock. The calls
// are per band of rows, a small share of reading them.
std::mutex g_netpbm;
char g_why[512];  // the last error's message, under g_netpbm

void keep_error(const char* msg) {
  std::snprintf(g_why, sizeof g_why, "%s", msg);
}
void drop_message(const char*) {}

// Runs fn(arg) with libnetpbm's errors caught: false, with the message in
// g_why, when it called pm_error. fn calls only C functions and holds no
// object with a destructor, so the longjmp skips nothing C++ must unwind.
bool guarded(void (*fn)(void*), void* arg) {
  static std::once_flag once;
  std::call_once(once, [] {
    pm_init("lenswave", 0);
    pm_setusererrormsgfn(keep_error);
    pm_setusermessagefn(drop_message);
  });
  jmp_buf jump;
  jmp_buf* saved = nullptr;
  g_why[0] = '\0';
  if (setjmp(jump) != 0) {
    pm_setjmpbuf(saved);
    return false;
  }
  pm_setjmpbufsave(&jump, &saved);
  fn(arg);
  pm_setjmpbuf(saved);
  return true;
}

struct HeaderCall {
  FILE* file;
  struct pam* pam;
};
void read_header(void* p) {
  auto* c = static_cast<HeaderCall*>(p);
  // PAM_STRUCT_SIZE(tuple_type), without the macro's member access through
  // a null pointer (undefined; UBSan stops on it).
  pnm_readpaminit(c->file, c->pam, offsetof(struct pam, tuple_type) + sizeof(c->pam->tuple_type));
}

struct RowsCall {
  const struct pam* pam;
  tuple* row;
  int rows;
  void* out;  // rows x width x depth samples (uint8, or uint16 for maxval 65535), or nullptr to skip the rows
};
template <class S>
void copy_rows(RowsCall* c) {
  const int w = c->pam->width, d = c->pam->depth;
  for (int y = 0; y < c->rows; ++y) {
    pnm_readpamrow(c->pam, c->row);
    if (!c->out) continue;
    S* o = static_cast<S*>(c->out) + static_cast<size_t>(y) * w * d;
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < d; ++k) o[static_cast<size_t>(x) * d + k] = static_cast<S>(c->row[x][k]);
  }
}
void read_rows_into(void* p) {
  auto* c = static_cast<RowsCall*>(p);
  if (c->pam->maxval == 65535)
    copy_rows<uint16_t>(c);
  else
    copy_rows<uint8_t>(c);
}

bool pnm_magic(FILE* f) {
  unsigned char m[2] = {0, 0};
  const bool ok = std::fread(m, 1, 2, f) == 2 && m[0] == 'P' && (m[1] == '2' || m[1] == '3' || m[1] == '5' || m[1] == '6');
  std::rewind(f);
  return ok;
}

class PnmReader : public ImageFileReader {
 public:
  PnmReader(std::string path, FILE* file, const struct pam& pam) : path_(std::move(path)), file_(file), pam_(pam) {
    info_.width = pam.width;
    info_.height = pam.height;
    info_.channel_names = pam.depth == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
    // maxval 255 or 65535 (open_pnm_file): the samples as they are.
    info_.pixel_type = pam.maxval == 65535 ? PixelType::kUInt16 : PixelType::kUInt8;
    info_.declared_bytes = static_cast<double>(pam.width) * pam.height * pam.depth * (pam.maxval == 65535 ? 2 : 1);
  }
  ~PnmReader() override {
    if (row_) pnm_freepamrow(row_);
    std::fclose(file_);
  }
  const ImageFileInfo& info() const override { return info_; }
  int subimages() override { return 1; }
  void seek(int subimage) override {
    if (subimage != 0) throw IoError(path_, "has no page " + std::to_string(subimage) + " (a PGM/PPM holds one image)");
  }
  GeoReference georef() const override { return {}; }

  void read_rows(int y0, int y1, PixelType type, void* out) override {
    if (y0 < 0 || y1 > info_.height || y0 > y1)
      throw IoError(path_, "internal: rows " + std::to_string(y0) + ".." + std::to_string(y1) + " outside the image");
    const size_t n = static_cast<size_t>(y1 - y0) * info_.width * pam_.depth;
    const bool direct = type == info_.pixel_type;
    const bool wide = info_.pixel_type == PixelType::kUInt16;
    if (!direct) scratch_.resize(n * (wide ? 2 : 1));
    std::lock_guard<std::mutex> lock(g_netpbm);
    // The row is allocated on the first read: after open_image_file has
    // checked that the file can hold what its header declares.
    if (!row_ && !guarded(alloc_row, this)) throw IoError(path_, std::string("cannot read its pixels: ") + g_why);
    if (y0 < next_row_) restart();  // rows come top to bottom; going back reads from the start again
    RowsCall skip{&pam_, row_, y0 - next_row_, nullptr};
    RowsCall read{&pam_, row_, y1 - y0, direct ? out : static_cast<void*>(scratch_.data())};
    if (!guarded(read_rows_into, &skip) || !guarded(read_rows_into, &read)) {
      next_row_ = INT_MAX;  // somewhere in the file: a later read starts over
      throw IoError(path_, std::string("cannot read its pixels: ") + g_why);
    }
    next_row_ = y1;
    if (direct) return;
    convert_native_samples(scratch_.data(), wide, n, type, out);
  }

 private:
  static void alloc_row(void* self) {
    auto* r = static_cast<PnmReader*>(self);
    r->row_ = pnm_allocpamrow(&r->pam_);
  }
  // Under g_netpbm.
  void restart() {
    std::rewind(file_);
    HeaderCall h{file_, &pam_};
    if (!guarded(read_header, &h)) throw IoError(path_, std::string("cannot read its header again: ") + g_why);
    next_row_ = 0;
  }

  std::string path_;
  FILE* file_;
  struct pam pam_;
  ImageFileInfo info_;
  tuple* row_ = nullptr;
  int next_row_ = 0;
  std::vector<uint8_t> scratch_;  // rows asked for in another type: the file's samples (uint8 or uint16)
};

}  // namespace

std::unique_ptr<ImageFileReader> open_pnm_file(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return nullptr;  // open_image_file names the reason (OIIO's open fails the same way)
  if (!pnm_magic(f)) {
    std::fclose(f);
    return nullptr;
  }
  struct pam pam {};
  {
    std::lock_guard<std::mutex> lock(g_netpbm);
    HeaderCall h{f, &pam};
    if (!guarded(read_header, &h)) {
      const std::string why = g_why;
      std::fclose(f);
      throw IoError(path, "not a PGM/PPM Netpbm can read: " + why);
    }
  }
  // maxval 255 and 65535 are the samples themselves. (Debian's OpenImageIO
  // 2.4 read 16-bit PNM up to 1 too low, 47324 as 47323: the store of such a
  // file was not the file.) Other maxvals OpenImageIO rescales; they stay there.
  const bool ours = (pam.depth == 1 || pam.depth == 3) && (pam.maxval == 255 || pam.maxval == 65535) &&
                    pam.width > 0 && pam.height > 0;
  if (!ours) {
    std::fclose(f);
    return nullptr;
  }
  return std::make_unique<PnmReader>(path, f, pam);
}

}  // namespace lw
