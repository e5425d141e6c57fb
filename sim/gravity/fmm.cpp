#include "sim/core/parallel.hpp"
#include "sim/gravity/fmm.hpp"
#include "sim/gravity/direct_kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace sphlab::gravity {

namespace {

// One thread's share of the results: expansions per cell, and the directly summed acceleration
// and potential per particle (separate arrays so the pair loops vectorise), per unit G.
struct Accumulator {
  std::vector<LocalExpansion> cells;
  std::vector<double> ax, ay, az, phi;
  double interactions = 0;
  double cell_interactions = 0;
  double particle_pairs = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack;  // the walks', kept allocated
  std::vector<std::uint32_t> particle_stack;

  void reset(std::size_t cell_count, std::size_t particle_count) {
    cells.assign(cell_count, LocalExpansion{});
    ax.assign(particle_count, 0.0);
    ay.assign(particle_count, 0.0);
    az.assign(particle_count, 0.0);
    phi.assign(particle_count, 0.0);
    interactions = cell_interactions = particle_pairs = 0;
  }
};

// Dehnen (2002) eq. (13): theta(M) from theta^5 / (1 - theta)^2 = target, as the root of
// h(t) = t^5 - target (1 - t)^2, which rises monotonically on (0, 1) from -target to 1: Newton
// steps, kept inside the bracket that the signs of h have narrowed to (bisecting where a step
// would leave it), to 1e-12. A few steps instead of the three dozen a bisection takes; the walk
// needs it once per cell and evaluation.
double opening_angle(double theta0, double mass_fraction) {
  const double target = std::pow(theta0, 5) / ((1 - theta0) * (1 - theta0)) *
                        std::cbrt(1.0 / std::max(mass_fraction, 1e-300));
  double lo = 0, hi = 1, t = theta0;  // the root is at least theta0: mass_fraction <= 1
  for (int it = 0; it < 100; ++it) {
    const double u = 1 - t;
    const double h = t * t * t * t * t - target * u * u;
    (h < 0 ? lo : hi) = t;
    const double next = t - h / (5 * t * t * t * t + 2 * target * u);
    if (std::abs(next - t) < 1e-12) return next;
    t = next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  return t;
}

// All pairs inside [a0, a1): the mutual loop over j > i for each i.
void self_block(const double* x, const double* y, const double* z, const double* m, std::size_t a0,
                std::size_t a1, double eps2, double* ax, double* ay, double* az, double* phi) {
  for (std::size_t i = a0; i + 1 < a1; ++i)
    mutual_pairs(x, y, z, m, i, i + 1, i + 1, a1, eps2, ax, ay, az, phi);
}

// What the walk reads of a cell to decide an interaction, in one 64-byte line (the walk's time
// goes mostly into fetching cells, so the multipole moments, read only when a pair is accepted,
// stay in their own array).
struct alignas(64) WalkCell {
  double x, y, z;       // centre of mass
  double r_max;         // largest distance of a particle from it
  double inverse_theta;  // 1 / theta(M)
  double unused;
  std::uint32_t begin, end;  // particles [begin, end)
  std::int32_t first_child;  // -1: a leaf
  std::uint32_t child_count;

  bool is_leaf() const { return first_child < 0; }
  std::uint32_t count() const { return end - begin; }
};
static_assert(sizeof(WalkCell) == 64);

// The walk's cells once more, one array per quantity, so that the children of a cell (stored
// next to each other) are tested against another cell in one eight-lane step.
struct CellColumns {
  std::vector<double> x, y, z, r_max, inverse_theta, count, leaf;  // leaf: 1 or 0

  void resize(std::size_t cells) {
    for (auto* v : {&x, &y, &z, &r_max, &inverse_theta, &count, &leaf}) v->resize(cells);
  }
};

// What becomes of the pairs (first + k, o), for the `count` <= 8 children from `first` of a cell
// split against cell o: bit k of `whole` if the pair interacts as two cells (the criterion of
// DualWalk::mutual), of `direct` if it fails but is summed particle by particle; the rest are
// split further. For the whole ones, the Green's function derivatives of multipoles.hpp at
// x = z_(first + k) - z_o, formed in eight lanes at once: the walk would otherwise wait on one
// inverse square root after another.
struct ChildVerdicts {
  std::uint32_t whole, direct;
  alignas(64) double x[8], y[8], z[8], g0[8], g1[8], g2[8], g3[8];

  GreensDerivatives greens(int k) const { return {g0[k], g1[k], g2[k], g3[k], Vec3(x[k], y[k], z[k])}; }
};

void judge_children(const CellColumns& t, std::uint32_t first, std::uint32_t count,
                    const WalkCell& o, unsigned direct_limit, double eps2, ChildVerdicts& v) {
  using D = simd::Double8;
  const simd::Mask k = simd::first_lanes(count);
  const auto load = [&](const std::vector<double>& c) { return D::load(k, c.data() + first); };
  const D dx = load(t.x) - D::broadcast(o.x), dy = load(t.y) - D::broadcast(o.y);
  const D dz = load(t.z) - D::broadcast(o.z);
  const D d2 = fma(dx, dx, fma(dy, dy, dz * dz));
  const D reach = (load(t.r_max) + D::broadcast(o.r_max)) *
                  max(load(t.inverse_theta), D::broadcast(o.inverse_theta));
  const simd::Mask whole = less(reach * reach, d2, k);
  simd::Mask direct =
      less_equal(load(t.count) * D::broadcast(o.count()), D::broadcast(direct_limit), k);
  if (o.is_leaf()) direct |= greater(load(t.leaf), D::broadcast(0.5), k);
  v.whole = whole;
  v.direct = static_cast<std::uint32_t>(direct & ~whole & k);
  if (whole == 0) return;
  const D inv = inverse_sqrt(d2 + D::broadcast(eps2));
  const D inv2 = inv * inv;
  const D g1 = D::zero() - inv * inv2;           // -R^-3
  const D g2 = D::broadcast(-3.0) * (g1 * inv2);  //  3 R^-5
  const D g3 = D::broadcast(-5.0) * (g2 * inv2);  // -15 R^-7
  dx.store(v.x);
  dy.store(v.y);
  dz.store(v.z);
  inv.store(v.g0);
  g1.store(v.g1);
  g2.store(v.g2);
  g3.store(v.g3);
}

// The walk's copy of the particles (separate coordinate arrays, so the direct sums vectorise)
// and of the cells; kept between evaluations with the workspace.
struct Sources {
  std::vector<double> x, y, z, m;
  std::vector<WalkCell> cells;
  CellColumns columns;
};

class DualWalk {
 public:
  DualWalk(const tree::Octree& tree, std::span<const CellMoments> moments,
           std::span<const Vec3> position, std::span<const double> mass,
           const FmmSettings& settings, double softening, Sources& sources)
      : moments_(moments),
        direct_limit_(settings.direct_pair_limit),
        eps2_(softening * softening),
        x_(sources.x),
        y_(sources.y),
        z_(sources.z),
        m_(sources.m),
        cells_(sources.cells),
        columns_(sources.columns) {
    const double total = moments.empty() ? 0.0 : moments[0].mass;
    const auto& nodes = tree.nodes();
    const auto cell_count = static_cast<std::ptrdiff_t>(moments.size());
    sources.cells.resize(moments.size());
    CellColumns& columns = sources.columns;
    columns.resize(moments.size());
#pragma omp parallel for schedule(static) if (cell_count > parallel_threshold)
    for (std::ptrdiff_t c = 0; c < cell_count; ++c) {
      const CellMoments& m = moments[c];
      const auto& node = nodes[c];
      const WalkCell cell{m.centre.x(), m.centre.y(), m.centre.z(), m.r_max,
                          1.0 / opening_angle(settings.theta, m.mass / total), 0.0,
                          node.begin, node.end, node.first_child, node.child_count};
      sources.cells[c] = cell;
      columns.x[c] = cell.x;
      columns.y[c] = cell.y;
      columns.z[c] = cell.z;
      columns.r_max[c] = cell.r_max;
      columns.inverse_theta[c] = cell.inverse_theta;
      columns.count[c] = cell.count();
      columns.leaf[c] = cell.is_leaf() ? 1.0 : 0.0;
    }
    const std::size_t n = position.size();
    sources.x.resize(n);
    sources.y.resize(n);
    sources.z.resize(n);
    sources.m.resize(n);
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
    for (std::ptrdiff_t i = 0; i < count; ++i) {
      sources.x[i] = position[i].x();
      sources.y[i] = position[i].y();
      sources.z[i] = position[i].z();
      sources.m[i] = mass[i];
    }
  }

  // Everything within one cell.
  void self(std::uint32_t c, Accumulator& acc) const {
    const WalkCell& node = cells_[c];
    if (node.is_leaf() || node.count() * node.count() <= 2 * direct_limit_) {
      direct_self(node.begin, node.end, acc);
      return;
    }
    for (std::uint32_t k = 0; k < node.child_count; ++k) self(node.first_child + k, acc);
    for (std::uint32_t k = 0; k < node.child_count; ++k)
      for (std::uint32_t l = k + 1; l < node.child_count; ++l)
        mutual(node.first_child + k, node.first_child + l, acc);
  }

  // Everything between two disjoint cells. A pair is judged when it is formed: it interacts as
  // two cells when
  //   (r_max(p) + r_max(q)) max(1 / theta(p), 1 / theta(q)) < |z_p - z_q|
  // (the heavier cell's angle: its pull dominates the errors of both sides), is summed directly
  // when both are leaves or N_p N_q <= direct_pair_limit, and is split otherwise; the stack
  // holds the pairs to split.
  void mutual(std::uint32_t a, std::uint32_t b, Accumulator& acc) const {
    auto& stack = acc.stack;
    stack.clear();
    const WalkCell& na = cells_[a];
    const WalkCell& nb = cells_[b];
    const Vec3 d(na.x - nb.x, na.y - nb.y, na.z - nb.z);
    const double reach = (na.r_max + nb.r_max) * std::max(na.inverse_theta, nb.inverse_theta);
    if (reach * reach < d.squaredNorm())
      cell_cell(a, b, greens_derivatives(d, eps2_), acc);
    else if ((na.is_leaf() && nb.is_leaf()) || na.count() * nb.count() <= direct_limit_)
      direct_pair(na.begin, na.end, nb.begin, nb.end, acc);
    else
      stack.emplace_back(a, b);
    while (!stack.empty()) {
      const auto [p, q] = stack.back();
      stack.pop_back();
      // Split the larger cell (the one whose size limits the criterion). A leaf that is the
      // larger one splits into its particles: its size would otherwise keep spoiling the
      // expansion the other cell's pieces send it.
      const bool split_p = cells_[p].r_max >= cells_[q].r_max;
      const WalkCell& split = cells_[split_p ? p : q];
      const std::uint32_t o = split_p ? q : p;
      const WalkCell& other = cells_[o];
      if (split.is_leaf()) {
        for (auto i = split.begin; i < split.end; ++i) particle_cell(i, o, acc);
        continue;
      }
      const auto first = static_cast<std::uint32_t>(split.first_child);
      ChildVerdicts verdicts;
      judge_children(columns_, first, split.child_count, other, direct_limit_, eps2_, verdicts);
      const std::uint32_t whole = verdicts.whole, direct = verdicts.direct;
      for (std::uint32_t bits = whole; bits != 0; bits &= bits - 1) {
        const int k = __builtin_ctz(bits);
        cell_cell(first + static_cast<std::uint32_t>(k), o, verdicts.greens(k), acc);
      }
      for (std::uint32_t bits = direct; bits != 0; bits &= bits - 1) {
        const WalkCell& child = cells_[first + static_cast<std::uint32_t>(__builtin_ctz(bits))];
        direct_pair(child.begin, child.end, other.begin, other.end, acc);
      }
      const std::uint32_t rest = ((1u << split.child_count) - 1) & ~(whole | direct);
      for (std::uint32_t bits = rest; bits != 0; bits &= bits - 1)
        stack.emplace_back(first + static_cast<std::uint32_t>(__builtin_ctz(bits)), o);
    }
  }

  // One particle against a cell it does not belong to: the particle feels the cell's multipoles
  // at its own position, the cell receives the particle's expansion (a cell-cell interaction
  // with a point of size zero, so equally mutual).
  void particle_cell(std::uint32_t i, std::uint32_t c0, Accumulator& acc) const {
    auto& stack = acc.particle_stack;
    stack.assign(1, c0);
    const Vec3 xi(x_[i], y_[i], z_[i]);
    const Sym2 point{};
    while (!stack.empty()) {
      const std::uint32_t c = stack.back();
      stack.pop_back();
      const WalkCell& cell = cells_[c];
      const Vec3 d = xi - Vec3(cell.x, cell.y, cell.z);
      const double reach = cell.r_max * cell.inverse_theta;
      if (reach * reach < d.squaredNorm()) {
        const CellMoments& m = moments_[c];
        GreensDerivatives g = greens_derivatives(d, eps2_);
        const Vec3 a = cell_acceleration(g, m.mass, &m.quadrupole);
        acc.ax[i] += a.x();
        acc.ay[i] += a.y();
        acc.az[i] += a.z();
        acc.phi[i] += cell_potential(g, m.mass, &m.quadrupole);
        g.x = -d;
        add_expansion_from_cell(acc.cells[c], g, m_[i], point);
        acc.interactions += 2;
        acc.cell_interactions += 1;
        continue;
      }
      if (cell.is_leaf())
        direct_pair(i, i + 1, cell.begin, cell.end, acc);
      else
        for (std::uint32_t k = 0; k < cell.child_count; ++k) stack.push_back(cell.first_child + k);
    }
  }

 private:
  // One set of Green's function derivatives (at x = z_p - z_q) serves both directions: odd orders
  // change sign.
  void cell_cell(std::uint32_t p, std::uint32_t q, const GreensDerivatives& g, Accumulator& acc) const {
    add_mutual_expansions(acc.cells[p], acc.cells[q], g, moments_[p].mass, moments_[p].quadrupole,
                          moments_[q].mass, moments_[q].quadrupole);
    acc.interactions += 2;
    acc.cell_interactions += 1;
  }

  void direct_pair(std::uint32_t a0, std::uint32_t a1, std::uint32_t b0, std::uint32_t b1,
                   Accumulator& acc) const {
    if (a1 - a0 > b1 - b0) {  // the inner, vectorised loop runs over the longer range
      std::swap(a0, b0);
      std::swap(a1, b1);
    }
    mutual_pairs(x_.data(), y_.data(), z_.data(), m_.data(), a0, a1, b0, b1, eps2_, acc.ax.data(),
               acc.ay.data(), acc.az.data(), acc.phi.data());
    acc.interactions += 2.0 * (a1 - a0) * (b1 - b0);
    acc.particle_pairs += double(a1 - a0) * (b1 - b0);
  }

  void direct_self(std::uint32_t a0, std::uint32_t a1, Accumulator& acc) const {
    self_block(x_.data(), y_.data(), z_.data(), m_.data(), a0, a1, eps2_, acc.ax.data(),
               acc.ay.data(), acc.az.data(), acc.phi.data());
    acc.interactions += double(a1 - a0) * (a1 - a0 - 1);
    acc.particle_pairs += 0.5 * double(a1 - a0) * (a1 - a0 - 1);
  }

  std::span<const CellMoments> moments_;
  unsigned direct_limit_;
  double eps2_;
  const std::vector<double>& x_;
  const std::vector<double>& y_;
  const std::vector<double>& z_;
  const std::vector<double>& m_;
  const std::vector<WalkCell>& cells_;
  const CellColumns& columns_;
};

// Units of work for the threads: the self-interactions and sibling pairs a few levels down.
void split_work(const tree::Octree& tree, std::uint32_t c, std::size_t finest,
                std::vector<std::pair<std::uint32_t, std::uint32_t>>& work) {
  const auto& node = tree.nodes()[c];
  if (node.is_leaf() || node.count() <= finest) {
    work.emplace_back(c, c);
    return;
  }
  for (int k = 0; k < node.child_count; ++k) split_work(tree, node.first_child + k, finest, work);
  for (int k = 0; k < node.child_count; ++k)
    for (int l = k + 1; l < node.child_count; ++l)
      work.emplace_back(node.first_child + k, node.first_child + l);
}

}  // namespace

struct FmmWorkspace::Buffers {
  Sources sources;
  std::vector<Accumulator> partial;  // one per thread
  std::vector<std::vector<std::uint32_t>> levels;  // cells by depth, for the downward pass
};

FmmWorkspace::FmmWorkspace() : buffers_(std::make_unique<Buffers>()) {}
FmmWorkspace::~FmmWorkspace() = default;
FmmWorkspace::FmmWorkspace(FmmWorkspace&&) noexcept = default;
FmmWorkspace& FmmWorkspace::operator=(FmmWorkspace&&) noexcept = default;

GravityStats fmm_gravity(const tree::Octree& tree, std::span<const CellMoments> moments,
                         std::span<const Vec3> position, std::span<const double> mass,
                         const FmmSettings& settings, double softening, double G,
                         std::span<Vec3> acceleration, std::span<double> potential,
                         FmmWorkspace& workspace) {
  const std::size_t n = position.size();
  if (n == 0) return {};
  const auto& nodes = tree.nodes();
  auto& buffers = workspace.buffers();
  const DualWalk walk(tree, moments, position, mass, settings, softening, buffers.sources);

  std::vector<std::pair<std::uint32_t, std::uint32_t>> work;
  split_work(tree, 0, std::max<std::size_t>(n / 256, 64), work);
  // Big pairs first, so that the last ones to finish are small.
  std::stable_sort(work.begin(), work.end(), [&](const auto& u, const auto& v) {
    return nodes[u.first].count() + nodes[u.second].count() >
           nodes[v.first].count() + nodes[v.second].count();
  });

  // Each thread sums its pairs into its own accumulator and the accumulators are added in
  // thread order; a static assignment of the (big-first) pairs to threads makes those sums,
  // and so the forces, the same in every run at a given thread count. A dynamic schedule
  // balances slightly better but adds each cell's terms in whatever order threads finish.
  std::vector<Accumulator>& partial = buffers.partial;
  if (static_cast<int>(partial.size()) < omp_get_max_threads()) partial.resize(omp_get_max_threads());
  int threads = 1;
  const auto work_count = static_cast<std::ptrdiff_t>(work.size());
#pragma omp parallel if (static_cast<std::ptrdiff_t>(n) > heavy_parallel_threshold)
  {
#pragma omp single
    threads = omp_get_num_threads();
    Accumulator& acc = partial[omp_get_thread_num()];
    acc.reset(nodes.size(), n);
#pragma omp for schedule(static, 1)
    for (std::ptrdiff_t w = 0; w < work_count; ++w) {
      const auto [a, b] = work[w];
      if (a == b)
        walk.self(a, acc);
      else
        walk.mutual(a, b, acc);
    }
  }
  Accumulator& total = partial[0];
  const auto cell_count = static_cast<std::ptrdiff_t>(nodes.size());
  const auto particle_count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel if (particle_count > heavy_parallel_threshold)
  {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t c = 0; c < cell_count; ++c)
      for (int t = 1; t < threads; ++t) total.cells[c].add(partial[t].cells[c]);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < particle_count; ++i)
      for (int t = 1; t < threads; ++t) {
        total.ax[i] += partial[t].ax[i];
        total.ay[i] += partial[t].ay[i];
        total.az[i] += partial[t].az[i];
        total.phi[i] += partial[t].phi[i];
      }
  }
  for (int t = 1; t < threads; ++t) {
    total.interactions += partial[t].interactions;
    total.cell_interactions += partial[t].cell_interactions;
    total.particle_pairs += partial[t].particle_pairs;
  }

  // Down the tree, a level at a time: each cell adds its parent's expansion, moved to its own
  // centre (the parent's is complete once the level above is done).
  std::vector<std::vector<std::uint32_t>>& levels = buffers.levels;
  for (auto& level : levels) level.clear();
  for (std::size_t c = 1; c < nodes.size(); ++c) {
    if (nodes[c].level >= levels.size()) levels.resize(nodes[c].level + 1);
    levels[nodes[c].level].push_back(static_cast<std::uint32_t>(c));
  }
  for (const auto& level : levels) {
    const auto count = static_cast<std::ptrdiff_t>(level.size());
#pragma omp parallel for schedule(static) if (count > parallel_threshold)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      const std::uint32_t c = level[k];
      const auto parent = static_cast<std::uint32_t>(nodes[c].parent);
      total.cells[c].add(total.cells[parent].shifted(moments[c].centre - moments[parent].centre));
    }
  }
  const auto& leaves = tree.leaves();
  const auto leaf_count = static_cast<std::ptrdiff_t>(leaves.size());
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > heavy_parallel_threshold)
  for (std::ptrdiff_t l = 0; l < leaf_count; ++l) {
    const auto& leaf = nodes[leaves[l]];
    const LocalExpansion& e = total.cells[leaves[l]];
    const Vec3 centre = moments[leaves[l]].centre;
    for (auto i = leaf.begin; i < leaf.end; ++i) {
      const Vec3 d = position[i] - centre;
      acceleration[i] += G * (Vec3(total.ax[i], total.ay[i], total.az[i]) - e.gradient(d));
      potential[i] = G * (total.phi[i] + e.potential(d));
    }
  }
  return {total.interactions / static_cast<double>(n), total.cell_interactions,
          total.particle_pairs};
}

}  // namespace sphlab::gravity
