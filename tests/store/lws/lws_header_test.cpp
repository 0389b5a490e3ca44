// The compact store's header as text attributes: format 4's depthwise
// attributes round trip, and what a reader must refuse.
#include "store/lws/lws_header.h"

#include <gtest/gtest.h>

#include "common/io_error.h"

namespace lw {
namespace {

PartHeader integer_header() {
  PartHeader h;
  h.codec = StoreCodec::kCompact;
  h.format_version = 3;
  h.filter = "bior2.2";
  h.levels = 3;
  h.original_width = h.padded_width = 64;
  h.original_height = h.padded_height = 64;
  h.pixel_type = PixelType::kUInt16;
  h.channels = {"Y"};
  h.slice_count = 4;
  h.transform = TransformKind::kInteger;
  return h;
}

void expect_refused(const std::map<std::string, std::string>& a, const std::string& words) {
  try {
    from_attributes(a, "x.lws");
    ADD_FAILURE() << "read a header that says " << words;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(LwsHeader, DepthwiseAttributesRoundTripAsFormat4) {
  PartHeader h = integer_header();
  EXPECT_EQ(to_attributes(h).at("lenswave.formatVersion"), "3");  // per slice: as before
  EXPECT_EQ(to_attributes(h).count("lenswave.depthwiseLevels"), 0u);
  h.depthwise_levels = 2;
  h.depthwise_filter = "haar";
  h.depthwise_context = 1;
  const auto a = to_attributes(h);
  EXPECT_EQ(a.at("lenswave.formatVersion"), "4");
  const PartHeader back = from_attributes(a, "x.lws");
  EXPECT_EQ(back.format_version, 4);
  EXPECT_EQ(back.depthwise_levels, 2);
  EXPECT_EQ(back.depthwise_filter, "haar");
  EXPECT_EQ(back.depthwise_context, 1);
  EXPECT_EQ(from_attributes(to_attributes(integer_header()), "x.lws").depthwise_levels, 0);
}

TEST(LwsHeader, RefusesNewerFormatsAndDepthwiseAttributesThatDoNotFit) {
  PartHeader h = integer_header();
  h.depthwise_levels = 2;
  h.depthwise_filter = "haar";
  const auto good = to_attributes(h);
  auto a = good;
  a["lenswave.formatVersion"] = "5";
  expect_refused(a, "newer Lenswave (store format 5; this one reads up to 4)");
  a = good;
  a.erase("lenswave.depthwiseLevels");
  expect_refused(a, "lacks lenswave.depthwiseLevels");
  a = good;
  a["lenswave.depthwiseFilter"] = "nonesuch";
  expect_refused(a, "lenswave.depthwiseFilter");
  a = good;
  a["lenswave.depthwiseContext"] = "4";  // deeper than the 3 levels
  expect_refused(a, "lenswave.depthwiseContext");
  a = good;
  a["lenswave.formatVersion"] = "3";  // depthwise attributes in a per-slice store
  expect_refused(a, "lenswave.formatVersion");
}

}  // namespace
}  // namespace lw
