// Shell stiffness assembly into compressed lower-triangular columns; see assembly.hpp.
#include "fem/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/parallel.hpp"

namespace tw::fem {

DofNumbering number_dofs(int32_t vertex_count, const std::vector<char>& fixed) {
  const size_t n = 6 * static_cast<size_t>(vertex_count);
  if (!fixed.empty() && fixed.size() != n)
    throw Error(Status::internal, "number_dofs: the fixed mask needs 6 entries per vertex");
  DofNumbering dofs;
  dofs.equation.assign(n, -1);
  for (size_t d = 0; d < n; ++d)
    if (fixed.empty() || !fixed[d]) dofs.equation[d] = dofs.count++;
  return dofs;
}

namespace {

// The sparsity pattern of the 6x6 node blocks: vertex v couples with the w >= v of its faces.
struct Pattern {
  std::vector<int64_t> adjacency_start;  // nv + 1
  std::vector<int32_t> adjacency;        // neighbours w > v of each v, sorted
  std::vector<int32_t> neighbour_offset; // per adjacency entry: free DOFs of earlier neighbours
  std::vector<int8_t> free_rank;         // 6 nv: rank of each free DOF within its vertex, -1
  std::vector<int8_t> free_count;        // nv
};

Pattern build_pattern(int32_t nv, const Faces& faces, const DofNumbering& dofs) {
  Pattern p;
  p.free_rank.assign(6 * static_cast<size_t>(nv), -1);
  p.free_count.assign(nv, 0);
  for (int32_t v = 0; v < nv; ++v)
    for (int a = 0; a < 6; ++a)
      if (dofs.equation[6 * v + a] >= 0) p.free_rank[6 * v + a] = p.free_count[v]++;

  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(3 * static_cast<size_t>(faces.rows()));
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int32_t a = faces(f, c), b = faces(f, (c + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  p.adjacency_start.assign(nv + 1, 0);
  for (const auto& e : edges) ++p.adjacency_start[e.first + 1];
  std::partial_sum(p.adjacency_start.begin(), p.adjacency_start.end(), p.adjacency_start.begin());
  p.adjacency.resize(edges.size());
  p.neighbour_offset.resize(edges.size());
  for (size_t k = 0; k < edges.size(); ++k) p.adjacency[k] = edges[k].second;  // sorted by (v, w)
  for (int32_t v = 0; v < nv; ++v) {
    int32_t offset = 0;
    for (int64_t k = p.adjacency_start[v]; k < p.adjacency_start[v + 1]; ++k) {
      p.neighbour_offset[k] = offset;
      offset += p.free_count[p.adjacency[k]];
    }
  }
  return p;
}

// Column pointers and row indices of the lower triangle for the pattern.
void fill_structure(int32_t nv, const Pattern& p, const DofNumbering& dofs, LowerCsc& k) {
  k.n = dofs.count;
  k.colptr.assign(static_cast<size_t>(k.n) + 1, 0);
  int64_t nnz = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const int64_t first = p.adjacency_start[v], last = p.adjacency_start[v + 1];
    const int32_t neighbours = last > first ? p.neighbour_offset[last - 1] + p.free_count[p.adjacency[last - 1]] : 0;
    for (int a = 0; a < 6; ++a) {
      const int32_t col = dofs.equation[6 * v + a];
      if (col < 0) continue;
      k.colptr[col] = nnz;
      nnz += p.free_count[v] - p.free_rank[6 * v + a] + neighbours;
    }
  }
  k.colptr[k.n] = nnz;
  k.rowind.resize(nnz);
  k.values.assign(nnz, 0.0);
  for (int32_t v = 0; v < nv; ++v)
    for (int a = 0; a < 6; ++a) {
      const int32_t col = dofs.equation[6 * v + a];
      if (col < 0) continue;
      int64_t at = k.colptr[col];
      for (int b = a; b < 6; ++b)
        if (dofs.equation[6 * v + b] >= 0) k.rowind[at++] = dofs.equation[6 * v + b];
      for (int64_t e = p.adjacency_start[v]; e < p.adjacency_start[v + 1]; ++e)
        for (int b = 0; b < 6; ++b)
          if (dofs.equation[6 * p.adjacency[e] + b] >= 0) k.rowind[at++] = dofs.equation[6 * p.adjacency[e] + b];
    }
}

}  // namespace

LowerCsc assemble_elements(int32_t nv, const Faces& faces, const DofNumbering& dofs, const ElementMatrix& element,
                           double pinned_diagonal, int threads) {
  const Eigen::Index nf = faces.rows();
  const Pattern p = build_pattern(nv, faces, dofs);
  LowerCsc k;
  fill_structure(nv, p, dofs, k);
  const bool any_pinned = !dofs.pinned.empty();
  auto coupled = [&](size_t d) { return dofs.equation[d] >= 0 && !(any_pinned && dofs.pinned[d]); };

  // Adds block (rows of vertex w, columns of vertex v), v <= w, of an element matrix.
  auto scatter = [&](const Matrix18& ke, int i, int j, int32_t v, int32_t w) {
    int64_t neighbour_base = 0;
    if (w != v) {
      int64_t e = p.adjacency_start[v];
      while (p.adjacency[e] != w) ++e;
      neighbour_base = p.neighbour_offset[e];
    }
    for (int a = 0; a < 6; ++a) {
      if (!coupled(6 * v + a)) continue;
      const int col = dofs.equation[6 * v + a];
      const int rank_a = p.free_rank[6 * v + a];
      const int64_t start = w == v ? k.colptr[col] - rank_a
                                   : k.colptr[col] + p.free_count[v] - rank_a + neighbour_base;
      for (int b = w == v ? a : 0; b < 6; ++b)
        if (coupled(6 * w + b)) k.values[start + p.free_rank[6 * w + b]] += ke(6 * j + b, 6 * i + a);
    }
  };

  const int workers = resolve_threads(threads);
  // Column vertices are split into ranges of about equal nonzeros, one per worker, so the
  // scatter of a chunk of element matrices runs in parallel without two writers on an entry.
  std::vector<int32_t> split{0};
  for (int32_t v = 0, t = 1; v < nv && t < workers; ++v) {
    const int32_t col = dofs.equation[6 * v];
    if (col >= 0 && k.colptr[col] >= t * (k.colptr[k.n] / workers)) {
      split.push_back(v);
      ++t;
    }
  }
  split.push_back(nv);
  const int parts = static_cast<int>(split.size()) - 1;

  constexpr Eigen::Index chunk = 2048;
  std::vector<Matrix18> ke(std::min<Eigen::Index>(chunk, nf));
  std::vector<char> flat(ke.size());
  for (Eigen::Index first = 0; first < nf; first += chunk) {
    const Eigen::Index count = std::min(chunk, nf - first);
    parallel_for(Eigen::Index(0), count, workers, [&](Eigen::Index e) {
        try {
          ke[e] = element(first + e);
          flat[e] = 0;
        } catch (const Error&) {
          flat[e] = 1;
        }
    });
    for (Eigen::Index e = 0; e < count; ++e)
      if (flat[e]) {
        const Eigen::Index f = first + e;
        throw Error(Status::mesh, "shell assembly: face " + std::to_string(f) + " (vertices " +
                                     std::to_string(faces(f, 0)) + ", " + std::to_string(faces(f, 1)) + ", " +
                                     std::to_string(faces(f, 2)) + ") has no area");
      }
    parallel_for(0, parts, workers, [&](int part) {
      for (Eigen::Index e = 0; e < count; ++e)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const int32_t v = faces(first + e, i), w = faces(first + e, j);
            if (v <= w && v >= split[part] && v < split[part + 1]) scatter(ke[e], i, j, v, w);
          }
    });
  }
  if (any_pinned) {
    if (!(pinned_diagonal > 0)) {  // the mean diagonal of the coupled translations
      double sum = 0;
      int64_t count = 0;
      for (size_t d = 0; d < dofs.equation.size(); ++d)
        if (d % 6 < 3 && coupled(d)) {
          sum += k.values[k.colptr[dofs.equation[d]]];
          ++count;
        }
      pinned_diagonal = count > 0 ? sum / count : 1.0;
    }
    for (size_t d = 0; d < dofs.equation.size(); ++d)
      if (dofs.equation[d] >= 0 && dofs.pinned[d]) k.values[k.colptr[dofs.equation[d]]] = pinned_diagonal;
  }
  return k;
}

LowerCsc assemble_stiffness(const Vertices& vertices, const Faces& faces, const std::vector<double>& thickness,
                            const Isotropic& material, const DofNumbering& dofs, double pinned_diagonal,
                            int threads) {
  return assemble_elements(
      static_cast<int32_t>(vertices.rows()), faces, dofs,
      [&](Eigen::Index f) {
        const double t = (thickness[faces(f, 0)] + thickness[faces(f, 1)] + thickness[faces(f, 2)]) / 3;
        return shell_triangle_stiffness(vertices.row(faces(f, 0)).transpose(), vertices.row(faces(f, 1)).transpose(),
                                        vertices.row(faces(f, 2)).transpose(), t, material);
      },
      pinned_diagonal, threads);
}

std::vector<double> area_load(const Vertices& vertices, const Faces& faces, const Eigen::Vector3d& traction) {
  std::vector<double> load(6 * static_cast<size_t>(vertices.rows()), 0.0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = vertices.row(faces(f, 1)) - vertices.row(faces(f, 0));
    const Eigen::Vector3d b = vertices.row(faces(f, 2)) - vertices.row(faces(f, 0));
    const Eigen::Vector3d share = traction * (a.cross(b).norm() / 6);
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) load[6 * faces(f, c) + d] += share[d];
  }
  return load;
}

