#pragma once
// `jamlab-worker analyze DIR [--settings S.json]`: recompute the measurements of a finished run
// from its saved packing, possibly with new settings.
#include <ostream>
#include <string>

namespace jamlab::measure {

// Reads DIR/final.extxyz and DIR/contacts.csv and prints measure_all's JSON (indent 2) to
// `out`. Settings: the JSON object in `settings_path` (a `measure` block, not a whole job)
// when non-empty, else job.measure of DIR/result.json when that file exists and has one, else
// the defaults. Returns 0. Throws jamlab::InputError for bad settings (exit code 2),
// FileFormatError (a std::runtime_error) for malformed files and std::runtime_error for
// unreadable ones; the caller maps them to exit codes.
int run_analyze(const std::string& run_dir, const std::string& settings_path, std::ostream& out);

}  // namespace jamlab::measure
