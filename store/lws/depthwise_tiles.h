// The tiles of a format-4 store's slices from its parts' tiles: part p holds
// position p of its group's transform along z (wavelet/depthwise_lifting.h)
// of the slices' 2D coefficients, pointwise, so tile (tx, ty) of slice s
// comes from tile (tx, ty) of the parts in s's z-cone: those are decoded,
// inverted along z, and every slice of the group the decoded parts cover is
// handed on (a scrub through the stack then decodes each tile once).
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "store/part_header.h"
#include "store/store.h"

namespace lw {

using TileDelivery = std::function<void(const TileKey&, std::shared_ptr<const TileSamples>)>;
// Decodes the stored tiles `keys` (distinct, sorted), whole, handing each on.
using StoredTileDecoder = std::function<void(const std::vector<TileKey>& keys, const TileDelivery& deliver)>;

// Slice tiles `keys` of a store of `parts` parts, the first with header
// `h0` (depthwise_levels > 0), through `decode_stored`. Returns the stored tiles
// decoded. Throws IoError (from the decoder) or WaveletError.
long long decode_depthwise_tiles(const PartHeader& h0, int parts, const std::vector<TileKey>& keys,
                                 const StoredTileDecoder& decode_stored, const TileDelivery& deliver);

}  // namespace lw
