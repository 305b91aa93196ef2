// The shell model of a mesh: materials, thickness, fixtures, antipodes, assembly, one factorization,
// inertia relief for the free fixture, contact solves and coupling matrices (model.hpp).
#include "fem/model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>

#include <Eigen/Geometry>

#include "base/error.hpp"
#include "base/parallel.hpp"
#include "fem/assembly.hpp"
#include "mesh/raycast.hpp"

namespace tw::fem {
namespace {

// Typical mid-range values of the datasheet ranges cited in docs/materials.md.
const Material presets[] = {
    {"pet", 2.7e9, 0.38, 1380},        {"hdpe", 1.0e9, 0.42, 955},   {"pp", 1.5e9, 0.42, 905},
    {"ldpe", 0.2e9, 0.45, 920},        {"ps", 3.2e9, 0.34, 1050},    {"aluminium", 69e9, 0.33, 2700},
    {"steel", 200e9, 0.30, 7850},
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string vertex_text(const Mesh& mesh, int32_t v) {
  char text[128];
  std::snprintf(text, sizeof text, "vertex %d at (%.6g, %.6g, %.6g)", v, mesh.vertices(v, 0), mesh.vertices(v, 1),
                mesh.vertices(v, 2));
  return text;
}

// Connected pieces of the mesh through its faces: piece id per vertex and the piece count.
std::vector<int32_t> pieces(const Mesh& mesh, int32_t& count) {
  const int32_t nv = mesh.vertex_count();
  std::vector<int32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int32_t f = 0; f < mesh.face_count(); ++f)
    for (int c = 1; c < 3; ++c) {
      const int32_t a = root(mesh.faces(f, 0)), b = root(mesh.faces(f, c));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int32_t> piece(nv, -1), id_of_root(nv, -1);
  count = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const int32_t r = root(v);
    if (id_of_root[r] < 0) id_of_root[r] = count++;
    piece[v] = id_of_root[r];
  }
  return piece;
}

// Material of the options: preset, then E and nu overrides, checked.
Material resolve_material(const ModelOptions& o) {
  Material m = material_preset(o.material);
  if (!std::isfinite(o.youngs_modulus) || o.youngs_modulus < 0)
    throw Error(Status::invalid_argument, "model: youngs_modulus = " + std::to_string(o.youngs_modulus) +
                                             " must be positive (Pa), or 0 for the preset's value");
  // poisson_ratio = -1 (the default) alone means "the preset's"; any other value is an override
  // that must be valid, and that only makes sense together with youngs_modulus.
  const bool keep_poisson = o.poisson_ratio == -1;
  if (!keep_poisson && !(o.poisson_ratio >= 0 && o.poisson_ratio < 0.5))
    throw Error(Status::invalid_argument, "model: poisson_ratio = " + std::to_string(o.poisson_ratio) +
                                             " must lie in [0, 0.5) (or be -1 for the preset's value)");
  if (!keep_poisson && o.youngs_modulus == 0)
    throw Error(Status::invalid_argument, "model: poisson_ratio overrides the preset only together with youngs_modulus");
  if (o.youngs_modulus > 0) {
    m.youngs_modulus = o.youngs_modulus;
    if (!keep_poisson) m.poisson_ratio = o.poisson_ratio;
    m.name = "custom";
  }
  if (!(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5))
    throw Error(Status::invalid_argument,
                "model: poisson_ratio = " + std::to_string(m.poisson_ratio) + " must lie in [0, 0.5)");
  return m;
}

// Per-vertex thickness of the options: zero is a singular model, negative or NaN invalid.
std::vector<double> resolve_thickness(const ModelOptions& o, int32_t nv) {
  std::vector<double> t(nv, o.thickness);
  if (o.thickness_field) t.assign(o.thickness_field, o.thickness_field + nv);
  for (int32_t v = 0; v < nv; ++v) {
    const std::string where = o.thickness_field ? "thickness_field[" + std::to_string(v) + "]" : std::string("thickness");
    if (!std::isfinite(t[v]) || t[v] < 0)
      throw Error(Status::invalid_argument, "model: " + where + " = " + std::to_string(t[v]) +
                                               " must be a positive finite thickness in metres");
    if (t[v] == 0)
      throw Error(Status::singular, "model: " + where + " is zero: a wall without thickness has no stiffness");
  }
  return t;
}

// Translational rows [I, -[x - centre]x] of the six rigid-body modes at vertex v.
Eigen::Matrix<double, 3, 6> rigid_rows(const Mesh& mesh, const RigidModes& r, int32_t v) {
  const Eigen::Vector3d d = mesh.vertices.row(v).transpose() - r.centre;
  Eigen::Matrix<double, 3, 6> rows;
  rows.leftCols<3>().setIdentity();
  rows.rightCols<3>() << 0, d.z(), -d.y(), -d.z(), 0, d.x(), d.y(), -d.x(), 0;
  return rows;
}

// The statically determinate 3-2-1 support of a free body: three well-separated, non-collinear
// vertices a (3 translations), b (the two translations across ab), c (the one across abc).
void choose_support(const Mesh& mesh, RigidModes& r) {
  const int32_t nv = mesh.vertex_count();
  auto farthest = [&](const std::function<double(int32_t)>& distance) {
    int32_t best = 0;
    for (int32_t v = 1; v < nv; ++v)
      if (distance(v) > distance(best)) best = v;
    return best;
  };
  const auto& x = mesh.vertices;
  const int32_t a = farthest([&](int32_t v) { return (x.row(v).transpose() - r.centre).squaredNorm(); });
  const int32_t b = farthest([&](int32_t v) { return (x.row(v) - x.row(a)).squaredNorm(); });
  const Eigen::Vector3d ab = (x.row(b) - x.row(a)).transpose();
  const int32_t c = farthest([&](int32_t v) { return ab.cross((x.row(v) - x.row(a)).transpose()).squaredNorm(); });
  const Eigen::Vector3d normal = ab.cross((x.row(c) - x.row(a)).transpose());
  if (!(normal.norm() > 1e-9 * ab.squaredNorm()))
    throw Error(Status::singular, "model (free fixture): the mesh is degenerate (all vertices on one line)");
  int along = 0, across = 0;
  ab.cwiseAbs().maxCoeff(&along);
  normal.cwiseAbs().maxCoeff(&across);
  r.support.assign(nv, 0);
  r.support[a] = 7;
  r.support[b] |= static_cast<char>(7 & ~(1 << along));
  r.support[c] |= static_cast<char>(1 << across);
  r.support_vertices = {a, b, c};
}

// Throws TW_ERR_SINGULAR naming a piece that the fixture does not hold.
void check_pieces(const Mesh& mesh, const Model& model, int fixture) {
  int32_t count = 0;
  const std::vector<int32_t> piece = pieces(mesh, count);
  std::vector<int32_t> size(count, 0), example(count, -1);
  std::vector<char> held(count, 0);
  for (int32_t v = 0; v < mesh.vertex_count(); ++v) {
    ++size[piece[v]];
    if (example[piece[v]] < 0) example[piece[v]] = v;
    if (!model.clamped.empty() && model.clamped[v]) held[piece[v]] = 1;
  }
  if (fixture == kFixtureFree) {
    if (count > 1)
      throw Error(Status::singular, "model (free fixture): the mesh has " + std::to_string(count) +
                                       " disconnected pieces; piece 2 (" + std::to_string(size[1]) +
                                       " vertices, e.g. " + vertex_text(mesh, example[1]) +
                                       ") is not connected to the rest");
    return;
  }
  if (std::none_of(held.begin(), held.end(), [](char h) { return h; }))
    throw Error(Status::singular, "model (base fixture): nothing is clamped");
  for (int32_t p = 0; p < count; ++p)
    if (!held[p])
      throw Error(Status::singular, "model (base fixture): piece " + std::to_string(p + 1) + " of " +
                                       std::to_string(count) + " (" + std::to_string(size[p]) + " vertices, e.g. " +
                                       vertex_text(mesh, example[p]) +
                                       ") does not touch the base clamp; it would float free (remove it, "
                                       "or use the free fixture on each piece)");
}

// Inertia relief data of the free fixture: masses, centre, A^-1, six solves for Q, B.
void compute_rigid_modes(Model& model, int threads) {
  const Mesh& mesh = *model.mesh;
  RigidModes& r = *model.rigid;
  const int32_t nv = mesh.vertex_count(), n = model.equations();
  r.mass.resize(nv);
  double total = 0;
  r.centre.setZero();
  for (int32_t v = 0; v < nv; ++v) {
    r.mass[v] = mesh.areas[v] * model.thickness[v];
    total += r.mass[v];
    r.centre += r.mass[v] * mesh.vertices.row(v).transpose();
  }
  r.centre /= total;
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 6);
  for (int32_t v = 0; v < nv; ++v) {
    const Eigen::Matrix<double, 3, 6> rows = rigid_rows(mesh, r, v);
    a.noalias() += r.mass[v] * rows.transpose() * rows;
    for (int k = 0; k < 3; ++k)
      if (!(r.support[v] >> k & 1)) rhs.row(model.dof_start[v] + k) = r.mass[v] * rows.row(k);
  }
  r.a_inv = a.inverse();
  Eigen::MatrixXd q(n, 6);
  model.factor->solve(rhs.data(), 6, q.data());
  r.q.assign(18 * static_cast<size_t>(nv), 0.0);
  r.b.setZero();
  for (int32_t v = 0; v < nv; ++v) {
    Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> qv(r.q.data() + 18 * static_cast<size_t>(v));
    qv = q.middleRows(model.dof_start[v], 3);
    r.b.noalias() += r.mass[v] * rigid_rows(mesh, r, v).transpose() * qv;
  }
}

}  // namespace

