#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sphlab::app {

// Where the members run: GNU parallel on this machine, or a Slurm job array.
enum class SweepBackend { local, slurm };

struct SweepOptions {
  std::filesystem::path scene;
  std::vector<std::string> vary;       // KEY=V1,V2,...
  bool zip = false;                    // pair the lists instead of their Cartesian product
  std::vector<std::string> overrides;  // --set, for every member
  std::optional<std::filesystem::path> out;  // default: output/sweep_<scene stem>/
  int jobs = 1;                        // members at once (threads divided among them)
  SweepBackend backend = SweepBackend::local;
  std::string slurm_args;              // more sbatch options, for both jobs
  bool dry_run = false;                // write the manifest and scripts, run nothing
  std::optional<double> still;         // sweep.png's time, scene units (default: the last frame)
};

// `sphlab sweep`: checks every member's scene (exit 2 naming the member and key before anything
// is written), locks DIR, writes DIR/sweep.json and DIR/members.txt, then runs the members not
// done through GNU parallel (local) or submits a Slurm job array and a collect job (slurm), and
// (local) writes DIR/sweep.csv and DIR/sweep.html. Exit 0 when every member is done, 1 when one
// failed, 2 on bad input, 130/143 when interrupted (re-run the same command to go on).
int sweep_command(const SweepOptions& options);

// `sphlab sweep-member DIR INDEX`: one member, as GNU parallel's and Slurm's tasks run it: skips
// a member already done, else runs (or resumes from its checkpoint) `sphlab run` into its
// folder, measures its outcomes and records its state. `threads` 0: the manifest's share.
int sweep_member_command(const std::filesystem::path& sweep_folder, std::size_t index,
                         int threads);

// `sphlab sweep-collect DIR`: DIR/sweep.csv and DIR/sweep.html from the manifest (the Slurm
// backend's last job; the local backend does the same itself). Exit 0, or 1 if a member failed
// or is not done.
int sweep_collect_command(const std::filesystem::path& sweep_folder);

}  // namespace sphlab::app
