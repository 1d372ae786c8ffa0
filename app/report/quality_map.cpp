#include "app/report/quality_map.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "app/report/plot.hpp"
#include "core/bounded_matrix.hpp"
#include "core/data.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

Eigen::VectorXd grid_axis(const Eigen::Vector2d& range, int steps) {
  return Eigen::VectorXd::LinSpaced(steps, range[0], range[1]);
}

// The maps sized for the grid, before any value is filled in.
std::vector<QualityMap> empty_maps(const QualityMapOptions& options, int rank) {
  std::vector<QualityMap> maps(options.projectors.size());
  for (size_t p = 0; p < maps.size(); ++p) {
    QualityMap& map = maps[p];
    map.kind = options.projectors[p];
    map.axis_a = grid_axis(options.ranges[0], options.steps);
    map.axis_b = grid_axis(options.ranges[1], options.steps);
    map.quality.setZero(options.steps, options.steps);
    map.manipulability.setZero(options.steps, options.steps);
    map.sigma.assign(rank, Eigen::MatrixXd::Zero(options.steps, options.steps));
  }
  return maps;
}

}  // namespace

std::vector<QualityMap> compute_quality_maps(const core::Model& model,
                                             const QualityMapOptions& options) {
  const int n = model.nq();
  core::Data data(model);
  core::TaskJacobian j_p(6, n), j_s(3, n);
  Eigen::VectorXd q = options.q;
  // k = min(n − m_P, m_S) (eq. 9) for the 6-D primary task and the 3-D point.
  const int rank = std::max(0, std::min(n - 6, 3));
  std::vector<QualityMap> maps = empty_maps(options, rank);
  const Eigen::VectorXd axis_a = grid_axis(options.ranges[0], options.steps);
  const Eigen::VectorXd axis_b = grid_axis(options.ranges[1], options.steps);
  for (int i = 0; i < options.steps; ++i) {
    for (int j = 0; j < options.steps; ++j) {
      q[options.joints[0]] = axis_a[i];
      q[options.joints[1]] = axis_b[j];
      core::forward_kinematics(model, data, q);
      core::link_jacobian(model, data, options.ee, j_p);
      core::point_jacobian(model, data, options.link, options.offset, j_s);
      const Eigen::MatrixXd& mass_matrix = core::compute_mass_matrix(model, data);
      for (QualityMap& map : maps) {
        const core::NullSpaceProjector projector =
            core::nullspace_projector(map.kind, j_p, mass_matrix, options.projector_options);
        const core::NullSpaceQuality quality = core::null_space_quality(projector, j_s);
        map.quality(i, j) = quality.quality;
        map.manipulability(i, j) = quality.manipulability;
        for (int s = 0; s < rank && s < quality.sigma.size(); ++s)
          map.sigma[s](i, j) = quality.sigma[s];
      }
    }
  }
  return maps;
}

std::vector<QualityMapDifference> compare_quality_maps(const std::vector<QualityMap>& maps) {
  std::vector<QualityMapDifference> differences;
  for (size_t first = 0; first < maps.size(); ++first) {
    for (size_t second = first + 1; second < maps.size(); ++second) {
      const QualityMap& x = maps[first];
      const QualityMap& y = maps[second];
      const Eigen::MatrixXd gap = (x.quality - y.quality).cwiseAbs();
      QualityMapDifference d;
      d.first = x.kind;
      d.second = y.kind;
      Eigen::Index i = 0, j = 0;
      d.largest = gap.maxCoeff(&i, &j);
      d.a = x.axis_a[i];
      d.b = x.axis_b[j];
      d.value_first = x.quality(i, j);
      d.value_second = y.quality(i, j);
      d.mean = gap.mean();
      differences.push_back(d);
    }
  }
  return differences;
}

void write_quality_map_csv(const QualityMap& map, const std::array<std::string, 2>& joint_names,
                           const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << joint_names[0] << "," << joint_names[1] << ",quality";
  for (size_t s = 0; s < map.sigma.size(); ++s)
    out << ",sigma_" << s + 1;
  out << ",manipulability\n";
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (Eigen::Index i = 0; i < map.axis_a.size(); ++i) {
    for (Eigen::Index j = 0; j < map.axis_b.size(); ++j) {
      out << map.axis_a[i] << "," << map.axis_b[j] << "," << map.quality(i, j);
      for (const Eigen::MatrixXd& sigma : map.sigma)
        out << "," << sigma(i, j);
      out << "," << map.manipulability(i, j) << "\n";
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::vector<fs::path> plot_quality_maps(const std::vector<QualityMap>& maps,
                                        const std::array<std::string, 2>& joint_names,
                                        const std::string& point_label, const Eigen::Vector2d& pose,
                                        const fs::path& dir, const std::string& format,
                                        const std::string& gnuplot) {
  if (format != "png" && format != "svg") {
    throw PlotError("--format: expected png or svg, got '" + format + "'");
  }
  // One colour scale for every map, from the lowest Q to the highest, so the figures compare.
  double low = std::numeric_limits<double>::infinity(), top = -low;
  for (const QualityMap& map : maps) {
    low = std::min(low, map.quality.minCoeff());
    top = std::max(top, map.quality.maxCoeff());
  }
  if (!(low < top)) top = low + 1.0;  // a constant map still needs a colour range
  std::ostringstream script;
  script << "# Generated by nsq quality-map; run with gnuplot.\n"
         << (format == "png" ? "set terminal pngcairo noenhanced size 560,440 font ',10'\n"
                             : "set terminal svg noenhanced size 560,440 font 'sans,10'\n")
         << "set datafile separator ','\n"
         << "set xlabel '" << joint_names[0] << " (rad)'\nset ylabel '" << joint_names[1]
         << " (rad)'\n"
         << "set cblabel 'Q (" << (maps.front().sigma.size() == 1 ? "m" : "m^k")
         << ")'\nset cbrange [" << low << ":" << top << "]\n"
         << "set view map\nset key off\nset size ratio -1\n"
         << "set xrange [" << maps.front().axis_a[0] << ":" << maps.front().axis_a.tail(1)[0]
         << "]\nset yrange [" << maps.front().axis_b[0] << ":" << maps.front().axis_b.tail(1)[0]
         << "]\n";
  std::vector<fs::path> files;
  for (const QualityMap& map : maps) {
    const std::string name = std::string("quality_map_") + core::projector_name(map.kind);
    const fs::path figure = dir / (name + "." + format);
    script << "set output '" << figure.string() << "'\n"
           << "set title \"Q of " << point_label << ", " << core::projector_name(map.kind)
           << " projector\"\n"
           << "splot '" << (dir / (name + ".csv")).string()
           << "' skip 1 using 1:2:3 with pm3d, '-' using 1:2:3 with points pointtype 2 "
              "pointsize 2 linewidth 2 linecolor rgb 'red'\n"
           << pose[0] << "," << pose[1] << ",0\ne\n";
    files.push_back(figure);
  }
  const fs::path script_file = dir / "quality_map.gp";
  std::ofstream(script_file) << script.str() << "unset output\n";
  run_gnuplot(gnuplot, script_file);
  for (const fs::path& file : files) {
    if (!fs::exists(file) || fs::file_size(file) == 0) {
      throw PlotError(file.string() + ": gnuplot wrote no figure");
    }
  }
  return files;
}

}  // namespace nsq::app
