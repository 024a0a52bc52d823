#pragma once
// Starting configurations: random non-overlapping spheres, or a user's extended XYZ file.
#include "core/job.hpp"
#include "core/system.hpp"

namespace jamlab {

// Radii for the scene (monodisperse, lognormal or list), drawn from the scene seed [m].
std::vector<double> draw_radii(const SceneSpec& s);

// Random sequential insertion of non-overlapping spheres at volume fraction phi, reproducible
// from the scene seed. Velocities start at zero.
void random_start(const SceneSpec& s, double phi, System& sys);

// Positions, velocities, angular velocities and radii from an extended XYZ file (the format
// final.extxyz is written in); masses follow from the scene's density.
void extxyz_start(const SceneSpec& s, const std::string& path, System& sys);

}  // namespace jamlab
