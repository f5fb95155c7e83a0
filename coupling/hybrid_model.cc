#include "coupling/hybrid_model.h"

#include "common/lanczos.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fdem::coupling {

CoupledStepBound coupled_stable_step(const dem::MassScaledStiffness& particles,
                                     const std::vector<std::uint8_t>& prescribed,
                                     fem::ElasticitySolver& continuum,
                                     const Handshake& handshake,
                                     double local_damping,
                                     const std::vector<std::uint32_t>& node_patch,
                                     std::size_t n_patches) {
  // The vectors: this process's particles (6 per ball), then the continuum's owned dofs.
  const std::size_t nD = particles.size();
  const std::size_t n_balls = prescribed.size();
  const fem::DofVector& M = continuum.lumped_mass();
  const std::size_t nC = M.get_partitioner()->locally_owned_size();
  std::vector<double> inv_sqrt_M(nC);
  for (std::size_t i = 0; i < nC; ++i)
    inv_sqrt_M[i] = 1.0 / std::sqrt(M.local_element(static_cast<unsigned>(i)));
  std::vector<bool> fixed_C(nC, false);
  for (const auto i : continuum.prescribed_dofs())
    fixed_C[M.get_partitioner()->global_to_local(i)] = true;
  fem::DofVector yC(M.get_partitioner());
  // Z, then P (they commute: P leaves the prescribed dofs, which carry no inverse mass, alone).
  const auto project = [&](std::vector<double>& y) {
    for (std::size_t q = 0; q < n_balls; ++q) {
      const std::uint8_t m = prescribed[q];
      for (int d = 0; d < 3; ++d)
        if (m & (1u << d))
          y[6 * q + d] = 0.0;
      if (m & dem::prescribe_rotation)
        for (int d = 3; d < 6; ++d)
          y[6 * q + d] = 0.0;
    }
    for (std::size_t i = 0; i < nC; ++i)
      if (fixed_C[i])
        y[nD + i] = 0.0;
    std::vector<double> yD(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(nD));
    for (std::size_t i = 0; i < nC; ++i)
      yC.local_element(static_cast<unsigned>(i)) = y[nD + i];
    handshake.project_mass_scaled(yD, yC);
    std::copy(yD.begin(), yD.end(), y.begin());
    for (std::size_t i = 0; i < nC; ++i)
      y[nD + i] = yC.local_element(static_cast<unsigned>(i));
  };
  fem::DofVector u(M.get_partitioner()), f(M.get_partitioner());
  std::vector<double> xD(nD), yD(nD);
  const LinearOperator S = [&](const std::vector<double>& x, std::vector<double>& y) {
    std::vector<double> z(x);
    project(z);
    std::copy(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(nD), xD.begin());
    if (nD > 0)
      particles.apply(xD, yD);
    for (std::size_t i = 0; i < nC; ++i)
      u.local_element(static_cast<unsigned>(i)) = z[nD + i] * inv_sqrt_M[i];
    continuum.apply_stiffness(u, f);
    y.resize(nD + nC);
    std::copy(yD.begin(), yD.end(), y.begin());
    for (std::size_t i = 0; i < nC; ++i)
      y[nD + i] = f.local_element(static_cast<unsigned>(i)) * inv_sqrt_M[i];
    project(y);
  };
  // The vectors as the one-process run's: its particles' entries, then the continuum's in the
  // serial dof order; every dot product summed in that order (the particles' part on each
  // process, added in the processes' order: the one-process sum while one process holds them).
  // With patches, the particles' entries patch by patch (their part of a dot product summed per
  // patch, the patches in order): the same on any placement of the patches, and for one patch
  // the one-process run's.
  const unsigned n_processes = continuum.n_processes();
  const MPI_Comm comm = continuum.communicator();
  const auto& part = *M.get_partitioner();
  std::vector<dealii::types::global_dof_index> serial(nC);
  for (std::size_t i = 0; i < nC; ++i)
    serial[i] = continuum.serial_index(part.local_to_global(static_cast<unsigned>(i)));
  if (n_patches > 1 && node_patch.size() * 6 != nD)
    throw std::invalid_argument("coupled_stable_step: " + std::to_string(node_patch.size()) +
                                " node patches for " + std::to_string(nD / 6) + " nodes");
  const auto patch_of = [&](std::size_t entry) -> std::size_t {
    return n_patches > 1 ? node_patch[entry / 6] : 0;
  };
  // Each particle entry's number patch by patch, over every process.
  std::vector<double> entries_of_patch(n_patches, 0.0); // counts, exact as doubles below 2^53
  for (std::size_t q = 0; q < nD; ++q)
    entries_of_patch[patch_of(q)] += 1.0;
  const auto sum_over_processes = [&](std::vector<double>& v) {
    if (n_processes > 1 && !v.empty()) {
      const std::vector<double> mine = v;
      dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(mine.data(), mine.size()), comm,
                                  dealii::ArrayView<double>(v.data(), v.size()));
    }
  };
  sum_over_processes(entries_of_patch);
  std::vector<std::size_t> entry_number(nD);
  std::size_t n_particle_entries = 0;
  {
    std::vector<std::size_t> next(n_patches);
    for (std::size_t p = 0; p < n_patches; ++p) {
      next[p] = n_particle_entries;
      n_particle_entries += static_cast<std::size_t>(entries_of_patch[p]);
    }
    for (std::size_t q = 0; q < nD; ++q)
      entry_number[q] = next[patch_of(q)]++;
  }
  LanczosVectors vectors;
  if (n_processes > 1 || n_patches > 1) {
    vectors.dot = [&](const std::vector<double>& x, const std::vector<double>& y) {
      std::vector<double> by_patch(n_patches, 0.0);
      for (std::size_t q = 0; q < nD; ++q)
        by_patch[patch_of(q)] += x[q] * y[q];
      std::vector<std::pair<dealii::types::global_dof_index, double>> terms(nC);
      for (std::size_t i = 0; i < nC; ++i)
        terms[i] = {serial[i], x[nD + i] * y[nD + i]};
      double sum = 0.0;
      // a patch's part is one process's, the others' exact zeros
      sum_over_processes(by_patch);
      for (const double p : by_patch)
        sum += p;
      std::vector<std::pair<dealii::types::global_dof_index, double>> all;
      for (const auto& t : dealii::Utilities::MPI::all_gather(comm, terms))
        all.insert(all.end(), t.begin(), t.end());
      std::sort(all.begin(), all.end());
      for (const auto& t : all)
        sum += t.second;
      return sum;
    };
    vectors.start = [&](std::vector<double>& v) {
      const std::vector<double> draws =
          lanczos_start_draws(n_particle_entries + continuum.n_dofs());
      for (std::size_t q = 0; q < nD; ++q)
        v[q] = draws[entry_number[q]];
      for (std::size_t i = 0; i < nC; ++i)
        v[nD + i] = draws[n_particle_entries + serial[i]];
    };
  }
  const EigenvalueEstimate e = largest_eigenvalue(nD + nC, S, 300, 1e-3, project, vectors);
  CoupledStepBound b;
  b.lambda_max = e.upper();
  b.iterations = e.iterations;
  b.undamped = b.lambda_max > 0.0 ? 2.0 / std::sqrt(b.lambda_max) : 0.0;
  b.damped = b.lambda_max > 0.0 ? 2.0 / std::sqrt((1.0 + local_damping) * b.lambda_max) : 0.0;
  return b;
}

