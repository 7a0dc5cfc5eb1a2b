#include "figure_files.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace bopbop::study {

namespace {

// ---- One description of a figure: its table, and what is drawn from which columns ---------------

struct Column {
  std::string name, unit, meaning;
};

struct Table {
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;
  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i].name == name) return i;
    throw std::logic_error("no column " + name);
  }
};

// A line drawn from two columns, over the rows whose `filter` column equals `filter_value` (every
// row when `filter` is empty): one pen path of a table that holds several.
struct Series {
  std::string label, x, y;
  std::string filter;
  double filter_value = 0;
  double y_scale = 1;  // shown unit over the SI one (degrees from radians)
  bool y2 = false;     // on the right-hand axis
  bool dashed = false;
  bool points = false;  // mark the grid points: the curves of a sweep
};

// A dashed reference line: vertical at x = value, or horizontal at value on the y2 axis.
struct Marker {
  enum Axis { x, y2 } axis;
  double value;
  std::string label;
};

struct Panel {
  std::string title, x_label, y_label, y2_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  double y2_max = NAN;  // NaN: autoscale (from 0 when set, so that a far reference stays in view)
};

struct Figure {
  int number = 0;
  std::string title, caption;  // ours, and the paper's
  Table table;
  std::vector<Panel> panels;
  int height = 600;  // px of the PNG (900 wide); the SVG has the same size
  std::string name(const std::string& extension) const { return "figure_" + std::to_string(number) + "." + extension; }
};

constexpr double kDegrees = 180.0 / M_PI;

// ---- The four figures ---------------------------------------------------------------------------

Table pen_table(const std::vector<PenPath>& paths) {
  Table t{{{"step_period", "s", "step period T"},
           {"step_length", "m", "step length L"},
           {"phase", "1",
            "step (0 or 1) plus t/T: the second step is the first mirrored onto the left foot, advanced by L"},
           {"x", "m", "pen forward, from the first support foot's sole centre"},
           {"y", "m", "pen lateral, from the walking line midway between the feet, + to the robot's left"},
           {"x_from_advance", "m",
            "x less the uniform progression L * phase, about its mean: the trunk's fore-aft motion"}},
          {}};
  for (const PenPath& path : paths)
    for (const PenPoint& p : path.points)
      t.rows.push_back({path.gait.step_period, path.gait.step_length, p.phase, p.x, p.y, p.x_from_advance});
  return t;
}

Table sweep_table(const Sweep& sweep) {
  Table t{{{"step_period", "s", "step period T"},
           {"step_length", "m", "step length L"},
           {"mean_power", "W", "mean required power: sum of |P_i qd_i| over the 8 actuated joints, mean over the step"},
           {"energy_per_metre", "J/m", "required energy per step over the step length"},
           {"energy_per_step", "J", "required power integrated over the step"},
           {"waist_energy_per_metre", "J/m", "the part of energy_per_metre the two waist joints spend (balance)"},
           {"trunk_inclination_mean", "rad", "mean angle between the trunk axis and the vertical"},
           {"trunk_pitch_mean", "rad", "mean sagittal trunk pitch, + forward"},
           {"trunk_roll_max", "rad", "largest lateral trunk lean"},
           {"pen_lateral_excursion", "m", "range of the pen's lateral position over a step"},
           {"pen_forward_excursion", "m", "range of the pen's forward position less the uniform progression"}},
          {}};
  for (const StudyPoint& p : sweep.points) {
    const Summary& s = p.summary;
    t.rows.push_back({p.gait.step_period, p.gait.step_length, s.mean_power, s.energy_per_metre, s.energy_per_step,
                      p.waist_energy_per_metre, s.trunk_inclination_mean, s.trunk_pitch_mean, s.trunk_roll_max,
                      s.pen_lateral_excursion, s.pen_forward_excursion});
  }
  return t;
}

std::string decimals(double v, int n) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(n);
  out << v;
  return out.str();
}

// One series per pen path, told apart by the swept parameter.
std::vector<Series> pen_series(const std::vector<PenPath>& paths, bool by_period, const std::string& x,
                               const std::string& y) {
  std::vector<Series> list;
  for (const PenPath& path : paths) {
    Series s;
    s.label = by_period ? "T = " + decimals(path.gait.step_period, 2) + " s"
                        : "L = " + decimals(path.gait.step_length, 3) + " m";
    s.x = x;
    s.y = y;
    s.filter = by_period ? "step_period" : "step_length";
    s.filter_value = by_period ? path.gait.step_period : path.gait.step_length;
    list.push_back(s);
  }
  return list;
}

