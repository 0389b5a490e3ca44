// The container of the compact store: one file, several parts (one per
// slice), each part a grid of tiles_x x tiles_y tiles with `channels` blobs
// per tile. A blob is the coded bytes of one channel of one tile; this layer
// never looks inside it. Each part also has string attributes (key -> value,
// any bytes), where the store keeps its per-part header fields.
// Format 3 is written; formats 2 and 3 are read. All integers little-endian,
// fixed width, written byte by byte. CRCs are zlib's crc32.
//
// Format 3 (for reading over a network: a window is a few contiguous runs,
// and opening reads only the end of the file):
//
//   offset        size  what
//   0             8     magic "LWSTORE\0"
//   8             4     u32 container version (3)
//   12            4     u32 reserved, written 0, ignored on read
//   16            ...   blobs: part by part; within a part tile by tile in
//                       Morton order (store/lws/tile_order.h: 8x8-tile
//                       bricks in Morton order, and so on up), a tile's
//                       channels adjacent; back to back, no gaps
//   pages_offset  ...   index pages: part by part, page by page. Page k of a
//                       part covers tiles [k*page_tiles, (k+1)*page_tiles)
//                       of its Morton order (the last page fewer); per
//                       blob of those tiles, in file order:
//                         u32 size, u32 crc32 of the bytes
//                       (a blob's offset is its page's data offset plus
//                       the sizes before it in the page)
//   root_offset   root_size  the root directory:
//                         u32 part count
//                         per part:
//                           u32 attribute count
//                           per attribute: u32 key length, key bytes,
//                                          u32 value length, value bytes
//                           u32 tiles_x, u32 tiles_y, u32 channels
//                           u32 page_tiles (4096: an aligned 64x64-tile square)
//                           per page, ceil(tiles_x * tiles_y / page_tiles):
//                             u64 data offset (its first blob), u64 data size
//                             (its blobs' bytes), u64 page offset, u32 crc32
//                             of the page
//   end - 32      32    the trailer:
//                         u64 root_offset, u64 root_size,
//                         u32 crc32 of the root directory,
//                         u32 container version (3),
//                         magic "LWEND\0\0\0"
//
// Why: a flat index costs 20 bytes a blob (~490 MB a channel at 10^11
// pixels) and tiles in the order they finished scatter a window over the
// file. Here the root costs 28 bytes per 4096 tiles, so a reader opens from
// the end alone: the trailer says the version and where the root is, and
// the last 16 KiB (one read; a remote source's one suffix request) usually
// hold both; it never reads offset 0. Index pages are read when a tile's
// entry is first needed, several in one vectored read, and kept. Morton
// order makes a window's tiles, and its index entries, a few contiguous
// runs. Blobs, pages and root follow each other without gaps, so the reader
// checks every offset against its neighbours. The order of the bytes comes
// from the layout alone (the writer spills puts to an unlinked temporary
// and places them at commit), so the same content gives the same file
// whatever the order or threads of the puts: a merge of parts built
// elsewhere is byte-identical to a one-machine build.
//
// Format 2 (read only; tests can still write it):
//
//   offset        size  what
//   0             8     magic "LWSTORE\0"
//   8             4     u32 container version (2)
//   12            4     u32 reserved, written 0, ignored on read
//   16            ...   blobs, back to back (written by Lenswave 0.1 in the
//                       order they were put; now in grid order)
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
//                         u32 reserved (written 0; format 3's version field),
//                         magic "LWEND\0\0\0"
//
// The index comes last because blobs' sizes are known only once coded; the
// trailer has a fixed size so a reader finds the index from the end. A
// trailer whose version field is 0 is format 2's: the reader then checks the
// version at the start, so that an older reader (which ignores the field)
// still recognises a format-3 file as newer. The index ends where the
// trailer begins; every blob lies in [16, index_offset). Attribute keys
// within a part are unique; tiles_x, tiles_y and channels are 1..2^31-1.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "store/byte_source.h"

namespace lw {

constexpr uint32_t kContainerVersion = 3;  // written; 2 and 3 are read

using ContainerAttributes = std::map<std::string, std::string>;

struct ContainerPartLayout {
  ContainerAttributes attributes;
  int tiles_x = 1, tiles_y = 1, channels = 1;
};

class ContainerReader;

// Writes a container to a temporary next to `path`; commit() renames it into
// place. Blobs go to an unlinked spill file as soon as they are put, so
// memory holds only the index (28 bytes a blob, 8 more while commit()
// writes the index pages); commit() copies them into the file's order
// (copy_file_range: in the kernel, no buffer). The disk holds the blobs
// twice until commit() returns. Blobs copied from another container in a
// local file (a merge) are not spilled: commit() copies them straight from
// that file, runs of blobs adjacent there in one copy_file_range.
class ContainerWriter {
 public:
  // Throws IoError: the temporary cannot be created (no such folder, no
  // permission) or written; a layout with a grid or channel count below 1.
  // `version` 2 is for tests of the format-2 reader.
  ContainerWriter(const std::string& path, std::vector<ContainerPartLayout> parts,
                  uint32_t version = kContainerVersion);
  ~ContainerWriter();  // without commit(): removes the temporary
  ContainerWriter(const ContainerWriter&) = delete;
  ContainerWriter& operator=(const ContainerWriter&) = delete;

