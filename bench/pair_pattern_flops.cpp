// What the pinch pairs cost the factor, by pattern (issue 9): factor and selected-inversion flops
// and nnz(L) of a mesh's stiffness with the model's pair pattern (3x3 translation blocks), with
// the pattern a normal-aligned translation basis would need (each vertex's first translation
// standing for its normal one: x's three translations with y's normal one and y's three with x's
// normal one; or one way only, which would drop the partner's displacement u_y from the map),
// with no pairs, and with only the pairs whose ends differ in height (along the antipode options'
// up axis) by less than 2, 10, 30 and 60 mm: where the cost of the long pairs of the normal rule
// (shoulder to the opposite body wall) comes from. A last table leaves the pairs rising 10 or
// 30 mm or more out of the pattern and adds what sparse tree solves for their blocks of K^-1
// would cost instead (SparseCholesky::path_solve_flops), as a ratio to today's factor and
// inversion flops. Flops depend on the pattern only, and rotating a vertex's
// translations leaves the stiffness's block pattern as it is, so this measures those levers before
// building them. `build/bin/pair_pattern_flops MESH [max_pinch_width]` (a mesh file in metres,
// e.g. written by thinwall.Mesh.save from thinwall.shapes.bottle_with_vertices).
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <iterator>
#include <cmath>
#include <limits>
#include <string>

#include "fem/model.hpp"
#include "mesh/build.hpp"

namespace {

using Pattern = std::vector<std::pair<int32_t, int32_t>>;

// Entries (i, j) of every paired vertex x with partner y whose height differs from x's by less
// than max_rise (metres along up): rows of x by the given columns of y.
Pattern pair_pattern(const tw::fem::Model& m, bool normal_basis, bool both_ways, const double* up,
                     double max_rise = std::numeric_limits<double>::infinity()) {
  auto height = [&](int32_t v) {
    return m.mesh->vertices(v, 0) * up[0] + m.mesh->vertices(v, 1) * up[1] + m.mesh->vertices(v, 2) * up[2];
  };
  Pattern out;
  auto add = [&](int32_t a, int32_t b, int columns) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < columns; ++c) {
        const int32_t i = m.dof_start[a] + r, j = m.dof_start[b] + c;
        out.emplace_back(std::max(i, j), std::min(i, j));
      }
  };
  for (int32_t x = 0; x < static_cast<int32_t>(m.partner.size()); ++x) {
    const int32_t y = m.partner[x];
    if (y < 0 || y == x || m.dof_start[x] < 0 || m.dof_start[y] < 0) continue;
    if (std::abs(height(x) - height(y)) >= max_rise) continue;
    add(x, y, normal_basis ? 1 : 3);
    if (normal_basis && both_ways) add(y, x, 1);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [max_pinch_width]\n", argv[0]);
    return 2;
  }
  tw::Vertices vertices;
  tw::Faces faces;
  tw::read_mesh_file(argv[1], 1.0, vertices, faces);
  tw::MeshOptions mesh_options;
  const tw::MeshPtr mesh = tw::build_mesh(vertices, faces, mesh_options, argv[1]);
  tw::fem::ModelOptions o;
  if (argc > 2) o.antipodes.max_pinch_width = std::atof(argv[2]);
  const tw::fem::ModelPtr model = tw::fem::build_model(mesh, o, nullptr, nullptr);
  const tw::fem::LowerCsc k = tw::fem::assemble_stiffness(
      mesh->vertices, mesh->faces, model->thickness, {model->material.youngs_modulus, model->material.poisson_ratio},
      tw::fem::model_dofs(*model), 0.0, 0);
  std::printf("%d vertices, %d equations, max_pinch_width %g m\n| pattern | entries | nnz(L) | factor flops | "
              "inversion flops |\n|---|---:|---:|---:|---:|\n",
              mesh->vertex_count(), k.n, o.antipodes.max_pinch_width);
  const double* up = o.antipodes.up;
  auto print_row = [&](const std::string& name, const Pattern& extra) {
    const tw::fem::SparseCholesky factor(k, extra, 0);
    std::printf("| %s | %zu | %.1fM | %.3g | %.3g |\n", name.c_str(), extra.size(), factor.factor_nonzeros() / 1e6,
                factor.factor_flops(), factor.inversion_flops());
  };
  print_row("3x3 pair blocks (now)", pair_pattern(*model, false, false, up));
  print_row("normal basis (x all with y normal, y all with x normal)", pair_pattern(*model, true, true, up));
  print_row("normal basis, one way (x all with y normal: no u_y)", pair_pattern(*model, true, false, up));
  print_row("no pairs", Pattern{});
  for (double rise_mm : {2.0, 10.0, 30.0, 60.0})
    print_row("pairs rising less than " + std::to_string(static_cast<int>(rise_mm)) + " mm",
              pair_pattern(*model, false, false, up, rise_mm * 1e-3));
  // The lever of leaving the long pairs out of the pattern and computing their blocks of K^-1 by
  // sparse solves along the elimination tree: what those solves cost against the fill they save.
  const Pattern all = pair_pattern(*model, false, false, up);
  const tw::fem::SparseCholesky now(k, all, 0);
  const double now_flops = now.factor_flops() + now.inversion_flops();
  std::printf("\n| pairs in the pattern, the others by path solves | factor + inversion flops | path solve flops | "
              "total against now (%.3g) |\n|---|---:|---:|---:|\n", now_flops);
  for (double rise_mm : {10.0, 30.0}) {
    const Pattern kept = pair_pattern(*model, false, false, up, rise_mm * 1e-3);
    Pattern left_out;
    std::set_difference(all.begin(), all.end(), kept.begin(), kept.end(), std::back_inserter(left_out));
    const tw::fem::SparseCholesky factor(k, kept, 0);
    const double in_pattern = factor.factor_flops() + factor.inversion_flops();
    const double paths = factor.path_solve_flops(left_out);
    std::printf("| rising less than %d mm (%zu entries left out) | %.3g | %.3g | %.2f |\n", static_cast<int>(rise_mm),
                left_out.size(), in_pattern, paths, (in_pattern + paths) / now_flops);
  }
  return 0;
}