const char* kPlaneX = "forward x (m), from the first support foot";
const char* kPlaneY = "lateral y (m), from the walking line, + left";

Figure figure_4(const FigureStudy& study) {
  Figure f;
  f.number = 4;
  f.title = "Pires & Lima, Figure 4, by BopBop: top of the trunk for different step periods, L = 0.204 m";
  f.caption = "Position of the top of the trunk for different step periods, given a step length of 0.204 m.";
  f.table = pen_table(study.by_period.paths);
  f.panels = {{"pen path on the horizontal plane, two steps (right foot, then left)",
               kPlaneX,
               kPlaneY,
               "",
               pen_series(study.by_period.paths, true, "x", "y"),
               {},
               NAN}};
  return f;
}

Figure figure_5(const FigureStudy& study) {
  Figure f;
  f.number = 5;
  f.title = "Pires & Lima, Figure 5, by BopBop: power and energy against step period, L = 0.204 m";
  f.caption = "Power/energy vs step period, for a step length of 0.204 m.";
  f.table = sweep_table(study.by_period);
  Panel p{"", "step period T (s)", "mean required power (W)", "energy per metre (J/m)", {}, {}, NAN};
  p.series = {{"mean required power (W, left axis)", "step_period", "mean_power", "", 0, 1, false, false, true},
              {"energy per metre (J/m, right axis)", "step_period", "energy_per_metre", "", 0, 1, true, false, true},
              {"of which the waist joints, balance (J/m, right axis)", "step_period", "waist_energy_per_metre", "", 0,
               1, true, true, true}};
  p.markers = {{Marker::x, GaitParameters{}.step_period, "reference gait, T = 0.75 s"}};
  f.panels = {p};
  return f;
}

Figure figure_6(const FigureStudy& study) {
  Figure f;
  f.number = 6;
  f.title = "Pires & Lima, Figure 6, by BopBop: top of the trunk for different step lengths, T = 0.75 s";
  f.caption = "Position of the top of the trunk for different step lengths, given a step period of 0.75 s.";
  f.table = pen_table(study.by_length.paths);
  f.height = 900;
  f.panels = {{"pen path on the horizontal plane, two steps (right foot, then left)",
               kPlaneX,
               kPlaneY,
               "",
               pen_series(study.by_length.paths, false, "x", "y"),
               {},
               NAN},
              {"fore-aft trunk motion: pen x less the uniform progression L * phase, about its mean",
               "phase over the two steps (step + t/T)",
               "x less L * phase, less its mean (m)",
               "",
               pen_series(study.by_length.paths, false, "phase", "x_from_advance"),
               {},
               NAN}};
  return f;
}

Figure figure_7(const FigureStudy& study) {
  Figure f;
  f.number = 7;
  f.title = "Pires & Lima, Figure 7, by BopBop: power and trunk inclination against step length, T = 0.75 s";
  f.caption = "Power/energy vs step length, for a step period of 0.75 s.";
  f.table = sweep_table(study.by_length);
  Panel p{"", "step length L (m)", "mean required power (W)", "trunk angle (deg)", {}, {}, 50.0};
  p.series = {{"mean required power (W, left axis)", "step_length", "mean_power", "", 0, 1, false, false, true},
              {"mean trunk inclination from vertical (deg, right axis)", "step_length", "trunk_inclination_mean", "", 0,
               kDegrees, true, false, true},
              {"mean sagittal trunk pitch (deg, right axis)", "step_length", "trunk_pitch_mean", "", 0, kDegrees, true,
               true, true}};
  p.markers = {{Marker::x, GaitParameters{}.step_length, "reference gait, L = 0.204 m"},
               {Marker::x, kPaperTurnoverLength, "paper: power turns over past 0.270 m"},
               {Marker::y2, kPaperTurnoverInclination * kDegrees, "paper: mean trunk inclination 45 deg there"}};
  f.panels = {p};
  return f;
}

// ---- CSV ----------------------------------------------------------------------------------------

// 10 significant digits, far below the solver's tolerances. The scripts' filter values are
// written the same way as the CSV's, so gnuplot reads both as the same double.
std::string number_text(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

std::string csv_quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';  // CSV doubles a quote inside a quoted field
    q += c;
  }
  return q + "\"";
}

