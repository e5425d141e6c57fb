// sphlab: SPH models of astronomy as lecture movies, with their physics checked.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/text.hpp"
#include "render/allocator_tuning.hpp"
#include "sim/app/bench_command.hpp"
#include "sim/app/export_command.hpp"
#include "sim/app/render_command.hpp"
#include "sim/app/run_command.hpp"
#include "sim/app/run_limits.hpp"
#include "sim/app/sweep_command.hpp"
#include "sim/app/validate_command.hpp"
#include "sim/app/wait_policy.hpp"

namespace {

// `--set KEY=VALUE`, repeatable: the scene overrides every command that reads a scene takes.
void add_overrides(CLI::App* command, std::vector<std::string>& overrides, const std::string& help) {
  command->add_option("--set", overrides, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace

int main(int argc, char** argv) {
  sphlab::app::keep_command_line(argv);
  sphlab::render::tune_allocator_for_rendering();

  CLI::App app{"sphlab: smoothed particle hydrodynamics models of astronomy, rendered as movies"};
  // One line per bad command line, like every other bad input; what the user typed may be of
  // any length, so it is cut short.
  app.failure_message([](const CLI::App*, const CLI::Error& error) {
    return fmt::format("sphlab: error: {} (see sphlab --help)\n", sphlab::elide(error.what(), 300));
  });
  app.set_version_flag("--version", "sphlab " SPHLAB_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // --threads may follow the subcommand
  int threads = 0;
  app.add_option("--threads", threads, "Threads for simulation and benchmarks (default: all cores)")
      ->check(CLI::Validator([](std::string& text) { return sphlab::app::threads_problem(text); },
                             fmt::format("1..{}", sphlab::app::max_threads()), "thread count"));
  const CLI::Validator folder_name(
      [](std::string& text) {
        return text.empty() ? std::string("expected a folder name, got an empty one")
                            : std::string();
      },
      "DIR", "folder name");

  sphlab::app::RunOptions run_options;
  CLI::App* run = app.add_subcommand("run", "Simulate a scene and render it to DIR/<scene>.mp4");
  run->add_option("scene", run_options.scene, "Scene file (TOML), e.g. scenes/roche.toml")
      ->required();
  run->add_option("--resume", run_options.resume,
                  "Continue the run in DIR from its checkpoint (the scene must be the one it ran)")
      ->check(folder_name);
  run->add_option("--out", run_options.out, "Output folder (default: output/<scene name>/)")
      ->check(folder_name);
  add_overrides(run, run_options.overrides,
                "Override a scene key by its dotted path, e.g. --set resolution.particles=1500");
  run->add_flag("--frames", run_options.frames, "Also write every frame as PNG to DIR/frames/");
  sphlab::app::RunOptions resume_options;
  CLI::App* resume = app.add_subcommand(
      "resume", "Continue a stopped or killed run from DIR/checkpoint/ (its scene as it ran)");
  resume->add_option("folder", resume_options.resume, "The run's output folder")
      ->required()
      ->check(folder_name);
  add_overrides(resume, resume_options.overrides,
                "Override a scene key (only output.checkpoint_minutes may differ)");
  sphlab::app::ValidateOptions validate_options;
  CLI::App* validate = app.add_subcommand(
      "validate", "Run the validation cases; write DIR/report.html, report.json and junit.xml");
  validate->add_flag("--quick", validate_options.quick,
                     "Reduced resolution: every case family in about a minute on two cores");
  validate->add_option("--out", validate_options.out, "Report folder (default: output/validate)")
      ->check(folder_name);
  validate->add_option("--only", validate_options.only, "Run only these cases (names as reported)")
      ->expected(1, -1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  validate->add_option("--compare", validate_options.compare,
                       "An earlier report.json: mark every metric that got worse beyond noise");
  sphlab::app::ExportOptions export_options;
  CLI::App* export_snapshot = app.add_subcommand(
      "export", "Convert a snapshot (DIR/snapshots/*.hdf5) for tools that do not read it");
  export_snapshot->add_option("snapshot", export_options.snapshot, "Snapshot file (HDF5)")
      ->required();
  export_snapshot->add_option("--format", export_options.format,
                              "gadget: GADGET format 1 (SPLASH's -f gadget); csv: a table")
      ->required()
      ->check(CLI::IsMember({"gadget", "csv"}));
  export_snapshot->add_option("--out", export_options.out,
                              "Output file (default: the snapshot's name, .gadget or .csv)");
  sphlab::app::RenderOptions render_options;
  CLI::App* render = app.add_subcommand(
      "render", "Film a run again from its frame data (DIR/frame_data/), without simulating");
  render->add_option("run", render_options.run, "The run's folder, e.g. output/giant_impact")
      ->required();
  add_overrides(render, render_options.overrides,
                "Override a presentation key (render.*, camera.*, resolution.width, "
                     "resolution.height, output.fps, output.frames, title)");
  CLI::Option* render_out =
      render->add_option("--out", render_options.out, "Output folder (default: DIR/rerender/)")
          ->check(folder_name);
  CLI::Option* still = render->add_option(
      "--still", render_options.still,
      "Write one PNG of the stored frame nearest this time (in the scene's time units)");
  CLI::Option* png = render->add_option("--png", render_options.png, "The still's PNG file");
  still->needs(png)->excludes(render_out);
  png->needs(still);
  sphlab::app::SweepOptions sweep_options;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a scene over parameter values (each member a sphlab run in DIR/runs/) and "
               "tabulate the outcomes in DIR/sweep.csv and sweep.html");
  sweep->add_option("scene", sweep_options.scene, "Scene file (TOML)")->required();
  sweep->add_option("--vary", sweep_options.vary,
                    "A scene key and its values, e.g. --vary collision.speed=7,10,16 (repeatable: "
                    "every combination)")
      ->expected(1)
      ->required()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep->add_flag("--zip", sweep_options.zip,
                  "Pair the --vary lists value by value instead of taking every combination");
  add_overrides(sweep, sweep_options.overrides,
                "Override a scene key for every member");
  sweep->add_option("--out", sweep_options.out, "Sweep folder (default: output/sweep_<scene>/)")
      ->check(folder_name);
  sweep->add_option("--jobs", sweep_options.jobs,
                    "Members at once (local: GNU parallel's --jobs; slurm: the array's %K); the "
                    "threads are divided among them")
      ->check(CLI::Range(1, 1024));
  // The word is turned into the enum here, once: an unknown one is refused by IsMember with the
  // words listed, as every other choice of the command line.
  const std::map<std::string, sphlab::app::SweepBackend> backends{
      {"local", sphlab::app::SweepBackend::local}, {"slurm", sphlab::app::SweepBackend::slurm}};
  std::string backend = "local";
  sweep->add_option("--backend", backend,
                    "local: GNU parallel on this machine; slurm: a job array and a collect job")
      ->check(CLI::IsMember({"local", "slurm"}));
  sweep->add_option("--slurm-args", sweep_options.slurm_args,
                    "More sbatch options for both jobs, e.g. \"--partition=short --time=2:00:00\"");
  sweep->add_option("--still", sweep_options.still,
                    "The time of DIR/sweep.png, in the scene's time units (default: the last frame)");
  sweep->add_flag("--dry-run", sweep_options.dry_run,
                  "Check the members and write the manifest (and Slurm scripts); run nothing");
  // The tasks a sweep's backends run; not for typing, so not listed in --help.
  std::string sweep_folder;
  std::size_t sweep_index = 0;
  CLI::App* sweep_member = app.add_subcommand("sweep-member", "Run one member of a sweep");
  sweep_member->group("");
  sweep_member->add_option("folder", sweep_folder, "The sweep's folder")->required();
  sweep_member->add_option("index", sweep_index, "The member's index")->required();
  CLI::App* sweep_collect =
      app.add_subcommand("sweep-collect", "Write a sweep's sweep.csv and sweep.html");
  sweep_collect->group("");
  sweep_collect->add_option("folder", sweep_folder, "The sweep's folder")->required();
  sphlab::app::add_bench_commands(app);

  // Runs after parsing, before any subcommand's callback (the benches run in theirs).
  app.parse_complete_callback([&] {
    if (threads > 0) omp_set_num_threads(threads);
    // OMP_NUM_THREADS is a thread count given another way, and as able to crash the runtime.
    if (threads == 0 && omp_get_max_threads() > sphlab::app::max_threads())
      throw CLI::ValidationError(
          "OMP_NUM_THREADS", sphlab::app::threads_problem(std::to_string(omp_get_max_threads())));
    // A run restarts itself once its scene is known to be good (run_command); every other
    // command here, before it starts.
    if (!*run && !*resume) sphlab::app::let_waiting_threads_sleep();
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;  // bad command line is bad input
  } catch (const std::exception& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 1;
  }

  try {
    if (*run) {
      if (run_options.resume && run_options.out && *run_options.out != *run_options.resume) {
        fmt::print(stderr, "sphlab: error: --out and --resume name different folders; a resumed "
                           "run writes into the folder it continues\n");
        return 2;
      }
      return sphlab::app::run_command(run_options);
    }
    if (*resume) return sphlab::app::run_command(resume_options);
    if (*sweep) {
      sweep_options.backend = backends.at(backend);
      return sphlab::app::sweep_command(sweep_options);
    }
    if (*sweep_member) return sphlab::app::sweep_member_command(sweep_folder, sweep_index, threads);
    if (*sweep_collect) return sphlab::app::sweep_collect_command(sweep_folder);
    if (*export_snapshot) return sphlab::app::export_command(export_options);
    if (*render) return sphlab::app::render_command(render_options);
    if (*validate) {
      validate_options.adapt_threads = threads == 0;
      return sphlab::app::validate_command(validate_options);
    }
  } catch (const std::exception& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 1;
  }
  return 0;
}
