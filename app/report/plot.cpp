#include "app/report/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "app/sim/run.hpp"

extern char** environ;

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

// One run's time series: where it is, what it is called, and which columns it has.
struct Series {
  std::string label;  // the mode, or the folder's name
  fs::path csv;
  std::map<std::string, int> columns;  // name -> 1-based gnuplot column
  std::vector<bool> finite;            // per column (0-based): some row holds a finite number
  bool has_clearance = false;          // some row has a finite clearance
  bool has_avoidance = false;          // some row has an active avoidance pair
};

Series read_series(const std::string& label, const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw PlotError(csv.string() + ": cannot be read");
  Series series{label, fs::absolute(csv), {}, {}, false, false};
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,", 0) != 0) {
    throw PlotError(csv.string() + ": not an nsq time series (expected a header starting 't,')");
  }
  std::stringstream header(line);
  std::string name;
  for (int index = 1; std::getline(header, name, ','); ++index)
    series.columns[name] = index;
  series.finite.assign(series.columns.size(), false);
  const int clearance = series.columns.count("clearance") ? series.columns["clearance"] - 1 : -1;
  const int active = series.columns.count("active_pairs") ? series.columns["active_pairs"] - 1 : -1;
  long rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string field;
    for (int index = 0; std::getline(fields, field, ','); ++index) {
      const double value = std::strtod(field.c_str(), nullptr);
      if (index < static_cast<int>(series.finite.size()) && std::isfinite(value))
        series.finite[index] = true;
      if (index == clearance && std::isfinite(value)) series.has_clearance = true;
      if (index == active && std::strtod(field.c_str(), nullptr) > 0) series.has_avoidance = true;
    }
  }
  if (rows == 0) throw PlotError(csv.string() + ": the time series has no rows");
  return series;
}

// The run folder itself, or its mode subfolders in the tool's mode order, then by name.
std::vector<Series> find_series(const fs::path& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw PlotError(dir.string() + ": no such folder");
  if (fs::is_regular_file(dir / "timeseries.csv", error)) {
    return {read_series(fs::absolute(dir).filename().string(), dir / "timeseries.csv")};
  }
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_directory() && fs::is_regular_file(entry.path() / "timeseries.csv", error))
      names.push_back(entry.path().filename().string());
  }
  if (names.empty()) {
    throw PlotError(dir.string() +
                    ": no timeseries.csv in it or in its subfolders (expected the output "
                    "folder of nsq run or nsq compare)");
  }
  const std::vector<std::string> order = {"none", "unprojected", "projected", "full"};
  const auto rank = [&](const std::string& name) {
    return std::find(order.begin(), order.end(), name) - order.begin();
  };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a < b;
  });
  std::vector<Series> series;
  for (const std::string& name : names)
    series.push_back(read_series(name, dir / name / "timeseries.csv"));
  return series;
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

// A curve: a gnuplot `using` expression over named columns ($name is replaced by the column)
// and its title suffix.
struct Curve {
  std::string expression;
  std::string title;
};

// Replaces each $name in `expression` by $N for the series' column N; empty if a column is
// missing or holds no finite number (gnuplot refuses a plot without a valid point).
std::string resolve(const std::string& expression, const Series& series) {
  std::string out;
  for (size_t i = 0; i < expression.size();) {
    if (expression[i] != '$') {
      out += expression[i++];
      continue;
    }
    size_t end = i + 1;
    while (end < expression.size() &&
           (std::isalnum(static_cast<unsigned char>(expression[end])) || expression[end] == '_'))
      ++end;
    const std::string name = expression.substr(i + 1, end - i - 1);
    const auto found = series.columns.find(name);
    if (found == series.columns.end() || !series.finite[found->second - 1]) return "";
    out += "$" + std::to_string(found->second);
    i = end;
  }
  return out;
}

class Script {
 public:
  Script(const std::vector<Series>& series, const PlotOptions& options, const fs::path& out)
      : series_(series), format_(options.format), out_(out) {
    text_ << "# Generated by nsq plot; run with gnuplot.\n"
          << "set datafile separator ','\n"
          << "set datafile missing 'nan'\n";
    if (format_ == "svg") {
      text_ << "set terminal svg size 900,560 dynamic enhanced font 'sans,12' background "
               "'white'\n";
    } else {
      text_ << "set terminal pngcairo size 900,560 enhanced font 'sans,10'\n";
    }
    text_ << "set grid\nset key outside right top box\nset xlabel 'time t [s]'\n";
  }

