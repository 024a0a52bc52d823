#include "exec/worker_binary.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/sha256.hpp"

namespace jamlab::orch {

WorkerBinary stage_worker_binary(const std::filesystem::path& worker,
                                 const std::filesystem::path& dir) {
  std::ifstream in(worker, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read the worker {}", worker.string()));
  std::stringstream bytes;
  bytes << in.rdbuf();
  const std::string data = bytes.str();
  WorkerBinary out;
  out.sha256 = sha256_hex(data);
  std::filesystem::create_directories(dir);
  out.path = dir / ("jamlab-worker-" + out.sha256.substr(0, 16));
  std::error_code ec;
  if (std::filesystem::exists(out.path, ec)) return out;
  const auto tmp = dir / fmt::format(".jamlab-worker-{}.{}", out.sha256.substr(0, 16), ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0755);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n <= 0) {
      ::close(fd);
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  std::filesystem::rename(tmp, out.path);
  return out;
}

}  // namespace jamlab::orch
