#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <random>

#include "io/io_error.h"

namespace lw {

namespace {
std::string with_tag(const std::string& path, const std::string& tag) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + tag;
  return path.substr(0, dot) + tag + path.substr(dot);
}
}  // namespace

AtomicFile::AtomicFile(const std::string& final_path) : final_(final_path) {
  std::random_device rd;
  temp_ = with_tag(final_path, ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(rd() % 100000));
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw IoError(final_, std::string("cannot rename finished output into place: ") + std::strerror(errno));
  committed_ = true;
}

void write_stream_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  std::ofstream out(file.temp_path(), std::ios::binary);
  if (!out) throw IoError(path, std::string("cannot write: ") + std::strerror(errno));
  write(out);
  out.close();
  if (!out) throw IoError(path, "cannot write (disk full?)");
  file.commit();
}

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/'), dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return e;
}

}  // namespace lw
