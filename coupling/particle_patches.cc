#include "coupling/particle_patches.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fdem::coupling {

std::size_t ParticlePatches::balls_on(unsigned rank) const {
  std::size_t n = 0;
  for (std::size_t p = 0; p < size(); ++p)
    n += process[p] == rank ? balls[p] : 0;
  return n;
}

ParticlePatches
find_particle_patches(const BridgingDomainSpec& d,
                      double reach,
                      const dem::Particles& balls,
                      unsigned n_processes,
                      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& joined) {
  if (n_processes == 0)
    throw std::invalid_argument("find_particle_patches: no process");
  if (!(reach >= 0.0))
    throw std::invalid_argument("find_particle_patches: reach " + std::to_string(reach) +
                                " m is negative");
  ParticlePatches p;
  const std::size_t N = balls.size();
  if (d.region == RegionKind::band) {
    p.of_ball.assign(N, 0);
    p.balls = {N};
  } else {
    // Union-find over the axes: two discs join when their edges come within reach.
    const auto axes = d.axes();
    std::vector<std::size_t> root(axes.size());
    std::iota(root.begin(), root.end(), std::size_t(0));
    const auto find = [&](std::size_t a) {
      while (root[a] != a)
        a = root[a] = root[root[a]];
      return a;
    };
    const double apart = 2.0 * (d.radius + d.overlap_width) + reach;
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (std::size_t b = a + 1; b < axes.size(); ++b)
        if (std::hypot(axes[a][0] - axes[b][0], axes[a][1] - axes[b][1]) < apart)
          root[std::max(find(a), find(b))] = std::min(find(a), find(b));
    for (const auto& [a, b] : joined) {
      if (a >= axes.size() || b >= axes.size())
        throw std::invalid_argument("find_particle_patches: joined axes " + std::to_string(a) +
                                    ", " + std::to_string(b) + " of " +
                                    std::to_string(axes.size()));
      root[std::max(find(a), find(b))] = std::min(find(a), find(b));
    }
    // Patches numbered by their first axis.
    std::vector<std::uint32_t> number(axes.size(), std::numeric_limits<std::uint32_t>::max());
    p.of_axis.resize(axes.size());
    std::uint32_t n_patches = 0;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::size_t r = find(a);
      if (number[r] == std::numeric_limits<std::uint32_t>::max())
        number[r] = n_patches++;
      p.of_axis[a] = number[r];
    }
    p.balls.assign(n_patches, 0);
    p.of_ball.resize(N);
    for (std::size_t q = 0; q < N; ++q) {
      double best = std::numeric_limits<double>::max();
      std::size_t nearest = 0;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const double d2 = std::pow(balls.x0[3 * q] - axes[a][0], 2) +
                          std::pow(balls.x0[3 * q + 1] - axes[a][1], 2);
        if (d2 < best) {
          best = d2;
          nearest = a;
        }
      }
      p.of_ball[q] = p.of_axis[nearest];
      ++p.balls[p.of_ball[q]];
    }
  }
  // Patch 0 (the first axis's: the process that writes holds the joint's first bolt) to process
  // 0, then the others largest first, each to the least loaded process.
  std::vector<std::size_t> by_size(p.size());
  std::iota(by_size.begin(), by_size.end(), std::size_t(0));
  std::stable_sort(by_size.begin() + 1, by_size.end(),
                   [&](std::size_t a, std::size_t b) { return p.balls[a] > p.balls[b]; });
  std::vector<std::size_t> load(n_processes, 0);
  p.process.assign(p.size(), 0);
  for (const std::size_t patch : by_size) {
    const auto least =
        static_cast<unsigned>(std::min_element(load.begin(), load.end()) - load.begin());
    p.process[patch] = least;
    load[least] += p.balls[patch];
  }
  return p;
}

std::vector<std::uint32_t> balls_of_process(const ParticlePatches& patches, unsigned rank) {
  std::vector<std::uint32_t> kept;
  for (std::size_t q = 0; q < patches.of_ball.size(); ++q)
    if (patches.process[patches.of_ball[q]] == rank)
      kept.push_back(static_cast<std::uint32_t>(q));
  return kept;
}

} // namespace fdem::coupling
