// OpenEXR compresses and decompresses its blocks on a
// global thread pool, which is empty unless sized.
#pragma once

namespace lw {

// Sizes OpenEXR's pool to hardware_threads() (every core, or LENSWAVE_THREADS),
// once per process (later calls do nothing).
void use_all_cores_for_openexr();

}  // namespace lw
