// `bopbop body`: the URDF of a body of Winter's proportions (engine/body.hpp), the one the other
// subcommands' --body walks. With no --body it is models/bopbop.urdf, byte for byte (a test
// checks).
#include "subcommands.hpp"

namespace bopbop::cli {

namespace {

int run_body(const Arguments& args) {
  const BodyParameters body = body_flag(args);
  const std::string table = args.text("models") + "/" + kAnthropometryFile;
  std::string urdf;
  try {
    urdf = body_urdf(body, load_anthropometry(table));
  } catch (const ParameterError& e) {
    throw UsageError("--body: " + std::string(e.what()));
  } catch (const ModelError& e) {
    throw UsageError(e.what());
  }
  Output output(args);
  output.stream() << urdf;
  return kExitOk;
}

}  // namespace

SubcommandEntry body_subcommand() {
  return {{"body",
           "Write the URDF of a body of Winter's proportions: the reference body (models/bopbop.urdf), or the "
           "one --body sets.",
           {kBodyFlag, kOutFlag, kModelsFlag}},
          run_body};
}

}  // namespace bopbop::cli
