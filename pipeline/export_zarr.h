// A store as OME-Zarr (NGFF), the levels as its multiscales: written in
// pipeline/export_zarr.cpp.
#pragma once
#include <string>

#include "store/store.h"

namespace lw {
struct ExportOptions;
void export_ome_zarr(const StoreReader& store, const std::string& out, const ExportOptions& o);
}  // namespace lw
