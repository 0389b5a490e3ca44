// The part header of store format 2 as the container's text attributes
// (the keys of store/part_header.h, values as text) and back.
#pragma once
#include <map>
#include <string>

#include "store/part_header.h"

namespace lw {

std::map<std::string, std::string> to_attributes(const PartHeader& h);
// Validates everything (sizes, levels, channels, tiles) and throws IoError
// naming `path` for anything a store cannot be.
PartHeader from_attributes(const std::map<std::string, std::string>& a, const std::string& path);

}  // namespace lw
