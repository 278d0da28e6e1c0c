// The seeded random-input driver: the fuzz targets of harness.hpp run on the committed corpus,
// on synthesised huge inputs, and on a fixed number of mutations of the corpus drawn from a
// fixed seed. It needs no libFuzzer, so it builds with g++ and runs in ctest in every build
// (under AddressSanitizer and UBSan in the sanitizer one); the same seed gives the same inputs
// on every run. A finding aborts (harness_common.hpp) after printing the input's origin.
//
//   fuzz_driver CORPUS_DIR [--iterations N] [--seed S] [--huge-scale F] [--target obj|stl|mesh]...
//
// CORPUS_DIR holds one folder per target (obj/, stl/, mesh/). Prints one summary line per target.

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
#include <string>
#include <string_view>
#include <vector>

#include "harness.hpp"

namespace {

using Input = std::string;
using Target = int (*)(const std::uint8_t*, std::size_t);

struct TargetInfo {
  std::string name;
  Target run;
};

// SplitMix64 (Steele, Lea, Flood 2014): a fixed seed gives the same stream everywhere.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : std::size_t(next() % n); }

 private:
  std::uint64_t state_;
};

// Tokens that have broken parsers before: non-finite and out-of-range numbers, index edge
// cases, the formats' keywords, separators.
const std::vector<std::string_view> tokens = {
    "nan", "-nan", "inf", "-inf", "1e309", "-1e309", "1e-320", "0", "-0", "-1", "+1", "1.", ".5", "0x10",
    "4294967295", "4294967296", "-2147483649", "99999999999999999999", "1/1/1", "1//1", "/", "//", "\n", "\r\n",
    " ", "\t", "#", "\\\n", "v ", "vn ", "vt ", "f ", "l ", "o ", "g ", "s ", "mtllib ", "usemtl ", "solid ",
    "endsolid", "facet normal ", "outer loop", "vertex ", "endloop", "endfacet", "\0"};

Input mutate(const Input& base, const std::vector<Input>& corpus, Random& rng) {
  Input s = base;
  const std::size_t rounds = 1 + rng.below(8);
  for (std::size_t r = 0; r < rounds; ++r) {
    const std::size_t at = rng.below(s.size() + 1);
    switch (rng.below(9)) {
      case 0:  // flip a bit
        if (!s.empty()) s[rng.below(s.size())] ^= char(1u << rng.below(8));
        break;
      case 1:  // an interesting byte
        if (!s.empty()) s[rng.below(s.size())] = "\0\xff\n -/.0123456789eE+"[rng.below(20)];
        break;
      case 2:  // delete a range
        s.erase(std::min(at, s.size()), 1 + rng.below(16));
        break;
      case 3: {  // duplicate a range
        const std::size_t from = rng.below(s.size() + 1), len = rng.below(64);
        s.insert(at, s.substr(std::min(from, s.size()), len));
        break;
      }
      case 4:  // truncate
        s.resize(at);
        break;
      case 5: {  // insert a token
        const std::string_view t = tokens[rng.below(tokens.size())];
        s.insert(at, t.data(), t.size());
        break;
      }
      case 6: {  // overwrite 4 bytes with a random or extreme 32-bit value (counts, float bits)
        const std::uint32_t extremes[] = {0u, 1u, 0x7fffffffu, 0x80000000u, 0xffffffffu, 0x7f800000u, 0x7fc00000u,
                                          0x00000001u, 0xff800000u};
        const std::uint32_t v = rng.below(2) ? std::uint32_t(rng.next()) : extremes[rng.below(9)];
        if (s.size() >= 4) {
          const std::size_t p = rng.below(s.size() - 3);
          for (int k = 0; k < 4; ++k) s[p + k] = char((v >> (8 * k)) & 0xffu);
        }
        break;
      }
      case 7: {  // splice with another corpus input
        const Input& other = corpus[rng.below(corpus.size())];
        const std::size_t from = rng.below(other.size() + 1);
        s.resize(at);
        s.append(other, std::min(from, other.size()));
        break;
      }
      default: {  // replace a number-looking run with a token
        std::size_t p = rng.below(s.size() + 1);
        while (p < s.size() && !(s[p] >= '0' && s[p] <= '9')) ++p;
        std::size_t e = p;
        while (e < s.size() && ((s[e] >= '0' && s[e] <= '9') || s[e] == '.' || s[e] == 'e' || s[e] == '-')) ++e;
        const std::string_view t = tokens[rng.below(18)];
        s.replace(std::min(p, s.size()), e - std::min(p, s.size()), t.data(), t.size());
        break;
      }
    }
    if (s.size() > 65536) s.resize(65536);
  }
  return s;
}

// Inputs too big for the corpus folder: a huge polygon, a very long line, many vertices, a
// binary STL whose header announces 2^32 - 1 triangles, a large binary STL of random floats.
// "<before><n><after>", appended piece by piece (GCC 12 warns falsely on literal + string).
std::string label(std::string_view before, std::size_t n, std::string_view after) {
  std::string s(before);
  s.append(std::to_string(n)).append(after);
  return s;
}