std::ofstream open_file(const std::string& dir, const std::string& name) {
  std::ofstream out(dir + "/" + name);
  if (!out) throw std::runtime_error("cannot write " + dir + "/" + name);
  return out;
}

void write_csv(const Figure& f, const std::string& dir) {
  std::ofstream out = open_file(dir, f.name("csv"));
  out << "# " << f.title << "\n# The paper's caption: " << f.caption << "\n# Written by bopbop figures. Columns:\n";
  for (const Column& c : f.table.columns) out << "#   " << c.name << " (" << c.unit << "): " << c.meaning << "\n";
  for (std::size_t i = 0; i < f.table.columns.size(); ++i) out << (i ? "," : "") << f.table.columns[i].name;
  out << "\n";
  for (const std::vector<double>& row : f.table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << number_text(row[i]);
    out << "\n";
  }
}

void write_claims_csv(const std::vector<Claim>& claims, const std::string& dir) {
  std::ofstream out = open_file(dir, "claims.csv");
  out << "# The claims of the paper's section 4 and what BopBop gives; written by bopbop figures\n";
  out << "figure,verdict,paper,bopbop\n";
  for (const Claim& c : claims)
    out << c.figure << "," << verdict_name(c.verdict) << "," << csv_quoted(c.paper) << "," << csv_quoted(c.bopbop)
        << "\n";
}

void write_zmp_csv(const ZmpSchedule& schedule, const std::string& dir) {
  std::ofstream out = open_file(dir, "zmp_schedule.csv");
  out << "# The paper's ZMP table (section 4), used by every gait of the figures: until phase `until`\n"
         "# the ZMP sits at (x, y) in the support-foot frame, y towards the swing foot; written by bopbop figures\n";
  out << "until,x,y\n";
  for (const ZmpSegment& s : schedule)
    out << number_text(s.until) << "," << number_text(s.x) << "," << number_text(s.y) << "\n";
}

// ---- gnuplot ------------------------------------------------------------------------------------

std::string gnuplot_quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// `plot` terms read the columns by number: 1-based, as gnuplot counts.
std::string column_of(const Table& t, const std::string& name) {
  return "column(" + std::to_string(t.index(name) + 1) + ")";
}

std::string plot_term(const Figure& f, const Series& s) {
  std::string y = column_of(f.table, s.y);
  if (s.y_scale != 1) y += " * " + number_text(s.y_scale);
  if (!s.filter.empty()) y = column_of(f.table, s.filter) + " == " + number_text(s.filter_value) + " ? " + y + " : NaN";
  return gnuplot_quoted(f.name("csv")) + " using (" + column_of(f.table, s.x) + "):(" + y + ")" +
         (s.y2 ? " axes x1y2" : "") + (s.points ? " with linespoints pt 7 ps 0.5" : " with lines") + " lw 2" +
         (s.dashed ? " dt 2" : "") + " title " + gnuplot_quoted(s.label);
}

// The middle of the x data: labels of markers past it read leftwards, so that they stay in the plot.
double x_middle(const Figure& f, const Panel& p) {
  const std::size_t x = f.table.index(p.series.front().x);
  double lo = INFINITY, hi = -INFINITY;
  for (const std::vector<double>& row : f.table.rows) {
    lo = std::min(lo, row[x]);
    hi = std::max(hi, row[x]);
  }
  return 0.5 * (lo + hi);
}

