#pragma once
// thermo.csv: one row every log_every steps (and at the end) with
// step, time [s], phi, pressure [Pa], kinetic_energy [J], rotational_kinetic_energy [J],
// contacts, z (floaters excluded), floater_fraction, max_overlap [m].
#include <cstdio>
#include <string>

#include "core/integrator.hpp"
#include "core/system.hpp"

namespace jamlab {

class ThermoLog {
 public:
  ThermoLog(const std::string& path, long long every);
  ~ThermoLog();
  ThermoLog(const ThermoLog&) = delete;
  ThermoLog& operator=(const ThermoLog&) = delete;

  bool due(long long step) const { return step % every_ == 0; }
  void write(const System& sys, const StepReport& r, double pressure);
  long long last_written() const { return last_; }
  void flush();

 private:
  std::FILE* file_ = nullptr;
  long long every_;
  long long last_ = -1;
};

}  // namespace jamlab
