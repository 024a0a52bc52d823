#include "core/trajectory_dump.hpp"

#include <stdexcept>

#include "measure/number_text.hpp"

namespace jamlab {

TrajectoryDump::TrajectoryDump(const std::string& path, long long every) : every_(every) {
  if (every_ <= 0) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write \"" + path + "\"");
}

TrajectoryDump::~TrajectoryDump() {
  if (file_) std::fclose(file_);
}

void TrajectoryDump::write(const System& sys) {
  if (!file_ || sys.step == last_) return;
  using measure::format_double;
  const Particles& p = sys.particles;
  const std::string l = format_double(sys.box.edge);
  std::string out = std::to_string(p.size()) + "\nLattice=\"" + l + " 0.0 0.0 0.0 " + l +
                    " 0.0 0.0 0.0 " + l +
                    "\" Properties=id:I:1:pos:R:3:radius:R:1:velo:R:3 pbc=\"T T T\" Time=" +
                    format_double(sys.time) + " step=" + std::to_string(sys.step) + "\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = sys.box.wrap(p.pos[i]);
    out += std::to_string(i) + ' ' + format_double(x.x) + ' ' + format_double(x.y) + ' ' +
           format_double(x.z) + ' ' + format_double(p.radius[i]) + ' ' + format_double(p.vel[i].x) +
           ' ' + format_double(p.vel[i].y) + ' ' + format_double(p.vel[i].z) + '\n';
  }
  std::fputs(out.c_str(), file_);
  last_ = sys.step;
}

void TrajectoryDump::finish(const System& sys) {
  write(sys);
  if (file_) std::fflush(file_);
}

}  // namespace jamlab