DofNumbering model_dofs(const Model& model) {
  const int32_t nv = model.mesh->vertex_count();
  std::vector<char> fixed(6 * static_cast<size_t>(nv), 0);
  for (int32_t v = 0; v < nv; ++v)
    if (model.clamped[v]) std::fill_n(fixed.begin() + 6 * v, 6, 1);
  DofNumbering dofs = number_dofs(nv, fixed);
  if (model.rigid) {
    dofs.pinned.assign(dofs.equation.size(), 0);
    for (int32_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) dofs.pinned[6 * v + k] = model.rigid->support[v] >> k & 1;
  }
  return dofs;
}

Material material_preset(const std::string& name) {
  std::string key = lower(name);
  if (key == "aluminum" || key == "al") key = "aluminium";
  for (const Material& m : presets)
    if (m.name == key) return m;
  throw Error(Status::invalid_argument, "unknown material '" + name + "' (presets: " + material_names() + ")");
}

const char* material_names() {
  static const std::string names = [] {
    std::string s;
    for (const Material& m : presets) s += (s.empty() ? "" : ",") + m.name;
    return s;
  }();
  return names.c_str();
}

std::shared_ptr<Model> build_model(MeshPtr mesh, const ModelOptions& o, ProgressFn progress, void* user,
                                   const LoadPairs* load_pairs) {
  if (!mesh || mesh->vertex_count() < 3 || mesh->face_count() < 1)
    throw Error(Status::mesh, "model: the mesh has no triangles");
  auto model = std::make_shared<Model>();
  Model& m = *model;
  const Mesh& surface = *mesh;
  const int32_t nv = surface.vertex_count();
  m.mesh = mesh;
  m.material = resolve_material(o);
  if (o.fixture != kFixtureBase && o.fixture != kFixtureFree)
    throw Error(Status::invalid_argument, "model: fixture = " + std::to_string(o.fixture) + " is neither base (0) nor free (1)");
  m.fixture = o.fixture;
  m.up = Eigen::Vector3d(o.up[0], o.up[1], o.up[2]);
  if (!m.up.allFinite() || !(m.up.stableNorm() > 0))
    throw Error(Status::invalid_argument, "model: the up axis must be a finite non-zero vector");
  m.up.stableNormalize();
  if (!std::isfinite(o.base_tolerance) || o.base_tolerance < 0)
    throw Error(Status::invalid_argument, "model: base_tolerance = " + std::to_string(o.base_tolerance) +
                                             " must be >= 0 (metres; 0 = 1e-3 x extent along up)");
  m.thickness = resolve_thickness(o, nv);
  const int threads = resolve_threads(o.threads);

  // Fixture.
  const Eigen::VectorXd height = surface.vertices * m.up;
  const double low = height.minCoeff(), extent = height.maxCoeff() - low;
  const double tolerance = o.base_tolerance > 0 ? o.base_tolerance : 1e-3 * extent;
  m.clamped.assign(nv, 0);
  if (m.fixture == kFixtureBase) {
    for (int32_t v = 0; v < nv; ++v)
      if (height[v] <= low + tolerance) m.clamped[v] = 1;
  }
  if (std::all_of(m.clamped.begin(), m.clamped.end(), [](char c) { return c; }))
    throw Error(Status::mesh, "model (base fixture): every vertex lies within base_tolerance " + std::to_string(tolerance) +
                                 " m of the lowest point along up, so nothing is left to deform (is up right?)");
  check_pieces(surface, m, m.fixture);
  if (m.fixture == kFixtureFree) {
    m.rigid.emplace();
    m.rigid->centre = surface.vertices.colwise().mean().transpose();
    choose_support(surface, *m.rigid);
  }
  const DofNumbering dofs = model_dofs(m);
  m.dof_start.resize(nv);
  for (int32_t v = 0; v < nv; ++v) m.dof_start[v] = m.clamped[v] ? -1 : dofs.equation[6 * v];

  // Antipodes: the load partner of every vertex, whose blocks must lie in the factor's pattern.
  report_progress(progress, user, 0.0, "model: antipodes");
  m.partner.assign(nv, -1);
  m.rule.assign(nv, kAntipodeNone);
  LoadPairs pairs;
  if (load_pairs) {
    pairs = *load_pairs;
  } else {
    compute_antipodes(surface, o.antipodes, m.partner.data(), nullptr, nullptr, m.rule.data(), threads);
    for (int32_t v = 0; v < nv; ++v) pairs.emplace_back(v, m.partner[v]);
  }
  std::vector<std::pair<int32_t, int32_t>> extra;
  for (const auto& [v, p] : pairs) {
    if (v < 0 || p < 0 || v >= nv || p >= nv || p == v || m.dof_start[v] < 0 || m.dof_start[p] < 0) continue;
    ++m.info.paired_vertices;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int32_t i = m.dof_start[v] + r, j = m.dof_start[p] + c;
        extra.emplace_back(std::max(i, j), std::min(i, j));
      }
  }
  std::sort(extra.begin(), extra.end());
  extra.erase(std::unique(extra.begin(), extra.end()), extra.end());

  report_progress(progress, user, 0.1, "model: assembly");
  const auto assembly_start = std::chrono::steady_clock::now();
  const LowerCsc k = assemble_stiffness(surface.vertices, surface.faces, m.thickness,
                                        {m.material.youngs_modulus, m.material.poisson_ratio}, dofs, 0.0, threads);
  m.info.assembly_seconds = seconds_since(assembly_start);

  report_progress(progress, user, 0.3, "model: factorization");
  try {
    m.factor = std::make_unique<SparseCholesky>(k, extra, threads);
  } catch (const NotPositiveDefinite& e) {
    int32_t v = 0;  // the vertex owning the failing equation
    for (int32_t w = 0; w < nv; ++w)
      if (m.dof_start[w] >= 0 && m.dof_start[w] <= e.equation()) v = w;
    throw Error(Status::singular, "model of " + surface.source + ": the stiffness is singular at " +
                                     vertex_text(surface, v) +
                                     " (a mechanism: a piece or a fold of the surface is not held) [" + e.what() + "]");
  }
  if (m.rigid) {
    report_progress(progress, user, 0.9, "model: rigid modes");
    compute_rigid_modes(m, threads);
  }

  ModelInfo& info = m.info;
  info.vertices = nv;
  info.dofs = m.factor->size();
  info.clamped_vertices = static_cast<int32_t>(std::count(m.clamped.begin(), m.clamped.end(), 1));
  info.nnz_stiffness = static_cast<int64_t>(k.values.size());
  info.nnz_factor = m.factor->factor_nonzeros();
  info.symbolic_seconds = m.factor->symbolic_seconds();
  info.numeric_seconds = m.factor->numeric_seconds();
  info.reused_analysis = m.factor->reused_analysis() ? 1 : 0;
  info.factor_flops = m.factor->factor_flops();
  info.inversion_flops = m.factor->inversion_flops();
  info.youngs_modulus = m.material.youngs_modulus;
  info.poisson_ratio = m.material.poisson_ratio;
  const auto range = std::minmax_element(m.thickness.begin(), m.thickness.end());
  info.min_thickness = *range.first;
  info.max_thickness = *range.second;
  m.base_tolerance = m.fixture == kFixtureBase ? tolerance : 0.0;
  report_progress(progress, user, 1.0, "model: done");
  return model;
}

