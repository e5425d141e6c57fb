#include "sim/app/sweep_command.hpp"
#include "sim/app/sweep_montage.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/stopwatch.hpp"
#include "common/text.hpp"
#include "sim/app/run_folder.hpp"
#include "sim/app/sweep_manifest.hpp"
#include "sim/app/sweep_outcomes.hpp"
#include "sim/app/sweep_plan.hpp"
#include "sim/app/sweep_report.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_./=+-:,") == std::string::npos)
    return word;
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  q += '\'';
  return q;
}

std::string command_line(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& w : words) {
    if (!line.empty()) line += ' ';
    line += quoted(w);
  }
  return line;
}

fs::path program_path() { return fs::read_symlink("/proc/self/exe"); }

// The relaxed-body cache every member shares (ic/relax_cache's rule), written into the Slurm
// script so that tasks on other nodes use the same one on the shared file system.
fs::path cache_folder() {
  if (const char* cache = std::getenv("SPHLAB_CACHE"); cache && *cache) return fs::absolute(cache);
  const char* home = std::getenv("HOME");
  return fs::path(home ? home : "/tmp") / ".cache" / "sphlab";
}

// What makes a sweep the same sweep: a re-run with these equal goes on with the members' states;
// anything else in the folder is another study and is refused.
json identity(const fs::path& scene, const std::vector<std::string>& sets,
              const std::vector<sweep::Parameter>& parameters, bool zip) {
  json vary = json::array();
  for (const auto& p : parameters) vary.push_back({{"key", p.key}, {"values", p.values}});
  return {{"scene", fs::absolute(scene).lexically_normal().string()},
          {"sets", sets},
          {"vary", vary},
          {"zip", zip}};
}

// The `sphlab run` that makes a member, as recorded in the manifest and run by its task.
std::vector<std::string> run_words(const json& manifest, const json& member, int threads) {
  std::vector<std::string> words{program_path().string(), "run", manifest["scene"], "--out",
                                 (fs::path(manifest["folder"].get<std::string>()) /
                                  member["folder"].get<std::string>()).string(),
                                 "--threads", std::to_string(threads)};
  for (const auto& set : member["overrides"]) {
    words.push_back("--set");
    words.push_back(set);
  }
  return words;
}

