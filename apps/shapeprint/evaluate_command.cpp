// shapeprint evaluate DB [--labels labels.tsv]: leave-one-out retrieval scores of the Princeton
// Shape Benchmark over the stored shapes, overall and per class.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "db_shared.h"
#include "shapeprint/applications/evaluate_collection.h"
#include "shapeprint/util/format.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct EvaluateCommand {
  std::string location, labels;
  bool json = false;
};

nlohmann::json to_json(const RetrievalScores& s) {
  return {{"nn", s.nn},
          {"first_tier", s.first_tier},
          {"second_tier", s.second_tier},
          {"e_measure", s.e_measure},
          {"dcg", s.dcg},
          {"queries", s.queries}};
}

void run(const EvaluateCommand& c) {
  const RetrievalEvaluation e =
      evaluate_collection(load_collection(c.location, c.labels), c.location);
  if (c.json) {
    nlohmann::json out = to_json(e.overall);
    nlohmann::json per_class = nlohmann::json::object();
    for (const auto& [name, s] : e.per_class) per_class[name] = to_json(s);
    out["per_class"] = per_class;
    print_json(out);
    return;
  }
  std::printf("%-14s %7s %6s %6s %6s %6s %6s\n", "class", "queries", "NN", "FT", "ST", "E", "DCG");
  auto row = [](const std::string& name, const RetrievalScores& s) {
    std::printf("%s %7zu %6.3f %6.3f %6.3f %6.3f %6.3f\n", pad_columns(name, 14).c_str(), s.queries,
                s.nn, s.first_tier, s.second_tier, s.e_measure, s.dcg);
  };
  for (const auto& [name, s] : e.per_class) row(name, s);
  row("overall", e.overall);
}

}  // namespace

void register_evaluate_command(CLI::App& app) {
  auto c = std::make_shared<EvaluateCommand>();
  CLI::App* sub = app.add_subcommand(
      "evaluate", "leave-one-out retrieval scores (NN, first/second tier, E-measure, DCG)");
  add_db_argument(*sub, c->location);
  sub->add_option("--labels", c->labels, "labels TSV overriding the stored labels")
      ->check(CLI::ExistingFile);
  sub->add_flag("--json", c->json,
                "print {nn, first_tier, second_tier, e_measure, dcg, queries, per_class}");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
