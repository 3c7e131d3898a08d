// shapeprint embed DB --png F [--csv F]: the shape space of a database (Figure 10): distances
// 1 - r between all pairs, classical MDS to 2-D, drawn with class colours.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.h"
#include "db_shared.h"
#include "shapeprint/plot/scatter_plot.h"
#include "shapeprint/retrieval/classical_mds.h"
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
  Collection all = load_collection(c.location, c.labels);
  // Drop excluded classes: one dominant cluster squeezes the rest of the map into a corner.
  Collection col;
  col.m = all.m;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < all.shapes.size(); ++i)
    if (std::find(c.excluded.begin(), c.excluded.end(), all.shapes[i].label) == c.excluded.end())
      kept.push_back(i), col.shapes.push_back(all.shapes[i]);
  for (std::size_t i : kept) {
    col.resemblance.emplace_back();
    for (std::size_t j : kept) col.resemblance.back().push_back(all.resemblance[i][j]);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(col.shapes.size());
  if (n < 3) throw InputError(c.location, "an embedding needs at least 3 stored shapes");
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) d(i, j) = i == j ? 0.0 : 1.0 - col.resemblance[i][j];
  const Eigen::MatrixXd xy = classical_mds(d, 2);

  if (!c.png.empty()) {
    std::vector<ScatterPoint> points;
    for (Eigen::Index i = 0; i < n; ++i)
      points.push_back(
          {xy(i, 0), xy(i, 1), c.names ? col.shapes[i].name : "", col.shapes[i].label});
    write_scatter_plot_png(c.png,
                           "shape space: classical MDS of 1 - resemblance (" + std::to_string(n) +
                               " shapes, m = " + std::to_string(col.m) + ")",
                           points);
  }
  if (!c.csv.empty()) {
    write_atomically(c.csv, [&](const std::string& temporary) {
      std::ofstream out(temporary);
      out << "name,label,x,y\n";
      for (Eigen::Index i = 0; i < n; ++i)
        out << col.shapes[i].name << "," << col.shapes[i].label << "," << xy(i, 0) << ","
            << xy(i, 1) << "\n";
      if (!out) throw InputError(c.csv, "cannot write the CSV file");
    });
  }
  if (c.png.empty() && c.csv.empty())
    for (Eigen::Index i = 0; i < n; ++i)
      std::printf("%s\t%s\t%.6f\t%.6f\n", col.shapes[i].name.c_str(), col.shapes[i].label.c_str(),
                  xy(i, 0), xy(i, 1));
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
  sub->add_option("--exclude-label", c->excluded, "leave out the shapes of this class")
      ->expected(1, -1);
  sub->add_flag("!--no-names", c->names, "do not write shape names next to the points");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
