// Times the model build stages (assembly, symbolic and numeric factorization) on closed capped
// cylinders of about 2k, 12k and 50k vertices: `build/bin/model_assembly`.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fem/assembly.hpp"
#include "fem/model.hpp"
#include "mesh/build.hpp"

#include "mesh/primitives.hpp"

namespace {

// A closed capped cylinder (radius 0.04 m, height 0.2 m) with about `target` vertices.
tw::MeshPtr cylinder(int target) {
  const int around = static_cast<int>(std::sqrt(target * 0.04 * 2 * 3.14159265 / 0.2 * 1.0) + 0.5);
  return tw::capped_cylinder(0.04, 0.2, around, target / around, "<capped cylinder>");
}

}  // namespace

int main() {
  std::printf("| vertices | assembly s (2 threads) | assembly s (1 thread) | symbolic s | numeric s | nnz(K) | nnz(L) |\n|---|---|---|---|---|---|---|\n");
  for (int target : {2000, 12000, 50000}) {
    const tw::MeshPtr mesh = cylinder(target);
    tw::fem::ModelOptions o;
    const tw::fem::ModelPtr model = tw::fem::build_model(mesh, o, nullptr, nullptr);
    // Single-threaded assembly of the same system, for the parallel speed-up.
    std::vector<char> fixed(6 * mesh->vertex_count(), 0);
    for (int v = 0; v < mesh->vertex_count(); ++v)
      if (model->clamped[v]) std::fill_n(fixed.begin() + 6 * v, 6, 1);
    const auto start = std::chrono::steady_clock::now();
    tw::fem::assemble_stiffness(mesh->vertices, mesh->faces, model->thickness,
                                {model->material.youngs_modulus, model->material.poisson_ratio},
                                tw::fem::number_dofs(mesh->vertex_count(), fixed), 0.0, 1);
    const double serial = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const tw::fem::ModelInfo& i = model->info;
    std::printf("| %d | %.3f | %.3f | %.3f | %.3f | %lld | %lld |\n", i.vertices, i.assembly_seconds, serial,
                i.symbolic_seconds, i.numeric_seconds, static_cast<long long>(i.nnz_stiffness),
                static_cast<long long>(i.nnz_factor));
  }
  return 0;
}
