// A walk over an OpenEXR file's headers before OpenEXR reads them: OpenEXR
// 3.1 allocates whatever an attribute's size field says, so one damaged byte
// makes it ask for gigabytes for a small file.
#pragma once
#include <string>

namespace lw {

// Throws IoError naming `path` when the file is not OpenEXR, or an attribute
// of any part's header is larger than the rest of the file, or the headers
// do not end inside the file.
void check_exr_headers(const std::string& path);

// Whether the file starts with OpenEXR's magic number (false when unreadable).
bool has_openexr_magic(const std::string& path);

}  // namespace lw
