// The fuzz targets without libFuzzer, for the normal (gcc) build's test suite: replays each seed
// and a fixed number of deterministic mutations of it (bit flips, byte changes, truncations,
// insertions, splices with another seed; a seeded generator) through LLVMFuzzerTestOneInput.
// It finds what a crash, an abort or (under SPHLAB_SANITIZE) a sanitizer report shows; the
// open-ended search is libFuzzer's (SPHLAB_FUZZ). On a crash the input is in replay-crash.bin.
//
//   sphlab_fuzz_replay_TARGET [--mutations N] [--seed S] FILE_OR_FOLDER...
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;
using Bytes = std::string;

// The input being run, for the signal handler to save: copied here before every call.
Bytes current;

void save_current(int signal) {
  const int fd = ::open("replay-crash.bin", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    [[maybe_unused]] const auto written = ::write(fd, current.data(), current.size());
    ::close(fd);
  }
  const char note[] = "sphlab fuzz replay: the failing input is in replay-crash.bin\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, note, sizeof note - 1);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void run_one(const Bytes& input) {
  current = input;
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(current.data()), current.size());
}

Bytes read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Bytes that parsers treat specially: NUL, line ends, quotes and brackets, high bits, the
// extremes of a byte.
constexpr char interesting[] = {'\0', '\n', '\r', '"', '\'', '[', ']', '{', '}', '=', '.', ',',
                                '-', 'e', '9', '\x7f', '\x80', '\xc3', '\xff'};

Bytes mutate(const Bytes& seed, const std::vector<Bytes>& seeds, std::mt19937_64& random) {
  Bytes out = seed;
  auto below = [&](std::size_t n) { return n == 0 ? 0 : std::size_t(random() % n); };
  const int edits = 1 + int(below(4));
  for (int e = 0; e < edits; ++e) {
    switch (below(6)) {
      case 0:  // flip a bit
        if (!out.empty()) out[below(out.size())] ^= char(1u << below(8));
        break;
      case 1:  // set a byte to one of the interesting ones
        if (!out.empty()) out[below(out.size())] = interesting[below(sizeof interesting)];
        break;
      case 2:  // truncate
        out.resize(below(out.size() + 1));
        break;
      case 3:  // insert a run of one interesting byte
        out.insert(below(out.size() + 1), 1 + below(8), interesting[below(sizeof interesting)]);
        break;
      case 4: {  // splice: this input's head with another seed's tail
        const Bytes& other = seeds[below(seeds.size())];
        out = out.substr(0, below(out.size() + 1)) + other.substr(below(other.size() + 1));
        break;
      }
      default: {  // duplicate a chunk
        if (out.empty()) break;
        const std::size_t at = below(out.size()), length = 1 + below(std::min<std::size_t>(64, out.size() - at));
        out.insert(below(out.size() + 1), out.substr(at, length));
        break;
      }
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 200;
  std::uint64_t seed = 1;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mutations" && i + 1 < argc) {
      mutations = std::atol(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg))
        if (entry.is_regular_file()) files.push_back(entry.path());
    } else if (fs::is_regular_file(arg)) {
      files.emplace_back(arg);
    } else {
      std::fprintf(stderr, "sphlab fuzz replay: %s: not a file, folder or option\n", argv[i]);
      return 2;
    }
  }
  // Sorted, so that the same seeds give the same mutations whatever order the folder lists.
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "sphlab fuzz replay: no seed inputs given\n");
    return 2;
  }
  std::vector<Bytes> seeds;
  for (const auto& file : files) seeds.push_back(read_file(file));

  for (int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(signal, save_current);
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 random(seed);
  long runs = 0;
  for (const Bytes& input : seeds) {
    run_one(input);
    ++runs;
    for (long m = 0; m < mutations; ++m, ++runs) run_one(mutate(input, seeds, random));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("sphlab fuzz replay: %ld inputs (%zu seeds, %ld mutations each) in %.1f s\n", runs,
              seeds.size(), mutations, seconds);
  return 0;
}
