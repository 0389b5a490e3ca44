// A walk over an OpenEXR file's headers before OpenEXR reads them: OpenEXR
// 3.1 allocates whatever an attribute's size field says, so one damaged byte
// makes it ask for gigabytes for a small file.
#pragma once
#include <cstddef>
#include <cstdint>

#include "store/byte_source.h"

namespace lw {

// Throws IoError naming the source when it is not OpenEXR, or an attribute
// of any part's header is larger than the rest of the file, or the headers
// do not end inside the file.
void check_exr_headers(const ByteSource& source);

// Whether `bytes` start with OpenEXR's magic number.
bool has_openexr_magic(const uint8_t* bytes, size_t size);

}  // namespace lw
