#pragma once
// The particle region's patches: the parts of it that share no bond and no contact with each
// other (a joint's bolt patches whose discs, with their overlaps, stand apart), and the process
// that holds each under mpirun.
#include "coupling/bridging_domain.h"
#include "dem/particles.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace fdem::coupling {

struct ParticlePatches {
  std::vector<std::uint32_t> of_ball; ///< per ball, its patch
  std::vector<std::uint32_t>
      of_axis;                    ///< around axes: per axis (BridgingDomainSpec::axes), its patch
  std::vector<std::size_t> balls; ///< per patch, its balls
  std::vector<unsigned> process;  ///< per patch, the process that holds it
  std::size_t size() const { return balls.size(); }
  /// The patch of axis (bolt) `a`: a band's one patch for every axis.
  std::uint32_t patch_of_axis(std::size_t a) const { return of_axis.empty() ? 0u : of_axis[a]; }
  /// Balls the patches of process `rank` hold.
  std::size_t balls_on(unsigned rank) const;
};

/// The patches of `balls` in the region `d`. A band is one patch. Around axes, each axis's disc
/// with its overlap (radius d.radius + d.overlap_width) is a patch, and two discs whose edges come
/// within `reach` of each other (at least the longest bond and the contact range) are one, as are
/// the pairs of axes in `joined` (the caller's: those whose overlaps' cells meet): every ball
/// belongs to the patch of its nearest axis, and no bond or contact joins two patches.
/// The patches are numbered by their first axis. Patch 0 goes to process 0, the others to the
/// `n_processes` processes largest first (by balls), each to the process with the fewest balls
/// so far (the lowest rank of equals); a process may hold none. Throws std::invalid_argument for
/// n_processes = 0, reach < 0 or an axis of `joined` out of range.
ParticlePatches
find_particle_patches(const BridgingDomainSpec& d,
                      double reach,
                      const dem::Particles& balls,
                      unsigned n_processes,
                      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& joined = {});

/// The balls of the patches of process `rank`, increasing.
std::vector<std::uint32_t> balls_of_process(const ParticlePatches& patches, unsigned rank);

} // namespace fdem::coupling
