#pragma once
// phi_c over the seeds of an ensemble: histories that differ only in scene.seed. Each seed is
// one draw of the random start, so the seed-to-seed spread is the physical uncertainty of a
// finite-N phi_c; the bisection's bracket only says how well one draw was resolved.
#include <vector>

namespace jamlab::orch {

struct SeedSummary {
  int n = 0;
  double mean = 0;
  double sd = 0;    // sample standard deviation (n - 1); 0 for one seed
  double se = 0;    // sd / sqrt(n)
  double ci68 = 0;  // half-width of the 68.27 % interval: t quantile (n - 1 dof) times se
};

// The mean with its Student-t interval: with three seeds, mean +- se covers the truth only
// 58 % of the time, so the stated 68 % interval is widened by t_{0.8413, n-1}.
SeedSummary summarize_seeds(const std::vector<double>& values);

// Quantile of Student's t with `dof` degrees of freedom (dof >= 1), 0 < p < 1.
double student_t_quantile(double p, int dof);

}  // namespace jamlab::orch
