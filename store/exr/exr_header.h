// Internal to store/exr/: PartHeader <-> OpenEXR header attributes.
#pragma once
#include <ImfHeader.h>

#include <string>

#include "store/part_header.h"

namespace lw {

Imf::Header to_exr_header(const PartHeader& h);
// Throws IoError naming `path` for anything that is not a readable
// Lenswave part of a version this build understands.
PartHeader from_exr_header(const Imf::Header& hdr, const std::string& path);

}  // namespace lw