// Runs `words` as a child with stdout and stderr appended to `log`, and waits. The child stays in
// this process's group, so that the SIGTERM GNU parallel sends a job's process family, or Slurm a
// task's, reaches it once; this process ignores the signals meanwhile and lets the run stop
// itself with a checkpoint. If this process is killed outright the run gets SIGTERM
// (PR_SET_PDEATHSIG) and stops the same way, instead of running on unsupervised.
int run_child(const std::vector<std::string>& words, const fs::path& log) {
  struct sigaction ignore {}, old_int{}, old_term{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGINT, &ignore, &old_int);
  ::sigaction(SIGTERM, &ignore, &old_term);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::sigaction(SIGINT, &old_int, nullptr);
    ::sigaction(SIGTERM, &old_term, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<char*> argv;
    for (const auto& w : words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (pid > 0)
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  if (pid < 0) return 1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The last line of the member's log that the program wrote about an error or instability: the
// diagnosis a failed member's row shows.
std::string last_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, found;
  while (std::getline(in, line))
    if (line.starts_with("sphlab: error:") || line.starts_with("sphlab: the run went unstable") ||
        line.starts_with("sphlab: the set-up is unstable"))
      found = line;
  return elide(found, 300);
}

void print_line(const std::string& line) {
  fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
}

int run_parallel(const json& manifest, const fs::path& folder, int jobs) {
  // --resume-failed: the joblog's members that exited 0 are not run again, the failed and the
  // unstarted are. --termseq: GNU parallel's default sends a second TERM 200 ms after the first,
  // which ends a run at once instead of letting it write its checkpoint; one TERM and two
  // minutes' grace let every member stop at a synchronised step.
  std::vector<std::string> words{"parallel",         "--joblog",      (folder / "parallel.log").string(),
                                 "--resume-failed",  "--jobs",        std::to_string(jobs),
                                 "--line-buffer",    "--termseq",     "TERM,120000,KILL,25",
                                 "::::",             (folder / "members.txt").string()};
  (void)manifest;
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& w : words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    ::execvp("parallel", argv.data());
    fmt::print(stderr, "sphlab: error: GNU parallel could not be started (install Debian's "
                       "parallel package)\n");
    ::_exit(127);
  }
  if (pid < 0) return 1;
  // Ctrl-C reaches parallel from the terminal as it reaches this process; parallel then stops
  // its members. A SIGTERM sent to this process alone is passed on as parallel's SIGINT.
  static pid_t parallel_pid = 0;
  parallel_pid = pid;
  struct sigaction ignore {}, forward{}, old_int{}, old_term{};
  ignore.sa_handler = SIG_IGN;
  forward.sa_handler = [](int) { ::kill(parallel_pid, SIGINT); };
  ::sigaction(SIGINT, &ignore, &old_int);
  ::sigaction(SIGTERM, &forward, &old_term);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string sbatch_script(const json& manifest, const fs::path& folder, int jobs, int threads) {
  const std::size_t n = manifest["members"].size();
  return fmt::format(
      "#!/bin/bash\n"
      "# sphlab sweep of {scene}: one array task per member (written by sphlab sweep).\n"
      "# Task K runs member K of {folder}/sweep.json (line K+1 of members.txt): a member already\n"
      "# done exits at once, one with a checkpoint resumes from it, so the array can be submitted\n"
      "# again after a time limit or a failure and runs only what is left.\n"
      "#SBATCH --job-name=sphlab-sweep\n"
      "#SBATCH --array=0-{last}%{jobs}\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task={threads}\n"
      "#SBATCH --output={folder}/slurm/member_%a.out\n"
      "#SBATCH --open-mode=append\n"
      "# A time limit's SIGTERM makes the run write a checkpoint; give it time before SIGKILL.\n"
      "#SBATCH --signal=TERM@120\n"
      "set -u\n"
      "export OMP_WAIT_POLICY=PASSIVE\n"
      "export SPHLAB_CACHE={cache}   # shared by every member: put it on the shared file system\n"
      "exec {program} sweep-member {folder} \"$SLURM_ARRAY_TASK_ID\" --threads \"${{SLURM_CPUS_PER_TASK:-{threads}}}\"\n",
      fmt::arg("scene", manifest["scene"].get<std::string>()), fmt::arg("folder", quoted(folder.string())),
      fmt::arg("last", n - 1), fmt::arg("jobs", jobs), fmt::arg("threads", threads),
      fmt::arg("cache", quoted(cache_folder().string())),
      fmt::arg("program", quoted(program_path().string())));
}

std::string collect_script(const fs::path& folder) {
  return fmt::format(
      "#!/bin/bash\n"
      "# The sweep's collection, after every array task succeeded (--dependency=afterok):\n"
      "# sweep.csv and sweep.html from sweep.json.\n"
      "#SBATCH --job-name=sphlab-sweep-collect\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --output={folder}/slurm/collect.out\n"
      "exec {program} sweep-collect {folder}\n",
      fmt::arg("folder", quoted(folder.string())), fmt::arg("program", quoted(program_path().string())));
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out.flush()) throw std::runtime_error(fmt::format("{}: cannot be written", file.string()));
}

// Runs `sbatch --parsable ARGS`, returns the job id it prints; throws with sbatch's message.
std::string sbatch(const std::string& arguments) {
  const std::string command = "sbatch --parsable " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("sbatch could not be started");
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = ::pclose(pipe);
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  if (status != 0 || output.empty() || output.find_first_not_of("0123456789;") != std::string::npos)
    throw std::runtime_error(fmt::format("{} failed: {}", command, elide(output, 300)));
  return output.substr(0, output.find(';'));
}

}  // namespace

