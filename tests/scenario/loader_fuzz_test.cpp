// A bounded, seeded mutation fuzzer over the scenario loader (libFuzzer's mutations, without
// clang): every shipped scenario is mutated byte- and token-wise thousands of times. Whatever the
// input, parseScenario returns (no exception, no crash) either a scenario or problems that each
// name a reason, and a scenario it accepts writes (toYaml) and reads back to the same scenario.
#include "flip/scenario/loader.hpp"

#include <gtest/gtest.h>

#include "flip_test/seeded_random.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace flip::scenario {
namespace {

std::vector<std::string> corpus() {
  std::vector<std::string> texts;
  for (const auto& entry : std::filesystem::directory_iterator(FLIP_SCENARIO_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    texts.push_back(text.str());
  }
  return texts;
}

// Tokens that reach deep branches: structure, numbers at the edges, names of every enum.
const std::vector<std::string> kTokens = {":",
                                          "- ",
                                          "[",
                                          "]",
                                          "{",
                                          "}",
                                          ", ",
                                          "\n  ",
                                          "\n",
                                          "&a ",
                                          "*a",
                                          "!!str ",
                                          "---\n",
                                          "-1",
                                          "0",
                                          "1e308",
                                          "1e-9",
                                          ".nan",
                                          ".inf",
                                          "99999999999999999999",
                                          "explicit",
                                          "rocket",
                                          "kill",
                                          "late_join",
                                          "crash",
                                          "wander",
                                          "0-9",
                                          "world",
                                          "recorder",
                                          "*",
                                          "octomap",
                                          "static",
                                          "null",
                                          "~",
                                          "\"",
                                          "'",
                                          "#",
                                          "until_s: ",
                                          "at_s: ",
                                          "groups: ",
                                          "points: ",
                                          "count: ",
                                          "faults:\n  - "};

std::string mutate(std::string text, const std::vector<std::string>& all, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const size_t at = text.empty() ? 0 : rng() % (text.size() + 1);
    switch (rng() % 7) {
      case 0:  // flip a bit
        if (!text.empty()) text[at % text.size()] ^= static_cast<char>(1 << (rng() % 8));
        break;
      case 1:  // erase a run
        if (!text.empty()) text.erase(at % text.size(), 1 + rng() % 16);
        break;
      case 2:  // insert a token
        text.insert(at, kTokens[rng() % kTokens.size()]);
        break;
      case 3: {  // duplicate a run
        if (text.empty()) break;
        const size_t from = rng() % text.size();
        text.insert(at, text.substr(from, 1 + rng() % 64));
        break;
      }
      case 4: {  // splice another file's tail
        const std::string& other = all[rng() % all.size()];
        if (!other.empty()) text = text.substr(0, at) + other.substr(rng() % other.size());
        break;
      }
      case 5:  // a random byte
        text.insert(at, 1, static_cast<char>(rng() % 256));
        break;
      default:  // truncate
        text.resize(at);
        break;
    }
  }
  return text;
}

enum class Verdict { kAccepted, kRejected, kBroken };

// The invariants every input must keep; kBroken (and a recorded failure) when one does not hold.
Verdict checkOne(const std::string& text) {
  ParseOutcome outcome;
  try {
    outcome = parseScenario(ParseInput{text, "fuzz.yaml", "/nonexistent", "fuzz", {}});
  } catch (const std::exception& e) {
    ADD_FAILURE() << "parseScenario threw " << e.what() << " on:\n" << text;
    return Verdict::kBroken;
  }
  if (outcome.scenario.has_value() == !outcome.problems.empty()) {
    ADD_FAILURE() << "a scenario and problems, or neither, for:\n" << text;
    return Verdict::kBroken;
  }
  for (const Problem& p : outcome.problems) {
    if (p.reason.empty()) {
      ADD_FAILURE() << "a problem without a reason (" << p.field << ") for:\n" << text;
      return Verdict::kBroken;
    }
  }
  if (!outcome.scenario) return Verdict::kRejected;
  const std::string written = toYaml(*outcome.scenario);
  const ParseOutcome again =
      parseScenario(ParseInput{written, "again.yaml", "/nonexistent", "fuzz", {}});
  if (!again.scenario || !(*again.scenario == *outcome.scenario)) {
    ADD_FAILURE() << "the written scenario does not read back the same; input:\n"
                  << text << "\nwritten:\n"
                  << written
                  << (again.problems.empty()
                          ? ""
                          : "\nfirst problem: " + again.problems.front().toString());
    return Verdict::kBroken;
  }
  return Verdict::kAccepted;
}

TEST(LoaderFuzzTest, MutatedScenariosNeverCrashAndAcceptedOnesRoundTrip) {
  const std::vector<std::string> all = corpus();
  ASSERT_FALSE(all.empty());
  std::mt19937_64 rng = flip_test::seededRng(20261216);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int inputs = 0;
  int accepted = 0;
  int failures = 0;
  // At most 20 000 inputs or 20 s, whichever comes first (a slow machine runs fewer).
  while (inputs < 20000 && std::chrono::steady_clock::now() < deadline && failures < 5) {
    std::string text = all[rng() % all.size()];
    const int rounds = 1 + static_cast<int>(rng() % 3);
    for (int r = 0; r < rounds; ++r) text = mutate(std::move(text), all, rng);
    const Verdict verdict = checkOne(text);
    failures += verdict == Verdict::kBroken ? 1 : 0;
    ++inputs;
    // Count what the loader accepted, to see the mutations are not all rejected at the first byte.
    accepted += verdict == Verdict::kAccepted ? 1 : 0;
  }
  EXPECT_GT(inputs, 500);  // inputs that trip yaml-cpp's endless allocation take ~4 s each
  EXPECT_GT(accepted, inputs / 50) << "mutations too destructive: the fuzzer tests only the parser";
  RecordProperty("inputs", inputs);
  RecordProperty("accepted", accepted);
  std::printf("loader fuzz: %d inputs, %d accepted\n", inputs, accepted);
}

}  // namespace
}  // namespace flip::scenario
