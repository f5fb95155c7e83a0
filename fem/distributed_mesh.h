#pragma once

// A serial mesh distributed over MPI processes: deal.II's fully distributed triangulation, each
// process holding its cells and a layer of ghost cells round them, with the partition the caller
// chooses (the bridging domain puts the cells of each particle patch's overlap on the patch's
// process). Every process builds the same serial mesh first; the continuum (ElasticitySolver)
// takes both, the serial one for the order its sums follow.

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <memory>
#include <vector>

namespace fdem::fem {

/// Per active cell of `serial` (by active_cell_index), its part in [0, n_parts): slabs along x,
/// each holding as near as may be an equal share of the cells' weights (`weight` at the cell's
/// centre; empty: 1 each), the cells taken in the order of their centres' x (then y, z, then the
/// cell index). With `pinned` (per active cell a part, or -1: free) some cells go to their part
/// first, and with `load` (per part, in the weights' units) each part carries work besides its
/// cells (a particle patch): the free cells then fill the parts in slabs so that each part's
/// cells and load come as near the mean as may be (a part already above it gets no free cell).
/// Throws std::invalid_argument if n_parts is 0 or exceeds the cells, the pins or loads have the
/// wrong size or name a part out of range, or a part is left without a cell.
std::vector<unsigned>
partition_along_x(const dealii::Triangulation<3>& serial,
                  unsigned n_parts,
                  const std::function<double(const dealii::Point<3>&)>& weight = {},
                  const std::vector<int>& pinned = {},
                  const std::vector<double>& load = {});

/// `serial` over the processes of `comm`, active cell c to process owner[c] (the same on every
/// process), as a parallel::fullydistributed::Triangulation: the same cells (ids, vertices,
/// boundary and manifold ids, manifolds) as the serial mesh's, its ghost cells those that share a
/// vertex with the owned ones. Throws std::invalid_argument if owner has not
/// one entry per active cell, names a process `comm` does not have, or leaves a process without
/// a cell. (The serial mesh's subdomain ids are used on the way and left 0.)
std::unique_ptr<dealii::parallel::fullydistributed::Triangulation<3>> distribute_mesh(
    const dealii::Triangulation<3>& serial, const std::vector<unsigned>& owner, MPI_Comm comm);

} // namespace fdem::fem
