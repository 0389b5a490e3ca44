// exr_output_compressions PPM THREADS [ROUNDS]: the choice behind
// `reconstruct -o x.exr` (PIZ): the 8-bit PPM written as `reconstruct`
// writes level 0 (half RGB scaled to 0..1, scanlines, 64-row writePixels)
// with each OpenEXR compression, on THREADS of OpenEXR's pool, rounds
// interleaved; prints seconds and bytes of each.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <half.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MOSAIC.ppm THREADS [ROUNDS]\n", argv[0]);
    return 2;
  }
  FILE* f = std::fopen(argv[1], "rb");
  int w = 0, h = 0, maxval = 0;
  if (!f || std::fscanf(f, "P6 %d %d %d", &w, &h, &maxval) != 3 || maxval != 255) {
    std::fprintf(stderr, "%s: not an 8-bit binary PPM\n", argv[1]);
    return 1;
  }
  std::fgetc(f);
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<unsigned char> px(n * 3);
  if (std::fread(px.data(), 1, px.size(), f) != px.size()) return 1;
  std::fclose(f);
  std::vector<half> planes(n * 3);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) planes[c * n + i] = half(px[i * 3 + c] / 255.0f);
  Imf::setGlobalThreadCount(std::atoi(argv[2]));
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 3;
  const struct {
    const char* name;
    Imf::Compression c;
    int level;  // zip levels (0: OpenEXR's default)
  } choices[] = {{"piz", Imf::PIZ_COMPRESSION, 0},  {"zip", Imf::ZIP_COMPRESSION, 0},   {"zip-1", Imf::ZIP_COMPRESSION, 1},
                 {"zip-3", Imf::ZIP_COMPRESSION, 3}, {"zips-1", Imf::ZIPS_COMPRESSION, 1}, {"rle", Imf::RLE_COMPRESSION, 0},
                 {"none", Imf::NO_COMPRESSION, 0}};
  const char* names[3] = {"R", "G", "B"};
  const std::string out = "/tmp/exr_output_compressions.exr";
  for (int r = 0; r < rounds; ++r)
    for (const auto& k : choices) {
      const auto t0 = std::chrono::steady_clock::now();
      {
        Imf::Header header(w, h);
        header.compression() = k.c;
        if (k.level) header.zipCompressionLevel() = k.level;
        for (const char* c : names) header.channels().insert(c, Imf::Channel(Imf::HALF));
        Imf::OutputFile file(out.c_str(), header);
        Imf::FrameBuffer fb;
        for (int c = 0; c < 3; ++c)
          fb.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(planes.data() + c * n), sizeof(half),
                                         sizeof(half) * w));
        file.setFrameBuffer(fb);
        for (int y = 0; y < h; y += 64) file.writePixels(std::min(64, h - y));
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      struct stat st {};
      stat(out.c_str(), &st);
      std::printf("round %d %-7s %6.3f s %6.2f MB\n", r, k.name, s, st.st_size / 1e6);
    }
  std::remove(out.c_str());
  return 0;
}
