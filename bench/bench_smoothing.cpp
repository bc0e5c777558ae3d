// Smoothing benchmarks (Release): the paper's refined example and a 10^5-element mesh.
#include "bench_common.h"

#include <gearquad/pipeline.h>
#include <gearquad/smoothing.h>

namespace {

void BM_smooth_paper_example(benchmark::State& st) {
  const gearquad::Job job = gearquad::read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  gearquad::Run_options o;
  o.smooth = false;
  const gearquad::Mesh_run run = gearquad::run_mesh(job, o);
  for (auto _ : st) {
    st.PauseTiming();
    gearquad::Mesh m = run.mesh();
    st.ResumeTiming();
    benchmark::DoNotOptimize(gearquad::smooth_oddy(m, run.base.section, {}));
  }
  st.counters["elements"] = static_cast<double>(run.mesh().number_of_faces());
}
BENCHMARK(BM_smooth_paper_example)->Unit(benchmark::kMillisecond);

// The same with the paper's settings (fixed boundary, the average f_O at the node).
void BM_smooth_paper_example_paper_settings(benchmark::State& st) {
  const gearquad::Job job = gearquad::read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  gearquad::Run_options o;
  o.smooth = false;
  const gearquad::Mesh_run run = gearquad::run_mesh(job, o);
  gearquad::Smoothing_options so;
  so.boundary = gearquad::Boundary_motion::fixed;
  so.power = 1;
  for (auto _ : st) {
    st.PauseTiming();
    gearquad::Mesh m = run.mesh();
    st.ResumeTiming();
    benchmark::DoNotOptimize(gearquad::smooth_oddy(m, run.base.section, so));
  }
}
BENCHMARK(BM_smooth_paper_example_paper_settings)->Unit(benchmark::kMillisecond);

// Three teeth at nseg = 32 (81,192 elements), 10 sweeps.
void BM_smooth_large(benchmark::State& st) {
  const gearquad::Base_mesh& base = gearquad_bench::large_base_mesh();
  gearquad::Smoothing_options o;
  o.tolerance = 0; // all ten sweeps
  for (auto _ : st) {
    st.PauseTiming();
    gearquad::Mesh m = base.mesh;
    st.ResumeTiming();
    benchmark::DoNotOptimize(gearquad::smooth_oddy(m, base.section, o));
  }
  st.counters["elements"] = static_cast<double>(base.mesh.number_of_faces());
}
BENCHMARK(BM_smooth_large)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace
