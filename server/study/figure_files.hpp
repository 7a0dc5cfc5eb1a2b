#pragma once
// The files of `bopbop figures`. For each of the paper's Figures 4 to 7: its data (figure_N.csv)
// and a gnuplot script (figure_N.gp) that draws it from that CSV as figure_N.png and
// figure_N.svg. Besides them: claims.csv (what each claim of section 4 comes to), zmp_schedule.csv
// (the paper's table every gait used) and figures.json, every figure's series ready to draw, the
// claims and the table, for the web analysis view. One description of each figure feeds its
// CSV, its script and its JSON, so the three cannot disagree.
#include "figures.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace bopbop::study {

struct FigureFiles {
  std::vector<std::string> data;     // file names in the folder: CSV and JSON
  std::vector<std::string> scripts;  // figure_N.gp
};

/// Writes the data files and the scripts into the existing folder `dir`; std::runtime_error when
/// a file cannot be written.
FigureFiles write_figure_files(const FigureStudy& study, const std::vector<Claim>& claims, const Model& model,
                               const std::string& dir);

/// The content of figures.json: every figure's panels and series ready to draw (values in the
/// units their labels name), the claims, the reference gait with its ZMP table, and the grid
/// points without a gait. What GET /api/figures returns (routes.cpp), for the web analysis view.
nlohmann::json figures_json(const FigureStudy& study, const std::vector<Claim>& claims, const Model& model);

/// Runs gnuplot on each script inside `dir`, at most `jobs` at once (0: every core), and returns
/// the images written. std::runtime_error when gnuplot is missing or a script fails.
std::vector<std::string> draw_figures(const std::string& dir, const std::vector<std::string>& scripts, int jobs);

}  // namespace bopbop::study
