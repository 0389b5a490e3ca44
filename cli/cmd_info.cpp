#include <algorithm>
#include <cstdio>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "store/store.h"

namespace lw::cli {
namespace {

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o;
}

// "transform": [...], "keys": {...}, or null.
std::string georef_json(const GeoReference& g) {
  if (!g.valid) return "null";
  std::string o = "{\"transform\": [";
  char b[64];
  for (int i = 0; i < 6; ++i) {
    std::snprintf(b, sizeof b, "%s%.17g", i ? ", " : "", g.transform[i]);
    o += b;
  }
  o += "], \"keys\": {";
  for (size_t i = 0; i < g.keys.size(); ++i) {
    const GeoKey& k = g.keys[i];
    o += (i ? ", \"" : "\"") + json_escape(k.name) + "\": ";
    o += k.kind == GeoKey::kShort ? k.value : "\"" + json_escape(k.value) + "\"";
  }
  return o + "}}";
}

std::string georef_text(const GeoReference& g) {
  const auto& t = g.transform;
  char b[256];
  std::snprintf(b, sizeof b, "origin %.12g, %.12g, pixel %.12g x %.12g", t[0], t[3], t[1], t[5]);
  std::string o = b;
  if (t[2] != 0 || t[4] != 0) {
    std::snprintf(b, sizeof b, ", rotation terms %.12g, %.12g", t[2], t[4]);
    o += b;
  }
  for (const GeoKey& k : g.keys) o += "\n               " + k.name + " = " + k.value;
  return o;
}

}  // namespace

void add_info(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe a store: size, slices, filter, levels, pixel type, spacing");
  add_request_flags(cmd);
  auto in = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("STORE", *in, "Store (.lws or .exr)")->required();
  cmd->add_flag("--json", *json, "One JSON object instead of text");
  cmd->callback([=] {
    const auto s = open_store(*in);
    const PartHeader& h = s->header(0);
    float lo = h.value_min, hi = h.value_max;
    for (int p = 0; p < s->parts(); ++p) {
      lo = std::min(lo, s->header(p).value_min);
      hi = std::max(hi, s->header(p).value_max);
    }
    const uint64_t bytes = s->source().size();
    std::string channels;
    for (const std::string& c : h.channels) channels += (channels.empty() ? "" : ",") + c;
    const int first = s->header(0).slice, last = s->header(s->parts() - 1).slice;
    if (*json) {
      std::string ch;
      for (const std::string& c : h.channels) ch += (ch.empty() ? "\"" : ", \"") + json_escape(c) + "\"";
      std::printf(
          "{\"file\": \"%s\", \"bytes\": %lld, \"format_version\": %d, \"slices\": %d, \"first_slice\": %d, "
          "\"last_slice\": %d, \"slice_count\": %d, \"width\": %d, \"height\": %d, \"padded_width\": %d, "
          "\"padded_height\": %d, \"channels\": [%s], \"pixel_type\": \"%s\", \"value_min\": %g, \"value_max\": %g, "
          "\"filter\": \"%s\", \"levels\": %d, \"layout\": \"%s\", \"fit\": \"%s\", \"tile_size\": %d, "
          "\"compression\": \"%s\", \"spacing\": [%g, %g, %g], \"codec\": \"%s\", \"transform\": \"%s\", "
          "\"color\": \"%s\", \"georef\": %s, \"depthwise_levels\": %d, \"depthwise_filter\": \"%s\", \"depthwise_context\": %d}\n",
          json_escape(s->name()).c_str(), static_cast<long long>(bytes), h.format_version, s->parts(), first, last,
          h.slice_count, h.original_width, h.original_height, h.padded_width, h.padded_height, ch.c_str(),
          pixel_type_name(h.pixel_type), lo, hi, h.filter.c_str(), h.levels, layout_name(h.layout), fit_name(h.fit),
          h.tile_size, compression_label(h), h.spacing[0],
          h.spacing[1], h.spacing[2], store_codec_name(h.codec),
          transform_kind_name(h.transform), color_transform_name(h.color), georef_json(h.geo).c_str(),
          h.depthwise_levels, h.depthwise_filter.c_str(), h.depthwise_context);
      return;
    }
    std::printf("%s: Lenswave store, format %d, %.2f MiB\n", s->name().c_str(), h.format_version, bytes / 1048576.0);
    std::printf("  slices       %d (%d-%d of %d)\n", s->parts(), first, last, h.slice_count);
    std::printf("  size         %dx%d (transform %dx%d, fit %s)\n", h.original_width, h.original_height, h.padded_width,
                h.padded_height, fit_name(h.fit));
    std::printf("  channels     %s, %s, values %g..%g\n", channels.c_str(), pixel_type_name(h.pixel_type), lo, hi);
    std::printf("  transform    %s, %d levels, %s layout (coarse image %dx%d)\n", h.filter.c_str(), h.levels,
                layout_name(h.layout), h.padded_width >> h.levels, h.padded_height >> h.levels);
    std::printf("  storage      %s\n", storage_description(h).c_str());
    std::printf("  spacing      %g x %g x %g\n", h.spacing[0], h.spacing[1], h.spacing[2]);
    if (h.geo.valid) std::printf("  georef       %s\n", georef_text(h.geo).c_str());
    std::printf("  source       %s%s\n", h.source.c_str(), s->parts() > 1 ? " ..." : "");
  });
}

}  // namespace lw::cli
