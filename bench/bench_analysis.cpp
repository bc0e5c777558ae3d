// Benchmarks of the stages around the mesher (Release): the pair's tooth contact analysis and
// the quality measures and validity check of a 10^5-element mesh.
#include "bench_common.h"

#include <gearquad/contact.h>
#include <gearquad/job.h>
#include <gearquad/mesh_checks.h>
#include <gearquad/pipeline.h>
#include <gearquad/quality.h>

namespace {

// The paper's pair at the pitch point (what `gearquad mesh` and `model` run once).
void BM_contact_paper_pair(benchmark::State& st) {
  const gearquad::Job job = gearquad::read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  const gearquad::Tooth g1 = gearquad::make_tooth(job, 1), g2 = gearquad::make_tooth(job, 2);
  for (auto _ : st) {
    const double rot = gearquad::rotation_at_pitch_point(g1, g2, job.centre_distance);
    benchmark::DoNotOptimize(gearquad::tooth_contact_analysis(g1, g2, job.centre_distance, rot));
  }
}
BENCHMARK(BM_contact_paper_pair)->Unit(benchmark::kMillisecond);

// compute_quality on three teeth at nseg = 32 (81,192 elements).
void BM_quality_large(benchmark::State& st) {
  const gearquad::Base_mesh& base = gearquad_bench::large_base_mesh();
  gearquad::Mesh m = base.mesh;
  for (auto _ : st) benchmark::DoNotOptimize(gearquad::compute_quality(m));
  st.counters["elements"] = static_cast<double>(m.number_of_faces());
}
BENCHMARK(BM_quality_large)->Unit(benchmark::kMillisecond);

// check_mesh on the same mesh.
void BM_check_mesh_large(benchmark::State& st) {
  const gearquad::Base_mesh& base = gearquad_bench::large_base_mesh();
  for (auto _ : st) benchmark::DoNotOptimize(gearquad::check_mesh(base.mesh));
  st.counters["elements"] = static_cast<double>(base.mesh.number_of_faces());
}
BENCHMARK(BM_check_mesh_large)->Unit(benchmark::kMillisecond);

} // namespace