std::vector<double> pressure_load(const Vertices& vertices, const Faces& faces, double pressure) {
  std::vector<double> load(6 * static_cast<size_t>(vertices.rows()), 0.0);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = vertices.row(faces(f, 1)) - vertices.row(faces(f, 0));
    const Eigen::Vector3d b = vertices.row(faces(f, 2)) - vertices.row(faces(f, 0));
    const Eigen::Vector3d share = a.cross(b) * (pressure / 6);  // |a x b| / 2 = area, / 3 corners
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) load[6 * faces(f, c) + d] += share[d];
  }
  return load;
}

Eigen::VectorXd reduce_load(const DofNumbering& dofs, const std::vector<double>& full) {
  Eigen::VectorXd reduced = Eigen::VectorXd::Zero(dofs.count);
  for (size_t d = 0; d < dofs.equation.size(); ++d)
    if (dofs.equation[d] >= 0 && (dofs.pinned.empty() || !dofs.pinned[d])) reduced[dofs.equation[d]] = full[d];
  return reduced;
}

std::vector<double> expand_solution(const DofNumbering& dofs, const Eigen::VectorXd& reduced) {
  std::vector<double> full(dofs.equation.size(), 0.0);
  for (size_t d = 0; d < dofs.equation.size(); ++d)
    if (dofs.equation[d] >= 0) full[d] = reduced[dofs.equation[d]];
  return full;
}

}  // namespace tw::fem
