#pragma once

// A bond law beside the built-in one: a research extension plugs its own law of the bonds into
// the particle engine through SimulationSettings::bond_law, without editing the engine.

#include "dem/contact_kinematics.h"
#include "dem/parallel_bond.h"
#include "dem/vec3.h"

namespace fdem::dem {

/// The law of every bond of a simulation, in place of PFC's linear parallel bond
/// (ParallelBondModel, which the engine inlines into its bond loop; a BondLaw costs a virtual
/// call per bond update instead: docs/developer_guide.md has the measured cost).
///
/// update() is called once per step for every intact bond, from several threads at once (bonds
/// of one colour in parallel: it must not write shared state), with the same arguments as
/// ParallelBondModel::update: the bond's type (stiffness, section and strength, as the material
/// calibration made them), its reference length, the pair's positions at the end of the step and
/// the velocities that moved them, the step, and the bond's own state: the shear force `fs`, the
/// twisting moment `mt`, the bending moment `mb` and the damage, which the law may use as it
/// likes and which the engine stores, checkpoints and hands back next step. It returns the force
/// and torques on the two balls and, in `state`, whether the bond broke in this update (a broken
/// bond is not called again; its pair may then meet through the contact law).
/// bond_strain_energy() keeps counting fs, mt, mb and the normal stretch as the parallel bond's
/// springs; a law whose springs differ should not be read through it.
class BondLaw {
public:
  virtual ~BondLaw() = default;
  virtual BondUpdate update(const BondType& type,
                            double length0,
                            const PairState& pair,
                            double dt,
                            Vec3& fs,
                            double& mt,
                            Vec3& mb,
                            double& damage) const = 0;
};

/// PFC's parallel bond reached through the interface: the same law as the inlined one, for
/// measuring what the virtual call costs (dem_bench) and testing the plug-in path against the
/// inlined loop.
class PluggedParallelBond : public BondLaw {
public:
  explicit PluggedParallelBond(double beta)
      : model_(beta) {}
  BondUpdate update(const BondType& t,
                    double length0,
                    const PairState& pair,
                    double dt,
                    Vec3& fs,
                    double& mt,
                    Vec3& mb,
                    double& damage) const override {
    return model_.update(t, length0, pair, dt, fs, mt, mb, damage);
  }

private:
  ParallelBondModel model_;
};

} // namespace fdem::dem
