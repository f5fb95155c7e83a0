#pragma once

// SI everywhere inside (m, N, Pa, s, kg). These factors convert only at input and output, and the
// unit is spelled in every output column name.
namespace fdem::units {

inline constexpr double mm = 1.0e-3;       // m
inline constexpr double MPa = 1.0e6;       // Pa
inline constexpr double GPa = 1.0e9;       // Pa
inline constexpr double kN = 1.0e3;        // N
inline constexpr double MPa_per_m = 1.0e6; // Pa/m (the paper's Table 2 unit)

} // namespace fdem::units
