#pragma once
// Which field of result.json lands in which column of the results table (schema/), and as
// what. The orchestrator binds by these names, and validation checks these types, so a field
// added to the worker's result needs one line here and one column in a migration.
#include <array>

namespace jamlab::contract {

enum class ColumnType { text, real, integer };

struct ResultColumn {
  const char* field;   // key in result.json
  const char* column;  // column of results
  ColumnType type;
};

inline constexpr std::array<ResultColumn, 21> kResultColumns{{
    {"status", "status", ColumnType::text},
    {"message", "message", ColumnType::text},
    {"classification", "classification", ColumnType::text},
    {"phi", "phi", ColumnType::real},
    {"box", "box", ColumnType::real},                            // box edge [m]
    {"pressure", "pressure", ColumnType::real},                  // contact pressure [Pa]
    {"kinetic_pressure", "kinetic_pressure", ColumnType::real},  // [Pa]
    {"z", "z", ColumnType::real},                                // contacts per non-floater
    {"floater_fraction", "floater_fraction", ColumnType::real},
    {"contacts", "contacts", ColumnType::integer},
    {"kinetic_energy", "kinetic_energy", ColumnType::real},                        // [J]
    {"rotational_kinetic_energy", "rotational_kinetic_energy", ColumnType::real},  // [J]
    {"max_overlap", "max_overlap", ColumnType::real},                              // [m]
    {"max_overlap_ratio", "max_overlap_ratio", ColumnType::real},                  // xi / R
    {"steps", "steps", ColumnType::integer},
    {"compression_steps", "compression_steps", ColumnType::integer},
    {"relax_steps", "relax_steps", ColumnType::integer},
    {"time", "sim_time", ColumnType::real},        // simulated time [s]
    {"dt", "dt", ColumnType::real},                // [s]
    {"wall_time", "wall_time", ColumnType::real},  // [s]
    {"particle_steps_per_second", "particle_steps_per_second", ColumnType::real},
}};

}  // namespace jamlab::contract