// `scale` multiplies every size (the unoptimised sanitizer build uses a quarter).
std::vector<std::pair<std::string, Input>> huge_inputs(const std::string& target, Random& rng, double scale) {
  std::vector<std::pair<std::string, Input>> out;
  const auto sized = [&](int n) { return std::max(1, int(n * scale)); };
  const int corners = sized(20000), vertices = sized(50000), triangles = sized(20000);
  const std::size_t token = std::size_t(sized(1 << 20));
  if (target == "obj") {
    Input polygon = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf";
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105651) on literal + string.
    for (int i = 0; i < corners; ++i) polygon.append(" ").append(std::to_string(1 + i % 4));
    out.emplace_back(label("a ", corners, "-corner polygon"), polygon.append("\n"));
    Input number = "v ";
    number.append(token, '7').append(" 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    out.emplace_back(label("a ", token, "-digit number"), number);
    Input many;
    for (int i = 0; i < vertices; ++i)
      many.append("v ").append(std::to_string(i)).append(" ").append(std::to_string(i % 7)).append(" 1\n");
    const std::string past = std::to_string(vertices + 1);
    many.append("f 1 2 ").append(past).append("\nf -1 -2 -").append(past).append("\n");
    out.emplace_back(label("", vertices, " vertices, faces out of range"), many);
  } else if (target == "stl") {
    Input header(80, 's');
    header += "\xff\xff\xff\xff";
    out.emplace_back("binary STL announcing 2^32 - 1 triangles", header + Input(50, '\0'));
    Input big(80, '\0');
    const auto n = std::uint32_t(triangles);
    for (int k = 0; k < 4; ++k) big += char((n >> (8 * k)) & 0xffu);
    for (std::uint32_t t = 0; t < n; ++t)
      for (int b = 0; b < 50; ++b) big += char(rng.next() & 0xffu);
    out.emplace_back(label("binary STL of ", n, " random triangles"), big);
    Input ascii = "solid x\nfacet normal ";
    out.emplace_back(label("ASCII STL with a ", token, "-digit token"), ascii.append(token, '1').append(" 0 0\n"));
  }
  return out;
}

std::vector<Input> load_corpus(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Input> out;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    out.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  return out;
}

// The input being run, so that a finding (an abort, also ASan's with abort_on_error=1) leaves
// it behind as fuzz-finding.bin in the working directory: a finding is then replayed with
// the libFuzzer program or a debugger on that one file.
const Input* current_input = nullptr;

extern "C" void save_current_input(int signal) {
  if (current_input != nullptr) {
    const int fd = ::open("fuzz-finding.bin", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      const ssize_t written = ::write(fd, current_input->data(), current_input->size());
      (void)written;
      ::close(fd);
    }
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void run_one(const TargetInfo& t, const Input& input) {
  current_input = &input;
  t.run(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  current_input = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [--iterations N] [--seed S] [--huge-scale F] [--target obj|stl|mesh]...\n", argv[0]);
    return 2;
  }
  const std::filesystem::path corpus_dir = argv[1];
  long iterations = 2000;
  double huge_scale = 1.0;
  std::uint64_t seed = 7;
  std::vector<std::string> wanted;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string_view flag = argv[i];
    if (flag == "--iterations") iterations = std::strtol(argv[i + 1], nullptr, 10);
    else if (flag == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--target") wanted.emplace_back(argv[i + 1]);
    else if (flag == "--huge-scale") huge_scale = std::strtod(argv[i + 1], nullptr);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::signal(SIGABRT, save_current_input);
  std::signal(SIGSEGV, save_current_input);
  std::vector<TargetInfo> targets = {{"stl", rigid::fuzz::stl}, {"mesh", rigid::fuzz::mesh}};
#ifdef RIGID_FUZZ_HAS_OBJ
  targets.insert(targets.begin(), TargetInfo{"obj", rigid::fuzz::obj});
#endif
  for (const TargetInfo& t : targets) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), t.name) == wanted.end()) continue;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Input> corpus = load_corpus(corpus_dir / t.name);
    if (corpus.empty()) {
      std::fprintf(stderr, "no corpus for target %s in %s\n", t.name.c_str(), (corpus_dir / t.name).c_str());
      return 2;
    }
    Random rng(seed);
    for (const Input& input : corpus) run_one(t, input);
    const auto huge = huge_inputs(t.name, rng, huge_scale);
    for (const auto& [what, input] : huge) {
      std::fprintf(stderr, "[fuzz] %s: %s\n", t.name.c_str(), what.c_str());
      run_one(t, input);
    }
    for (long i = 0; i < iterations; ++i) {
      const Input input = mutate(corpus[rng.below(corpus.size())], corpus, rng);
      run_one(t, input);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[fuzz] %s: %zu corpus inputs, %zu huge inputs, %ld mutations (seed %llu): no finding, %.2f s\n",
                t.name.c_str(), corpus.size(), huge.size(), iterations, static_cast<unsigned long long>(seed), seconds);
  }
  return 0;
}
