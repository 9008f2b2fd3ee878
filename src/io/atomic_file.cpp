#include "slung/io/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "slung/io/run_folder.hpp"

namespace slung::io {

namespace fs = std::filesystem;

namespace {
// FINAL.tmp.PID.N: unique per process and per file, so two writers never share a temporary.
fs::path temporary_name(const fs::path& final_path) {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}.tmp.{}.{}", final_path.string(), ::getpid(), counter++);
}
}  // namespace

AtomicFile::AtomicFile(const fs::path& final_path)
    : final_(final_path), tmp_(temporary_name(final_path)) {
  f_ = std::fopen(tmp_.c_str(), "w");
  if (!f_)
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", short_path(final_.string()), std::strerror(errno)));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  if (f_ || closed_) {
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
  throw std::runtime_error(fmt::format("cannot write {}: {} ({})", short_path(final_.string()),
                                       what, std::strerror(err)));
}

void AtomicFile::write(const void* data, std::size_t n) {
  if (!f_)
    throw std::runtime_error(fmt::format("cannot write {}: closed", short_path(final_.string())));
  if (n > 0 && std::fwrite(data, 1, n, f_) != n) fail("short write");
}

void AtomicFile::close() {
  if (!f_)
    throw std::runtime_error(fmt::format("cannot write {}: closed", short_path(final_.string())));
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail("flush failed");
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fclose(f) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(tmp_, ec);
    throw std::runtime_error(fmt::format("cannot write {}: close failed ({})",
                                         short_path(final_.string()), std::strerror(err)));
  }
  closed_ = true;
}

void AtomicFile::publish() {
  if (!closed_)
    throw std::runtime_error(
        fmt::format("cannot write {}: not closed", short_path(final_.string())));
  closed_ = false;
  std::error_code ec;
  fs::rename(tmp_, final_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp_, ignored);
    throw std::runtime_error(fmt::format("cannot write {}: rename failed ({})",
                                         short_path(final_.string()), ec.message()));
  }
}

void write_text_file(const fs::path& p, const std::string& text) {
  AtomicFile f(p);
  f.write(text);
  f.commit();
}

}  // namespace slung::io
