// magadcs_fuzz_replay HARNESS PATH...: every file of each PATH (a file, or a folder read
// recursively) through the harness once, as libFuzzer would run it, without libFuzzer: the test
// suite's replay of the stored corpora (label fuzz-replay) with any compiler. A finding aborts, or
// throws an exception other than Error out of main; the sanitizers of the build catch the rest.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "harnesses.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s HARNESS PATH...\nharnesses:", argv[0]);
    for (const auto& h : magadcs::fuzz::kHarnesses)
      std::fprintf(stderr, " %.*s", static_cast<int>(h.name.size()), h.name.data());
    std::fprintf(stderr, "\n");
    return 2;
  }
  magadcs::fuzz::Harness run = nullptr;
  for (const auto& h : magadcs::fuzz::kHarnesses) {
    if (h.name == argv[1]) run = h.run;
  }
  if (!run) {
    std::fprintf(stderr, "%s: no harness '%s'\n", argv[0], argv[1]);
    return 2;
  }
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (fs::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "%s: %s: neither a file nor a folder\n", argv[0], argv[i]);
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "%s: no input files\n", argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.eof() && in.fail()) {
      std::fprintf(stderr, "%s: cannot read %s\n", argv[0], f.c_str());
      return 2;
    }
    // a copy of exactly `size` bytes, as libFuzzer passes them: ASan sees a read past the end
    std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
    run(data.empty() ? nullptr : data.data(), data.size());
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu inputs replayed in %.2f s, no finding\n", argv[1], files.size(), s);
  return 0;
}
