#include "fem/distributed_mesh.h"

#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria_description.h>

#include <algorithm>
#include <array>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace fdem::fem {

using namespace dealii;

std::vector<unsigned> partition_along_x(const Triangulation<3>& serial,
                                        unsigned n_parts,
                                        const std::function<double(const Point<3>&)>& weight,
                                        const std::vector<int>& pinned,
                                        const std::vector<double>& load) {
  const unsigned n_cells = serial.n_active_cells();
  if (n_parts == 0 || n_parts > n_cells) {
    std::ostringstream msg;
    msg << "partition_along_x: " << n_parts << " parts for a mesh of " << n_cells << " cells (1 to "
        << n_cells << ")";
    throw std::invalid_argument(msg.str());
  }
  if ((!pinned.empty() && pinned.size() != n_cells) || (!load.empty() && load.size() != n_parts))
    throw std::invalid_argument("partition_along_x: " + std::to_string(pinned.size()) +
                                " pins for " + std::to_string(n_cells) + " cells, " +
                                std::to_string(load.size()) + " loads for " +
                                std::to_string(n_parts) + " parts");
  struct Cell {
    std::array<double, 3> centre;
    unsigned index;
    double weight;
  };
  std::vector<Cell> cells;
  cells.reserve(n_cells);
  std::vector<unsigned> owner(n_cells, 0);
  // Each part's share: the mean of all the work (cells and loads) less what it has already.
  std::vector<double> budget(n_parts, 0.0);
  double total = 0.0;
  for (unsigned p = 0; p < n_parts; ++p)
    total += load.empty() ? 0.0 : load[p];
  for (const auto& cell : serial.active_cell_iterators()) {
    const Point<3> c = cell->center();
    const double w = weight ? weight(c) : 1.0;
    if (!(w > 0.0)) {
      std::ostringstream msg;
      msg << "partition_along_x: the weight at (" << c << ") is " << w << "; weights are positive";
      throw std::invalid_argument(msg.str());
    }
    total += w;
    const int pin = pinned.empty() ? -1 : pinned[cell->active_cell_index()];
    if (pin >= static_cast<int>(n_parts))
      throw std::invalid_argument("partition_along_x: a cell is pinned to part " +
                                  std::to_string(pin) + " of " + std::to_string(n_parts));
    if (pin >= 0) {
      owner[cell->active_cell_index()] = static_cast<unsigned>(pin);
      budget[static_cast<unsigned>(pin)] -= w;
    } else
      cells.push_back({{{c[0], c[1], c[2]}}, cell->active_cell_index(), w});
  }
  double free_weight = 0.0, budgets = 0.0;
  for (const auto& c : cells)
    free_weight += c.weight;
  for (unsigned p = 0; p < n_parts; ++p) {
    budget[p] = std::max(0.0, budget[p] + total / n_parts - (load.empty() ? 0.0 : load[p]));
    budgets += budget[p];
  }
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return std::tie(a.centre, a.index) < std::tie(b.centre, b.index);
  });
  // The free cells in slabs, part after part, each slab its budget's share of the free weight.
  std::vector<double> end_of(n_parts, 0.0);
  for (unsigned p = 0; p < n_parts; ++p)
    end_of[p] = (p > 0 ? end_of[p - 1] : 0.0) +
                (budgets > 0.0 ? budget[p] / budgets : 1.0 / n_parts) * free_weight;
  const bool pins =
      !pinned.empty() && std::any_of(pinned.begin(), pinned.end(), [](int p) { return p >= 0; });
  double before = 0.0;
  unsigned part = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    // the part whose slab holds this cell's middle; without pins, never fewer cells left than
    // parts still to fill
    const double middle = before + 0.5 * cells[k].weight;
    while (part + 1 < n_parts && middle >= end_of[part])
      ++part;
    if (!pins)
      part = std::max(
          part, static_cast<unsigned>(n_parts - std::min<std::size_t>(n_parts, cells.size() - k)));
    owner[cells[k].index] = part;
    before += cells[k].weight;
  }
  std::vector<bool> has_cell(n_parts, false);
  for (const unsigned p : owner)
    has_cell[p] = true;
  for (unsigned p = 0; p < n_parts; ++p)
    if (!has_cell[p])
      throw std::invalid_argument("partition_along_x: part " + std::to_string(p) +
                                  " gets no cell (its load leaves no share of the mesh)");
  return owner;
}

std::unique_ptr<parallel::fullydistributed::Triangulation<3>>
distribute_mesh(const Triangulation<3>& serial, const std::vector<unsigned>& owner, MPI_Comm comm) {
  const unsigned n_processes = Utilities::MPI::n_mpi_processes(comm);
  if (owner.size() != serial.n_active_cells()) {
    std::ostringstream msg;
    msg << "distribute_mesh: " << owner.size() << " owners for " << serial.n_active_cells()
        << " cells";
    throw std::invalid_argument(msg.str());
  }
  std::vector<unsigned> cells_of(n_processes, 0);
  for (const unsigned p : owner) {
    if (p >= n_processes) {
      std::ostringstream msg;
      msg << "distribute_mesh: a cell is given to process " << p << " of " << n_processes;
      throw std::invalid_argument(msg.str());
    }
    ++cells_of[p];
  }
  for (unsigned p = 0; p < n_processes; ++p)
    if (cells_of[p] == 0)
      throw std::invalid_argument("distribute_mesh: process " + std::to_string(p) +
                                  " gets no cell");
  // The description reads the partition from the cells' subdomain ids: they are set on the
  // serial mesh for it and put back to 0 after (a serial mesh's solver does not read them; a copy
  // of the mesh would clone a transfinite manifold that refers to the coarse cells of the
  // original, which deal.II 9.4 gets wrong).
  for (const auto& cell : serial.active_cell_iterators())
    cell->set_subdomain_id(owner[cell->active_cell_index()]);
  const auto description =
      TriangulationDescription::Utilities::create_description_from_triangulation(serial, comm);
  for (const auto& cell : serial.active_cell_iterators())
    cell->set_subdomain_id(0);
  auto tria = std::make_unique<parallel::fullydistributed::Triangulation<3>>(comm);
  // The serial mesh's manifolds (a hole's cylinder): a curved mapping then sees the same cells. A
  // transfinite interpolation refers to its mesh's coarse cells: it is set up again on this one.
  std::vector<types::manifold_id> transfinite;
  for (const auto id : serial.get_manifold_ids()) {
    if (id == numbers::flat_manifold_id)
      continue;
    if (dynamic_cast<const TransfiniteInterpolationManifold<3>*>(&serial.get_manifold(id)))
      transfinite.push_back(id);
    else
      tria->set_manifold(id, serial.get_manifold(id));
  }
  tria->create_triangulation(description);
  for (const auto id : transfinite) {
    TransfiniteInterpolationManifold<3> manifold;
    manifold.initialize(*tria);
    tria->set_manifold(id, manifold);
  }
  // The description rebuilds the refined levels from the coarse cells with the manifolds as they
  // are now, which need not be those the serial mesh was refined with (a hole's O-grid refined
  // under its transfinite interpolation, then flattened): every cell gets its serial twin's
  // vertices.
  for (const auto& cell : tria->active_cell_iterators()) {
    const auto twin = serial.create_cell_iterator(cell->id());
    for (const unsigned v : cell->vertex_indices())
      cell->vertex(v) = twin->vertex(v);
  }
  return tria;
}

} // namespace fdem::fem
