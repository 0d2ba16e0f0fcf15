#include "warpkit/implicit/polygonize.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/memory_advice.h"
#include "core/padded.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/geometry.h"
#include "warpkit/implicit/warp_bounds.h"

namespace warpkit::implicit {

namespace {

// Eigen's allFinite() computes x − x, which raises FE_INVALID on ±∞: test componentwise.
bool all_finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The seven grid edges leaving a sample towards +x/+y/+z: direction code d ↔ offset bits d + 1
// (bit 0: x, bit 1: y, bit 2: z). Every edge of the Freudenthal split is one of them.
constexpr int edge_directions = 7;

int popcount7(unsigned m) {
  int c = 0;
  for (; m; m &= m - 1) ++c;
  return c;
}

// A regular grid of (n+1)³ samples at origin + h·(i, j, k).
struct Grid {
  Vec3 origin = Vec3::Zero();
  double h = 1.0;
  std::array<long long, 3> cells = {1, 1, 1};

  long long sx() const { return cells[0] + 1; }
  long long sy() const { return cells[1] + 1; }
  long long sz() const { return cells[2] + 1; }
  long long plane() const { return sx() * sy(); }
  long long samples() const { return plane() * sz(); }
  long long index(long long i, long long j, long long k) const { return (k * sy() + j) * sx() + i; }
  Vec3 position(long long i, long long j, long long k) const {
    return origin + h * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
  }
};

// The six tetrahedra of a cube: paths 000 → e_π0 → e_π0 + e_π1 → 111 over the permutations π
// of the axes; corner bits as in the edge codes. det(v1 − v0, v2 − v0, v3 − v0) = sign(π).
struct Tet {
  std::array<int, 4> corner;
  int orientation;
};

const std::array<Tet, 6>& cube_tets() {
  static const std::array<Tet, 6> tets = [] {
    std::array<Tet, 6> t{};
    const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    for (int p = 0; p < 6; ++p) {
      int c = 0;
      t[p].corner[0] = 0;
      for (int s = 0; s < 3; ++s) {
        c |= 1 << perms[p][s];
        t[p].corner[s + 1] = c;
      }
      t[p].orientation = p < 3 ? 1 : -1;  // the first three are cyclic (even) permutations
    }
    return t;
  }();
  return tets;
}

int parity(const std::array<int, 4>& p) {
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
  return inversions % 2 == 0 ? 1 : -1;
}

// A per-sample array left uninitialised: every stage writes each entry before reading it,
// in parallel, so the pages are first touched by the thread that uses them (std::vector
// would zero the whole grid on one thread first).
// Large ones are 2 MiB aligned and advised as transparent huge pages (core/memory_advice.h):
// the demo grid's arrays (6.3 M samples, 87 MB) otherwise cost some 21 000 page faults, a
// large share of a sparse run in perf's profile.
struct FreeDeleter {
  void operator()(void* p) const { std::free(p); }
};

template <class T>
struct SampleArray {
  std::unique_ptr<T[], FreeDeleter> data;
  void allocate(long long n) {
    constexpr std::size_t huge_page = std::size_t{1} << 21;
    const std::size_t bytes = std::max<std::size_t>(1, static_cast<std::size_t>(n) * sizeof(T));
    void* p = nullptr;
    if (bytes >= huge_page) {
      p = std::aligned_alloc(huge_page, (bytes + huge_page - 1) / huge_page * huge_page);
      if (p) memory::advise_huge_pages(p, (bytes + huge_page - 1) / huge_page * huge_page);
    }
    if (!p) p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    data.reset(static_cast<T*>(p));
  }
  T& operator[](std::size_t i) { return data[i]; }
  const T& operator[](std::size_t i) const { return data[i]; }
};

struct EdgeCrossings {
  SampleArray<std::uint8_t> mask;    // per sample: bit d set where edge d crosses the surface
  SampleArray<std::uint32_t> first;  // per sample: id of the vertex on its first crossing edge
  std::size_t vertex_count = 0;
};

/// Planes of samples per block between progress reports and cancellation checks.
constexpr long long kPlanesPerBlock = 8;

/// Points per Field::values call when sampling: small batches reuse the heap instead of
/// mapping (and faulting in) fresh pages for every call's temporaries.
constexpr Eigen::Index kBatch = 2048;

/// Sparse evaluation: cells along a side of the largest blocks (the first level tested) and of
/// the smallest (whose samples are all evaluated when it cannot be skipped).
constexpr long long kTopCells = 32;
constexpr long long kLeafCells = 4;

/// A block is skipped when |g(c)| > L·r·(1 + kBoundSlack) + kValueSlack·h: the relative slack
/// covers the rounding of L·r, the absolute one (a millionth of a cell) the rounding of g
/// itself, so every sample's computed value, not only the exact one, has g(c)'s sign.
constexpr double kBoundSlack = 1e-6;
constexpr double kValueSlack = 1e-6;

// A Lipschitz constant of the marched field on a box of the grid: the field's own, times the
// warp inverse's over the box in field mode (g = f∘D⁻¹; warp_bounds.h).
struct FieldBound {
  double field_lipschitz = 0.0;
  const Warp* warp = nullptr;
  std::optional<double> on(const Bounds& box) const {
    if (!warp) return field_lipschitz;
    const std::optional<InverseBound> b = inverse_bound(*warp, box);
    if (!b) return std::nullopt;
    return field_lipschitz * b->lipschitz;
  }
};

// Values of `points` in batches of kBatch (one thread: called inside parallel loops).
void values_in_batches(const Field& field, ConstPointsView points, double* out) {
  for (Eigen::Index b = 0; b < points.rows(); b += kBatch) {
    const Eigen::Index m = std::min(kBatch, points.rows() - b);
    field.values(ConstPointsView(points.data() + 3 * b, m, 3), out + b);
  }
}

// The leaf blocks of the sparse path: which are evaluated (active), the others skipped.
struct SparsePlan {
  long long leaf = kLeafCells;
  std::array<long long, 3> blocks = {0, 0, 0};  // leaf blocks along x, y, z
  std::vector<std::uint8_t> active;             // per leaf block
  SampleArray<std::uint8_t> needed;             // per sample: in some active leaf block
  std::size_t tested = 0;                       // block centres evaluated

