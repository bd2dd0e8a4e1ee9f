#include "builder_test_util.h"

namespace dsgx::builder {
namespace {

TEST(DsgBuilder, BuildsEveryLayerOnAShortTour) {
  const MappedGraph run = mapStudio(60);
  expectLayout(run.graph, run.keyframes);
  // The file round trip of what was built.
  const std::string text = dsg::dumpDsg(run.graph);
  EXPECT_EQ(dsg::dumpDsg(dsg::parseDsg(text)), text);
}

}  // namespace
}  // namespace dsgx::builder