Eigen::Matrix3d project_block(const Model& model, int32_t i, int32_t j, const Eigen::Matrix3d& gc_ij) {
  if (!model.rigid) return gc_ij;
  const RigidModes& r = *model.rigid;
  Eigen::Matrix3d g = gc_ij;
  for (int k = 0; k < 3; ++k) {
    if (r.support[i] >> k & 1) g.row(k).setZero();
    if (r.support[j] >> k & 1) g.col(k).setZero();
  }
  const Eigen::Matrix<double, 3, 6> ri = rigid_rows(*model.mesh, r, i), rj = rigid_rows(*model.mesh, r, j);
  const Eigen::Map<const Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> qi(r.q.data() + 18 * static_cast<size_t>(i));
  const Eigen::Map<const Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> qj(r.q.data() + 18 * static_cast<size_t>(j));
  return g - ri * r.a_inv * qj.transpose() - qi * r.a_inv * rj.transpose() +
         ri * r.a_inv * r.b * r.a_inv * rj.transpose();
}

std::vector<double> solve_contacts(const Model& model, const std::vector<int32_t>& ids, const std::vector<double>& forces) {
  const Mesh& mesh = *model.mesh;
  const int32_t nv = mesh.vertex_count(), n = model.equations();
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> f = Eigen::MatrixXd::Zero(nv, 3);
  for (size_t c = 0; c < ids.size(); ++c)
    for (int k = 0; k < 3; ++k) f(ids[c], k) += forces[3 * c + k];
  Eigen::Matrix<double, 6, 1> resultant = Eigen::Matrix<double, 6, 1>::Zero();
  if (model.rigid)
    for (int32_t v = 0; v < nv; ++v) resultant.noalias() += rigid_rows(mesh, *model.rigid, v).transpose() * f.row(v).transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n), u(n);
  for (int32_t v = 0; v < nv; ++v) {
    if (model.dof_start[v] < 0) continue;
    Eigen::Vector3d fv = f.row(v).transpose();
    if (model.rigid)  // inertia relief: the body's acceleration balances the resultant
      fv -= model.rigid->mass[v] * rigid_rows(mesh, *model.rigid, v) * (model.rigid->a_inv * resultant);
    for (int k = 0; k < 3; ++k)
      if (!model.rigid || !(model.rigid->support[v] >> k & 1)) rhs[model.dof_start[v] + k] = fv[k];
  }
  model.factor->solve(rhs.data(), 1, u.data());
  std::vector<double> out(3 * static_cast<size_t>(nv), 0.0);
  Eigen::Matrix<double, 6, 1> rigid_part = Eigen::Matrix<double, 6, 1>::Zero();
  if (model.rigid) {
    for (int32_t v = 0; v < nv; ++v)
      rigid_part.noalias() += model.rigid->mass[v] * rigid_rows(mesh, *model.rigid, v).transpose() *
                              u.segment<3>(model.dof_start[v]);
    rigid_part = model.rigid->a_inv * rigid_part;
  }
  for (int32_t v = 0; v < nv; ++v) {
    if (model.dof_start[v] < 0) continue;
    Eigen::Vector3d uv = u.segment<3>(model.dof_start[v]);
    if (model.rigid) uv -= rigid_rows(mesh, *model.rigid, v) * rigid_part;
    for (int k = 0; k < 3; ++k) out[3 * v + k] = uv[k];
  }
  return out;
}

