// shapeprint embed DB --png F [--csv F]: the shape space of a database (Figure 10): distances
// 1 - r between all pairs, classical MDS to 2-D, drawn with class colours.
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.h"
#include "db_shared.h"
#include "shapeprint/applications/shape_space.h"
#include "shapeprint/plot/scatter_plot.h"
#include "shapeprint/util/atomic_file.h"
#include "shapeprint/util/error.h"

namespace shapeprint::cli {
namespace {

struct EmbedCommand {
  std::string location, png, csv, labels;
  std::vector<std::string> excluded;
  bool names = true;
};

void run(const EmbedCommand& c) {
  const ShapeSpace space =
      embed_collection(load_collection(c.location, c.labels), c.excluded, c.location);
  const Eigen::Index n = space.xy.rows();
  const Eigen::MatrixXd& xy = space.xy;
  const std::vector<ShapeRecord>& shapes = space.shapes;
  if (!c.png.empty()) {
    std::vector<ScatterPoint> points;
    for (Eigen::Index i = 0; i < n; ++i)
      points.push_back({xy(i, 0), xy(i, 1), c.names ? shapes[i].name : "", shapes[i].label});
    write_scatter_plot_png(c.png,
                           "shape space: classical MDS of 1 - resemblance (" + std::to_string(n) +
                               " shapes, m = " + std::to_string(space.m) + ")",
                           points);
  }
  if (!c.csv.empty()) {
    write_atomically(c.csv, [&](const std::string& temporary) {
      std::ofstream out(temporary);
      out << "name,label,x,y\n";
      for (Eigen::Index i = 0; i < n; ++i)
        out << shapes[i].name << "," << shapes[i].label << "," << xy(i, 0) << "," << xy(i, 1)
            << "\n";
      if (!out) throw InputError(c.csv, "cannot write the CSV file");
    });
  }
  if (c.png.empty() && c.csv.empty())
    for (Eigen::Index i = 0; i < n; ++i)
      std::printf("%s\t%s\t%.6f\t%.6f\n", shapes[i].name.c_str(), shapes[i].label.c_str(), xy(i, 0),
                  xy(i, 1));
}

}  // namespace

void register_embed_command(CLI::App& app) {
  auto c = std::make_shared<EmbedCommand>();
  CLI::App* sub = app.add_subcommand(
      "embed", "2-D map of a database's shapes by classical MDS of 1 - resemblance");
  add_db_argument(*sub, c->location);
  sub->add_option("--png", c->png, "scatter-plot picture, coloured by label");
  sub->add_option("--csv", c->csv, "coordinates as CSV: name,label,x,y");
  sub->add_option("--labels", c->labels, "labels TSV overriding the stored labels")
      ->check(CLI::ExistingFile);
  sub->add_option("--exclude-label", c->excluded,
                  "leave out the shapes of this class (repeat for several)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_flag("!--no-names", c->names, "do not write shape names next to the points");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
