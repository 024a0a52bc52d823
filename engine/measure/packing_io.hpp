#pragma once
// The two files a run leaves for later analysis, final.extxyz (particles, readable by OVITO
// as is) and contacts.csv (one row per contact). Doubles are written in their shortest
// round-trip form, so write followed by read returns bit-identical values. Writes are atomic
// (PATH.tmp, then rename). Readers are strict: anything unexpected throws FileFormatError.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "measure/packing.hpp"

namespace jamlab::measure {

// What final.extxyz carries beyond the Packing.
struct ExtxyzExtras {
  std::int64_t step = 0;   // integration step of the snapshot
  double time = 0;         // simulated time [s]
  std::vector<Vec> omega;  // angular velocity per particle [rad/s] (empty: column omitted)
  std::vector<Vec> force;  // total force per particle [N] (empty: column omitted)
};

struct ExtxyzFile {
  Packing packing;  // contacts empty: they live in contacts.csv
  ExtxyzExtras extras;
};

// A malformed file: what() reads "PATH:LINE: problem".
class FileFormatError : public std::runtime_error {
 public:
  FileFormatError(const std::string& path, long line, const std::string& problem)
      : std::runtime_error(path + ":" + std::to_string(line) + ": " + problem),
        path_(path),
        line_(line) {}
  const std::string& path() const { return path_; }
  long line() const { return line_; }

 private:
  std::string path_;
  long line_;
};

// Line 1: N. Line 2: Lattice="L 0.0 0.0 0.0 L 0.0 0.0 0.0 L" Properties=id:I:1:pos:R:3:
// radius:R:1:mass:R:1:velo:R:3:omega:R:3:force:R:3 pbc="T T T" Time=<t [s]> step=<n>
// friction=<mu or inf>. Then one line per particle, id = row index (0-based). Columns whose
// data is empty (mass, velo, omega, force) are left out of Properties and of the rows.
// Throws std::invalid_argument on inconsistent sizes, std::runtime_error on I/O failure.
void write_extxyz(const std::string& path, const Packing& packing, const ExtxyzExtras& extras = {});
ExtxyzFile read_extxyz(const std::string& path);

// Header i,j,branch_x,branch_y,branch_z,overlap,fn_x,fn_y,fn_z,ft_x,ft_y,ft_z; one row per
// Contact in order, fields as in Contact (SI units).
void write_contacts_csv(const std::string& path, const Packing& packing);
// Replaces packing.contacts; contact ends must index packing's particles.
void read_contacts_csv(const std::string& path, Packing& packing);

}  // namespace jamlab::measure
