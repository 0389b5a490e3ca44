// Loading a Lenswave module (a shared library that wraps one heavy library:
// liblenswave_oiio.so, liblenswave_gdal.so) on first use, so commands that
// never need that library never pay for its start-up.
#pragma once
#include <string>

namespace lw {

// dlopens `file_name` from (in order) the path in environment variable
// `env_var` (then only that), the executable's folder, ../lib/lenswave beside
// it, the folder of the shared library holding this code (a Python extension),
// and `build_path` (the build tree); returns the address of its symbol
// `entry`. `what` names the library in errors ("OpenImageIO"), `purpose`
// what it is for ("reading or writing images other than stores"). Throws
// IoError naming the module when it cannot be found or loaded.
void* load_module_entry(const std::string& file_name, const char* env_var, const char* build_path, const char* entry,
                        const std::string& what, const std::string& purpose);

}  // namespace lw
