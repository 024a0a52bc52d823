#pragma once
// Verlet half list built from a cell list, with a skin.
//
// Each pair (i, j) with i < j and |x_i - x_j| < R_i + R_j + skin is stored once, in row i,
// rows sorted by j. That canonical order makes every force sum independent of when the list
// was rebuilt, which is what lets a run continued from a checkpoint match an uninterrupted one
// bit for bit. Tangential history (TangentialHistory) is kept beside `neighbour`, entry for
// entry.
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "core/periodic_box.hpp"

namespace jamlab {

class NeighbourList {
 public:
  explicit NeighbourList(double skin = 0) : skin_(skin) {}

  void build(const Particles& p, const PeriodicBox& box);
  // The reference used by the O(N) cell build: O(N^2) over all pairs.
  void build_brute_force(const Particles& p, const PeriodicBox& box);

  // True once some pair not in the list might touch: twice the largest non-affine
  // displacement plus the affine shrink of the largest list cutoff exceeds the skin.
  bool needs_rebuild(const Particles& p, const PeriodicBox& box) const;
  // The same test in parts, so that the integrator can take the O(N) part in its drift: the
  // squared displacement each particle may have before a rebuild is due in this box
  // (negative: due now), the largest squared displacement since the build over particles
  // [lo, hi), and one particle's.
  double displacement_budget2(const Particles& p, const PeriodicBox& box) const;
  double max_displacement2(const Particles& p, const PeriodicBox& box, std::size_t lo,
                           std::size_t hi) const;
  // Squared displacement of particle i, now at `pos`, since the build; for a budget >= 0 only
  // (before the first build there is no reference).
  double displacement2(std::size_t i, const Vec3& pos, const PeriodicBox& box) const {
    const Vec3 d = box.minimum_image(pos - reference_[i] * box.edge);
    return dot(d, d);
  }

  double skin() const { return skin_; }
  void set_skin(double s) { skin_ = s; }
  std::size_t pairs() const { return neighbour.size(); }
  long builds() const { return builds_; }

  std::vector<std::uint32_t> row_start;  // size N + 1
  std::vector<std::uint32_t> neighbour;  // j of each pair, rows sorted ascending

 private:
  void remember_reference(const Particles& p, const PeriodicBox& box);
  void sort_rows();

  double skin_;
  double max_cutoff_ = 0;        // 2 R_max + skin [m]
  double reference_edge_ = 0;    // box edge at the build [m]
  std::vector<Vec3> reference_;  // positions at the build, in box units (x / L)
  long builds_ = 0;
  std::vector<std::uint32_t> cell_head_, cell_next_;  // reused between builds
};

}  // namespace jamlab
