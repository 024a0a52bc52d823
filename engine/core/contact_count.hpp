#pragma once
// Contacts per particle from the neighbour list (read-only), for the running Z in thermo.csv.
#include <vector>

#include "core/system.hpp"

namespace jamlab {

struct ContactCount {
  long contacts = 0;  // M, touching pairs
  long carriers = 0;  // particles with at least one contact
  double z = 0;       // 2 M / carriers, floaters excluded (0 when no contacts)
  double floater_fraction = 1;
};

ContactCount count_contacts(const System& sys, std::vector<int>* per_particle = nullptr);

}  // namespace jamlab
