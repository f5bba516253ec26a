// A main() for the fuzz targets without libFuzzer (any compiler): runs LLVMFuzzerTestOneInput
// on every file given (directories: every file in them), then on `--mutations N` seeded random
// mutations of each (byte flips, insertions, deletions, truncations, splices). The regression
// half of fuzzing, and a cheap search, in the normal gcc build; real fuzzing is run_fuzzers.sh.
//   replay [--mutations N] [--seed S] FILE_OR_DIR...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void Run(const std::string& bytes) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

std::string Mutate(std::string s, const std::vector<std::string>& all, std::mt19937_64* rng) {
  const int edits = 1 + static_cast<int>((*rng)() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t n = s.size();
    const std::size_t at = n ? (*rng)() % n : 0;
    switch ((*rng)() % 6) {
      case 0:
        if (n) s[at] = static_cast<char>((*rng)() & 0xff);
        break;
      case 1:
        if (n) s[at] = static_cast<char>(s[at] ^ (1 << ((*rng)() % 8)));
        break;
      case 2:
        s.insert(at, 1, static_cast<char>((*rng)() & 0xff));
        break;
      case 3:
        if (n) s.erase(at, 1 + (*rng)() % std::min<std::size_t>(8, n - at));
        break;
      case 4:
        s.resize(at);
        break;
      default: {
        const std::string& other = all[(*rng)() % all.size()];
        if (!other.empty()) s = s.substr(0, at) + other.substr((*rng)() % other.size());
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> inputs;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutations" && i + 1 < argc) {
      mutations = std::atol(argv[++i]);
      continue;
    }
    if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
      continue;
    }
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(a)) {
      for (const auto& entry : std::filesystem::directory_iterator(a)) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(a);
    }
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      if (!in) {
        std::cerr << "cannot read " << f << "\n";
        return 2;
      }
      std::stringstream buffer;
      buffer << in.rdbuf();
      inputs.push_back(buffer.str());
      names.push_back(f.string());
    }
  }
  if (inputs.empty()) {
    std::cerr << "usage: replay [--mutations N] [--seed S] FILE_OR_DIR...\n";
    return 2;
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) Run(inputs[i]);
  std::mt19937_64 rng(seed);
  for (long m = 0; m < mutations; ++m) {
    Run(Mutate(inputs[static_cast<std::size_t>(m) % inputs.size()], inputs, &rng));
  }
  std::printf("replayed %zu inputs and %ld mutations: no failure\n", inputs.size(), mutations);
  return 0;
}
