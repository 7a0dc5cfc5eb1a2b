// GET /api/figures: the paper's Figures 4 to 7, ready to draw.
#include "resources.hpp"

#include "study/figure_files.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

std::string paper_figures_body(const Robot& robot) {
  const study::FigureStudy figures = study::compute_figure_study(robot, study::paper_figure_settings());
  return study::figures_json(figures, study::read_claims(figures), robot.model).dump();
}

void get_figures(ApiContext& context, Call& call) {
  context.figures.respond(call.respond, call.request.if_none_match, call.request.line());
}

}  // namespace bopbop::api
