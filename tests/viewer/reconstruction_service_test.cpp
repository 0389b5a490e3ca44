// The viewer's reconstruction workers: a store whose file is replaced under
// them (SourceChangedError from its byte source) is reported as such, so the
// viewer opens it again, instead of as an ordinary failure.
#include "viewer/reconstruction_service.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <iterator>

#include "io/image_io.h"
#include "io/slice_source.h"
#include "pipeline/store_build.h"
#include "store/byte_source.h"
#include "tests/io/io_test_util.h"
#include "tests/test_util.h"

namespace lw {
namespace {

// A store's bytes that start failing on demand: as a replaced URL does, or
// with an ordinary read error.
class FailingSource : public ByteSource {
 public:
  explicit FailingSource(std::vector<uint8_t> bytes) : inner_(std::move(bytes), "http://host/s.lws") {}
  const std::string& name() const override { return inner_.name(); }
  uint64_t size() const override { return inner_.size(); }
  size_t read_at(uint64_t offset, size_t n, void* dst) const override {
    if (fail == kReplaced) throw SourceChangedError(name(), "changed on the server since it was opened; open it again");
    if (fail == kReadError) throw IoError(name(), "HTTP 500 after 5 tries");
    return inner_.read_at(offset, n, dst);
  }
  enum { kNone, kReplaced, kReadError };
  mutable std::atomic<int> fail{kNone};

 private:
  MemoryByteSource inner_;
};

std::vector<uint8_t> built_store(const std::string& name) {
  const std::string dir = test::temp_dir("reconstruction_service");
  write_image(dir + "/in.png", test::noise_image(96, 80, {"Y"}, PixelType::kUInt8, 7), PixelType::kUInt8);
  StoreBuildOptions o;
  o.build.levels = 3;
  o.build.tile_size = 16;
  build_store(*open_slices({dir + "/in.png"}), dir + "/" + name, o);
  std::ifstream f(dir + "/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

TEST(ReconstructionService, AReplacedStoreIsReportedSoTheViewerReopensIt) {
  auto source = std::make_shared<FailingSource>(built_store("s.lws"));
  std::shared_ptr<const StoreReader> store = open_store(source);
  viewer::ReconstructionService service(store, 1);
  // Before: contexts arrive, nothing is reported.
  while (!service.context(0, 2)) service.wait_idle();
  EXPECT_FALSE(service.take_source_changed());
  EXPECT_EQ(service.take_error(), "");
  // After: a request fails, is reported as a replaced store once, and no
  // bytes of the new file reach the image.
  source->fail = FailingSource::kReplaced;
  EXPECT_EQ(service.context(0, 1), nullptr);
  service.wait_idle();
  EXPECT_EQ(service.context(0, 1), nullptr);
  EXPECT_TRUE(service.take_source_changed());
  EXPECT_FALSE(service.take_source_changed());
  EXPECT_NE(service.take_error().find("changed on the server"), std::string::npos);
}

TEST(ReconstructionService, AnOrdinaryFailureIsNotAReplacedStore) {
  auto source = std::make_shared<FailingSource>(built_store("t.lws"));
  std::shared_ptr<const StoreReader> store = open_store(source);
  viewer::ReconstructionService service(store, 1);
  source->fail = FailingSource::kReadError;
  EXPECT_EQ(service.context(0, 1), nullptr);
  service.wait_idle();
  EXPECT_NE(service.take_error().find("HTTP 500"), std::string::npos);
  EXPECT_FALSE(service.take_source_changed());
}

}  // namespace
}  // namespace lw
