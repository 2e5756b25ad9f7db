// Contact geometry of mesh links (issue 15): the cost of turning one link's
// URDF collision mesh into contact spheres (read the OBJ/STL, Qhull hull,
// facet grids), per link of the shipped four-finger hand, spacing 12 mm,
// radius 1 mm, palmar (+z) facets and all facets. Done once per run.
#include "contact/link_contact_points.h"

#include <benchmark/benchmark.h>

#include "model/urdf_loader.h"

namespace {

const handsim::HandDescription& hand() {
  static const handsim::HandDescription d =
      handsim::loadUrdfFile(std::string(HANDSIM_SOURCE_DIR) + "/model/hands/four_finger/four_finger_hand.urdf");
  return d;
}

const char* const kLinks[] = {"palm", "f1_knuckle", "f1_proximal", "f1_medial", "f1_distal"};

void BM_LinkContactPoints(benchmark::State& state) {
  const std::string link = kLinks[state.range(0)];
  handsim::LinkContactSampling s;
  s.spacing_m = 0.012;
  s.box_sphere_radius_m = 0.001;
  s.box_faces = {state.range(1) ? "all" : "+z"};
  size_t n = 0;
  for (auto _ : state) {
    const auto pts = handsim::linkContactPoints(hand(), link, s);
    n = pts.size();
    benchmark::DoNotOptimize(pts.data());
  }
  state.SetLabel(link + (state.range(1) ? " all facets" : " +z facets"));
  state.counters["points"] = static_cast<double>(n);
}
BENCHMARK(BM_LinkContactPoints)->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