int sweep_command(const SweepOptions& options) {
  const Stopwatch clock;
  std::vector<sweep::Parameter> parameters;
  std::vector<sweep::Member> members;
  try {
    for (const auto& text : options.vary) parameters.push_back(sweep::parse_vary(text));
    members = sweep::expand(parameters, options.zip);
  } catch (const sweep::PlanError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  // Every member's scene is checked before anything is written: a typo in the third value must
  // not be found after two members have run for an hour.
  for (const auto& member : members) {
    try {
      const Scene scene = load_scene(options.scene, member.overrides(options.overrides));
      if (!scene.snapshots)
        throw SceneError(fmt::format("{}: output.snapshots: a sweep measures each member's "
                                     "outcomes on its final snapshot; keep it true",
                                     scene.file.string()));
    } catch (const SceneError& error) {
      fmt::print(stderr, "sphlab: error: sweep member {} ({}): {}\n", member.index,
                 elide(member.label(), 200), error.what());
      return 2;
    }
  }
  const int cores = omp_get_max_threads();
  const int jobs = std::clamp(options.jobs, 1, static_cast<int>(members.size()));
  const int threads = std::max(1, cores / jobs);

  std::optional<RunFolder> owned;
  try {
    owned.emplace(options.out.value_or(fs::path("output") /
                                       ("sweep_" + options.scene.stem().string())));
  } catch (const FolderError& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  const fs::path folder = fs::absolute(owned->path()).lexically_normal();
  const json wanted = identity(options.scene, options.overrides, parameters, options.zip);

  json manifest;
  if (fs::exists(sweep::manifest_path(folder))) {
    try {
      manifest = sweep::read_manifest(folder);
    } catch (const std::exception& error) {
      fmt::print(stderr, "sphlab: error: {}\n", error.what());
      return 2;
    }
    for (const char* key : {"scene", "sets", "vary", "zip"})
      if (manifest[key] != wanted[key]) {
        fmt::print(stderr,
                   "sphlab: error: {} holds another sweep (its {} differs: {}); give this one "
                   "another --out, or remove the folder\n",
                   folder.string(), key, elide(manifest[key].dump(), 200));
        return 2;
      }
    // Under the sweep's lock no local member runs: a state left "running" is a member that was
    // killed with its sweep, to be run (or resumed) again.
    for (auto& member : manifest["members"])
      if (member.value("state", "") == "running") member["state"] = "pending";
  } else {
    manifest = wanted;
    manifest["format"] = sweep::manifest_format;
    manifest["version"] = sweep::manifest_version;
    manifest["members"] = json::array();
    for (const auto& m : members) {
      json values = json::object();
      for (const auto& [key, value] : m.values) values[key] = value;
      manifest["members"].push_back({{"index", m.index},
                                     {"label", m.label()},
                                     {"folder", m.folder},
                                     {"values", values},
                                     {"overrides", m.overrides(options.overrides)},
                                     {"state", "pending"}});
    }
  }
  manifest["folder"] = folder.string();
  manifest["jobs"] = jobs;
  manifest["threads_per_member"] = threads;
  const bool slurm = options.backend == SweepBackend::slurm;
  manifest["backend"] = slurm ? "slurm" : "local";
  if (options.still) manifest["still"] = *options.still;
  std::string lines;
  for (auto& member : manifest["members"]) {
    member["command"] = command_line(run_words(manifest, member, threads));
    lines += command_line({program_path().string(), "sweep-member", folder.string(),
                           std::to_string(member["index"].get<int>())}) + "\n";
  }
  try {
    sweep::write_manifest(folder, manifest);
    write_file(folder / "members.txt", lines);
  } catch (const std::exception& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 1;
  }
  const sweep::SweepProgress before = sweep::progress_of(manifest, now_seconds());
  print_line(fmt::format("sweep: {} members ({} done already) in {}, {} at a time on {} thread(s) "
                         "each ({} backend)", members.size(), before.done, folder.string(), jobs,
                         threads, manifest["backend"].get<std::string>()));

  if (slurm) {
    try {
      fs::create_directories(folder / "slurm");
      write_file(folder / "sweep.sbatch", sbatch_script(manifest, folder, jobs, threads));
      write_file(folder / "collect.sbatch", collect_script(folder));
      const std::string extra = options.slurm_args.empty() ? "" : options.slurm_args + " ";
      if (options.dry_run) {
        print_line(fmt::format("sweep: wrote {0}/sweep.sbatch and {0}/collect.sbatch; submit with\n"
                               "  id=$(sbatch --parsable {1}{0}/sweep.sbatch)\n"
                               "  sbatch {1}--dependency=afterok:$id {0}/collect.sbatch",
                               folder.string(), extra));
        return 0;
      }
      const std::string array = sbatch(extra + quoted((folder / "sweep.sbatch").string()));
      const std::string collect = sbatch(extra + "--dependency=afterok:" + array + " " +
                                         quoted((folder / "collect.sbatch").string()));
      sweep::update_manifest(folder, [&](json& m) {
        m["slurm"] = {{"array_job", array}, {"collect_job", collect}};
      });
      print_line(fmt::format("sweep: submitted array job {} ({} tasks, {} at a time) and collect "
                             "job {} (afterok); results in {}/sweep.csv when it has run",
                             array, members.size(), jobs, collect, folder.string()));
      return 0;
    } catch (const std::exception& error) {
      fmt::print(stderr, "sphlab: error: {}\n", error.what());
      return 1;
    }
  }

  if (options.dry_run) {
    for (const auto& member : manifest["members"])
      fmt::print("{}\n", member["command"].get<std::string>());
    print_line(fmt::format("sweep: wrote {}/sweep.json and members.txt; nothing run (--dry-run)",
                           folder.string()));
    return 0;
  }
  const int parallel_status = run_parallel(manifest, folder, jobs);
  if (parallel_status == 127) return 1;
  manifest = sweep::read_manifest(folder);
  const sweep::SweepProgress after = sweep::progress_of(manifest, now_seconds());
  if (after.pending + after.running > 0) {
    print_line(fmt::format("sweep: stopped with {} member(s) not done ({} done, {} failed); run "
                           "the same command again to go on",
                           after.pending + after.running, after.done, after.failed));
    return parallel_status == 255 || parallel_status >= 128 ? 130 : 1;
  }
  const int collected = sweep_collect_command(folder);
  double member_seconds = 0;
  for (const auto& member : manifest["members"]) member_seconds += member.value("wall_seconds", 0.0);
  print_line(fmt::format("sweep: {:.1f} s wall for {} members whose runs took {:.1f} s together "
                         "({} at a time)", clock.seconds(), members.size(), member_seconds, jobs));
  return collected;
}

int sweep_member_command(const fs::path& sweep_folder, std::size_t index, int threads) {
  const fs::path folder = fs::absolute(sweep_folder).lexically_normal();
  json manifest;
  try {
    manifest = sweep::read_manifest(folder);
  } catch (const std::exception& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 2;
  }
  if (index >= manifest["members"].size()) {
    fmt::print(stderr, "sphlab: error: {} has {} members, no member {}\n",
               sweep::manifest_path(folder).string(), manifest["members"].size(), index);
    return 2;
  }
  const fs::path run_folder = folder / manifest["members"][index]["folder"].get<std::string>();
  if (manifest["members"][index].value("state", "") == "done") {
    print_line(fmt::format("sweep: member {}/{} ({}) is done already", index + 1,
                           manifest["members"].size(),
                           manifest["members"][index].value("label", "")));
    return 0;
  }
  if (threads <= 0) threads = manifest.value("threads_per_member", 1);
  const bool resume = fs::exists(io::checkpoint_path(run_folder));
  std::vector<std::string> words =
      resume ? std::vector<std::string>{program_path().string(), "resume", run_folder.string(),
                                        "--threads", std::to_string(threads)}
             : run_words(manifest, manifest["members"][index], threads);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const double started = now_seconds();
  manifest = sweep::update_manifest(folder, [&](json& m) {
    json& member = m["members"][index];
    member["state"] = "running";
    member["resumed"] = resume;
    member["started"] = started;
    member["host"] = host;
    member["pid"] = ::getpid();
    member.erase("message");
  });
  print_line(sweep::progress_line(manifest, index, now_seconds()));

  fs::create_directories(run_folder);
  const fs::path log = run_folder / "sweep_member.log";
  {
    std::ofstream(log, std::ios::app) << "# " << command_line(words) << "\n";
  }
  const int status = run_child(words, log);
  const double wall = now_seconds() - started;

  json result;
  std::string state = "done", message;
  if (status == 0) {
    try {
      result = sweep::measure_member(run_folder);
    } catch (const std::exception& error) {
      state = "failed";
      message = std::string("outcomes: ") + error.what();
    }
  } else if (status == 130 || status == 143) {
    state = "pending";
    message = fs::exists(io::checkpoint_path(run_folder))
                  ? fmt::format("stopped by signal {}; resumes from its checkpoint", status - 128)
                  : fmt::format("stopped by signal {} before its first checkpoint", status - 128);
  } else {
    state = "failed";
    message = last_error(log);
    if (message.empty()) message = fmt::format("sphlab run exited with status {}", status);
    message += fmt::format(" (exit {}; see {})", status, log.string());
  }
  manifest = sweep::update_manifest(folder, [&](json& m) {
    json& member = m["members"][index];
    member["state"] = state;
    member["exit_status"] = status;
    // A resumed member's wall time is what this part took plus what the run reported before.
    member["wall_seconds"] = wall + (resume ? member.value("wall_seconds", 0.0) : 0.0);
    if (!message.empty()) member["message"] = message;
    else member.erase("message");
    if (result.contains("outcomes")) {
      member["outcomes"] = result["outcomes"];
      member["errors"] = result["errors"];
      member["final_time"] = result["time"];
    }
  });
  print_line(sweep::progress_line(manifest, index, now_seconds()));
  return state == "done" ? 0 : status == 0 ? 1 : status;
}

int sweep_collect_command(const fs::path& sweep_folder) {
  const fs::path folder = fs::absolute(sweep_folder).lexically_normal();
  try {
    const json manifest = sweep::read_manifest(folder);
    const std::string unavailable = sweep::write_report(folder, manifest);
    if (!unavailable.empty()) print_line(fmt::format("sweep: {}", unavailable));
    const std::optional<double> still =
        manifest.contains("still") ? std::optional<double>(manifest["still"].get<double>()) : std::nullopt;
    const MontageResult montage = write_montage(folder, manifest, still);
    print_line(fmt::format("sweep: wrote {0}/sweep.mp4 ({1} frames, {2}x{3}, {4}x{5} tiles) and "
                           "{0}/sweep.png in {6:.1f} s", folder.string(), montage.frames,
                           montage.width, montage.height, montage.columns, montage.rows,
                           montage.seconds));
    const sweep::SweepProgress p = sweep::progress_of(manifest, now_seconds());
    print_line(fmt::format("sweep: wrote {0}/sweep.csv and {0}/sweep.html: {1} done, {2} failed, "
                           "{3} not run", folder.string(), p.done, p.failed, p.pending + p.running));
    return p.failed + p.pending + p.running == 0 ? 0 : 1;
  } catch (const std::exception& error) {
    fmt::print(stderr, "sphlab: error: {}\n", error.what());
    return 1;
  }
}

}  // namespace sphlab::app