void panel_commands(const Figure& f, const Panel& p, std::ostream& out) {
  const bool y2 = !p.y2_label.empty();
  out << "  unset arrow; unset label; unset y2tics; unset y2label; set ytics mirror; set autoscale y2\n";
  out << "  set title " << gnuplot_quoted(p.title) << "\n";
  out << "  set xlabel " << gnuplot_quoted(p.x_label) << "; set ylabel " << gnuplot_quoted(p.y_label) << "\n";
  if (y2) {
    out << "  set y2label " << gnuplot_quoted(p.y2_label) << "; set y2tics; set ytics nomirror\n";
    out << "  set y2range [0:" << (std::isnan(p.y2_max) ? std::string("*") : number_text(p.y2_max)) << "]\n";
  }
  for (std::size_t i = 0; i < p.markers.size(); ++i) {
    const Marker& m = p.markers[i];
    const std::string v = number_text(m.value);
    if (m.axis == Marker::x) {  // labels stacked at the top, clear of each other
      out << "  set arrow from first " << v << ", graph 0 to first " << v
          << ", graph 1 nohead dt 3 lc rgb \"gray40\"\n";
      out << "  set label " << gnuplot_quoted(m.label) << " at first " << v << ", graph "
          << number_text(0.96 - 0.06 * static_cast<double>(i))
          << (m.value > x_middle(f, p) ? " right offset -0.5, 0" : " left offset 0.5, 0")
          << " boxed textcolor rgb \"gray30\"\n";
    } else {
      out << "  set arrow from graph 0, second " << v << " to graph 1, second " << v
          << " nohead dt 3 lc rgb \"gray40\"\n";
      out << "  set label " << gnuplot_quoted(m.label) << " at graph 0.02, second " << v
          << " offset 0, 0.7 boxed textcolor rgb \"gray30\"\n";
    }
  }
  out << "  plot ";
  for (std::size_t i = 0; i < p.series.size(); ++i) out << (i ? ", \\\n       " : "") << plot_term(f, p.series[i]);
  out << "\n";
}

// The script draws from the CSV beside it: `gnuplot figure_N.gp` in the folder redraws both images.
void write_script(const Figure& f, const std::string& dir) {
  std::ofstream out = open_file(dir, f.name("gp"));
  out << "# " << f.title << "\n# Written by bopbop figures; redraw " << f.name("png") << " and " << f.name("svg")
      << " from " << f.name("csv") << " with `gnuplot " << f.name("gp") << "` in this folder.\n";
  out << "set encoding utf8\nset datafile separator comma\nset datafile columnheaders\n";
  out << "set grid\nset key outside top center horizontal maxcols 3 noenhanced\nset style textbox opaque noborder\n";
  out << "do for [format in \"png svg\"] {\n";
  out << "  if (format eq \"png\") {\n    set terminal pngcairo size 900," << f.height
      << " font \"DejaVu Sans,10\" noenhanced\n  } else {\n    set terminal svg size 900," << f.height
      << " font \"DejaVu Sans,10\" noenhanced background rgb \"white\"\n  }\n";
  out << "  set output \"figure_" << f.number << ".\" . format\n";
  out << "  set multiplot layout " << f.panels.size() << ",1 title " << gnuplot_quoted(f.title) << "\n";
  for (const Panel& p : f.panels) panel_commands(f, p, out);
  out << "  unset multiplot\n  set output\n}\n";
}

// ---- JSON for the web ---------------------------------------------------------------------------

nlohmann::json series_json(const Figure& f, const Series& s) {
  const std::size_t x = f.table.index(s.x), y = f.table.index(s.y);
  nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
  for (const std::vector<double>& row : f.table.rows) {
    if (!s.filter.empty() && row[f.table.index(s.filter)] != s.filter_value) continue;
    xs.push_back(row[x]);
    ys.push_back(row[y] * s.y_scale);
  }
  return {{"label", s.label}, {"axis", s.y2 ? "y2" : "y"}, {"dashed", s.dashed}, {"points", s.points}, {"x", xs},
          {"y", ys}};
}

nlohmann::json figure_json(const Figure& f) {
  nlohmann::json panels = nlohmann::json::array(), columns = nlohmann::json::array();
  for (const Column& c : f.table.columns)
    columns.push_back({{"name", c.name}, {"unit", c.unit}, {"meaning", c.meaning}});
  for (const Panel& p : f.panels) {
    nlohmann::json series = nlohmann::json::array(), markers = nlohmann::json::array();
    for (const Series& s : p.series) series.push_back(series_json(f, s));
    for (const Marker& m : p.markers)
      markers.push_back({{"axis", m.axis == Marker::x ? "x" : "y2"}, {"value", m.value}, {"label", m.label}});
    nlohmann::json panel = {
        {"title", p.title}, {"x_label", p.x_label}, {"y_label", p.y_label}, {"series", series}, {"markers", markers}};
    if (!p.y2_label.empty()) panel["y2_label"] = p.y2_label;
    if (!std::isnan(p.y2_max)) panel["y2_range"] = {0.0, p.y2_max};
    panels.push_back(panel);
  }
  return {{"id", "figure_" + std::to_string(f.number)},
          {"number", f.number},
          {"title", f.title},
          {"paper_caption", f.caption},
          {"csv", f.name("csv")},
          {"png", f.name("png")},
          {"svg", f.name("svg")},
          {"script", f.name("gp")},
          {"columns", columns},
          {"panels", panels}};
}

