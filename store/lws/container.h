// The container of store format 2: one file, several parts (one per slice),
// each part a grid of tiles_x x tiles_y tiles with `channels` blobs per tile.
// A blob is the coded bytes of one channel of one tile; this layer never
// looks inside it. Each part also has string attributes (key -> value, any
// bytes), where the store keeps its per-part header fields.
//
// Layout (all integers little-endian, fixed width, written byte by byte):
//
//   offset        size  what
//   0             8     magic "LWSTORE\0"
//   8             4     u32 container version (2)
//   12            4     u32 reserved, written 0, ignored on read
//   16            ...   blobs, back to back, in the order they were put
//                       (not grid order: tiles are written as they finish)
//   index_offset  index_size  the index:
//                         u32 part count
//                         per part:
//                           u32 attribute count
//                           per attribute: u32 key length, key bytes,
//                                          u32 value length, value bytes
//                           u32 tiles_x, u32 tiles_y, u32 channels
//                           per blob, tile row by tile row, tile by tile,
//                           channel by channel:
//                             u64 offset, u64 size, u32 crc32 of the bytes
//   end - 32      32    the trailer:
//                         u64 index_offset, u64 index_size,
//                         u32 crc32 of the index bytes,
//                         u32 reserved (written 0, ignored on read),
//                         magic "LWEND\0\0\0"
//
// The index comes last because blobs arrive in any order and their sizes are
// known only once coded; the trailer has a fixed size so a reader finds the
// index from the end. The version sits at the start so that a newer file is
// recognised as newer even if its trailer has changed. The index ends where
// the trailer begins; every blob lies in [16, index_offset). Attribute keys
// within a part are unique; tiles_x, tiles_y and channels are 1..2^31-1.
// CRCs are zlib's crc32.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "store/byte_source.h"

namespace lw {

constexpr uint32_t kContainerVersion = 2;

using ContainerAttributes = std::map<std::string, std::string>;

struct ContainerPartLayout {
  ContainerAttributes attributes;
  int tiles_x = 1, tiles_y = 1, channels = 1;
};

class ContainerReader;

// Writes a container to a temporary next to `path`; commit() renames it into
// place. Blobs go to the file as soon as they are put, so memory holds only
// the index (20 bytes a blob).
class ContainerWriter {
 public:
  // Throws IoError: the temporary cannot be created (no such folder, no
  // permission) or written; a layout with a grid or channel count below 1.
  ContainerWriter(const std::string& path, std::vector<ContainerPartLayout> parts);
  ~ContainerWriter();  // without commit(): removes the temporary
  ContainerWriter(const ContainerWriter&) = delete;
  ContainerWriter& operator=(const ContainerWriter&) = delete;

  // The blob of channel `channel` of tile (tx, ty) of part `part`: `size`
  // bytes (0 allowed, `data` may then be null) written now. Any order, any thread; each blob once.
  // Throws IoError: a write error (disk full), coordinates outside the
  // layout, a blob put twice, a put after commit().
  void put(int part, int tx, int ty, int channel, const uint8_t* data, size_t size);

  // Copies a blob from `source` without decoding it; its checksum is
  // verified on the way (a merge does not spread damage). Thread-safe like put.
  void put_copy(int part, int tx, int ty, int channel, const ContainerReader& source, int source_part,
                int source_tx, int source_ty, int source_channel);
  // Copies every blob of `source_part` into `part`, same tile and channel;
  // the two grids and channel counts must match. Attributes are the layout's.
  void put_part_copy(int part, const ContainerReader& source, int source_part);

  // Checks that every blob was put, writes the index and trailer, renames.
  // Call once, after every put has returned. Throws IoError and then leaves
  // nothing under the final name.
  void commit();

  // Replaces a part's attributes before commit() (the index is written
  // last, so values known only at the end, such as a value range found
  // while streaming, can still go in). Thread-safe.
  void set_attributes(int part, ContainerAttributes attributes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads a container. The constructor reads and validates the trailer and the
// whole index, so a damaged or truncated file fails there; blobs are checked
// (crc32) as they are read.
class ContainerReader {
 public:
  // Throws IoError: unreadable, not a container, made by a newer Lenswave,
  // truncated, damaged index.
  explicit ContainerReader(std::shared_ptr<const ByteSource> source);
  ~ContainerReader();
  ContainerReader(const ContainerReader&) = delete;
  ContainerReader& operator=(const ContainerReader&) = delete;

  const std::string& path() const { return path_; }
  int parts() const;
  // All of these throw IoError for a part, tile or channel outside the file.
  const ContainerAttributes& attributes(int part) const;
  int tiles_x(int part) const;
  int tiles_y(int part) const;
  int channels(int part) const;
  uint64_t blob_size(int part, int tx, int ty, int channel) const;

  // The blob's bytes into *out (resized). Thread-safe (the source keeps no
  // position). Throws IoError: read error, checksum mismatch.
  void read_blob(int part, int tx, int ty, int channel, std::vector<uint8_t>* out) const;

  // Several blobs in one vectored read of the source (a remote source plans
  // them into few requests): blob i of `keys` into (*out)[i], each checked.
  struct BlobKey {
    int part = 0, tx = 0, ty = 0, channel = 0;
  };
  void read_blobs(const std::vector<BlobKey>& keys, std::vector<std::vector<uint8_t>>* out) const;

 private:
  struct Impl;
  std::shared_ptr<const ByteSource> source_;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// The 8 bytes a container starts with.
bool has_container_magic(const uint8_t* bytes, size_t size);

}  // namespace lw
