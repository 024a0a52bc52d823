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
  // Hashing the binary costs a noticeable part of a start; a note of the last source's size
  // and mtime beside the copies lets an unchanged binary skip it.
  std::error_code ec0;
  const auto size = std::filesystem::file_size(worker, ec0);
  const auto mtime = std::filesystem::last_write_time(worker, ec0).time_since_epoch().count();
  const std::string key =
      fmt::format("{} {} {}", std::filesystem::absolute(worker).string(), size, mtime);
  {
    std::ifstream note(dir / ".last-source");
    std::string line, sha;
    if (!ec0 && note && std::getline(note, line) && line == key && std::getline(note, sha)) {
      WorkerBinary hit{dir / ("jamlab-worker-" + sha.substr(0, 16)), sha};
      if (sha.size() == 64 && std::filesystem::exists(hit.path)) return hit;
    }
  }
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
  const auto remember = [&] {
    if (!ec0) std::ofstream(dir / ".last-source") << key << "\n" << out.sha256 << "\n";
  };
  if (std::filesystem::exists(out.path, ec)) {
    remember();
    return out;
  }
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
  remember();
  return out;
}

}  // namespace jamlab::orch