  std::size_t block(long long ib, long long jb, long long kb) const {
    return static_cast<std::size_t>((kb * blocks[1] + jb) * blocks[0] + ib);
  }
};

// Everything one marching run needs to share between its stages.
struct March {
  const Field& field;
  const Grid& grid;
  const PolygonizeOptions& options;
  SampleArray<double> values;
  EdgeCrossings edges;
  TriangleMesh mesh;
  std::size_t no_preimage = 0;
  std::size_t unconverged = 0;
  SparsePlan plan;
  bool sparse = false;
  std::size_t evaluated = 0;

  bool defined(long long s) const { return !std::isinf(values[static_cast<std::size_t>(s)]); }
  bool inside(long long s) const { return values[static_cast<std::size_t>(s)] < 0; }

  void sample();
  void plan_blocks(const FieldBound& bound);
  void sample_sparse();
  void find_crossings();
  void place_vertices();
  void emit_triangles();
  void set_normals();
  void drop_unused_vertices();

  std::uint32_t vertex_on(long long s, int code) const {
    const unsigned m = edges.mask[static_cast<std::size_t>(s)];
    return edges.first[static_cast<std::size_t>(s)] +
           static_cast<std::uint32_t>(popcount7(m & ((1u << code) - 1u)));
  }
};

void March::sample() {
  values.allocate(grid.samples());
  const long long nz = grid.sz(), plane = grid.plane();
  std::size_t undefined = 0;
  // One batch (one virtual call per field node) per z-plane of samples; progress and
  // cancellation between blocks of planes.
  for (long long k0 = 0; k0 < nz; k0 += kPlanesPerBlock) {
    options.run.check_cancel();
    options.run.report(0.8 * static_cast<double>(k0) / static_cast<double>(nz), "sampling");
    const long long k1 = std::min(nz, k0 + kPlanesPerBlock);
#pragma omp parallel for schedule(dynamic) reduction(+ : undefined)
    for (long long k = k0; k < k1; ++k) {
      PointMatrix points(plane, 3);
      for (long long j = 0; j < grid.sy(); ++j)
        for (long long i = 0; i < grid.sx(); ++i) points.row(j * grid.sx() + i) = grid.position(i, j, k).transpose();
      double* out = values.data.get() + k * plane;
      values_in_batches(field, ConstPointsView(points.data(), plane, 3), out);
      for (long long s = 0; s < plane; ++s) undefined += std::isinf(out[s]) ? 1 : 0;
    }
  }
  options.run.check_cancel();
  no_preimage = undefined;
  evaluated = static_cast<std::size_t>(grid.samples());
}

// Decides block by block, coarse to fine, where the field keeps one sign: a block of cells
// (corners and centre c, half-diagonal r) is skipped when |g(c)| > L·r, L the field's
// Lipschitz constant on it, since then |g(x) − g(c)| ≤ L·|x − c| < |g(c)| everywhere in the
// closed block. Others split in eight until kLeafCells; those leaves are evaluated in full.
void March::plan_blocks(const FieldBound& bound) {
  const long long leaf = plan.leaf;
  for (int a = 0; a < 3; ++a) plan.blocks[a] = (grid.cells[a] + leaf - 1) / leaf;
  const std::size_t leaves = static_cast<std::size_t>(plan.blocks[0] * plan.blocks[1] * plan.blocks[2]);
  plan.active.assign(leaves, 0);
  struct Block {
    std::array<long long, 3> first;  // lowest cell
    long long size;                  // cells along a side (clipped to the grid)
  };
  std::vector<Block> level, next;
  for (long long k = 0; k < grid.cells[2]; k += kTopCells)
    for (long long j = 0; j < grid.cells[1]; j += kTopCells)
      for (long long i = 0; i < grid.cells[0]; i += kTopCells) level.push_back({{i, j, k}, kTopCells});
  PointMatrix centres;
  std::vector<double> radius, value, lipschitz;
  while (!level.empty()) {
    options.run.check_cancel();
    const Eigen::Index n = static_cast<Eigen::Index>(level.size());
    centres.resize(n, 3);
    radius.resize(level.size());
    value.resize(level.size());
    lipschitz.resize(level.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (Eigen::Index b = 0; b < n; ++b) {
      const Block& blk = level[static_cast<std::size_t>(b)];
      const Vec3 lo = grid.position(blk.first[0], blk.first[1], blk.first[2]);
      const Vec3 hi = grid.position(std::min(blk.first[0] + blk.size, grid.cells[0]),
                                    std::min(blk.first[1] + blk.size, grid.cells[1]),
                                    std::min(blk.first[2] + blk.size, grid.cells[2]));
      centres.row(b) = (0.5 * (lo + hi)).transpose();
      radius[static_cast<std::size_t>(b)] = 0.5 * (hi - lo).norm();
      const std::optional<double> l = bound.on(Bounds{lo, hi});
      lipschitz[static_cast<std::size_t>(b)] = l ? *l : -1.0;  // −1: no bound on this block
    }
#pragma omp parallel for schedule(dynamic)
    for (Eigen::Index b = 0; b < n; b += kBatch) {
      const Eigen::Index m = std::min(kBatch, n - b);
      field.values(ConstPointsView(centres.data() + 3 * b, m, 3), value.data() + b);
    }
    plan.tested += level.size();
    next.clear();
    for (std::size_t b = 0; b < level.size(); ++b) {
      const Block& blk = level[b];
      const double v = value[b], l = lipschitz[b];
      // Never skipped without a bound or where the centre has no preimage (+∞).
      const bool skip =
          l >= 0 && std::isfinite(v) && std::abs(v) > l * radius[b] * (1.0 + kBoundSlack) + kValueSlack * grid.h;
      if (skip || blk.size <= leaf) {
        std::array<long long, 3> lo, hi;
        for (int a = 0; a < 3; ++a) {
          lo[a] = blk.first[a] / leaf;
          hi[a] = std::min(blk.first[a] + blk.size, grid.cells[a]);
          hi[a] = (hi[a] + leaf - 1) / leaf;
        }
        for (long long kb = lo[2]; kb < hi[2]; ++kb)
          for (long long jb = lo[1]; jb < hi[1]; ++jb)
            for (long long ib = lo[0]; ib < hi[0]; ++ib) plan.active[plan.block(ib, jb, kb)] = skip ? 0 : 1;
        continue;
      }
      const long long half = blk.size / 2;
      for (int c = 0; c < 8; ++c) {
        const std::array<long long, 3> first = {blk.first[0] + (c & 1) * half, blk.first[1] + ((c >> 1) & 1) * half,
                                                blk.first[2] + ((c >> 2) & 1) * half};
        if (first[0] < grid.cells[0] && first[1] < grid.cells[1] && first[2] < grid.cells[2])
          next.push_back({first, half});
      }
    }
    std::swap(level, next);
  }
  // Every sample of an active leaf block (its closed box: corners shared with neighbours) is
  // evaluated.
  plan.needed.allocate(grid.samples());
  std::memset(plan.needed.data.get(), 0, static_cast<std::size_t>(grid.samples()));
  for (long long kb = 0; kb < plan.blocks[2]; ++kb)
    for (long long jb = 0; jb < plan.blocks[1]; ++jb)
      for (long long ib = 0; ib < plan.blocks[0]; ++ib) {
        if (!plan.active[plan.block(ib, jb, kb)]) continue;
        const long long k1 = std::min((kb + 1) * leaf, grid.cells[2]);
        const long long j1 = std::min((jb + 1) * leaf, grid.cells[1]);
        const long long i1 = std::min((ib + 1) * leaf, grid.cells[0]);
        for (long long k = kb * leaf; k <= k1; ++k)
          for (long long j = jb * leaf; j <= j1; ++j)
            std::fill_n(plan.needed.data.get() + grid.index(ib * leaf, j, k), i1 - ib * leaf + 1, std::uint8_t{1});
      }
}

// Only the samples of the active leaf blocks are evaluated. The others are never read: a
// sample outside every active block lies only in skipped blocks, so every edge and cell at it
// lies in a skipped block and keeps one sign (no crossing, no triangle); find_crossings and
// emit_triangles look at active blocks only.
void March::sample_sparse() {
  values.allocate(grid.samples());
  const long long nz = grid.sz(), plane = grid.plane();
  std::size_t undefined = 0, count = 0;
  for (long long k0 = 0; k0 < nz; k0 += kPlanesPerBlock) {
    options.run.check_cancel();
    options.run.report(0.8 * static_cast<double>(k0) / static_cast<double>(nz), "sampling");
    const long long k1 = std::min(nz, k0 + kPlanesPerBlock);
#pragma omp parallel for schedule(dynamic) reduction(+ : undefined, count)
    for (long long k = k0; k < k1; ++k) {
      std::vector<long long> gathered;
      PointMatrix points;
      std::vector<double> out;
      for (long long j = 0; j < grid.sy(); ++j)
        for (long long i = 0, s = grid.index(0, j, k); i < grid.sx(); ++i, ++s)
          if (plan.needed[static_cast<std::size_t>(s)]) gathered.push_back(s);
      const Eigen::Index m = static_cast<Eigen::Index>(gathered.size());
      points.resize(m, 3);
      for (Eigen::Index q = 0; q < m; ++q) {
        const long long s = gathered[static_cast<std::size_t>(q)] - k * plane;
        points.row(q) = grid.position(s % grid.sx(), s / grid.sx(), k).transpose();
      }
      out.resize(static_cast<std::size_t>(m));
      values_in_batches(field, ConstPointsView(points.data(), m, 3), out.data());
      for (Eigen::Index q = 0; q < m; ++q) {
        const double v = out[static_cast<std::size_t>(q)];
        values[static_cast<std::size_t>(gathered[static_cast<std::size_t>(q)])] = v;
        undefined += std::isinf(v) ? 1 : 0;
      }
      count += static_cast<std::size_t>(m);
    }
  }
  options.run.check_cancel();
  no_preimage = undefined;
  evaluated = count;
}

void March::find_crossings() {
  const long long nz = grid.sz(), plane = grid.plane();
  edges.mask.allocate(grid.samples());
  edges.first.allocate(grid.samples());
  std::vector<std::size_t> plane_count(static_cast<std::size_t>(nz), 0);
#pragma omp parallel for schedule(dynamic)
  for (long long k = 0; k < nz; ++k) {
    std::size_t count = 0;
    for (long long j = 0; j < grid.sy(); ++j)
      for (long long i = 0; i < grid.sx(); ++i) {
        const long long s = grid.index(i, j, k);
        edges.mask[static_cast<std::size_t>(s)] = 0;
        // A sample outside every active block has no crossing edge (see sample_sparse).
        if (sparse && !plan.needed[static_cast<std::size_t>(s)]) continue;
        if (!defined(s)) continue;
        unsigned m = 0;
        for (int d = 0; d < edge_directions; ++d) {
          const int b = d + 1;
          const long long i2 = i + (b & 1), j2 = j + ((b >> 1) & 1), k2 = k + ((b >> 2) & 1);
          if (i2 >= grid.sx() || j2 >= grid.sy() || k2 >= grid.sz()) continue;
          const long long t = grid.index(i2, j2, k2);
          if (sparse && !plan.needed[static_cast<std::size_t>(t)]) continue;  // in a skipped block
          if (defined(t) && inside(s) != inside(t)) m |= 1u << d;
        }
        edges.mask[static_cast<std::size_t>(s)] = static_cast<std::uint8_t>(m);
        count += static_cast<std::size_t>(popcount7(m));
      }
    plane_count[static_cast<std::size_t>(k)] = count;
  }
  std::vector<std::size_t> plane_first(static_cast<std::size_t>(nz), 0);
  std::size_t total = 0;
  for (long long k = 0; k < nz; ++k) {
    plane_first[static_cast<std::size_t>(k)] = total;
    total += plane_count[static_cast<std::size_t>(k)];
  }
  if (total >= std::numeric_limits<std::uint32_t>::max())
    throw Error("polygonize: more than 2^32 vertices; use a coarser grid");
  edges.vertex_count = total;
#pragma omp parallel for schedule(dynamic)
  for (long long k = 0; k < nz; ++k) {
    std::size_t next = plane_first[static_cast<std::size_t>(k)];
    for (long long s = k * plane; s < (k + 1) * plane; ++s) {
      edges.first[static_cast<std::size_t>(s)] = static_cast<std::uint32_t>(next);
      next += static_cast<std::size_t>(popcount7(edges.mask[static_cast<std::size_t>(s)]));
    }
  }
}

// Root of f on every crossing edge, batched by groups of z-planes: each iteration evaluates the
// current probe of every unfinished edge of the group in one call. Illinois (regula falsi that
// halves the stale end's value) with a bisection step whenever the bracket did not halve over
// two steps or an end is +∞.
void March::place_vertices() {
  mesh.positions.resize(static_cast<Eigen::Index>(edges.vertex_count), 3);
  // Tasks of kPlanesPerRootTask planes: each Illinois step is one field call per task, whose
  // fixed cost (a virtual call and temporaries per node) dominates the long tail of steps with
  // few unfinished edges; fewer, larger tasks make fewer calls. Each edge is solved on its
  // own, so the grouping changes no vertex.
  constexpr long long kPlanesPerRootTask = 4;
  const long long tasks = (grid.sz() + kPlanesPerRootTask - 1) / kPlanesPerRootTask;
  std::size_t failed = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : failed)
  for (long long task = 0; task < tasks; ++task) {
    const long long k_begin = task * kPlanesPerRootTask, k_end = std::min(grid.sz(), k_begin + kPlanesPerRootTask);
    // Per edge: the inside end (t_in, f_in < 0) and the outside end (t_out, f_out ≥ 0), t ∈ [0, 1]
    // along a → b.
    struct Root {
      Vec3 a, b;
      double t_in, f_in, t_out, f_out, width_before;
      double tol_t;
      int last_side;  // −1 in, +1 out, 0 none
      bool bisect, done;
      std::uint32_t id;
    };
    std::vector<Root> roots;
    for (long long k = k_begin; k < k_end; ++k) {
      for (long long j = 0; j < grid.sy(); ++j)
        for (long long i = 0; i < grid.sx(); ++i) {
          const long long s = grid.index(i, j, k);
          const unsigned m = edges.mask[static_cast<std::size_t>(s)];
          if (!m) continue;
          for (int d = 0; d < edge_directions; ++d) {
            if (!(m & (1u << d))) continue;
            const int bits = d + 1;
            const long long i2 = i + (bits & 1), j2 = j + ((bits >> 1) & 1), k2 = k + ((bits >> 2) & 1);
            const long long t = grid.index(i2, j2, k2);
            Root r;
            r.a = grid.position(i, j, k);
            r.b = grid.position(i2, j2, k2);
            const double fa = values[static_cast<std::size_t>(s)], fb = values[static_cast<std::size_t>(t)];
            if (fa < 0) {
              r.t_in = 0, r.f_in = fa, r.t_out = 1, r.f_out = fb;
            } else {
              r.t_in = 1, r.f_in = fb, r.t_out = 0, r.f_out = fa;
            }
            r.width_before = 2.0;
            r.tol_t = options.root_tolerance * grid.h / (r.b - r.a).norm();
            r.last_side = 0;
            r.bisect = false;
            r.done = r.f_out == 0;  // the outside sample lies on the surface
            r.id = vertex_on(s, d);
            roots.push_back(r);
          }
        }
    }
    std::vector<std::size_t> active;
    PointMatrix probes;
    std::vector<double> probe_t, probe_f;
    for (int it = 0; it < options.max_root_iterations; ++it) {
      active.clear();
      for (std::size_t e = 0; e < roots.size(); ++e) {
        Root& r = roots[e];
        if (!r.done && std::abs(r.t_out - r.t_in) <= r.tol_t) r.done = true;
        if (!r.done) active.push_back(e);
      }
      if (active.empty()) break;
      const Eigen::Index n = static_cast<Eigen::Index>(active.size());
      probes.resize(n, 3);
      probe_t.resize(active.size());
      probe_f.resize(active.size());
      for (std::size_t q = 0; q < active.size(); ++q) {
        const Root& r = roots[active[q]];
        double t = 0.5 * (r.t_in + r.t_out);
        if (!r.bisect && std::isfinite(r.f_out)) {
          // Regula falsi: f_in < 0 ≤ f_out, so the denominator is < 0 and t stays in the bracket.
          const double secant = r.t_in + (r.t_out - r.t_in) * r.f_in / (r.f_in - r.f_out);
          if (std::isfinite(secant)) t = secant;
        }
        probe_t[q] = t;
        probes.row(static_cast<Eigen::Index>(q)) = (r.a + t * (r.b - r.a)).transpose();
      }
      field.values(ConstPointsView(probes.data(), n, 3), probe_f.data());
      for (std::size_t q = 0; q < active.size(); ++q) {
        Root& r = roots[active[q]];
        const double width = std::abs(r.t_out - r.t_in);
        const double t = probe_t[q], f = probe_f[q];
        if (f < 0) {
          r.t_in = t, r.f_in = f;
          if (r.last_side == -1) r.f_out *= 0.5;  // Illinois: the outside end went stale
          r.last_side = -1;
        } else {
          r.t_out = t, r.f_out = f;
          if (r.last_side == 1) r.f_in *= 0.5;
          r.last_side = 1;
          if (f == 0) r.done = true;
        }
        const double new_width = std::abs(r.t_out - r.t_in);
        r.bisect = new_width > 0.5 * r.width_before;  // safeguard: halve at least every 2 steps
        r.width_before = width;
      }
    }
    for (Root& r : roots) {
      if (!r.done && std::abs(r.t_out - r.t_in) > r.tol_t) ++failed;
      // The end nearer the surface (|f| smaller; the outside end can be +∞ without preimage).
      const double t = std::isfinite(r.f_out) && std::abs(r.f_out) <= std::abs(r.f_in) ? r.t_out : r.t_in;
      mesh.positions.row(r.id) = (r.a + t * (r.b - r.a)).transpose();
    }
  }
  unconverged = failed;
}

void March::emit_triangles() {
  const long long nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
  std::array<long long, 8> corner_offset;
  for (int c = 0; c < 8; ++c) corner_offset[c] = grid.index(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  const auto& tets = cube_tets();
  std::vector<Padded<std::vector<std::array<std::uint32_t, 3>>>> layers(static_cast<std::size_t>(nz));
  const auto& positions = mesh.positions;
#pragma omp parallel for schedule(dynamic)
  for (long long k = 0; k < nz; ++k) {
    auto& out = layers[static_cast<std::size_t>(k)].value;
    for (long long j = 0; j < ny; ++j)
      for (long long i = 0; i < nx; ++i) {
        if (sparse && !plan.active[plan.block(i / plan.leaf, j / plan.leaf, k / plan.leaf)]) {
          i = (i / plan.leaf + 1) * plan.leaf - 1;  // a skipped block keeps one sign: no triangles
          continue;
        }
        const long long s0 = grid.index(i, j, k);
        for (const Tet& tet : tets) {
          std::array<long long, 4> s;
          int in_mask = 0;
          bool skip = false;
          for (int v = 0; v < 4; ++v) {
            s[v] = s0 + corner_offset[tet.corner[v]];
            skip |= !defined(s[v]);
            in_mask |= inside(s[v]) ? 1 << v : 0;
          }
          // Next to a sample without preimage no surface is invented.
          if (skip || in_mask == 0 || in_mask == 15) continue;
          // Vertex on the tet edge between tet vertices u and v (corners nested along the path).
          auto vertex = [&](int u, int v) {
            if (u > v) std::swap(u, v);
            const int cu = tet.corner[u], cv = tet.corner[v];
            return vertex_on(s0 + corner_offset[cu], (cv - cu) - 1);
          };
          // An ordering (p0, p1, p2, p3) of the tet's vertices with positive orientation.
          auto positive = [&](std::array<int, 4> p) {
            if (parity(p) * tet.orientation < 0) std::swap(p[2], p[3]);
            return p;
          };
          const int count = popcount7(static_cast<unsigned>(in_mask));
          std::array<int, 4> order;
          if (count == 1 || count == 3) {
            // The lone vertex first: the triangle around it faces away from it; flip it when
            // the lone vertex is the outside one so the normal points outward.
            const int lone_mask = count == 1 ? in_mask : (~in_mask & 15);
            int lone = 0;
            while (!(lone_mask & (1 << lone))) ++lone;
            int w = 1;
            order[0] = lone;
            for (int v = 0; v < 4; ++v)
              if (v != lone) order[w++] = v;
            order = positive(order);
            const std::uint32_t a = vertex(order[0], order[1]), b = vertex(order[0], order[2]),
                                c = vertex(order[0], order[3]);
            if (count == 1) out.push_back({a, b, c});
            else out.push_back({a, c, b});
          } else {
            // Two inside (p0, p1), two outside (p2, p3): the quad ik, il, jl, jk.
            int w_in = 0, w_out = 2;
            for (int v = 0; v < 4; ++v) {
              if (in_mask & (1 << v)) order[w_in++] = v;
              else order[w_out++] = v;
            }
            order = positive(order);
            const std::uint32_t ik = vertex(order[0], order[2]), il = vertex(order[0], order[3]),
                                jl = vertex(order[1], order[3]), jk = vertex(order[1], order[2]);
            // Split along the shorter diagonal.
            if ((positions.row(ik) - positions.row(jl)).squaredNorm() <=
                (positions.row(il) - positions.row(jk)).squaredNorm()) {
              out.push_back({ik, il, jl});
              out.push_back({ik, jl, jk});
            } else {
              out.push_back({ik, il, jk});
              out.push_back({il, jl, jk});
            }
          }
        }
      }
  }
  std::vector<std::size_t> first(layers.size() + 1, 0);
  for (std::size_t k = 0; k < layers.size(); ++k) first[k + 1] = first[k] + layers[k].value.size();
  memory::reserve_huge(mesh.triangles, first.back());
  mesh.triangles.resize(first.back());
#pragma omp parallel for schedule(static)
  for (long long k = 0; k < nz; ++k)
    std::copy(layers[static_cast<std::size_t>(k)].value.begin(), layers[static_cast<std::size_t>(k)].value.end(),
              mesh.triangles.begin() + static_cast<std::ptrdiff_t>(first[static_cast<std::size_t>(k)]));
}

void March::set_normals() {
  const Eigen::Index n = mesh.positions.rows();
  mesh.normals.resize(n, 3);
  std::vector<double> v(static_cast<std::size_t>(n));
  // Chunks of kBatch keep the gradients' temporaries (a Jacobian per point) on the heap.
  constexpr Eigen::Index chunk = kBatch;
  bool any_zero = false;
#pragma omp parallel for schedule(dynamic) reduction(|| : any_zero)
  for (Eigen::Index begin = 0; begin < n; begin += chunk) {
    const Eigen::Index m = std::min(chunk, n - begin);
    field.gradients(ConstPointsView(mesh.positions.data() + 3 * begin, m, 3), v.data() + begin,
                    PointsView(mesh.normals.data() + 3 * begin, m, 3));
    for (Eigen::Index i = begin; i < begin + m; ++i) {
      const double len = mesh.normals.row(i).norm();
      if (len > 0 && std::isfinite(len)) mesh.normals.row(i) /= len;
      else {
        mesh.normals.row(i).setZero();
        any_zero = true;
      }
    }
  }
  if (!any_zero) return;
  // Where ∇f vanishes (or is unusable) use the area-weighted normal of the adjacent faces.
  std::vector<std::uint8_t> fix(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) fix[static_cast<std::size_t>(i)] = mesh.normals.row(i).isZero(0.0);
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions.row(t[0]), b = mesh.positions.row(t[1]), c = mesh.positions.row(t[2]);
    const Vec3 area = (b - a).cross(c - a);
    for (std::uint32_t v : t)
      if (fix[v]) mesh.normals.row(v) += area.transpose();
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!fix[static_cast<std::size_t>(i)]) continue;
    const double len = mesh.normals.row(i).norm();
    if (len > 0) mesh.normals.row(i) /= len;
  }
}

void March::drop_unused_vertices() {
  const Eigen::Index n = mesh.positions.rows();
  std::vector<std::uint32_t> remap(static_cast<std::size_t>(n), std::numeric_limits<std::uint32_t>::max());
  for (const auto& t : mesh.triangles)
    for (std::uint32_t v : t) remap[v] = 0;
  std::uint32_t next = 0;
  for (auto& r : remap)
    if (r == 0) r = next++;
  if (next == n) return;
  PointMatrix kept(next, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    if (remap[static_cast<std::size_t>(i)] != std::numeric_limits<std::uint32_t>::max())
      kept.row(remap[static_cast<std::size_t>(i)]) = mesh.positions.row(i);
  mesh.positions = std::move(kept);
  for (auto& t : mesh.triangles)
    for (std::uint32_t& v : t) v = remap[v];
}

void check_options(const PolygonizeOptions& o) {
  if (o.cell < 0 || !std::isfinite(o.cell))
    throw std::invalid_argument("polygonize: cell must be > 0 (or 0 to use resolution)");
  if (o.cell == 0 && o.resolution < 1) throw std::invalid_argument("polygonize: resolution must be >= 1");
  if (!(o.padding >= 0) || !std::isfinite(o.padding)) throw std::invalid_argument("polygonize: padding must be >= 0");
  if (!(o.root_tolerance > 0)) throw std::invalid_argument("polygonize: root_tolerance must be > 0");
  if (o.max_root_iterations < 1) throw std::invalid_argument("polygonize: max_root_iterations must be >= 1");
  if (o.bounds && !o.bounds->finite())
    throw std::invalid_argument("polygonize: bounds must be finite and non-empty");
}

double longest_side(const Bounds& b) { return (b.max - b.min).maxCoeff(); }

// The field's own box padded by options.padding of its longest side; throws when unbounded.
Bounds padded_field_bounds(const Field& field, const PolygonizeOptions& o) {
  const Bounds b = field.bounds();
  if (b.empty()) return b;
  if (!b.finite())
    throw Error("polygonize: the field is unbounded (a plane, or a warped field); give bounds");
  return b.padded(o.padding * std::max(longest_side(b), 0.0));
}

// The grid over `box`; `margin` adds one cell on every side (automatic bounds).
Grid make_grid(const Bounds& box, const PolygonizeOptions& o, bool margin) {
  Grid g;
  const Vec3 extent = box.max - box.min;
  const double longest = extent.maxCoeff();
  g.h = o.cell > 0 ? o.cell : (longest > 0 ? longest / o.resolution : 1.0);
  for (int a = 0; a < 3; ++a) {
    // Round up, tolerating rounding noise so an exact multiple does not gain a cell.
    const double cells = std::ceil(extent[a] / g.h * (1.0 - 1e-12));
    g.cells[static_cast<std::size_t>(a)] = std::max(1LL, static_cast<long long>(cells));
    if (cells > 1e9) throw Error("polygonize: grid too large; use a coarser cell");
  }
  g.origin = box.min;
  if (margin) {
    g.origin.array() -= g.h;
    for (auto& c : g.cells) c += 2;
  }
  if (g.samples() > o.max_samples)
    throw Error("polygonize: grid of " + std::to_string(g.samples()) + " samples exceeds the limit of " +
                std::to_string(o.max_samples) + "; use a coarser grid");
  return g;
}

// The bound the sparse path uses, or nullopt for dense: options.dense, a field without a
// Lipschitz constant, or a warp whose kind has no inverse bound (warp_bounds.h). Blocks where
// a known warp's bound fails (a taper's scale reaching 0) are evaluated.
std::optional<FieldBound> sparse_bound(const Field& f, const Warp* warp, const PolygonizeOptions& options) {
  if (options.dense) return std::nullopt;
  const std::optional<double> l = f.lipschitz();
  if (!l || !std::isfinite(*l)) return std::nullopt;
  if (warp && !inverse_bound_known(*warp)) return std::nullopt;
  return FieldBound{*l, warp};
}

// `field` is what is marched (a WarpedField in field mode); `bound` from sparse_bound.
PolygonizeResult march(const Field& field, const Grid& grid, const PolygonizeOptions& options,
                       const std::optional<FieldBound>& bound) {
  March m{field, grid, options, {}, {}, {}, 0, 0, {}, false, 0};
  if (bound) {
    m.sparse = true;
    m.plan_blocks(*bound);
    m.sample_sparse();
  } else {
    m.sample();
  }
  options.run.check_cancel();
  m.find_crossings();
  options.run.check_cancel();
  m.place_vertices();
  options.run.check_cancel();
  options.run.report(0.8, "polygonising");
  m.emit_triangles();
  options.run.check_cancel();
  if (m.no_preimage > 0) m.drop_unused_vertices();
  m.set_normals();
  PolygonizeResult result;
  result.mesh = std::move(m.mesh);
  PolygonizeStats& st = result.stats;
  st.bounds = {grid.origin, grid.position(grid.cells[0], grid.cells[1], grid.cells[2])};
  st.cell = grid.h;
  for (int a = 0; a < 3; ++a) st.cells[a] = static_cast<int>(grid.cells[static_cast<std::size_t>(a)]);
  st.no_preimage = m.no_preimage;
  st.unconverged = m.unconverged;
  st.sparse = m.sparse;
  st.evaluated_samples = m.evaluated;
  st.tested_blocks = m.plan.tested;
  return result;
}

PolygonizeResult empty_result(const Bounds& b) {
  PolygonizeResult r;
  r.mesh.positions.resize(0, 3);
  r.mesh.normals.resize(0, 3);
  r.stats.bounds = b;
  return r;
}

void finish_stats(PolygonizeResult& r, const Field& g, const PolygonizeOptions& options, Clock::time_point start) {
  r.stats.boundary_edges = boundary_edge_count(r.mesh);
  r.stats.seconds = seconds_since(start);
  const Clock::time_point d = Clock::now();
  if (options.measure_deviation) {
    r.stats.max_deviation = surface_deviation(g, r.mesh, &r.stats.deviation_skipped);
    r.stats.max_centroid_deviation = centroid_deviation(g, r.mesh);
  }
  r.stats.deviation_seconds = seconds_since(d);
}

}  // namespace

PolygonizeResult polygonize(const Field& field, const PolygonizeOptions& options) {
  const Clock::time_point start = Clock::now();
  check_options(options);
  const Bounds box = options.bounds ? *options.bounds : padded_field_bounds(field, options);
  if (box.empty()) return empty_result(box);
  const Grid grid = make_grid(box, options, !options.bounds);
  PolygonizeResult r = march(field, grid, options, sparse_bound(field, nullptr, options));
  finish_stats(r, field, options, start);
  return r;
}

PolygonizeResult polygonize(const FieldPtr& field, const std::shared_ptr<const Warp>& warp,
                            const PolygonizeOptions& options) {
  const Clock::time_point start = Clock::now();
  check_options(options);
  if (!field || !warp) throw std::invalid_argument("polygonize: null field or warp");
  const WarpedField warped(field, warp);

  if (options.mode == PolygonizeMode::mesh) {
    const Bounds rest = options.bounds ? *options.bounds : padded_field_bounds(*field, options);
    if (rest.empty()) return empty_result(rest);
    const Grid grid = make_grid(rest, options, !options.bounds);
    PolygonizeResult r = march(*field, grid, options, sparse_bound(*field, nullptr, options));
    TriangleMesh& mesh = r.mesh;
    const Eigen::Index n = mesh.positions.rows();
    std::vector<Mat3> jacobians(static_cast<std::size_t>(n));
    warp->jacobian(ConstPointsView(mesh.positions.data(), n, 3), jacobians.data());
    warp->apply(ConstPointsView(mesh.positions.data(), n, 3), PointsView(mesh.positions.data(), n, 3));
    for (Eigen::Index i = 0; i < n; ++i)
      mesh.normals.row(i) =
          transform_normal(jacobians[static_cast<std::size_t>(i)], mesh.normals.row(i).transpose())
              .transpose();
    finish_stats(r, warped, options, start);
    return r;
  }

  Bounds box;
  bool margin = false;
  if (options.bounds) {
    box = *options.bounds;
  } else {
    const Bounds rest = padded_field_bounds(*field, options);
    if (rest.empty()) return empty_result(rest);
    // Forward-warp a lattice over the rest box; its image's box, padded, holds the surface.
    constexpr int lattice = 17;
    PointMatrix samples(lattice * lattice * lattice, 3);
    for (int k = 0, row = 0; k < lattice; ++k)
      for (int j = 0; j < lattice; ++j)
        for (int i = 0; i < lattice; ++i, ++row) {
          const Vec3 t = Vec3(i, j, k) / static_cast<double>(lattice - 1);
          samples.row(row) = (rest.min + t.cwiseProduct(rest.max - rest.min)).transpose();
        }
    PointMatrix images(samples.rows(), 3);
    warp->apply(ConstPointsView(samples.data(), samples.rows(), 3), PointsView(images.data(), images.rows(), 3));
    for (Eigen::Index row = 0; row < images.rows(); ++row) {
      const Vec3 p = images.row(row).transpose();
      if (all_finite(p)) box = box.merged({p, p});
    }
    if (box.empty()) throw Error("polygonize: the warp maps the field's bounds nowhere finite; give bounds");
    box = box.padded(options.padding * longest_side(box));
    margin = true;
  }
  const Grid grid = make_grid(box, options, margin);
  PolygonizeResult r = march(warped, grid, options, sparse_bound(*field, warp.get(), options));
  finish_stats(r, warped, options, start);
  return r;
}

namespace {
// max |g(p)|/|∇g(p)| over points; points with g = +∞ or ∇g = 0 are skipped and counted.
double max_distance_estimate(const Field& g, ConstPointsView points, std::size_t* skipped) {
  const Eigen::Index n = points.rows();
  std::vector<double> v(static_cast<std::size_t>(n));
  PointMatrix grad(n, 3);
  constexpr Eigen::Index chunk = 4096;
#pragma omp parallel for schedule(dynamic)
  for (Eigen::Index begin = 0; begin < n; begin += chunk) {
    const Eigen::Index m = std::min(chunk, n - begin);
    g.gradients(ConstPointsView(points.data() + 3 * begin, m, 3), v.data() + begin,
                PointsView(grad.data() + 3 * begin, m, 3));
  }
  double worst = 0;
  std::size_t skip = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double value = v[static_cast<std::size_t>(i)];
    const double len = grad.row(i).norm();
    if (std::isinf(value) || !(len > 0)) {
      ++skip;
      continue;
    }
    worst = std::max(worst, std::abs(value) / len);
  }
  if (skipped) *skipped = skip;
  return worst;
}
}  // namespace

