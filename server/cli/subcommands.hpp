#pragma once
// The subcommands of bopbop, each a flag table and a function (one file each: solve_command.cpp,
// sweep_command.cpp, optimize_command.cpp, walk_command.cpp, figures_command.cpp,
// serve_command.cpp), and what they share.
#include "arguments.hpp"

#include "engine/offline_stage.hpp"

#include <fstream>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace bopbop::cli {

/// Exit statuses (docs/api.md, "The command line").
constexpr int kExitOk = 0;       // done
constexpr int kExitFailure = 1;  // the tools or the disk failed (`bopbop figures`: gnuplot missing, a file unwritable)
constexpr int kExitUsage = 2;    // bad arguments: a one-line reason naming the flag or field and its range
constexpr int kExitInfeasible = 3;  // the gait has no periodic solution, or its trunk leaves its joint limits
constexpr int kExitTipped = 4;      // `bopbop walk`: the robot tipped over

struct SubcommandEntry {
  Subcommand command;
  std::function<int(const Arguments&)> run;
};

/// Every subcommand, in the order --help lists them.
const std::vector<SubcommandEntry>& subcommands();
SubcommandEntry solve_subcommand();
SubcommandEntry sweep_subcommand();
SubcommandEntry optimize_subcommand();
SubcommandEntry walk_subcommand();
SubcommandEntry figures_subcommand();
SubcommandEntry serve_subcommand();
SubcommandEntry body_subcommand();

/// Flags more than one subcommand takes.
extern const Flag kModelsFlag, kBodyFlag, kUrdfFlag, kZmpFlag, kRateFlag, kOutFlag;
extern const std::string kPeriodHelp, kLengthHelp;  // "step period, seconds (0.5 to 1.2)", ...
/// "what (from to to)", from the engine's own range, so that --help never disagrees with it.
std::string ranged(const std::string& what, const Range& range);

/// The body of --body ("height=1.6,mass=60": body_from_json()'s fields), the reference body
/// without it; UsageError "--body: ..." for a list that is not KEY=NUMBER pairs or an unknown
/// field. Not validated: body_urdf() checks the ranges where the body is made.
BodyParameters body_flag(const Arguments& args);
/// The robot of the --models folder: its bopbop.urdf, the body --body makes, or the --urdf file
/// (one of the two at most), with the folder's human gait data. UsageError saying what is wrong.
Robot load_robot_flag(const Arguments& args);

/// The gait of --period, --length and --zmp: the paper's reference gait with the given fields
/// replaced (a flag that is a swept range is left to the caller). Not validated: solve_gait does
/// it, with the engine's messages. UsageError for a --zmp file that cannot be read or is not a
/// schedule.
GaitParameters gait_from_flags(const Arguments& args, bool period_is_range = false, bool length_is_range = false);

/// Standard output, or the --out file (UsageError when it cannot be written).
class Output {
 public:
  explicit Output(const Arguments& args);
  std::ostream& stream();

 private:
  std::ofstream file_;
};

}  // namespace bopbop::cli
