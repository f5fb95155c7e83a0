#pragma once

#include "dem/plate_lattice.h"
#include "dem/tension_test.h"
#include "dem/vec3.h"

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace fdem::dem {

/// A single-bolt lap joint: two plates of the same width and thickness overlapping over the lap
/// length E, one bolt hole through both at the middle of the lap. The lower plate spans x in
/// [0, F + E], z in [0, T]; the upper one x in [F, 2F + E], z in [T, 2T]; the hole's axis is at
/// x = F + E/2, y = W/2. F is each plate's length beyond the lap (grip included).
///
/// The defaults: the paper's 25 mm joint as this project reads it (apps/scenes/joint_e25.prm): the
/// paper's E as the end distance, so a 50 mm overlap; 40 mm wide (the paper's section cuts of its
/// 40 mm joint lie at y = 10, 20 and 30 mm, the middle one through the bolt), 6.4 mm thick, the
/// 10 mm hole; 86 mm of each plate beyond the lap (50 mm of it in the grips).
struct LapJointGeometry {
  double width = 0.040;
  double thickness = 0.0064;
  double hole_diameter = 0.010;
  double lap_length = 0.050;  ///< the overlap
  double free_length = 0.086; ///< F
  /// The bolt pattern, centred in the lap and across the width: `columns` along the load (x),
  /// `pitch` apart, and `rows` across it (y), `gauge` apart. One bolt: the single-bolt joint.
  unsigned bolt_rows = 1, bolt_columns = 1;
  double pitch = 0.0, gauge = 0.0; ///< m (used with more than one column, row)
  double washer_diameter = 0.0;    ///< m, for the check that no two bolts' washers meet
  double end_distance() const;     ///< end bolt axis to each plate's end in the lap
  double edge_distance() const;    ///< outer row's axis to the plate's edge
};

/// The bolts' axes at the plates' interface (z = T), along x then across y. Throws InputError
/// naming the Joint entry when a hole leaves the lap or the plate (end or edge distance at most
/// the hole's radius), two holes meet (pitch or gauge at most the diameter) or two bolts' washers
/// do (pitch or gauge at most the washer diameter).
std::vector<Vec3> bolt_axes(const LapJointGeometry& g);

struct LapJointLattice {
  Particles particles;             ///< the lower plate's balls, then the upper plate's
  Bonds bonds;                     ///< within each plate only: the plates meet through contact
  std::vector<std::uint8_t> plate; ///< per ball: 0 lower, 1 upper
  std::size_t n_lower = 0;         ///< balls of the lower plate (indices [0, n_lower))
  double radius = 0.0;
  Vec3 bolt_axis;              ///< the pattern's centre at the plates' interface (z = T): one
                               ///< bolt's axis
  std::vector<Vec3> bolt_axes; ///< every bolt's (bolt_axes)
  double upper_shift = 0.0;    ///< the upper plate spans x in [shift, shift + F + E]
  double plate_length = 0.0;   ///< F + E
  double thickness = 0.0;
  double width = 0.0;
};

/// Both plates' lattices (build_plate_lattice each, the same radius and lattice kind), the upper
/// one shifted into place by F rounded to whole ball spacings (at most R off), so the balls of the
/// two plates stand in columns across the lap. `keep(x, y, z)`, if given, selects the balls kept
/// (by their centre in the joint's frame: the hybrid model keeps those of its particle region); a
/// bond is kept where both its balls are. Throws InputError naming the entry for an impossible
/// joint.
LapJointLattice
build_lap_joint_lattice(const LapJointGeometry& g,
                        const LatticeSpec& spec,
                        double density,
                        const std::function<bool(double, double, double)>& keep = {});

/// The balls `kept` of `whole` (indices, increasing) and the bonds whose two balls are kept, each
/// in its order in `whole` (`kept_bonds`, if given, gets each kept bond's index there): a part of
/// the joint (a process's particle patches). The lower plate's balls stay first. The bolt axes
/// are whole's; the caller keeps those of its part. Throws std::invalid_argument if `kept` is not
/// increasing or names a ball out of range.
LapJointLattice select_balls(const LapJointLattice& whole,
                             const std::vector<std::uint32_t>& kept,
                             std::vector<std::size_t>* kept_bonds = nullptr);
/// How far each ball reaches towards a bolt's shank (a radius of the hole's diameter): the
/// balls of a hole's wall (those with an in-plane face neighbour position inside the hole) reach
/// exactly to the hole's circle, r - D/2 for a centre at r from its axis; every other ball by its
/// radius. The cut lattice's wall is ragged (centres between D/2 and D/2 + 2R from the axis);
/// with these reaches the bolt fits the hole as drilled, touching every wall ball without force at
/// the start, so that bearing spreads round the hole as in the plate rather than on the one or two
/// balls that stand furthest in.
std::vector<double> hole_wall_reach(const LapJointLattice& lattice, double hole_diameter);

/// The pairs of balls that can meet across the lap, (lower plate's ball, upper plate's ball): each
/// ball of the lower plate's top layer in the lap and the upper plate's bottom-layer ball standing
/// on it (centre distance 2R, along z).
std::vector<std::pair<std::uint32_t, std::uint32_t>>
interface_contact_pairs(const LapJointLattice& lattice);

/// Adds to `rows` (per ball, see stable_time_step.h) the Gershgorin row sums of the plate-on-plate
/// contacts in the lap: each ball facing a ball of the other plate at a centre distance of 2R
/// gets one contact with stiffness kn, ks (the pairs of interface_contact_pairs).
void add_interface_gershgorin_rows(const LapJointLattice& lattice,
                                   double kn,
                                   double ks,
                                   std::vector<double>& rows);

/// A cleavage split as the paper's 25 mm joint shows it: a crack along the load from the hole's
/// edge to the plate's free end on the side the bolt bears on (the lower plate, held at x = 0,
/// towards its end at x = F + E; the upper plate, pulled along +x, towards its end at the upper
/// shift), opened by the yy bonds across it. Counted over the ball columns of that plate between
/// the hole's edge and that end, within the hole's half width of the bolt's axis.
struct CleavageSplit {
  std::size_t columns = 0;   ///< ball columns (x positions) between the hole's edge and the end
  std::size_t split = 0;     ///< of them, those where a yy bond within the strip has broken
  std::size_t yy_broken = 0; ///< broken yy bonds in the strip
  /// split / columns: 0 no split, 1 a split from the hole to the end (0 for no column).
  double fraction() const { return columns ? double(split) / double(columns) : 0.0; }
};

/// The cleavage split of `plate` (0 lower, 1 upper) from the broken bonds of a test (`bonds` the
/// simulation's, whose ball indices are the lattice's), behind the bolt at `axis` (the pattern's
/// centre by default: the single bolt's).
CleavageSplit cleavage_split(const LapJointLattice& lattice,
                             double hole_diameter,
                             int plate,
                             const Bonds& bonds,
                             const std::vector<BrokenBondRecord>& broken);
CleavageSplit cleavage_split(const LapJointLattice& lattice,
                             double hole_diameter,
                             int plate,
                             const Bonds& bonds,
                             const std::vector<BrokenBondRecord>& broken,
                             const Vec3& axis);

/// The joint's tension test: the lower plate's far end (x < grip length) held, the upper plate's
/// far end pulled; the deformation across the lap as the test's gauge measures it, between a
/// target point on the lower plate's top surface at bolt x - gauge/2 and one on the upper plate's
/// top surface at bolt x + gauge/2 (both on the centre line). Throws InputError if a grip is
/// empty, the gauge length does not exceed the lap length or a target point lies in a grip.
TensionSpecimen lap_joint_specimen(const LapJointLattice& lattice,
                                   const LapJointGeometry& geometry,
                                   const TensionTestSettings& settings);

} // namespace fdem::dem
