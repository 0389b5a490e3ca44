#include "io/exr_header_check.h"

#include <cstdint>
#include <cstring>
#include <fstream>

#include "io/io_error.h"

namespace lw {
namespace {

// Reads a NUL-terminated name of at most `limit` characters; false at EOF or past the limit.
bool read_name(std::istream& in, std::string* s, size_t limit) {
  s->clear();
  for (;;) {
    const int ch = in.get();
    if (ch == EOF) return false;
    if (ch == 0) return true;
    if (s->size() >= limit) return false;
    s->push_back(static_cast<char>(ch));
  }
}

}  // namespace

void check_exr_headers(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const long long size = in.tellg();
  in.seekg(0);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f || head[2] != 0x31 ||
      head[3] != 0x01)
    throw IoError(path, "not an OpenEXR file or a Lenswave store");
  const uint32_t flags = head[4] | head[5] << 8 | head[6] << 16 | static_cast<uint32_t>(head[7]) << 24;
  const bool multipart = flags & 0x1000;
  const size_t name_limit = (flags & 0x400) ? 255 : 31;
  std::string name, type;
  for (int part = 0;; ++part) {
    // A header: attributes until an empty name. Multi-part files end the
    // list of headers with one more empty name.
    int attributes = 0;
    for (;;) {
      if (!read_name(in, &name, name_limit))
        throw IoError(path, "damaged OpenEXR header (part " + std::to_string(part) + "): an attribute name runs past the file");
      if (name.empty()) break;
      unsigned char sz[4];
      if (!read_name(in, &type, name_limit) || !in.read(reinterpret_cast<char*>(sz), 4))
        throw IoError(path, "damaged OpenEXR header: attribute '" + name + "' is cut off");
      const int32_t n = static_cast<int32_t>(sz[0] | sz[1] << 8 | sz[2] << 16 | static_cast<uint32_t>(sz[3]) << 24);
      const long long left = size - static_cast<long long>(in.tellg());
      if (n < 0 || n > left)
        throw IoError(path, "damaged OpenEXR header: attribute '" + name + "' claims " + std::to_string(n) +
                                " bytes, the file has " + std::to_string(left) + " left");
      in.seekg(n, std::ios::cur);
      ++attributes;
    }
    if (!multipart) return;
    if (attributes == 0) return;  // the empty header that ends the list
  }
}

}  // namespace lw