  // The blob of channel `channel` of tile (tx, ty) of part `part`: `size`
  // bytes (0 allowed, `data` may then be null) written now. Any order, any thread; each blob once.
  // Throws IoError: a write error (disk full), coordinates outside the
  // layout, a blob put twice, a put after commit().
  void put(int part, int tx, int ty, int channel, const uint8_t* data, size_t size);

  // Copies a blob from `source` without decoding it. From a local file
  // (FileByteSource) it is copied by reference: commit() copies the bytes
  // in the kernel, never reading them, and the checksum of the source's
  // index goes along, so a damaged blob fails where the result is read
  // (checking it here would cost a pass over the bytes: crc32 runs at
  // about the speed of the copy). `source` stays open until commit(). From
  // other sources the blob is read and checked now. Thread-safe like put.
  void put_copy(int part, int tx, int ty, int channel, const ContainerReader& source, int source_part,
                int source_tx, int source_ty, int source_channel);
  // Copies every blob of `source_part` into `part`, same tile and channel;
  // the two grids and channel counts must match. Attributes are the layout's.
  void put_part_copy(int part, const ContainerReader& source, int source_part);

  // Checks that every blob was put, places the blobs in the file's order,
  // writes the index and trailer, renames.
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
// index (format 3: the root directory; its pages when first needed, each
// checked then), so a damaged or truncated file fails there; blobs are
// checked (crc32) as they are read.
class ContainerReader {
 public:
  // Throws IoError: unreadable, not a container, made by a newer Lenswave,
  // truncated, damaged index.
  explicit ContainerReader(std::shared_ptr<const ByteSource> source);
  ~ContainerReader();
  ContainerReader(const ContainerReader&) = delete;
  ContainerReader& operator=(const ContainerReader&) = delete;

  const std::string& path() const { return path_; }
  uint32_t version() const;  // 2 or 3
  int parts() const;
  // All of these throw IoError for a part, tile or channel outside the file.
  const ContainerAttributes& attributes(int part) const;
  int tiles_x(int part) const;
  int tiles_y(int part) const;
  int channels(int part) const;
  // Format 3 reads the index page of the blob first when needed (and
  // throws IoError for a damaged one).
  uint64_t blob_size(int part, int tx, int ty, int channel) const;
  uint64_t blob_offset(int part, int tx, int ty, int channel) const;  // in the file
  struct BlobEntry {
    uint64_t offset = 0, size = 0;  // in the file
    uint32_t crc = 0;               // crc32 of the bytes, as the index holds it
  };
  BlobEntry blob_entry(int part, int tx, int ty, int channel) const;
  // The bytes read (a writer copying blobs by reference keeps it open).
  const std::shared_ptr<const ByteSource>& shared_source() const { return source_; }

  // The blob's bytes into *out (resized). Thread-safe (the source keeps no
  // position). Throws IoError: read error, checksum mismatch.
  void read_blob(int part, int tx, int ty, int channel, std::vector<uint8_t>* out) const;

  // Several blobs in one vectored read of the source (a remote source plans
  // them into few requests): blob i of `keys` into (*out)[i], each checked.
  struct BlobKey {
    int part = 0, tx = 0, ty = 0, channel = 0;
  };
  // Index pages first, as fetch_index.
  void read_blobs(const std::vector<BlobKey>& keys, std::vector<std::vector<uint8_t>>* out) const;
  // Reads every index page these blobs need and are not read yet, in one
  // vectored read (format 3; format 2 holds its whole index). Thread-safe.
  void fetch_index(const std::vector<BlobKey>& keys) const;

 private:
  struct Impl;
  std::shared_ptr<const ByteSource> source_;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// The 8 bytes a container starts with.
bool has_container_magic(const uint8_t* bytes, size_t size);
// Whether `bytes` (the last `size` bytes of a file) end with the container's
// end marker: how open_store knows a store from its tail.
bool has_container_end_marker(const uint8_t* bytes, size_t size);

}  // namespace lw
