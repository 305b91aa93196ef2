// Cleaning steps of a triangle soup: welding, degenerate/duplicate faces, components, orientation.
#include "mesh/clean.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <unordered_map>

#include <Eigen/Geometry>

namespace tw {
namespace {

// Union-find with path halving and union by index (the smaller root wins: deterministic).
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int64_t find(int64_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int64_t a, int64_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int64_t> parent_;
};

Eigen::Vector3d corner(const Vertices& v, const Faces& f, int64_t face, int k) {
  return v.row(f(face, k)).transpose();
}

// Keeps the faces whose mask entry is true, in order.
void keep_faces(Faces& faces, const std::vector<char>& keep) {
  Faces kept(std::count(keep.begin(), keep.end(), 1), 3);
  int64_t n = 0;
  for (int64_t f = 0; f < faces.rows(); ++f)
    if (keep[f]) kept.row(n++) = faces.row(f);
  faces.swap(kept);
}

// Vertex at the start of edge slot s, i.e. corner s % 3 of face s / 3.
int32_t slot_start(const Faces& faces, int64_t s) { return faces(s / 3, s % 3); }

}  // namespace

EdgeTable edge_table(const Faces& faces) {
  const int64_t slots = 3 * faces.rows();
  std::vector<uint64_t> key(slots);
  for (int64_t s = 0; s < slots; ++s) {
    uint64_t a = static_cast<uint32_t>(faces(s / 3, s % 3));
    uint64_t b = static_cast<uint32_t>(faces(s / 3, (s % 3 + 1) % 3));
    key[s] = std::min(a, b) << 32 | std::max(a, b);
  }
  std::vector<int32_t> order(slots);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int32_t x, int32_t y) { return key[x] != key[y] ? key[x] < key[y] : x < y; });
  EdgeTable table;
  table.slots = order;
  for (int64_t i = 0; i < slots; ++i) {
    if (i == 0 || key[order[i]] != key[order[i - 1]]) {
      uint64_t k = key[order[i]];
      table.edges.push_back({static_cast<int32_t>(k >> 32), static_cast<int32_t>(k & 0xffffffffu)});
      table.offsets.push_back(i);
    }
  }
  table.offsets.push_back(slots);
  return table;
}

Topology analyse_topology(const Faces& faces, int32_t vertex_count) {
  Topology t;
  const EdgeTable table = edge_table(faces);
  DisjointSets boundary(vertex_count);
  DisjointSets corners(3 * faces.rows());
  std::vector<char> on_boundary(vertex_count, 0);
  for (size_t e = 0; e < table.edges.size(); ++e) {
    const int64_t count = table.face_count(e);
    const int64_t first = table.slots[table.offsets[e]];
    if (count == 1) {
      ++t.boundary_edges;
      boundary.unite(table.edges[e][0], table.edges[e][1]);
      on_boundary[table.edges[e][0]] = on_boundary[table.edges[e][1]] = 1;
      continue;
    }
    if (count > 2) ++t.nonmanifold_edges;
    if (count == 2 && slot_start(faces, first) == slot_start(faces, table.slots[table.offsets[e] + 1]))
      ++t.inconsistent_edges;
    // Faces sharing this edge join the fans of both its end vertices.
    for (int64_t i = table.offsets[e] + 1; i < table.offsets[e + 1]; ++i) {
      const int64_t s = table.slots[i];
      const int64_t a0 = first, a1 = 3 * (first / 3) + (first % 3 + 1) % 3;
      const int64_t b0 = s, b1 = 3 * (s / 3) + (s % 3 + 1) % 3;
      if (slot_start(faces, a0) == slot_start(faces, b0)) {
        corners.unite(a0, b0), corners.unite(a1, b1);
      } else {
        corners.unite(a0, b1), corners.unite(a1, b0);
      }
    }
  }
  std::vector<int64_t> fan(vertex_count, -1);
  std::vector<char> split(vertex_count, 0);
  for (int64_t c = 0; c < 3 * faces.rows(); ++c) {
    const int32_t v = faces(c / 3, c % 3);
    const int64_t root = corners.find(c);
    if (fan[v] < 0) fan[v] = root;
    else if (fan[v] != root) split[v] = 1;
  }
  t.nonmanifold_vertices = static_cast<int32_t>(std::count(split.begin(), split.end(), 1));
  for (int32_t v = 0; v < vertex_count; ++v)
    if (on_boundary[v] && boundary.find(v) == v) ++t.boundary_loops;
  t.watertight = faces.rows() > 0 && t.boundary_edges == 0 && t.nonmanifold_edges == 0 &&
                 t.nonmanifold_vertices == 0 && t.inconsistent_edges == 0;
  return t;
}

