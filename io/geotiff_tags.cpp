#include "io/geotiff_tags.h"

#include <tiffio.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "common/io_error.h"

namespace lw {
namespace {

enum : ttag_t {
  kPixelScale = 33550,
  kTiepoint = 33922,
  kTransformation = 34264,
  kKeyDirectory = 34735,
  kDoubleParams = 34736,
  kAsciiParams = 34737,
};
constexpr int kRasterTypeKey = 1025, kPixelIsArea = 1, kPixelIsPoint = 2;

// libtiff reads unknown tags, but writes only registered ones (as
// libgeotiff's xtiff.c registers them).
TIFFExtendProc g_parent = nullptr;
const TIFFFieldInfo kFields[] = {
    {kPixelScale, -1, -1, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelPixelScale")},
    {kTiepoint, -1, -1, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelTiepoint")},
    {kTransformation, -1, -1, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("ModelTransformation")},
    {kKeyDirectory, -1, -1, TIFF_SHORT, FIELD_CUSTOM, 1, 1, const_cast<char*>("GeoKeyDirectory")},
    {kDoubleParams, -1, -1, TIFF_DOUBLE, FIELD_CUSTOM, 1, 1, const_cast<char*>("GeoDoubleParams")},
    {kAsciiParams, -1, -1, TIFF_ASCII, FIELD_CUSTOM, 1, 0, const_cast<char*>("GeoAsciiParams")},
};
void extend(TIFF* tif) {
  TIFFMergeFieldInfo(tif, kFields, sizeof(kFields) / sizeof(kFields[0]));
  if (g_parent) g_parent(tif);
}
void register_tags() {
  static std::once_flag once;
  std::call_once(once, [] { g_parent = TIFFSetTagExtender(extend); });
}

std::vector<double> doubles(TIFF* tif, ttag_t tag) {
  uint16_t n = 0;
  double* v = nullptr;
  if (TIFFGetField(tif, tag, &n, &v) != 1 || !v) return {};
  return std::vector<double>(v, v + n);
}

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::string geokey_name(int id) {
  static const std::map<int, const char*> names = {
      {1024, "GTModelTypeGeoKey"},        {1025, "GTRasterTypeGeoKey"},       {1026, "GTCitationGeoKey"},
      {2048, "GeographicTypeGeoKey"},     {2049, "GeogCitationGeoKey"},       {2050, "GeogGeodeticDatumGeoKey"},
      {2051, "GeogPrimeMeridianGeoKey"},  {2052, "GeogLinearUnitsGeoKey"},    {2054, "GeogAngularUnitsGeoKey"},
      {2056, "GeogEllipsoidGeoKey"},      {2057, "GeogSemiMajorAxisGeoKey"},  {2058, "GeogSemiMinorAxisGeoKey"},
      {2059, "GeogInvFlatteningGeoKey"},  {3072, "ProjectedCSTypeGeoKey"},    {3073, "PCSCitationGeoKey"},
      {3074, "ProjectionGeoKey"},         {3075, "ProjCoordTransGeoKey"},     {3076, "ProjLinearUnitsGeoKey"},
      {4096, "VerticalCSTypeGeoKey"},     {4097, "VerticalCitationGeoKey"},   {4098, "VerticalDatumGeoKey"},
      {4099, "VerticalUnitsGeoKey"}};
  const auto it = names.find(id);
  return it != names.end() ? it->second : "GeoKey" + std::to_string(id);
}

GeoReference read_geotiff_tags(const std::string& path) {
  register_tags();
  GeoReference g;
  TIFFErrorHandler oe = TIFFSetErrorHandler(nullptr), ow = TIFFSetWarningHandler(nullptr);
  TIFF* tif = TIFFOpen(path.c_str(), "r");
  TIFFSetErrorHandler(oe);
  TIFFSetWarningHandler(ow);
  if (!tif) return g;
  const std::vector<double> scale = doubles(tif, kPixelScale), tie = doubles(tif, kTiepoint),
                            m = doubles(tif, kTransformation);
  if (m.size() == 16) {
    g.transform = {m[3], m[0], m[1], m[7], m[4], m[5]};
    g.valid = true;
  } else if (scale.size() >= 2 && tie.size() >= 6) {
    g.transform = {tie[3] - tie[0] * scale[0], scale[0], 0, tie[4] + tie[1] * scale[1], 0, -scale[1]};
    g.valid = true;
  }
  uint16_t n = 0;
  uint16_t* dir = nullptr;
  const std::vector<double> dparams = doubles(tif, kDoubleParams);
  char* ascii = nullptr;
  if (TIFFGetField(tif, kAsciiParams, &ascii) != 1) ascii = nullptr;
  const std::string aparams = ascii ? ascii : "";
  bool point = false;
  if (TIFFGetField(tif, kKeyDirectory, &n, &dir) == 1 && dir && n >= 4) {
    const int keys = dir[3];
    for (int k = 0; k < keys && 4 + 4 * k + 3 < n; ++k) {
      const uint16_t* e = dir + 4 + 4 * k;
      GeoKey key;
      key.id = e[0];
      key.name = geokey_name(key.id);
      const int count = e[2], at = e[3];
      if (e[1] == 0) {
        key.kind = GeoKey::kShort;
        key.value = std::to_string(at);
        if (key.id == kRasterTypeKey && at == kPixelIsPoint) {
          point = true;
          key.value = std::to_string(kPixelIsArea);  // the transform below is made PixelIsArea
        }
      } else if (e[1] == kDoubleParams) {
        key.kind = GeoKey::kDouble;
        for (int i = 0; i < count && at + i < static_cast<int>(dparams.size()); ++i)
          key.value += (i ? " " : "") + fmt(dparams[at + i]);
      } else if (e[1] == kAsciiParams) {
        key.kind = GeoKey::kAscii;
        if (at < static_cast<int>(aparams.size())) key.value = aparams.substr(at, count);
        while (!key.value.empty() && (key.value.back() == '|' || key.value.back() == '\0')) key.value.pop_back();
      } else if (e[1] == kKeyDirectory) {
        key.kind = GeoKey::kShort;
        for (int i = 0; i < count && e[3] + i < n; ++i) key.value += (i ? " " : "") + std::to_string(dir[e[3] + i]);
      } else {
        continue;
      }
      g.keys.push_back(key);
    }
  }
  if (g.valid && point) {  // raster (0, 0) is the first pixel's centre: move it to its corner
    g.transform[0] -= 0.5 * g.transform[1] + 0.5 * g.transform[2];
    g.transform[3] -= 0.5 * g.transform[4] + 0.5 * g.transform[5];
  }
  TIFFClose(tif);
  return g;
}

void write_geotiff_tags(const std::string& file, const std::string& shown, const GeoReference& g) {
  register_tags();
  TIFFErrorHandler oe = TIFFSetErrorHandler(nullptr), ow = TIFFSetWarningHandler(nullptr);
  TIFF* tif = TIFFOpen(file.c_str(), "r+");
  TIFFSetErrorHandler(oe);
  TIFFSetWarningHandler(ow);
  if (!tif) throw IoError(shown, "cannot reopen the TIFF to add its GeoTIFF tags");
  const auto& t = g.transform;
  bool ok = true;
  if (t[2] == 0 && t[4] == 0) {
    const double scale[3] = {t[1], -t[5], 0}, tie[6] = {0, 0, 0, t[0], t[3], 0};
    ok &= TIFFSetField(tif, kPixelScale, 3, scale) == 1;
    ok &= TIFFSetField(tif, kTiepoint, 6, tie) == 1;
  } else {
    const double m[16] = {t[1], t[2], 0, t[0], t[4], t[5], 0, t[3], 0, 0, 0, 0, 0, 0, 0, 1};
    ok &= TIFFSetField(tif, kTransformation, 16, m) == 1;
  }
  std::vector<uint16_t> dir = {1, 1, 0, 0};
  std::vector<double> dparams;
  std::string aparams;
  bool has_raster_type = false;
  for (const GeoKey& k : g.keys) {
    if (k.id == kRasterTypeKey) has_raster_type = true;
    if (k.kind == GeoKey::kShort) {
      const long v = std::strtol(k.value.c_str(), nullptr, 10);
      dir.insert(dir.end(), {static_cast<uint16_t>(k.id), 0, 1, static_cast<uint16_t>(v)});
    } else if (k.kind == GeoKey::kDouble) {
      const size_t at = dparams.size();
      const char* p = k.value.c_str();
      char* end = nullptr;
      for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
        dparams.push_back(v);
        p = end;
      }
      dir.insert(dir.end(), {static_cast<uint16_t>(k.id), static_cast<uint16_t>(kDoubleParams),
                             static_cast<uint16_t>(dparams.size() - at), static_cast<uint16_t>(at)});
    } else {
      const size_t at = aparams.size();
      aparams += k.value + "|";
      dir.insert(dir.end(), {static_cast<uint16_t>(k.id), static_cast<uint16_t>(kAsciiParams),
                             static_cast<uint16_t>(k.value.size() + 1), static_cast<uint16_t>(at)});
    }
  }
  if (!has_raster_type)  // the transform is PixelIsArea; say so
    dir.insert(dir.begin() + 4, {static_cast<uint16_t>(kRasterTypeKey), 0, 1, static_cast<uint16_t>(kPixelIsArea)});
  dir[3] = static_cast<uint16_t>((dir.size() - 4) / 4);
  // Keys sorted by id, as the specification requires.
  std::vector<std::array<uint16_t, 4>> entries;
  for (size_t i = 4; i < dir.size(); i += 4) entries.push_back({dir[i], dir[i + 1], dir[i + 2], dir[i + 3]});
  std::sort(entries.begin(), entries.end());
  for (size_t i = 0; i < entries.size(); ++i)
    for (int j = 0; j < 4; ++j) dir[4 + 4 * i + j] = entries[i][j];
  ok &= TIFFSetField(tif, kKeyDirectory, static_cast<int>(dir.size()), dir.data()) == 1;
  if (!dparams.empty()) ok &= TIFFSetField(tif, kDoubleParams, static_cast<int>(dparams.size()), dparams.data()) == 1;
  if (!aparams.empty()) ok &= TIFFSetField(tif, kAsciiParams, aparams.c_str()) == 1;
  ok &= TIFFRewriteDirectory(tif) == 1;
  TIFFClose(tif);
  if (!ok) throw IoError(shown, "cannot write the GeoTIFF tags");
}

}  // namespace lw
