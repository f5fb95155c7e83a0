#pragma once

#include "dem/plate_lattice.h"
#include "dem/tension_test.h"

namespace fdem::dem {

/// The tension test of a plate (the paper's Section 3): grips at both ends (Loading/grip length;
/// 0: the end layer of balls only), the gauge target points on the top surface at
/// L/2 -+ gauge_length/2 on the centre line. Throws InputError if a grip is empty or the gauge
/// does not fit between the grips.
TensionSpecimen plate_specimen(const PlateLattice& lattice,
                               const PlateGeometry& geometry,
                               const TensionTestSettings& settings);

class PlateTensionTest : public TensionTest {
public:
  PlateTensionTest(BondedParticleSimulation& sim,
                   const PlateLattice& lattice,
                   const PlateGeometry& geometry,
                   const TensionTestSettings& settings)
      : TensionTest(sim, plate_specimen(lattice, geometry, settings), settings) {}
};

} // namespace fdem::dem