int32_t weld_vertices(Vertices& vertices, Faces& faces, double tolerance) {
  const int64_t n = vertices.rows();
  if (n == 0) return 0;
  // Grid cells of the tolerance's size; cell coordinates stay far inside int64 range.
  const double reach = vertices.cwiseAbs().maxCoeff();
  const double cell = std::max(tolerance, reach * 1e-15);
  const double tol2 = tolerance * tolerance;
  auto cell_of = [&](int64_t i) {
    return Eigen::Array3d(std::floor(vertices(i, 0) / cell), std::floor(vertices(i, 1) / cell),
                          std::floor(vertices(i, 2) / cell)).cast<int64_t>().eval();
  };
  auto hash = [](const Eigen::Array<int64_t, 3, 1>& c) {
    return static_cast<uint64_t>(c[0]) * 73856093u ^ static_cast<uint64_t>(c[1]) * 19349663u ^
           static_cast<uint64_t>(c[2]) * 83492791u;
  };
  // Representatives only are stored; those in one cell are more than tolerance apart, so few.
  std::unordered_map<uint64_t, std::vector<int32_t>> grid;
  grid.reserve(n);
  std::vector<int32_t> representative(n);
  int32_t kept = 0;
  std::vector<int32_t> new_index(n, -1);
  for (int64_t i = 0; i < n; ++i) {
    const auto c = cell_of(i);
    int32_t found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(hash(c + Eigen::Array<int64_t, 3, 1>(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (int32_t j : it->second)
            if ((vertices.row(i) - vertices.row(j)).squaredNorm() <= tol2) {
              found = j;
              break;
            }
        }
    if (found >= 0) {
      representative[i] = found;
    } else {
      representative[i] = static_cast<int32_t>(i);
      new_index[i] = kept++;
      grid[hash(c)].push_back(static_cast<int32_t>(i));
    }
  }
  Vertices welded(kept, 3);
  for (int64_t i = 0; i < n; ++i)
    if (new_index[i] >= 0) welded.row(new_index[i]) = vertices.row(i);
  for (int64_t f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces(f, k) = new_index[representative[faces(f, k)]];
  vertices.swap(welded);
  return static_cast<int32_t>(n - kept);
}

int32_t drop_degenerate_faces(const Vertices& vertices, Faces& faces) {
  std::vector<char> keep(faces.rows(), 1);
  for (int64_t f = 0; f < faces.rows(); ++f) {
    const int32_t a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    if (a == b || b == c || a == c) {
      keep[f] = 0;
      continue;
    }
    const Eigen::Vector3d p = corner(vertices, faces, f, 0), q = corner(vertices, faces, f, 1),
                          r = corner(vertices, faces, f, 2);
    const double longest2 =
        std::max({(q - p).squaredNorm(), (r - q).squaredNorm(), (p - r).squaredNorm()});
    // Twice the area against the longest edge squared: zero up to double round-off.
    if (!((q - p).cross(r - p).norm() > 1e-12 * longest2)) keep[f] = 0;
  }
  const int32_t dropped = static_cast<int32_t>(std::count(keep.begin(), keep.end(), 0));
  if (dropped) keep_faces(faces, keep);
  return dropped;
}

int32_t drop_duplicate_faces(Faces& faces) {
  const int64_t nf = faces.rows();
  if (nf < 2) return 0;  // no face to repeat (and no order[0] to start from)
  std::vector<std::array<int32_t, 3>> sorted(nf);
  for (int64_t f = 0; f < nf; ++f) {
    sorted[f] = {faces(f, 0), faces(f, 1), faces(f, 2)};
    std::sort(sorted[f].begin(), sorted[f].end());
  }
  std::vector<int32_t> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t x, int32_t y) {
    return sorted[x] != sorted[y] ? sorted[x] < sorted[y] : x < y;
  });
  // Same cyclic order as face g: the vertex after g's first one is the same.
  auto same_orientation = [&](int64_t f, int64_t g) {
    for (int k = 0; k < 3; ++k)
      if (faces(f, k) == faces(g, 0)) return faces(f, (k + 1) % 3) == faces(g, 1);
    return false;
  };
  std::vector<char> keep(nf, 1), sliver(nf, 0);
  for (int64_t i = 1, first = order[0]; i < nf; ++i) {
    if (sorted[order[i]] != sorted[first]) {
      first = order[i];
      continue;
    }
    keep[order[i]] = 0;
    if (!same_orientation(order[i], first)) sliver[first] = 1;
  }
  int32_t dropped = static_cast<int32_t>(std::count(keep.begin(), keep.end(), 0));
  if (dropped == 0) return 0;
  // A face left of an opposite pair that sits on a non-manifold edge was a zero-volume fin on
  // a body (as in YCB scans): it goes too. A double-sided sheet keeps one copy.
  const EdgeTable table = edge_table(faces);
  for (size_t e = 0; e < table.edges.size(); ++e) {
    int64_t kept = 0;
    for (int64_t i = table.offsets[e]; i < table.offsets[e + 1]; ++i) kept += keep[table.slots[i] / 3];
    if (kept <= 2) continue;
    for (int64_t i = table.offsets[e]; i < table.offsets[e + 1]; ++i) {
      const int64_t f = table.slots[i] / 3;
      if (sliver[f] && keep[f]) keep[f] = 0, ++dropped;
    }
  }
  keep_faces(faces, keep);
  return dropped;
}

ComponentCount split_components(Faces& faces, bool keep_largest) {
  const int64_t nf = faces.rows();
  ComponentCount count;
  if (nf == 0) return count;
  const EdgeTable table = edge_table(faces);
  DisjointSets sets(nf);
  for (size_t e = 0; e < table.edges.size(); ++e)
    for (int64_t i = table.offsets[e] + 1; i < table.offsets[e + 1]; ++i)
      sets.unite(table.slots[table.offsets[e]] / 3, table.slots[i] / 3);
  std::vector<int32_t> size(nf, 0);
  for (int64_t f = 0; f < nf; ++f) ++size[sets.find(f)];
  // Roots are each component's first face, so the first largest one wins ties.
  int64_t largest = 0;
  for (int64_t f = 0; f < nf; ++f) {
    if (size[f] == 0) continue;
    ++count.components;
    if (size[f] > size[largest]) largest = f;
  }
  if (!keep_largest || count.components == 1) return count;
  count.removed = count.components - 1;
  count.faces_removed = static_cast<int32_t>(nf - size[largest]);
  std::vector<char> keep(nf);
  for (int64_t f = 0; f < nf; ++f) keep[f] = sets.find(f) == largest;
  keep_faces(faces, keep);
  return count;
}

int32_t orient_faces(const Vertices& vertices, Faces& faces) {
  const int64_t nf = faces.rows();
  const EdgeTable table = edge_table(faces);
  std::vector<int32_t> edge_of_slot(3 * nf);
  std::vector<int64_t> position(3 * nf);
  for (size_t e = 0; e < table.edges.size(); ++e)
    for (int64_t i = table.offsets[e]; i < table.offsets[e + 1]; ++i) {
      edge_of_slot[table.slots[i]] = static_cast<int32_t>(e);
      position[table.slots[i]] = i;
    }
  std::vector<char> flip(nf, 0), seen(nf, 0);
  int32_t flipped = 0;
  std::vector<int32_t> patch;
  for (int64_t seed = 0; seed < nf; ++seed) {
    if (seen[seed]) continue;
    // Breadth-first over manifold edges: a neighbour must run the shared edge the other way.
    patch.clear();
    std::queue<int32_t> queue;
    queue.push(static_cast<int32_t>(seed));
    seen[seed] = 1;
    while (!queue.empty()) {
      const int32_t f = queue.front();
      queue.pop();
      patch.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int64_t s = 3 * f + k;
        const int32_t e = edge_of_slot[s];
        if (table.face_count(e) != 2) continue;
        const int64_t first = table.offsets[e];
        const int64_t other = table.slots[position[s] == first ? first + 1 : first];
        const int32_t g = static_cast<int32_t>(other / 3);
        if (seen[g]) continue;
        seen[g] = 1;
        const bool same_direction = slot_start(faces, s) == slot_start(faces, other);
        flip[g] = flip[f] ^ same_direction;
        queue.push(g);
      }
    }
    // Signed volume of the patch's faces as seen from its centroid, with the chosen orientation.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int32_t f : patch)
      centre += (corner(vertices, faces, f, 0) + corner(vertices, faces, f, 1) + corner(vertices, faces, f, 2)) / 3;
    centre /= static_cast<double>(patch.size());
    double volume = 0, magnitude = 0;
    for (int32_t f : patch) {
      const Eigen::Vector3d p = corner(vertices, faces, f, 0) - centre, q = corner(vertices, faces, f, 1) - centre,
                            r = corner(vertices, faces, f, 2) - centre;
      const double v = p.dot(q.cross(r));
      volume += flip[f] ? -v : v;
      magnitude += std::abs(v);
    }
    const bool inward = volume < -1e-9 * magnitude;
    for (int32_t f : patch) {
      if (inward) flip[f] ^= 1;
      if (flip[f]) ++flipped;
    }
  }
  for (int64_t f = 0; f < nf; ++f)
    if (flip[f]) std::swap(faces(f, 1), faces(f, 2));
  return flipped;
}

void remove_unreferenced_vertices(Vertices& vertices, Faces& faces) {
  std::vector<char> used(vertices.rows(), 0);
  for (int64_t f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[faces(f, k)] = 1;
  std::vector<int32_t> new_index(vertices.rows(), -1);
  int32_t kept = 0;
  for (int64_t v = 0; v < vertices.rows(); ++v)
    if (used[v]) new_index[v] = kept++;
  if (kept == vertices.rows()) return;
  Vertices compact(kept, 3);
  for (int64_t v = 0; v < vertices.rows(); ++v)
    if (new_index[v] >= 0) compact.row(new_index[v]) = vertices.row(v);
  for (int64_t f = 0; f < faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces(f, k) = new_index[faces(f, k)];
  vertices.swap(compact);
}

}  // namespace tw