nlohmann::json document(const std::vector<Figure>& figures, const std::vector<Claim>& claims, const FigureStudy& study,
                        const Model& model) {
  nlohmann::json list = nlohmann::json::array(), claim_list = nlohmann::json::array(), failed = nlohmann::json::array();
  for (const Figure& f : figures) list.push_back(figure_json(f));
  for (const Claim& c : claims)
    claim_list.push_back(
        {{"figure", c.figure}, {"verdict", verdict_name(c.verdict)}, {"paper", c.paper}, {"bopbop", c.bopbop}});
  for (const SweepResult& r : study.infeasible)
    failed.push_back(
        {{"gait", gait_to_json(r.gait)}, {"error", {{"code", r.error_code}, {"message", r.error_message}}}});
  return {{"source", "G. Pires and P. Lima, 3D Graphical Simulation of Biped Dynamic Locomotion, section 4"},
          {"robot", model.description},
          {"reference_gait", gait_to_json(GaitParameters{})},
          {"figures", list},
          {"claims", claim_list},
          {"infeasible", failed}};
}

std::vector<Figure> paper_figures(const FigureStudy& study) {
  return {figure_4(study), figure_5(study), figure_6(study), figure_7(study)};
}

// ---- Running gnuplot ----------------------------------------------------------------------------

struct Running {
  pid_t pid;
  std::string script;
};

Running start_gnuplot(const std::string& dir, const std::string& script) {
  // The scripts name their files relative to the folder: gnuplot changes into it, then loads the script.
  std::string cd = "cd '";
  for (char c : dir) {
    if (c == '\'') cd += '\'';  // gnuplot doubles a quote inside a single-quoted string
    cd += c;
  }
  cd += "'";
  std::string program = "gnuplot", e = "-e", file = script;
  char* argv[] = {program.data(), e.data(), cd.data(), file.data(), nullptr};
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ);
  if (error == ENOENT)
    throw std::runtime_error("gnuplot is not installed (Debian: gnuplot-nox; scripts/setup installs it)");
  if (error != 0) throw std::runtime_error("cannot start gnuplot: " + std::string(std::strerror(error)));
  return {pid, script};
}

void finish(const Running& r) {
  int status = 0;
  while (waitpid(r.pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("cannot wait for gnuplot: " + std::string(std::strerror(errno)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed on " + r.script + " (its messages are above)");
}

}  // namespace

nlohmann::json figures_json(const FigureStudy& study, const std::vector<Claim>& claims, const Model& model) {
  return document(paper_figures(study), claims, study, model);
}

FigureFiles write_figure_files(const FigureStudy& study, const std::vector<Claim>& claims, const Model& model,
                               const std::string& dir) {
  const std::vector<Figure> figures = paper_figures(study);
  FigureFiles files;
  for (const Figure& f : figures) {
    write_csv(f, dir);
    write_script(f, dir);
    files.data.push_back(f.name("csv"));
    files.scripts.push_back(f.name("gp"));
  }
  write_claims_csv(claims, dir);
  write_zmp_csv(GaitParameters{}.zmp_schedule, dir);
  open_file(dir, "figures.json") << document(figures, claims, study, model).dump(1) << "\n";
  files.data.insert(files.data.end(), {"claims.csv", "zmp_schedule.csv", "figures.json"});
  return files;
}

std::vector<std::string> draw_figures(const std::string& dir, const std::vector<std::string>& scripts, int jobs) {
  const std::size_t limit =
      jobs > 0 ? static_cast<std::size_t>(jobs) : std::max(1u, std::thread::hardware_concurrency());
  std::deque<Running> running;
  std::vector<std::string> images;
  try {
    for (const std::string& script : scripts) {
      if (running.size() == limit) {
        finish(running.front());
        running.pop_front();
      }
      running.push_back(start_gnuplot(dir, script));
      const std::string stem = script.substr(0, script.rfind('.'));
      images.insert(images.end(), {stem + ".png", stem + ".svg"});
    }
    for (; !running.empty(); running.pop_front()) finish(running.front());
  } catch (...) {
    for (const Running& r : running) waitpid(r.pid, nullptr, 0);  // no zombies left behind
    throw;
  }
  return images;
}

}  // namespace bopbop::study
