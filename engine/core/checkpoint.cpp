#include "core/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "contract/atomic_file.hpp"

namespace jamlab {

namespace {

constexpr char kMagic[8] = {'J', 'A', 'M', 'L', 'A', 'B', 'C', 'K'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    const char* b = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), b, b + sizeof(T));
  }
  template <class T>
  void put_array(const std::vector<T>& v) {
    const char* b = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), b, b + sizeof(T) * v.size());
  }
  std::vector<char> bytes;
};

class Reader {
 public:
  Reader(const std::vector<char>& b, const std::string& path) : bytes_(b), path_(path) {}
  template <class T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& v, std::size_t n) {
    if (n > (bytes_.size() - pos_) / sizeof(T))  // also catches counts whose size overflows
      throw std::runtime_error("checkpoint \"" + path_ + "\" is truncated or corrupt (count " +
                               std::to_string(n) + ")");
    need(sizeof(T) * n);
    v.resize(n);
    std::memcpy(v.data(), bytes_.data() + pos_, sizeof(T) * n);
    pos_ += sizeof(T) * n;
  }
  std::size_t pos() const { return pos_; }

 private:
  void need(std::size_t k) {
    if (k > bytes_.size() - pos_)
      throw std::runtime_error("checkpoint \"" + path_ + "\" is truncated");
  }
  const std::vector<char>& bytes_;
  std::string path_;
  std::size_t pos_ = 0;
};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
  return h;
}

}  // namespace

void write_checkpoint(const std::string& path, const System& sys, const CheckpointMeta& meta) {
  const Particles& p = sys.particles;
  Writer w;
  w.bytes.insert(w.bytes.end(), kMagic, kMagic + 8);
  w.put(kVersion);
  w.put(static_cast<std::uint64_t>(p.size()));
  w.put(static_cast<std::uint8_t>(p.rotational()));
  w.put(static_cast<std::int64_t>(sys.step));
  w.put(sys.time);
  w.put(sys.box.edge);
  w.put(sys.anchor_edge);
  w.put(static_cast<std::int64_t>(sys.anchor_step));
  w.put(meta.dt);
  w.put(static_cast<std::uint64_t>(meta.job_json.size()));
  w.bytes.insert(w.bytes.end(), meta.job_json.begin(), meta.job_json.end());
  w.put_array(p.pos), w.put_array(p.vel), w.put_array(p.force);
  w.put_array(p.radius), w.put_array(p.mass);
  if (p.rotational()) w.put_array(p.omega), w.put_array(p.torque);
  // Before its first neighbour-list build a system keeps its springs as records.
  const std::vector<SpringRecord> springs = !p.rotational() ? std::vector<SpringRecord>{}
                                            : sys.list.row_start.empty()
                                                ? sys.pending_springs
                                                : sys.history.records(sys.list);
  w.put(static_cast<std::uint64_t>(springs.size()));
  w.put_array(springs);
  w.put(fnv1a(w.bytes.data(), w.bytes.size()));
  contract::write_file_atomically(path, std::string_view(w.bytes.data(), w.bytes.size()));
}

System read_checkpoint(const std::string& path, CheckpointMeta* meta) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open checkpoint \"" + path + "\"");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 + sizeof(std::uint64_t) || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw std::runtime_error("\"" + path + "\" is not a jamlab checkpoint");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (stored != fnv1a(bytes.data(), bytes.size() - 8))
    throw std::runtime_error("checkpoint \"" + path + "\" is corrupt (checksum mismatch)");
  Reader r(bytes, path);
  for (int k = 0; k < 8; ++k) r.get<char>();
  const auto version = r.get<std::uint32_t>();
  if (version != kVersion)
    throw std::runtime_error("checkpoint \"" + path + "\" has version " + std::to_string(version) +
                             ", this build reads " + std::to_string(kVersion));
  const auto n = static_cast<std::size_t>(r.get<std::uint64_t>());
  const bool rot = r.get<std::uint8_t>() != 0;
  System sys;
  sys.step = r.get<std::int64_t>();
  sys.time = r.get<double>();
  sys.box.edge = r.get<double>();
  sys.anchor_edge = r.get<double>();
  sys.anchor_step = r.get<std::int64_t>();
  const double dt = r.get<double>();
  const auto json_len = static_cast<std::size_t>(r.get<std::uint64_t>());
  std::vector<char> json;
  r.get_array(json, json_len);
  Particles& p = sys.particles;
  r.get_array(p.pos, n), r.get_array(p.vel, n), r.get_array(p.force, n);
  r.get_array(p.radius, n), r.get_array(p.mass, n);
  p.inv_mass.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.inv_mass[i] = 1.0 / p.mass[i];
  if (rot) {
    r.get_array(p.omega, n), r.get_array(p.torque, n);
    p.inv_inertia.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      p.inv_inertia[i] = 1.0 / (0.4 * p.mass[i] * p.radius[i] * p.radius[i]);
  }
  const auto ns = static_cast<std::size_t>(r.get<std::uint64_t>());
  std::vector<SpringRecord> springs;
  r.get_array(springs, ns);
  sys.forces_valid = true;
  if (meta) {
    meta->dt = dt;
    meta->job_json.assign(json.begin(), json.end());
  }
  // The neighbour list is not saved: it is rebuilt by the caller (its skin comes from the
  // job), and the springs are put back by particle ids.
  sys.pending_springs = std::move(springs);
  return sys;
}

}  // namespace jamlab