HybridModel::HybridModel(dem::BondedParticleSimulation& particles,
                         fem::ElasticitySolver& continuum,
                         Handshake& handshake,
                         const CoupledStepBound& bound)
    : particles_(particles)
    , continuum_(continuum)
    , handshake_(handshake) {
  const double dt = time_step();
  const double alpha = particles.settings().local_damping;
  const double limit = alpha > 0.0 ? bound.damped : bound.undamped;
  if (!(dt > 0.0) || !(dt <= limit)) {
    std::ostringstream msg;
    msg << "time step " << dt << " s is above the coupled pair's stable step " << limit << " s ("
        << (alpha > 0.0 ? "under local damping " + std::to_string(alpha) : std::string("undamped"))
        << ", Lanczos on the projected operator)";
    throw std::invalid_argument(msg.str());
  }
  continuum_.set_step_limit(bound.undamped);
  damped_ = alpha > 0.0;
  if (damped_) {
    particles_.set_undamped(handshake_.constrained_masks(particles_.particles().size()));
    continuum_.set_local_damping(alpha);
  }
}

void HybridModel::step(double continuum_velocity_scale) {
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  const double dt = time_step();
  particles_.compute_forces();
  auto t0 = clock::now();
  continuum_.compute_internal_forces();
  continuum_seconds_ += since(t0);
  particles_.update_velocities();
  t0 = clock::now();
  if (damped_) {
    unbalanced_ = continuum_.internal_force();
    unbalanced_ *= -1.0;
    handshake_.transmit(particles_.particles(), unbalanced_);
  }
  coupling_seconds_ += since(t0);
  t0 = clock::now();
  continuum_.update_velocities(dt, continuum_velocity_scale, damped_ ? &unbalanced_ : nullptr);
  continuum_seconds_ += since(t0);
  t0 = clock::now();
  handshake_.correct(particles_.particles(), continuum_.velocity());
  if (residual_every > 0 && particles_.steps_done() % residual_every == 0)
    max_residual_ = std::max(
        max_residual_, handshake_.velocity_residual(particles_.particles(), continuum_.velocity()));
  coupling_seconds_ += since(t0);
  particles_.update_positions();
  t0 = clock::now();
  continuum_.update_positions(dt);
  continuum_seconds_ += since(t0);
}

