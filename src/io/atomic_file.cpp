#include "slung/io/atomic_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace slung::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& final_path)
    : final_(final_path), tmp_(final_path.string() + ".tmp") {
  f_ = std::fopen(tmp_.c_str(), "w");
  if (!f_)
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", tmp_.string(), std::strerror(errno)));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicFile::fail(const char* what) {
  const int err = errno;
  // The handle is closed once, here; the destructor then only removes nothing.
  if (f_) std::fclose(f_);
  f_ = nullptr;
  std::error_code ec;
  fs::remove(tmp_, ec);
  throw std::runtime_error(
      fmt::format("cannot write {}: {} ({})", final_.string(), what, std::strerror(err)));
}

void AtomicFile::write(const void* data, std::size_t n) {
  if (!f_) throw std::runtime_error(fmt::format("cannot write {}: closed", final_.string()));
  if (n > 0 && std::fwrite(data, 1, n, f_) != n) fail("short write");
}

void AtomicFile::commit() {
  if (!f_) throw std::runtime_error(fmt::format("cannot write {}: closed", final_.string()));
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail("flush failed");
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fclose(f) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp_, ec);
    throw std::runtime_error(
        fmt::format("cannot write {}: close failed ({})", final_.string(), std::strerror(err)));
  }
  std::error_code ec;
  fs::rename(tmp_, final_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp_, ignored);
    throw std::runtime_error(
        fmt::format("cannot write {}: rename failed ({})", final_.string(), ec.message()));
  }
}

void write_text_file(const fs::path& p, const std::string& text) {
  AtomicFile f(p);
  f.write(text);
  f.commit();
}

}  // namespace slung::io