  // One figure with one panel per entry of `panels` (title, y label, curves).
  struct Panel {
    std::string ylabel;
    std::vector<Curve> curves;
    bool reference_once = false;  // the first curve is drawn once (from the first run), dashed
  };

  // Draws the figure unless no panel has a curve to draw (then no file is made).
  void figure(const std::string& name, const std::string& title, const std::vector<Panel>& panels) {
    std::vector<std::pair<std::string, std::vector<std::string>>> drawn;  // y label, curves
    for (const Panel& panel : panels) {
      std::vector<std::string> plots = curves(panel);
      if (!plots.empty()) drawn.emplace_back(panel.ylabel, std::move(plots));
    }
    if (drawn.empty()) return;
    const fs::path file = out_ / (name + "." + format_);
    text_ << "\nset output " << quoted(file.string()) << "\n";
    if (drawn.size() > 1) {
      text_ << "set multiplot layout " << drawn.size() << ",1 title " << quoted(title) << "\n";
    } else {
      text_ << "set title " << quoted(title) << "\n";
    }
    for (const auto& [ylabel, plots] : drawn) {
      text_ << "set ylabel " << quoted(ylabel) << "\n";
      text_ << "plot ";
      for (size_t i = 0; i < plots.size(); ++i)
        text_ << (i ? ", \\\n     " : "") << plots[i];
      text_ << "\n";
    }
    if (drawn.size() > 1) text_ << "unset multiplot\n";
    text_ << "unset title\nunset output\n";
    files_.push_back(file);
  }

  std::string text() const { return text_.str(); }
  const std::vector<fs::path>& files() const { return files_; }

 private:
  // The panel's plot clauses, one per run and curve that has data.
  std::vector<std::string> curves(const Panel& panel) const {
    std::vector<std::string> plots;
    for (size_t s = 0; s < series_.size(); ++s) {
      for (size_t c = 0; c < panel.curves.size(); ++c) {
        const bool reference = panel.reference_once && c == 0;
        if (reference && s > 0) continue;
        const std::string expression = resolve(panel.curves[c].expression, series_[s]);
        if (expression.empty()) continue;
        std::string title = panel.curves[c].title;
        if (!reference) {
          title = series_.size() > 1 || title.empty()
                      ? series_[s].label + (title.empty() ? "" : " " + title)
                      : title;
        }
        // Colour by run; within a run, by curve (a line style per curve and dash per run).
        std::ostringstream plot;
        plot << quoted(series_[s].csv.string()) << " skip 1 using " << expression << " with lines";
        if (reference) {
          plot << " lw 2 dt 2 lc rgb 'black'";
        } else {
          const size_t curve = panel.reference_once ? c - 1 : c;
          const size_t colour =
              panel.curves.size() - (panel.reference_once ? 1 : 0) > 1 ? curve : s;
          plot << " lw 2 lc " << colour + 1 << " dt " << (panel.curves.size() > 1 ? s + 1 : 1);
        }
        plot << " title " << quoted(title);
        plots.push_back(plot.str());
      }
    }
    return plots;
  }

  const std::vector<Series>& series_;
  std::string format_;
  fs::path out_;
  std::ostringstream text_;
  std::vector<fs::path> files_;
};

}  // namespace