void coupling(const Model& model, const std::vector<int32_t>& ids, const std::vector<double>& directions,
              double* normal, double* block) {
  const int32_t k = static_cast<int32_t>(ids.size()), n = model.equations();
  const int32_t columns = 3 * k;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(columns, columns);  // G_c, rows and columns (contact, axis)
  constexpr int32_t batch = 24;
  Eigen::MatrixXd rhs, x;
  for (int32_t first = 0; first < columns; first += batch) {
    const int32_t count = std::min(batch, columns - first);
    rhs.setZero(n, count);
    x.resize(n, count);
    for (int32_t c = 0; c < count; ++c) {
      const int32_t start = model.dof_start[ids[(first + c) / 3]];
      if (start >= 0) rhs(start + (first + c) % 3, c) = 1.0;
    }
    model.factor->solve(rhs.data(), count, x.data());
    for (int32_t i = 0; i < k; ++i) {
      const int32_t start = model.dof_start[ids[i]];
      if (start >= 0) g.block(3 * i, first, 3, count) = x.middleRows(start, 3);
    }
  }
  for (int32_t i = 0; i < k; ++i) {
    const Eigen::Vector3d di = Eigen::Vector3d::Map(&directions[3 * i]);
    for (int32_t j = 0; j < k; ++j) {
      const Eigen::Vector3d dj = Eigen::Vector3d::Map(&directions[3 * j]);
      const Eigen::Matrix3d gij = project_block(model, ids[i], ids[j], g.block<3, 3>(3 * i, 3 * j));
      normal[i * k + j] = di.dot(gij * dj);
      if (block)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) block[(3 * i + a) * columns + 3 * j + b] = gij(a, b);
    }
  }
}

