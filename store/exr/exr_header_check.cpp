#include "store/exr/exr_header_check.h"

#include <cstdint>
#include <cstring>
#include <istream>
#include <utility>

#include "common/io_error.h"
#include "store/exr/exr_stream.h"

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

// Bytes OpenEXR 3.1 reads for a value of a fixed-size type, whatever the
// size field says (its typed attributes read their own layout); 0: none.
int fixed_size(const std::string& type) {
  static const std::pair<const char*, int> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"compression", 1}, {"double", 8}, {"envmap", 1}, {"float", 4},
      {"int", 4}, {"keycode", 28}, {"lineOrder", 1}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64},
      {"m44d", 128}, {"rational", 8}, {"tiledesc", 9}, {"timecode", 8}, {"v2i", 8}, {"v2f", 8},
      {"v2d", 16}, {"v3i", 12}, {"v3f", 12}, {"v3d", 24}, {"chromaticities", 32}, {"deepImageState", 1}};
  for (const auto& [name, bytes] : kSizes)
    if (type == name) return bytes;
  return 0;
}

// Moves past one attribute value the way OpenEXR reads it, so the walk stays
// where OpenEXR will be: a channel list is read up to its empty name and a
// preview by its own width and height, not by the size field.
void skip_value(std::istream& in, const std::string& type, long long declared, long long file_size,
                const std::string& path, const std::string& name) {
  const auto left = [&] { return file_size - static_cast<long long>(in.tellg()); };
  const auto fail = [&](const std::string& why) {
    throw IoError(path, "damaged OpenEXR header: attribute '" + name + "' " + why);
  };
  if (type == "chlist") {
    std::string channel;
    for (;;) {
      if (!read_name(in, &channel, 255)) fail("runs past the file");
      if (channel.empty()) return;
      if (left() < 16) fail("runs past the file");
      in.seekg(16, std::ios::cur);
    }
  }
  if (type == "preview") {
    unsigned char wh[8];
    if (!in.read(reinterpret_cast<char*>(wh), 8)) fail("is cut off");
    const long long w = wh[0] | wh[1] << 8 | wh[2] << 16 | static_cast<long long>(wh[3]) << 24;
    const long long h = wh[4] | wh[5] << 8 | wh[6] << 16 | static_cast<long long>(wh[7]) << 24;
    if (w * h * 4 > left()) fail("is a preview larger than the file");
    in.seekg(w * h * 4, std::ios::cur);
    return;
  }
  const int fixed = fixed_size(type);
  if (fixed > 0) {
    if (fixed > left()) fail("runs past the file");
    in.seekg(fixed, std::ios::cur);
    return;
  }
  in.seekg(declared, std::ios::cur);  // strings, vectors, opaque types: as long as the size says (checked)
}

}  // namespace

bool has_openexr_magic(const uint8_t* bytes, size_t size) {
  return size >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 && bytes[3] == 0x01;
}

void check_exr_headers(const ByteSource& source) {
  const std::string& path = source.name();
  SourceStreamBuf buf(source);
  std::istream in(&buf);
  const long long size = static_cast<long long>(source.size());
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
      skip_value(in, type, n, size, path, name);
      ++attributes;
    }
    if (!multipart) return;
    if (attributes == 0) return;  // the empty header that ends the list
  }
}

}  // namespace lw
