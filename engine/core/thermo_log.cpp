#include "core/thermo_log.hpp"

#include <stdexcept>

#include "core/contact_count.hpp"

namespace jamlab {

ThermoLog::ThermoLog(const std::string& path, long long every) : every_(every) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write \"" + path + "\"");
  std::fputs(
      "step,time,phi,pressure,kinetic_energy,rotational_kinetic_energy,contacts,z,"
      "floater_fraction,max_overlap\n",
      file_);
}

ThermoLog::~ThermoLog() {
  if (file_) std::fclose(file_);
}

void ThermoLog::write(const System& sys, const StepReport& r, double pressure) {
  const ContactCount c = count_contacts(sys);
  std::fprintf(file_, "%lld,%.10g,%.10g,%.10g,%.10g,%.10g,%ld,%.10g,%.10g,%.10g\n", sys.step,
               sys.time, sys.phi(), pressure, r.kinetic, r.rotational, c.contacts, c.z,
               c.floater_fraction, r.tally.max_overlap);
  last_ = sys.step;
}

void ThermoLog::flush() {
  if (file_) std::fflush(file_);
}

}  // namespace jamlab