void point_compliance(const Model& model, const std::vector<PointGroup>& groups, const std::vector<double*>& blocks) {
  const int32_t n = model.equations();
  constexpr size_t chunk = 384;  // columns per solve: BLAS-3 wide, n x 384 doubles at most
  Eigen::MatrixXd rhs, x;
  for (size_t first = 0; first < groups.size();) {
    size_t last = first, columns = 0;  // groups [first, last) in one solve, a group never split
    while (last < groups.size() && (last == first || columns + 3 * groups[last].ids.size() <= chunk))
      columns += 3 * groups[last++].ids.size();
    rhs.setZero(n, static_cast<Eigen::Index>(columns));
    x.resize(n, static_cast<Eigen::Index>(columns));
    for (size_t group = first, offset = 0; group < last; offset += 3 * groups[group++].ids.size())
      for (size_t p = 0; p < groups[group].ids.size(); ++p)
        for (int a = 0; a < 3; ++a) {
          const int32_t start = model.dof_start[groups[group].ids[p][a]];
          const double w = groups[group].weights[p][a];
          if (start >= 0 && w != 0)
            for (int axis = 0; axis < 3; ++axis) rhs(start + axis, offset + 3 * p + axis) += w;
        }
    // Half a solve: with Y = L^-1 P B, the group's block B^T K^-1 B is Y^T Y.
    model.factor->forward_solve(rhs.data(), static_cast<int32_t>(columns), x.data());
    for (size_t group = first, offset = 0; group < last; offset += 3 * groups[group++].ids.size()) {
      const Eigen::Index k = static_cast<Eigen::Index>(3 * groups[group].ids.size());
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> g(blocks[group], k, k);
      const auto y = x.middleCols(static_cast<Eigen::Index>(offset), k);
      g.noalias() = y.transpose() * y;
    }
    first = last;
  }
}

}  // namespace tw::fem