double surface_deviation(const Field& g, const TriangleMesh& mesh, std::size_t* skipped) {
  return max_distance_estimate(g, ConstPointsView(mesh.positions.data(), mesh.positions.rows(), 3), skipped);
}

double centroid_deviation(const Field& g, const TriangleMesh& mesh, std::size_t* skipped) {
  PointMatrix centroids(static_cast<Eigen::Index>(mesh.triangles.size()), 3);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    centroids.row(static_cast<Eigen::Index>(f)) =
        (mesh.positions.row(t[0]) + mesh.positions.row(t[1]) + mesh.positions.row(t[2])) / 3.0;
  }
  return max_distance_estimate(g, ConstPointsView(centroids.data(), centroids.rows(), 3), skipped);
}

std::size_t boundary_edge_count(const TriangleMesh& mesh) {
  // Every triangle edge filed under its lower vertex (compressed rows), then each vertex's few
  // upper ends sorted on their own, in parallel: an edge in one triangle appears once.
  // The rows are filled in parallel (atomic slots: the order inside a row varies, the sorted
  // row and so the count do not).
  std::size_t n = static_cast<std::size_t>(mesh.positions.rows());
  for (const auto& t : mesh.triangles) n = std::max<std::size_t>(n, 1 + std::max({t[0], t[1], t[2]}));
  const long long triangles = static_cast<long long>(mesh.triangles.size());
  std::vector<std::size_t> start(n + 1, 0);
#pragma omp parallel for schedule(static)
  for (long long f = 0; f < triangles; ++f)
    for (int e = 0; e < 3; ++e) {
      const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
#pragma omp atomic
      ++start[std::min(t[e], t[(e + 1) % 3]) + 1];
    }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> upper(start[n]);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
#pragma omp parallel for schedule(static)
  for (long long f = 0; f < triangles; ++f)
    for (int e = 0; e < 3; ++e) {
      const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
      const std::uint32_t a = t[e], b = t[(e + 1) % 3];
      std::size_t slot;
#pragma omp atomic capture
      slot = next[std::min(a, b)]++;
      upper[slot] = std::max(a, b);
    }
  std::size_t boundary = 0;
  const long long vertices = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(+ : boundary)
  for (long long v = 0; v < vertices; ++v) {
    const auto first = upper.begin() + static_cast<std::ptrdiff_t>(start[static_cast<std::size_t>(v)]);
    const auto last = upper.begin() + static_cast<std::ptrdiff_t>(start[static_cast<std::size_t>(v) + 1]);
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && *j == *i) ++j;
      boundary += j - i == 1 ? 1 : 0;
      i = j;
    }
  }
  return boundary;
}

}  // namespace warpkit::implicit
