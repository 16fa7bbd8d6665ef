// Parameters bound to the members of a stage's struct: each key written once.
#include <gtest/gtest.h>

#include "apples/apple_clustering.h"
#include "apples/apple_split.h"
#include "framework/errors.h"
#include "framework/param_bindings.h"
#include "trunks/ground_plane.h"
#include "trunks/sampling.h"
#include "trunks/tree_selection.h"

namespace orchard {
namespace {

enum class Mode { Fast, Exact, Lazy };

struct Upstream {
  int count = 3;
  static const ParamBindings<Upstream>& bindings() {
    static const auto b =
        ParamBindings<Upstream>().add(&Upstream::count, ParamSpec::integer("count", "Count", 3, 1, 10, "", ""));
    return b;
  }
};

struct Toy {
  double scale = 1;
  bool on = false;
  Mode mode = Mode::Fast;
  std::uint64_t seed = 0;
  int count = 0;  // read from Upstream's key
  float unused = 0;
  static const ParamBindings<Toy>& bindings() {
    static const auto b = ParamBindings<Toy>()
                              .add(&Toy::scale, ParamSpec::real("scale", "Scale", 1, 0, 5, 0.1, "", ""))
                              .add(&Toy::on, ParamSpec::boolean("on", "On", false, ""))
                              .add(&Toy::mode, ParamSpec::choice("mode", "Mode", {"fast", "exact", "lazy"}, 0, ""))
                              .add(&Toy::seed, ParamSpec::integer("seed", "Seed", 0, 0, 1000000, "", ""))
                              .use(&Toy::count, Upstream::bindings(), &Upstream::count);
    return b;
  }
};

TEST(ParamBindings, ReadFillsEveryBoundMemberFromItsKey) {
  ParamSpecList specs = Upstream::bindings().specs();
  for (const auto& s : Toy::bindings().specs()) specs.push_back(s);
  ParamSet p(specs);
  p.setText("scale", "2.5");
  p.setText("on", "true");
  p.setText("mode", "lazy");
  p.setText("seed", "123456");
  p.setText("count", "7");
  const Toy t = Toy::bindings().read(p);
  EXPECT_DOUBLE_EQ(t.scale, 2.5);
  EXPECT_TRUE(t.on);
  EXPECT_EQ(t.mode, Mode::Lazy);
  EXPECT_EQ(t.seed, 123456u);
  EXPECT_EQ(t.count, 7);
  // Only the owned parameters are described by Toy; `count` stays Upstream's.
  ASSERT_EQ(Toy::bindings().specs().size(), 4u);
  EXPECT_EQ(Toy::bindings().keyOf(&Toy::count), "count");
}

TEST(ParamBindings, AMemberBoundToNothingFailsWhenTheBindingsAreBuilt) {
  EXPECT_THROW(Toy::bindings().keyOf(&Toy::unused), Error);
  struct Bad {
    float x = 0;
  };
  EXPECT_THROW(ParamBindings<Bad>().use(&Bad::x, Toy::bindings(), &Toy::unused), Error);
}

// The descriptions' defaults and the structs' defaults are one: reading the
// default parameter set gives a default-constructed struct's values.
TEST(ParamBindings, PipelineStagesReadTheirStructDefaults) {
  using namespace trunks;
  ParamSpecList specs = SamplingParams::specs();
  for (const auto* list : {&GroundPlaneParams::specs(), &GroundExtractParams::specs(), &SelectionParams::specs()})
    specs.insert(specs.end(), list->begin(), list->end());
  const ParamSet p(specs);
  const SelectionParams s = SelectionParams::bindings().read(p), d;
  EXPECT_EQ(s.kO, d.kO);
  EXPECT_DOUBLE_EQ(s.tO, d.tO);
  EXPECT_EQ(s.position, d.position);
  EXPECT_EQ(s.density, d.density);
  EXPECT_DOUBLE_EQ(s.tP, GroundExtractParams{}.tP);
  const GroundPlaneParams g = GroundPlaneParams::bindings().read(p);
  EXPECT_EQ(g.frame, InputFrame::Body);
  EXPECT_EQ(g.seed, SamplingParams{}.seed);
  EXPECT_EQ(g.iterations, GroundPlaneParams{}.iterations);

  ParamSpecList a = apples::ClusteringParams::specs();
  a.insert(a.end(), apples::SplitParams::specs().begin(), apples::SplitParams::specs().end());
  const ParamSet q(a);
  EXPECT_EQ(apples::ClusteringParams::bindings().read(q).method, apples::ClusterMethod::Auto);
  EXPECT_EQ(apples::SplitParams::bindings().read(q).minPiece, apples::ClusteringParams{}.minSize);
  EXPECT_DOUBLE_EQ(apples::SplitParams::bindings().read(q).fruitMax, apples::SplitParams{}.fruitMax);
}

}  // namespace
}  // namespace orchard