void run_gnuplot(const std::string& gnuplot, const fs::path& script) {
  const std::string script_path = script.string();
  char* argv[] = {const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script_path.c_str()),
                  nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, gnuplot.c_str(), nullptr, nullptr, argv, environ);
  if (spawned != 0) {
    throw PlotError("cannot run '" + gnuplot + "': " + std::strerror(spawned) +
                    " (install gnuplot, Debian package gnuplot-nox: make deps)");
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) throw PlotError("waiting for gnuplot failed");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    throw PlotError("cannot run '" + gnuplot +
                    "' (install gnuplot, Debian package gnuplot-nox: make deps)");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw PlotError("gnuplot failed on " + script_path + " (exit status " +
                    std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

std::vector<fs::path> plot_directory(const fs::path& dir, const PlotOptions& options) {
  if (options.format != "png" && options.format != "svg") {
    throw PlotError("--format: expected png or svg, got '" + options.format + "'");
  }
  const std::vector<Series> series = find_series(dir);
  const fs::path out = fs::absolute(options.out_dir.empty() ? dir / "figures" : options.out_dir);
  fs::create_directories(out);
  Script script(series, options, out);
  const bool tracking = std::any_of(series.begin(), series.end(),
                                    [](const Series& s) { return s.columns.count("task_pos"); });
  const bool clearance =
      std::any_of(series.begin(), series.end(), [](const Series& s) { return s.has_clearance; });
  const bool avoidance =
      std::any_of(series.begin(), series.end(), [](const Series& s) { return s.has_avoidance; });
  using Panel = Script::Panel;
  if (tracking) {
    script.figure("tracking", "Control point along the task axis",
                  {Panel{"position along the axis [mm]",
                         {{"1:(1000*$target_pos)", "target"}, {"1:(1000*$task_pos)", ""}},
                         true}});
    script.figure("quality", "Null-space quality Q and manipulability w at the point",
                  {Panel{"Q [m]", {{"1:($task_quality)", ""}}},
                   Panel{"w [m^3]", {{"1:($task_manipulability)", ""}}}});
    script.figure(
        "direction", "Controllable direction V_{1X} (components, world frame)",
        {Panel{"component [-]",
               {{"1:($task_dir_x)", "x"}, {"1:($task_dir_y)", "y"}, {"1:($task_dir_z)", "z"}}}});
    script.figure("force", "Applied tracking force |F|, and the angle between the task axis and V",
                  {Panel{"|F| [N]", {{"1:(sqrt($task_fx**2+$task_fy**2+$task_fz**2))", ""}}},
                   Panel{"angle axis to V [deg]", {{"1:($task_angle_deg)", ""}}}});
    script.figure(
        "basis", "Projector basis z_1 against J_S's right singular vectors (Fig. 3b, 3d)",
        {Panel{
            "|z_1^T v_j| [-]",
            {{"1:($basis_dot1)", "j=1"}, {"1:($basis_dot2)", "j=2"}, {"1:($basis_dot3)", "j=3"}}}});
  }
  if (clearance) {
    script.figure("clearance", "Smallest link-obstacle distance",
                  {Panel{"clearance [mm]", {{"1:(1000*$clearance)", ""}}}});
  }
  if (avoidance || !tracking) {
    script.figure("avoidance_force", "Avoidance force at the nearest control point",
                  {Panel{"|F| [N]",
                         {{"1:(sqrt($applied_fx**2+$applied_fy**2+$applied_fz**2))", "applied"},
                          {"1:(sqrt($raw_fx**2+$raw_fy**2+$raw_fz**2))", "F_{obs}"}}}});
  }
  if (!tracking) {
    script.figure(
        "quality", "Null-space quality Q and manipulability w at the avoidance point",
        {Panel{"Q [m]", {{"1:($quality)", ""}}}, Panel{"w [m^3]", {{"1:($manipulability)", ""}}}});
    script.figure(
        "direction", "Controllable direction V_{1X} at the avoidance point",
        {Panel{"component [-]", {{"1:($dir_x)", "x"}, {"1:($dir_y)", "y"}, {"1:($dir_z)", "z"}}}});
  }
  if (script.files().empty())
    throw PlotError(dir.string() + ": the time series hold nothing to plot");
  const fs::path script_file = out / "plot.gp";
  write_file_atomically(script_file, script.text());
  std::string gnuplot = options.gnuplot;
  if (const char* override_path = std::getenv("NSQ_GNUPLOT")) gnuplot = override_path;
  for (const fs::path& file : script.files())
    fs::remove(file);
  run_gnuplot(gnuplot, script_file);
  for (const fs::path& file : script.files()) {
    std::error_code error;
    if (!fs::is_regular_file(file, error) || fs::file_size(file, error) == 0) {
      throw PlotError(file.string() + ": gnuplot wrote no figure");
    }
  }
  return script.files();
}

}  // namespace nsq::app