double HybridModel::leapfrog_energy() {
  double e = particles_.leapfrog_kinetic_energy() + particles_.bond_strain_energy();
  if (continuum_.n_processes() > 1)
    e = dealii::Utilities::MPI::sum(e, continuum_.communicator());
  return e + continuum_.leapfrog_energy();
}

dem::Vec3 HybridModel::momentum() {
  const dem::Vec3 m = particles_.momentum();
  const fem::DofVector& M = continuum_.lumped_mass();
  const fem::DofVector& v = continuum_.velocity();
  const unsigned n_owned = M.get_partitioner()->locally_owned_size();
  double c[6] = {m.x, m.y, m.z, 0.0, 0.0, 0.0};
  for (unsigned i = 0; i < n_owned; ++i)
    c[3 + continuum_.component_of_local(i)] += M.local_element(i) * v.local_element(i);
  if (continuum_.n_processes() > 1)
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(c, 6), continuum_.communicator(),
                                dealii::ArrayView<double>(c, 6));
  return dem::Vec3{c[0] + c[3], c[1] + c[4], c[2] + c[5]};
}

void HybridModel::save_state(StateArchive& a, const std::string& prefix) const {
  particles_.save_state(a, prefix + ".particles");
  continuum_.save_state(a, prefix + ".continuum");
  a.put(prefix + ".sums",
        std::vector<double>{max_residual_, coupling_seconds_, continuum_seconds_});
}

void HybridModel::restore_state(const StateArchive& a, const std::string& prefix) {
  particles_.restore_state(a, prefix + ".particles");
  continuum_.restore_state(a, prefix + ".continuum");
  std::vector<double> sums;
  a.get(prefix + ".sums", sums, 3);
  max_residual_ = sums[0];
  coupling_seconds_ = sums[1];
  continuum_seconds_ = sums[2];
}

} // namespace fdem::coupling
