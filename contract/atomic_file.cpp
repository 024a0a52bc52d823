#include "contract/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace jamlab::contract {
namespace {

// Unique per process and call: two threads, or two processes sharing a directory, never
// write the same temporary file.
std::string temporary_for(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// fsync of a path opened read-only: enough for a file's data and for a directory's entries.
bool sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

[[noreturn]] void fail(const std::string& tmp, const std::string& what) {
  const std::string why = std::strerror(errno);
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  throw std::runtime_error(what + ": " + why);
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& body) {
  const std::string tmp = temporary_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(tmp, tmp + ": cannot open for writing");
    try {
      body(out);
    } catch (...) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw;
    }
    out.flush();
    if (!out) fail(tmp, tmp + ": write failed");
  }
  // A full disk can surface only here (delayed allocation, network file systems).
  if (!sync_path(tmp, false)) fail(tmp, tmp + ": cannot sync");
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail(tmp, path + ": cannot rename from " + tmp);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!sync_path(dir.empty() ? "." : dir.string(), true))
    throw std::runtime_error(path + ": cannot sync its directory: " + std::strerror(errno));
}

void write_file_atomically(const std::string& path, std::string_view content) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

}  // namespace jamlab::contract
