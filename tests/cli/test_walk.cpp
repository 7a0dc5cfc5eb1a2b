// `bopbop walk` as a user runs it: the binary through popen, its output parsed back.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Outcome {
  int status = -1;
  std::string out;  // standard output
};

// Runs `bopbop ARGS` with standard error sent to standard output when `merge`.
Outcome run(const std::string& args, bool merge = false) {
  const std::string command = std::string(BOPBOP_EXE) + " " + args + (merge ? " 2>&1" : " 2>/dev/null");
  Outcome r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[65536];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

TEST(Walk, CsvHasOneRowPerFrameOfTheStepsWalked) {
  const Outcome r = run("walk --steps 3 --format csv");
  ASSERT_EQ(r.status, 0);
  std::vector<std::string> lines = split(r.out, '\n'), rows;
  std::string header;
  for (const std::string& line : lines) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty())
      header = line;
    else
      rows.push_back(line);
  }
  const std::vector<std::string> columns = split(header, ',');
  // index to pen_z (15), q and power of the 8 joints (16), BopBop's 10 links' x y z qw qx qy qz (70).
  ASSERT_EQ(columns.size(), 15u + 16u + 10u * 7u);
  EXPECT_EQ(columns[1], "time");
  EXPECT_EQ(columns[15], "q:right_ankle_pitch");
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  // 3 steps of 0.75 s at 60 frames per second: the frames before t = 2.25 s, those of ticks 1 to
  // 134 (tick k at k / 60 s, the 135th at 2.25 s).
  EXPECT_EQ(rows.size(), 134u);
  // s: a frame is 16 or 17 motion cycles of 1 ms (1000 / 60 Hz = 16.7), so never 17.5 ms apart.
  constexpr double kLongestFrameInterval = 0.0175;
  double previous_time = 0.0;
  long last_step = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::vector<std::string> v = split(rows[k], ',');
    ASSERT_EQ(v.size(), columns.size()) << "row " << k;
    EXPECT_EQ(std::stol(v[0]), static_cast<long>(k));
    const double t = std::stod(v[1]);
    EXPECT_GT(t, previous_time);
    EXPECT_LT(t - previous_time, kLongestFrameInterval);
    previous_time = t;
    const long step = std::stol(v[2]);
    EXPECT_TRUE(step == last_step || step == last_step + 1);
    last_step = step;
    EXPECT_EQ(v[3], step % 2 ? "left" : "right");
    EXPECT_EQ(v[4], "false");
    for (const std::string& x : v) EXPECT_NE(x, "nan");
  }
  EXPECT_EQ(last_step, 2);
  // The pelvis advances L per step of T (0.204 m in 0.75 s, the reference gait's); the feet stand
  // the hip width apart (0.1 m, 0.1 H of the 1 m body), the right one at the origin.
  constexpr double kStepLength = 0.204, kStepPeriod = 0.75, kHipWidth = 0.1;  // m, s, m
  const std::vector<std::string> first = split(rows.front(), ','), last = split(rows.back(), ',');
  const double seconds = std::stod(last[1]) - std::stod(first[1]);
  EXPECT_NEAR(std::stod(last[column("pelvis:x")]) - std::stod(first[column("pelvis:x")]),
              kStepLength / kStepPeriod * seconds, 0.02);
  EXPECT_NEAR(std::stod(first[column("left_foot:y")]) - std::stod(first[column("right_foot:y")]), kHipWidth, 1e-6);
  EXPECT_LT(std::abs(std::stod(first[column("right_foot:y")])), 0.5 * kHipWidth);  // the right foot, not the left
}

TEST(Walk, JsonIsTheWebSocketsHelloThenStateFrames) {
  const Outcome r = run("walk --steps 1 --format json --rate-display 30 --period 0.8 --length 0.18");
  ASSERT_EQ(r.status, 0);
  const std::vector<std::string> lines = split(r.out, '\n');
  ASSERT_GE(lines.size(), 2u);
  const nlohmann::json hello = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(hello.at("type"), "hello");
  std::size_t states = 0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    const nlohmann::json f = nlohmann::json::parse(lines[k]);
    EXPECT_EQ(f.at("type"), "state");
    EXPECT_EQ(f.at("index").get<long>(), static_cast<long>(states));
    EXPECT_TRUE(f.at("links").contains("trunk"));
    EXPECT_EQ(f.at("q").size(), 8u);  // the actuated joints
    ++states;
  }
  EXPECT_EQ(states, 23u);  // one 0.8 s step at 30 frames per second: ticks 1 to 23 of k / 30 s, t < 0.8 s
}

TEST(Walk, HelpListsEveryFlagWithUnitsAndDefaults) {
  const Outcome r = run("walk --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag :
       {"--steps N", "--format csv|json", "--period S", "--length M", "--zmp FILE.json", "--rate-display HZ",
        "--rate-motion HZ", "--rate-world HZ", "--out FILE", "--record FILE.mcap", "--models DIR"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(r.out.find("(default: 1000)"), std::string::npos);
  EXPECT_NE(r.out.find("seconds"), std::string::npos);
}

TEST(Walk, BadArgumentsExitTwoWithOneLine) {
  for (const char* args : {"walk --steps 0", "walk --steps 2.5", "walk --format xml", "walk --rate-motion 50",
                           "walk --period 3", "walk --colour red", "walk --out /nonexistent/dir/file.csv",
                           "walk --record walk.csv", "walk --record /nonexistent/dir/walk.mcap"}) {
    const Outcome r = run(args, true);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("bopbop walk: ", 0), 0u) << r.out;
  }
}
