// The bad-input catalogue: every case of tests/bad_inputs/cases.txt runs the pileplan program on
// a malformed input and checks the exit code, that no signal ended it, that it finished within
// the time limit, and that its diagnostic contains the expected fragment (file and line/column
// or field). Large inputs (10 MB of garbage, deep nesting) are generated here, not committed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/test_paths.h"

namespace pileplan::test {
namespace {

constexpr int kTimeLimitSeconds = 10;

struct BadInputCase {
  std::string name;
  int exit_code = 0;
  std::string stream;  // "err" or "out"
  std::string fragment;
  std::string args;
  int manifest_line = 0;
};

// For GoogleTest's messages (instead of a byte dump).
void PrintTo(const BadInputCase& c, std::ostream* os) {
  *os << c.name << " (tests/bad_inputs/cases.txt:" << c.manifest_line << ")";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::string generated_dir() {
  return ::testing::TempDir() + "pileplan_bad_inputs/";
}

// Paths in the manifest: "@" is tests/bad_inputs/ (relative: the tests run in the source tree),
// "$GEN/" the folder of generated inputs.
std::string expand(const std::string& s) {
  return replace_all(replace_all(s, "$GEN/", generated_dir()), "@", "tests/bad_inputs/");
}

std::vector<BadInputCase> load_cases() {
  const std::string path = source_path("tests/bad_inputs/cases.txt");
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<BadInputCase> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> fields;
    std::size_t begin = 0;
    for (int i = 0; i < 3; ++i) {
      const std::size_t bar = line.find(" | ", begin);
      if (bar == std::string::npos) break;
      fields.push_back(trim(line.substr(begin, bar - begin)));
      begin = bar + 3;
    }
    fields.push_back(trim(line.substr(begin)));
    if (fields.size() != 4)
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 4 fields");
    BadInputCase c;
    c.name = fields[0];
    c.exit_code = std::stoi(fields[1]);
    c.stream = "err";
    c.fragment = fields[2];
    if (c.fragment.rfind("out:", 0) == 0) {
      c.stream = "out";
      c.fragment = trim(c.fragment.substr(4));
    }
    c.args = fields[3];
    c.manifest_line = number;
    cases.push_back(c);
  }
  return cases;
}

// Deterministic generated inputs, written once per temporary folder (atomically, so that
// concurrent test processes do not see half a file).
void write_generated(const std::string& name, const std::function<std::string()>& make) {
  namespace fs = std::filesystem;
  const fs::path target = generated_dir() + name;
  if (fs::exists(target)) return;
  fs::create_directories(target.parent_path());
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    const std::string data = make();
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
  }
  fs::rename(tmp, target);
}

std::string repeat(const std::string& s, std::size_t n) {
  std::string r;
  r.reserve(s.size() * n);
  for (std::size_t i = 0; i < n; ++i) r += s;
  return r;
}

void generate_inputs() {
  constexpr std::size_t kTenMegabytes = 10u * 1024u * 1024u;
  constexpr std::size_t kOneMegabyte = 1024u * 1024u;
  constexpr std::size_t kDepth = 100000;
  write_generated("garbage_10mb.bin", [] {
    std::string s(kTenMegabytes, '\0');
    std::uint64_t x = 0x9e3779b97f4a7c15ull;  // xorshift64: the same bytes on every run
    for (char& c : s) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      c = static_cast<char>(x & 0xff);
    }
    return s;
  });
  write_generated("deep_parens.pddl", [] { return repeat("(", kDepth) + repeat(")", kDepth); });
  write_generated("deep_and_domain.pddl", [] {
    return "(define (domain d) (:predicates (p))\n  (:action a :parameters () :precondition " +
           repeat("(and ", kDepth) + "(p)" + repeat(")", kDepth) + " :effect (not (p))))\n";
  });
  write_generated("deep_array_scene.json", [] {
    return "{\"objects\": " + repeat("[", kDepth) + repeat("]", kDepth) + "}\n";
  });
  write_generated("deep_object_graph.json", [] {
    return "{\"objects\": [\"a\"], \"edges\": [], \"parameters\": " + repeat("{\"x\": ", kDepth) +
           "1" + repeat("}", kDepth) + "}\n";
  });
  write_generated("long_line_plan.txt",
                  [] { return "(lift " + repeat("sugar", kOneMegabyte / 5) + " table left)\n"; });
  write_generated("open_parens_plan.txt", [] { return repeat("(", kTenMegabytes); });
  write_generated("many_columns_trace.csv", [] { return "0" + repeat(", 1", kDepth) + "\n"; });
  write_generated("many_objects_problem.pddl", [] {
    std::string s = "(define (problem big) (:domain pile)\n  (:objects";
    for (int i = 0; i < 20000; ++i) s += " o" + std::to_string(i);
    return s +
           " - item left right - hand)\n  (:init (free left) (free right))\n  (:goal (away o0)))\n";
  });
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {
 protected:
  static void SetUpTestSuite() { generate_inputs(); }
};

TEST_P(BadInput, RejectedWithDiagnostic) {
  const BadInputCase& c = GetParam();
  SCOPED_TRACE("tests/bad_inputs/cases.txt:" + std::to_string(c.manifest_line) + ": " + c.name);
  const std::string base = ::testing::TempDir() + "pileplan_bad_input_" + c.name;
  const std::string cmd = "timeout -k 2 " + std::to_string(kTimeLimitSeconds) + " " +
                          pileplan_binary() + " " + expand(c.args) + " >" + base + ".out 2>" +
                          base + ".err";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string out = slurp(base + ".out"), err = slurp(base + ".err");
  ASSERT_FALSE(WIFSIGNALED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << err;
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  ASSERT_NE(code, 124) << "no answer within " << kTimeLimitSeconds << " s";
  ASSERT_LT(code, 128) << "ended by signal " << code - 128 << "\n" << err;
  EXPECT_LT(seconds, kTimeLimitSeconds);
  EXPECT_EQ(code, c.exit_code) << "stderr: " << err << "\nstdout: " << out.substr(0, 2000);
  const std::string& text = c.stream == "out" ? out : err;
  EXPECT_NE(text.find(expand(c.fragment)), std::string::npos)
      << "std" << c.stream << " lacks \"" << expand(c.fragment) << "\":\n"
      << text.substr(0, 2000);
  if (c.exit_code == 3) {
    EXPECT_NE(err.find("error"), std::string::npos) << err;
  }
}

std::vector<BadInputCase> cases_or_empty() {
  try {
    return load_cases();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return {};
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(cases_or_empty()),
                         [](const ::testing::TestParamInfo<BadInputCase>& info) {
                           return info.param.name;
                         });

TEST(BadInputCatalogue, ManifestIsComplete) {
  const auto cases = load_cases();
  EXPECT_GE(cases.size(), 40u);
  std::map<std::string, int> seen;
  for (const auto& c : cases) EXPECT_EQ(++seen[c.name], 1) << "duplicate case " << c.name;
  // Every committed input is used by some case.
  namespace fs = std::filesystem;
  for (const auto& entry : fs::recursive_directory_iterator(source_path("tests/bad_inputs"))) {
    if (!entry.is_regular_file()) continue;
    const std::string rel =
        fs::relative(entry.path(), source_path("tests/bad_inputs")).generic_string();
    if (rel.find('/') == std::string::npos) continue;  // cases.txt, the test, CMakeLists.txt
    bool used = false;
    for (const auto& c : cases) used = used || c.args.find("@" + rel) != std::string::npos;
    EXPECT_TRUE(used) << "tests/bad_inputs/" << rel << " is in no case";
  }
}

}  // namespace
}  // namespace pileplan::test
