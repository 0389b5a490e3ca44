// libpng's messages kept instead of printed (io/quiet_png.cpp); part of
// liblenswave_oiio.so.
#pragma once
#include <string>

namespace lw {

// The last libpng error (or first warning) of this thread since the last
// call, "" when none; clears it.
std::string take_png_message();

}  // namespace lw
