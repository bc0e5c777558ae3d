// --plan: one self-contained CalculiX deck per position and the task list for GNU parallel or a
// Slurm array job (the engines as they are; gearquad schedules nothing there).
#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "gearquad/pipeline.h"
#include "gearquad/writers.h"

#include <filesystem>

namespace gearquad {

namespace {

// Single quotes for the shell: ' becomes '\''.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

} // namespace

Cycle_setup write_cycle_plan(const Job& job, const Cycle_options& o, const std::string& dir) {
  const Cycle_setup s = plan_cycle(job, o);
  const std::string abs = std::filesystem::absolute(dir).lexically_normal().string();
  std::error_code ec;
  std::filesystem::create_directories(abs, ec);
  if (ec) throw Error("cannot create the output directory '" + dir + "': " + ec.message());
  std::string tasks;
  const std::string env = "OMP_NUM_THREADS=" + std::to_string(o.ccx.threads) + " CCX_NPROC_EQUATION_SOLVER=" + std::to_string(o.ccx.threads);
  for (std::size_t i = 0; i < s.rotations.size(); ++i) {
    const Job pj = position_job(job, s, i, o);
    const Model_options mo = position_model_options(pj, s);
    const std::string pd = abs + "/" + cycle_position_dir(i);
    std::filesystem::create_directories(pd, ec);
    if (ec) throw Error("cannot create '" + pd + "': " + ec.message());
    write_file_atomic(pd + "/model.inp", write_inp(make_pair_model(pj, mo), Dialect::calculix));
    tasks += "cd " + quoted(pd) + " && " + env + " " + quoted(o.ccx.program) + " -i model > ccx.log 2>&1\n";
  }
  const std::string parallel =
      "#!/usr/bin/env bash\n# The cycle's positions with GNU parallel, e.g. bash run_parallel.sh -j 2, or over machines\n"
      "# that share this directory: bash run_parallel.sh --sshloginfile nodes.txt. Then gearquad cycle --collect DIR.\n"
      "set -eu\ncd " + quoted(abs) + "\nexec parallel --joblog parallel.log \"$@\" < tasks.txt\n";
  const std::string sbatch =
      "#!/usr/bin/env bash\n# The cycle's positions as a Slurm array job: sbatch cycle.sbatch (the directory must be on a shared\n"
      "# file system). Then gearquad cycle --collect DIR.\n#SBATCH --job-name=gearquad-cycle\n#SBATCH --array=0-" +
      std::to_string(s.rotations.size() - 1) + "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(o.ccx.threads) +
      "\n# (Slurm reads #SBATCH lines without a shell: the log goes to slurm-%A_%a.out where sbatch runs.)\nset -eu\nline=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " +
      quoted(abs + "/tasks.txt") + ")\nbash -c \"$line\"\n";
  write_files_atomic({{abs + "/tasks.txt", tasks}, {abs + "/run_parallel.sh", parallel}, {abs + "/cycle.sbatch", sbatch}});
  return s;
}

} // namespace gearquad
