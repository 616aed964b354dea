// constants.h: physical constants in SI units (CODATA 2018; k_B, N_A and e are exact
// since the 2019 SI redefinition, mu_0 and eps_0 are measured).
#pragma once

#include <numbers>

namespace magfilt::phys {

inline constexpr double pi = std::numbers::pi;
// volume of a sphere of diameter d [m^3]
inline constexpr double sphere_volume(double d) { return pi * d * d * d / 6; }
// vacuum permeability [N/A^2] (CODATA 2018; 4 pi 1e-7 to 1.5e-10 relative)
inline constexpr double mu_0 = 1.25663706212e-6;
// boltzmann constant [J/K] (exact)
inline constexpr double k_B = 1.380649e-23;
// avogadro constant [1/mol] (exact)
inline constexpr double N_A = 6.02214076e23;
// elementary charge [C] (exact)
inline constexpr double e = 1.602176634e-19;
// vacuum permittivity [F/m] (CODATA 2018)
inline constexpr double eps_0 = 8.8541878128e-12;

}  // namespace magfilt::phys
