#pragma once
// Every end-of-run measurement of a packing in one JSON object: what the worker stores as
// result.json's "measurements" and what `jamlab-worker analyze` prints. Layout in
// docs/measurements.md.
#include <nlohmann/json.hpp>

#include "measure/measure_settings.hpp"
#include "measure/packing.hpp"

namespace jamlab::measure {

// Deterministic: the same Packing (bit for bit) and settings give the same JSON, so a result
// recomputed from the saved files compares equal (==) to the one the run stored.
// Throws std::invalid_argument when the packing is inconsistent (see check_packing).
nlohmann::json measure_all(const Packing& packing, const MeasureSettings& settings);

}  // namespace jamlab::measure
