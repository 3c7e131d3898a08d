// shapeprint compare A.fp B.fp: the estimated resemblance of two fingerprints.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "shapeprint/fingerprint/fingerprint_file.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shared_options.h"

namespace shapeprint::cli {
namespace {

struct CompareCommand {
  std::string a, b;
  bool json = false;
};

void run(const CompareCommand& c) {
  const Fingerprint a = read_fingerprint(c.a);
  const Fingerprint b = read_fingerprint(c.b);
  const ResemblanceEstimate r = estimate_resemblance(a, b);
  if (c.json) {
    print_json({{"a", c.a},
                {"b", c.b},
                {"resemblance", r.resemblance},
                {"matches", r.matches},
                {"m", r.m}});
  } else {
    std::printf("%.4f\t(%d of %d min-hashes agree)\n", r.resemblance, r.matches, r.m);
  }
}

}  // namespace

void register_compare_command(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  CLI::App* sub = app.add_subcommand("compare", "estimate the resemblance of two fingerprints");
  sub->add_option("a", c->a, "first .fp file")->required();
  sub->add_option("b", c->b, "second .fp file")->required();
  sub->add_flag("--json", c->json, "print {resemblance, matches, m} as JSON");
  sub->callback([c] { run(*c); });
}

}  // namespace shapeprint::cli
