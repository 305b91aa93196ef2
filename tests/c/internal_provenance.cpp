// io/provenance: the fem room attaches no provenance of its own; io builds the model's record in
// its fixed member order from the model's resolved values, and a map's record is the model's with
// the force, the method used and (blocked solves only) the block size appended.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fem/stiffness_map.hpp"
#include "fem/surface_model.hpp"
#include "io/provenance.hpp"
#include "mesh/primitives.hpp"

namespace {

using tw::json::Json;

std::vector<std::string> keys(const Json& object) {
  std::vector<std::string> out;
  for (auto it = object.begin(); it != object.end(); ++it) out.push_back(it.key());
  return out;
}

// A base-clamped PET cylinder (R 30 mm, H 60 mm) modelled as given, with its provenance.
struct Built {
  tw::fem::SurfaceModel built;
  tw::fem::ModelOptions options;
  Json provenance;
};

const Built& cylinder() {
  static const Built b = [] {
    Built out;
    tw::fem::SurfaceSettings settings;
    settings.surface = tw::fem::kSurfaceAsIs;
    out.built = tw::fem::build_surface_model(tw::capped_cylinder(0.03, 0.06, 24, 8, "cylinder"), out.options,
                                             settings, nullptr, nullptr);
    out.provenance = tw::json::parse(tw::io::model_provenance(out.built, out.options, settings), "test");
    return out;
  }();
  return b;
}

TEST(Provenance, TheModelRecordsItsResolvedValuesInTheFixedOrder) {
  const Built& b = cylinder();
  const tw::fem::Model& model = *b.built.model;
  EXPECT_TRUE(model.provenance_json.empty()) << "the fem room writes no provenance";
  const std::vector<std::string> order = {"library_version", "mesh_hash", "material", "youngs_modulus",
                                          "poisson_ratio", "thickness_min", "thickness_max", "thickness_hash",
                                          "fixture", "up", "base_tolerance", "antipodes", "element", "surface"};
  EXPECT_EQ(keys(b.provenance), order);
  EXPECT_EQ(b.provenance["mesh_hash"], model.mesh->hash);
  EXPECT_EQ(b.provenance["material"], "pet");
  EXPECT_EQ(b.provenance["fixture"], "base");
  EXPECT_GT(model.base_tolerance, 0) << "the base fixture resolves its clamp band";
  EXPECT_EQ(b.provenance["base_tolerance"].get<double>(), model.base_tolerance);
  EXPECT_EQ(b.provenance["thickness_min"].get<double>(), b.options.thickness);
  EXPECT_EQ(b.provenance["antipodes"]["pinch"], "auto");
  EXPECT_EQ(b.provenance["surface"]["model"], "as_is");
  EXPECT_EQ(b.provenance["surface"]["requested"], "as_is");
  EXPECT_EQ(b.provenance["surface"].count("midsurface_hash"), 0u) << "as-is: no mid-surface";
}

TEST(Provenance, AMapAppendsForceMethodAndBlockSizeToTheModels) {
  const Built& b = cylinder();
  auto model = std::make_shared<tw::fem::Model>();
  model->provenance_json = tw::json::dump(b.provenance);
  tw::fem::StiffnessOptions blocked;
  blocked.force = 5;
  blocked.method = tw::fem::kMapBlockedSolves;
  blocked.block_size = 16;
  const Json map = tw::json::parse(tw::io::map_provenance(*model, blocked), "test");
  std::vector<std::string> order = keys(b.provenance);
  for (const char* k : {"force", "method", "block_size"}) order.push_back(k);
  EXPECT_EQ(keys(map), order);
  EXPECT_EQ(map["force"].get<double>(), 5.0);
  EXPECT_EQ(map["method"], "blocked_solves");
  EXPECT_EQ(map["block_size"], 16);

  const Json automatic = tw::json::parse(tw::io::map_provenance(*model, tw::fem::StiffnessOptions{}), "test");
  EXPECT_EQ(automatic["method"], "selected_inversion") << "auto resolves to selected inversion";
  EXPECT_EQ(automatic.count("block_size"), 0u) << "the block size belongs to blocked solves only";
}

TEST(Provenance, AComputedMapCarriesNoneUntilCapiAttachesIt) {
  const tw::fem::StiffnessOptions o;
  EXPECT_TRUE(tw::fem::compute_stiffness_map(*cylinder().built.model, o, nullptr, nullptr)->provenance_json.empty());
  const tw::MeshPtr mesh = cylinder().built.model->mesh;
  const Json arrays = tw::json::parse(tw::io::array_map_provenance(*mesh, 7.0), "test");
  EXPECT_EQ(keys(arrays), (std::vector<std::string>{"source", "mesh_hash", "library_version", "force"}));
  EXPECT_EQ(arrays["source"], "arrays");
  EXPECT_EQ(arrays["force"].get<double>(), 7.0);
}

}  // namespace
