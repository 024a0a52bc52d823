#include "worker/spare.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

namespace jamlab {

namespace {

bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= static_cast<std::size_t>(w);
  }
  return true;
}

// Everything up to end of input.
std::string read_all(int fd) {
  std::string s;
  char buf[4096];
  while (true) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return s;
    s.append(buf, static_cast<std::size_t>(r));
  }
}

bool redirect(const std::string& path, int flags, int to) {
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) return false;
  const bool ok = ::dup2(fd, to) == to;
  ::close(fd);
  return ok;
}

}  // namespace

std::variant<std::vector<std::string>, int> await_spare_job() {
  if (!write_all(0, "R", 1)) return 0;
  const std::string in = read_all(0);
  std::vector<std::string> parts;
  for (std::size_t at = 0; at < in.size();) {
    const std::size_t end = in.find('\0', at);
    if (end == std::string::npos) return 0;  // cut short: the executor died mid-send
    parts.emplace_back(in, at, end - at);
    at = end + 1;
  }
  if (parts.size() < 3) return 0;
  if (!redirect(parts[0], O_WRONLY | O_CREAT | O_APPEND, 1) ||
      !redirect(parts[1], O_WRONLY | O_CREAT | O_APPEND, 2) || !redirect("/dev/null", O_RDONLY, 0))
    return 127;
  return std::vector<std::string>(parts.begin() + 2, parts.end());
}

}  // namespace jamlab
