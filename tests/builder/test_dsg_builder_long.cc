#include "builder_test_util.h"

namespace dsgx::builder {
namespace {

TEST(DsgBuilderLong, FullTourIsDeterministic) {
  const MappedGraph a = mapStudio(100000);
  expectLayout(a.graph, a.keyframes);
  const MappedGraph b = mapStudio(100000);
  EXPECT_EQ(dsg::dumpDsg(a.graph), dsg::dumpDsg(b.graph));
}

}  // namespace
}  // namespace dsgx::builder
