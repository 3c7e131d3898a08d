#include "shapeprint/applications/find_duplicates.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

#include "shapeprint/alignment/fit_matched_motion.h"
#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/surface_agreement.h"
#include "shapeprint/applications/motion_json.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/geometry/principal_axes.h"
#include "shapeprint/geometry/separate_pieces.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/retrieval/lsh_self_join.h"
#include "shapeprint/util/parallel.h"
#include "shapeprint/util/progress.h"

namespace shapeprint {
namespace {

/// Part scales are absolute: delta = 2^level file units, rho = kPartRhoOverDelta delta (small
/// enough to fit inside a part, as the fragments preset), and each shape is fingerprinted at the
/// two levels around 1 % of its diagonal, so two shapes whose diagonals are less than 2x apart
/// always share one.
constexpr double kPartRhoOverDelta = 10.0;
constexpr double kPartDeltaFraction = 0.01;
/// The smallest part whose containment the banding is chosen to find: a quarter of the larger
/// shape's shingles (diagonals 2x apart).
constexpr double kSmallestPartShare = 0.25;
/// A file's separate pieces are fingerprinted apart when each holds this share of its area (a
/// plate of up to ten copies), at most kMaxPieces of them.
constexpr double kMinPieceShare = 0.1;
constexpr int kMaxPieces = 8;

struct Piece {
  double diagonal = 0;
  Fingerprint fingerprint;  ///< scale-normalised, as Shape::whole
};

struct Shape {
  std::string path;
  const Surface* surface = nullptr;  ///< the shape itself, when it was read (not from a store)
  double diagonal = 0;
  Fingerprint whole;
  std::map<int, Fingerprint> parts;  ///< by level
  std::vector<Piece> pieces;         ///< largest first; empty for a shape in one piece
};

int lower_part_level(double diagonal) {
  return static_cast<int>(std::floor(std::log2(kPartDeltaFraction * diagonal)));
}

FingerprintParams whole_params(const DuplicateOptions& o) {
  ParameterRequest request;
  request.base.m = o.m;
  request.base.seed = o.seed;
  return resolve_parameters(request, 1.0);  // shapes are normalised to a unit diagonal
}

FingerprintParams part_params(int level, const DuplicateOptions& o) {
  ParameterRequest request;
  request.base.m = o.m;
  request.base.seed = o.seed;
  request.delta = std::ldexp(1.0, level);
  request.rho = kPartRhoOverDelta * *request.delta;
  return resolve_parameters(request, 1.0);
}

/// Fingerprints every shape whole and at its part levels; a shape that fails goes to `skipped`
/// (or throws without it) and is left out.
std::vector<Shape> fingerprint_collection(const std::vector<Surface>& surfaces,
                                          const std::vector<std::string>& paths,
                                          const DuplicateOptions& o, SkippedInputs* skipped) {
  const FingerprintParams whole = whole_params(o);
  std::vector<Shape> shapes(surfaces.size());
  std::vector<char> ok(surfaces.size(), 1);
  ProgressBar bar("fingerprinting", surfaces.size(), o.show_progress && surfaces.size() > 1);
  auto body = [&](std::size_t i) {
    Shape& s = shapes[i];
    s.path = paths[i];
    s.surface = &surfaces[i];
    s.diagonal = bounding_box_diagonal(surfaces[i]);
    s.whole = fingerprint_surface(normalized(surfaces[i], Normalization::Diagonal), whole, nullptr,
                                  {}, o.limits);
    if (o.pieces)
      for (const Surface& piece : separate_pieces(surfaces[i], kMinPieceShare, kMaxPieces))
        s.pieces.push_back({bounding_box_diagonal(piece),
                            fingerprint_surface(normalized(piece, Normalization::Diagonal), whole,
                                                nullptr, {}, o.limits)});
    if (o.parts) {
      const int level = lower_part_level(s.diagonal);
      for (int l : {level, level + 1})
        s.parts[l] = fingerprint_surface(surfaces[i], part_params(l, o), nullptr, {}, o.limits);
    }
    bar.advance();
  };
  if (skipped) {
    tbb::parallel_for(std::size_t{0}, surfaces.size(), [&](std::size_t i) {
      try {
        body(i);
      } catch (const std::exception& e) {
        ok[i] = 0;
        skipped->add(paths[i], e);
        bar.advance();
      }
    });
  } else {
    parallel_for_first_error(surfaces.size(), body);
  }
  bar.finish();
  std::vector<Shape> out;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (ok[i]) out.push_back(std::move(shapes[i]));
  return out;
}

/// Candidate pairs of shapes from the LSH self-join of fingerprints: row k is `fingerprint(k)`,
/// of shape `owners[k]` (a shape may own several rows: its pieces); rows of one shape never pair.
template <typename Get>
void add_candidates(const std::vector<std::size_t>& owners, const Get& fingerprint, int m,
                    double threshold, std::set<RowPair>& out) {
  if (owners.size() < 2) return;
  PackedFingerprints packed(m);
  packed.reserve(owners.size());
  for (std::size_t k = 0; k < owners.size(); ++k)
    packed.add(static_cast<std::int64_t>(k), min_hash_keys(fingerprint(k)));
  for (const RowPair& p : lsh_candidate_pairs(packed, choose_lsh_bands(m, threshold))) {
    const std::size_t a = owners[p.first], b = owners[p.second];
    if (a != b)
      out.emplace(static_cast<std::uint32_t>(std::min(a, b)),
                  static_cast<std::uint32_t>(std::max(a, b)));
  }
}

/// The motion the matched shingles of `a` and `b` agree on, and the estimate `r` scaled by the
/// share of the matched shingle pairs it fits: chance matches between unrelated shapes scatter
/// and fit no one motion, so they drop out.
struct VerifiedMatch {
  MatchedMotion motion;
  double verified = 0;
};

VerifiedMatch verify(const Fingerprint& a, const Fingerprint& b, double r) {
  MotionFitOptions fit;
  fit.tolerance = 2 * a.params.sampling.delta;
  const std::vector<MatchedShingle> matches = overlap_hints(a, b).matches;
  VerifiedMatch out;
  out.motion = fit_matched_motion(matches, fit);
  if (out.motion.found) out.verified = r * out.motion.inliers / static_cast<double>(matches.size());
  return out;
}

/// A mirror image stands only when its surfaces agree by this much more than in any rigid motion.
constexpr double kMirrorMargin = 0.05;

/// The surfaces of `a` and `b` compared in `motion` (surface_agreement). Few matches may fit a
/// reflection of a mirror-symmetric shape as well as its motion; so an improper motion is kept
/// only when it agrees clearly better than the rigid motions it gives when composed with a's
/// reflections about its principal planes (one of which is a symmetric shape's mirror plane).
SurfaceAgreement compare_surfaces(const OrientedPoints& a, const OrientedPoints& b,
                                  const MatchedMotion& motion) {
  SurfaceAgreement best = surface_agreement(a, b, motion.a_to_b);
  if (!motion.mirrored || a.points.empty()) return best;
  const PrincipalAxes principal = principal_axes(a.points);
  std::optional<SurfaceAgreement> rigid;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d n = principal.axes.col(k);
    Eigen::Matrix4d reflection = Eigen::Matrix4d::Identity();
    reflection.topLeftCorner<3, 3>() -= 2 * n * n.transpose();
    reflection.topRightCorner<3, 1>() = 2 * n * n.dot(principal.mean);
    const SurfaceAgreement candidate = surface_agreement(a, b, motion.a_to_b * reflection);
    if (!rigid || candidate.share > rigid->share) rigid = candidate;
  }
  return best.share > rigid->share + kMirrorMargin ? best : *rigid;
}

/// Takes a's file coordinates onto b's from a motion fitted between their unit-diagonal copies:
/// y_b = R y_a + t with y = x / diagonal, so x_b = (d_b / d_a) R x_a + d_b t.
Eigen::Matrix4d file_motion(const Eigen::Matrix4d& normalised, double diagonal_a,
                            double diagonal_b) {
  Eigen::Matrix4d t = normalised;
  t.topLeftCorner<3, 3>() *= diagonal_b / diagonal_a;
  t.topRightCorner<3, 1>() *= diagonal_b;
  return t;
}

/// The pair (i, j) if it is related as whole shapes or at a part scale, oriented so that a part
/// comes first.
std::optional<DuplicatePair> relate_shapes(const std::vector<Shape>& shapes, std::size_t i,
                                           std::size_t j, const DuplicateOptions& o) {
  DuplicatePair p;
  p.a = i;
  p.b = j;
  p.resemblance = estimate_resemblance(shapes[i].whole, shapes[j].whole).resemblance;
  // Containment at each shared part level, of the shape with fewer shingles in the other.
  int part_level = 0;
  bool i_smaller = true;
  double part_resemblance = 0;
  for (const auto& [level, fa] : shapes[i].parts) {
    const auto other = shapes[j].parts.find(level);
    if (other == shapes[j].parts.end()) continue;
    const Fingerprint& fb = other->second;
    const double r = estimate_resemblance(fa, fb).resemblance;
    const bool smaller = fa.num_shingles <= fb.num_shingles;
    const double c = smaller ? containment_estimate(r, static_cast<double>(fa.num_shingles),
                                                    static_cast<double>(fb.num_shingles))
                             : containment_estimate(r, static_cast<double>(fb.num_shingles),
                                                    static_cast<double>(fa.num_shingles));
    if (!p.containment || c > *p.containment) {
      p.containment = c;
      part_level = level;
      i_smaller = smaller;
      part_resemblance = r;
    }
  }
  // Verified values never exceed the estimates, so pairs below every threshold stop here.
  const bool may_resemble = p.resemblance >= o.min_resemblance;
  const bool may_contain = p.containment && *p.containment >= o.min_containment;
  if (!may_resemble && !may_contain) return std::nullopt;
  VerifiedMatch whole_match, part_match;
  if (may_resemble) {
    whole_match = verify(shapes[i].whole, shapes[j].whole, p.resemblance);
    p.verified = whole_match.verified;
    // Pairs that verify anyway need no comparison; the bound is at least surface_min_resemblance
    // so that a run with a lower min_resemblance compares what one at the defaults compares.
    const double compare_below = std::max(o.min_resemblance, o.surface_min_resemblance);
    if (o.surface_check && whole_match.motion.found && p.verified < compare_below &&
        p.resemblance >= o.surface_min_resemblance && shapes[i].surface && shapes[j].surface) {
      const SurfaceAgreement agreement = compare_surfaces(
          area_sample(*shapes[i].surface, o.surface_points, 1.0 / shapes[i].diagonal),
          area_sample(*shapes[j].surface, o.surface_points, 1.0 / shapes[j].diagonal),
          whole_match.motion);
      p.surface_share = agreement.share;
      whole_match.motion.a_to_b = agreement.a_to_b;
      whole_match.motion.mirrored = agreement.a_to_b.topLeftCorner<3, 3>().determinant() < 0;
    }
  }
  const std::size_t part = i_smaller ? i : j, whole = i_smaller ? j : i;
  if (may_contain) {
    const Fingerprint& fa = shapes[part].parts.at(part_level);
    const Fingerprint& fb = shapes[whole].parts.at(part_level);
    part_match = verify(fa, fb, part_resemblance);
    p.verified_containment =
        containment_estimate(part_match.verified, static_cast<double>(fa.num_shingles),
                             static_cast<double>(fb.num_shingles));
  }
  if (p.containment) {
    const double na = static_cast<double>(shapes[part].parts.at(part_level).num_shingles),
                 nb = static_cast<double>(shapes[whole].parts.at(part_level).num_shingles);
    p.size_ratio = na / std::max(nb, 1.0);
  }
  const std::optional<Relation> relation = relation_at(p, o);
  if (!relation) return std::nullopt;
  p.relation = *relation;
  if (p.relation != Relation::Part) {
    p.mirrored = whole_match.motion.mirrored;
    p.transform = file_motion(whole_match.motion.a_to_b, shapes[i].diagonal, shapes[j].diagonal);
    return p;
  }
  p.a = part;
  p.b = whole;
  p.mirrored = part_match.motion.mirrored;
  p.transform = part_match.motion.a_to_b;
  return p;
}

/// (i, j) as a part pair when one is a copy or variant of a separate piece of the other (a model
/// and a plate holding copies of it): its verified containment in the piece reaches the
/// threshold. The piece it matches best, by verified resemblance.
std::optional<DuplicatePair> relate_through_pieces(const std::vector<Shape>& shapes, std::size_t i,
                                                   std::size_t j, const DuplicateOptions& o) {
  std::optional<DuplicatePair> best;
  double best_verified = 0;
  const double resemblance = estimate_resemblance(shapes[i].whole, shapes[j].whole).resemblance;
  for (const auto& [part, whole] : {std::pair{i, j}, std::pair{j, i}}) {
    const Fingerprint& a = shapes[part].whole;
    for (std::size_t k = 0; k < shapes[whole].pieces.size(); ++k) {
      const Piece& piece = shapes[whole].pieces[k];
      const double r = estimate_resemblance(a, piece.fingerprint).resemblance;
      if (r < o.min_resemblance) continue;
      const VerifiedMatch match = verify(a, piece.fingerprint, r);
      const double na = static_cast<double>(a.num_shingles),
                   nb = static_cast<double>(piece.fingerprint.num_shingles);
      const double contained = containment_estimate(match.verified, na, nb);
      if (contained < o.min_containment) continue;
      if (best && match.verified <= best_verified) continue;
      best_verified = match.verified;
      DuplicatePair p;
      p.a = part;
      p.b = whole;
      p.resemblance = resemblance;
      p.containment = containment_estimate(r, na, nb);
      p.verified_containment = contained;
      p.relation = Relation::Part;
      p.piece = k + 1;
      p.mirrored = match.motion.mirrored;
      p.transform = file_motion(match.motion.a_to_b, shapes[part].diagonal, piece.diagonal);
      best = p;
    }
  }
  return best;
}

/// The pair (i, j) if it is related, oriented so that a part comes first. A part found through a
/// piece is preferred to one found at a part scale: it names the piece, and its motion is a
/// copy's.
std::optional<DuplicatePair> relate(const std::vector<Shape>& shapes, std::size_t i, std::size_t j,
                                    const DuplicateOptions& o) {
  std::optional<DuplicatePair> p = relate_shapes(shapes, i, j, o);
  if (p && p->relation != Relation::Part) return p;
  std::optional<DuplicatePair> through_piece = relate_through_pieces(shapes, i, j, o);
  return through_piece ? through_piece : p;
}

std::vector<std::vector<std::size_t>> connected_groups(std::size_t n,
                                                       const std::vector<DuplicatePair>& pairs) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto root = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const DuplicatePair& p : pairs) {
    const std::size_t ra = root(p.a), rb = root(p.b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::map<std::size_t, std::vector<std::size_t>> by_root;
  for (std::size_t i = 0; i < n; ++i) by_root[root(i)].push_back(i);
  std::vector<std::vector<std::size_t>> groups;
  for (auto& [r, members] : by_root)
    if (members.size() > 1) groups.push_back(std::move(members));
  return groups;  // by first member: roots are the smallest index of their group
}

/// Candidate pairs of `shapes` by the LSH self-joins of their fingerprints in memory.
std::set<RowPair> lsh_join(const std::vector<Shape>& shapes, const DuplicateOptions& o) {
  const int m = shapes.empty() ? o.m : shapes.front().whole.params.m;  // a store's own m
  // Whole shapes and their pieces in one join: a file that is a copy of another's piece meets it
  // there.
  std::vector<std::size_t> owners;
  std::vector<const Fingerprint*> rows;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    owners.push_back(i), rows.push_back(&shapes[i].whole);
    for (const Piece& piece : shapes[i].pieces)
      owners.push_back(i), rows.push_back(&piece.fingerprint);
  }
  std::set<RowPair> candidates;
  add_candidates(
      owners, [&](std::size_t k) -> const Fingerprint& { return *rows[k]; }, m, o.min_resemblance,
      candidates);
  if (o.parts) {
    std::map<int, std::vector<std::size_t>> by_level;
    for (std::size_t i = 0; i < shapes.size(); ++i)
      for (const auto& [level, fp] : shapes[i].parts) by_level[level].push_back(i);
    const double c = o.min_containment, k = kSmallestPartShare;
    const double part_threshold = c * k / (1 + k - c * k);  // resemblance of such a part
    for (const auto& [level, level_owners] : by_level)
      add_candidates(
          level_owners,
          [&, level = level, &level_owners = level_owners](std::size_t r) -> const Fingerprint& {
            return shapes[level_owners[r]].parts.at(level);
          },
          m, part_threshold, candidates);
  }
  return candidates;
}

/// The `candidates` of `shapes` related and grouped.
Duplicates relate_candidates(const std::vector<Shape>& shapes, const std::set<RowPair>& candidates,
                             const DuplicateOptions& o) {
  Duplicates out;
  for (const Shape& s : shapes) out.paths.push_back(s.path);
  out.candidate_pairs = candidates.size();
  const std::vector<RowPair> ordered(candidates.begin(), candidates.end());
  std::vector<std::optional<DuplicatePair>> related(ordered.size());
  // Comparing surfaces makes this stage take minutes on a large collection.
  ProgressBar bar("comparing pairs", ordered.size(), o.show_progress && ordered.size() > 1000);
  tbb::parallel_for(std::size_t{0}, ordered.size(), [&](std::size_t k) {
    related[k] = relate(shapes, ordered[k].first, ordered[k].second, o);
    bar.advance();
  });
  bar.finish();
  for (auto& p : related)
    if (p) out.pairs.push_back(*p);
  std::sort(out.pairs.begin(), out.pairs.end(), [](const DuplicatePair& x, const DuplicatePair& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  out.groups = connected_groups(shapes.size(), out.pairs);
  return out;
}

}  // namespace

std::string to_string(Relation relation) {
  switch (relation) {
    case Relation::Copy:
      return "copy";
    case Relation::Variant:
      return "variant";
    case Relation::Part:
      return "part";
  }
  return "unknown";
}

std::optional<Relation> relation_at(const DuplicatePair& p, const DuplicateOptions& o) {
  const bool contained = p.verified_containment && *p.verified_containment >= o.min_containment;
  const bool clearly_smaller = p.size_ratio && *p.size_ratio <= o.part_size_ratio;
  const bool resembles =
      p.verified >= o.min_resemblance ||
      (o.surface_check && p.surface_share && *p.surface_share >= o.min_surface_share);
  if (resembles && !(contained && clearly_smaller))
    return p.verified >= o.copy_resemblance ? Relation::Copy : Relation::Variant;
  if (contained) return Relation::Part;
  return std::nullopt;
}

namespace {

void check_options(const DuplicateOptions& o) {
  if (!(o.min_resemblance > 0 && o.min_resemblance <= o.copy_resemblance &&
        o.copy_resemblance <= 1))
    throw std::invalid_argument(
        "duplicates needs 0 < minimum resemblance <= copy resemblance <= 1");
  if (!(o.min_containment > 0 && o.min_containment <= 1))
    throw std::invalid_argument("the minimum containment must be in (0, 1]");
  if (!(o.part_size_ratio >= 0 && o.part_size_ratio <= 1))
    throw std::invalid_argument("the part size ratio must be in [0, 1]");
  if (!(o.min_surface_share > 0 && o.min_surface_share <= 1))
    throw std::invalid_argument("the minimum surface share must be in (0, 1]");
  if (o.surface_points < 100)
    throw std::invalid_argument("the surface check needs at least 100 points a shape");
}

}  // namespace

void require_shape_paths(const std::vector<std::string>& paths) {
  for (const std::string& path : paths)
    if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".fp") == 0)
      throw std::invalid_argument(path +
                                  ": duplicates fingerprints each shape at its own scales; give "
                                  "the mesh or scan, not a .fp file");
}

Duplicates find_duplicates(const std::vector<std::string>& paths, const DuplicateOptions& o,
                           SkippedInputs* skipped) {
  check_options(o);
  require_shape_paths(paths);
  std::vector<std::size_t> kept;
  std::vector<Surface> surfaces;
  if (skipped) {
    surfaces = read_surfaces(paths, o.read, o.show_progress, skipped, kept);
  } else {
    surfaces = read_surfaces(paths, o.read, o.show_progress);
    kept.resize(paths.size());
    std::iota(kept.begin(), kept.end(), std::size_t{0});
  }
  std::vector<std::string> names;
  for (std::size_t k : kept) names.push_back(paths[k]);
  return find_duplicates(surfaces, names, o, skipped);
}

Duplicates find_duplicates(const std::vector<Surface>& surfaces,
                           const std::vector<std::string>& names, const DuplicateOptions& o,
                           SkippedInputs* skipped) {
  check_options(o);
  if (names.size() != surfaces.size())
    throw std::invalid_argument("find_duplicates needs one name per surface");
  const std::vector<Shape> shapes = fingerprint_collection(surfaces, names, o, skipped);
  return relate_candidates(shapes, lsh_join(shapes, o), o);
}

Duplicates find_duplicates(FingerprintStore& store, const DuplicateOptions& o) {
  check_options(o);
  if (store.header().entries == EntryForm::KeysOnly)
    throw StoreError(store.location(),
                     "is a keys-only store: duplicates verifies each pair by its shingle "
                     "locations, which such a store does not keep (make the store with "
                     "db init --entries compact)");
  const std::vector<ShapeRecord> records = store.list();
  std::map<std::int64_t, std::size_t> index;
  std::vector<Shape> shapes;
  for (const ShapeRecord& r : records) {
    index[r.id] = shapes.size();
    shapes.push_back({r.name, nullptr, 1.0, {}, {}, {}});
  }
  // The store's index is banded for its own threshold, so it finds the pairs asked for only when
  // that threshold is no higher; then the database joins, and only the fingerprints of shapes in
  // a candidate pair are loaded.
  const bool by_index = o.min_resemblance >= store.header().lsh_threshold;
  std::set<RowPair> candidates;
  std::vector<std::int64_t> ids;
  if (by_index) {
    for (const auto& [a, b] : store.lsh_pairs()) {
      candidates.emplace(static_cast<std::uint32_t>(index.at(a)),
                         static_cast<std::uint32_t>(index.at(b)));
      ids.push_back(a), ids.push_back(b);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  } else {
    for (const ShapeRecord& r : records) ids.push_back(r.id);
  }
  if (!ids.empty())  // load({}) would load every shape
    for (StoredShape& stored : store.load(ids))
      shapes[index.at(stored.record.id)].whole = std::move(stored.fingerprint);
  if (!by_index) candidates = lsh_join(shapes, o);
  Duplicates out = relate_candidates(shapes, candidates, o);
  out.joined_by_store = by_index;
  // Stored centres are in the store's frame: file coordinates only without normalisation.
  if (store.header().normalization != Normalization::None)
    for (DuplicatePair& p : out.pairs) p.transform.reset();
  return out;
}

nlohmann::json to_json(const Duplicates& d) {
  nlohmann::json groups = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (const auto& group : d.groups) {
    nlohmann::json members = nlohmann::json::array();
    for (std::size_t i : group) members.push_back(d.paths[i]);
    groups.push_back({{"members", members}});
  }
  for (const DuplicatePair& p : d.pairs)
    pairs.push_back(
        {{"a", d.paths[p.a]},
         {"b", d.paths[p.b]},
         {"resemblance", p.resemblance},
         {"verified", p.verified},
         {"surface_share", p.surface_share ? nlohmann::json(*p.surface_share) : nullptr},
         {"containment", p.containment ? nlohmann::json(*p.containment) : nullptr},
         {"verified_containment",
          p.verified_containment ? nlohmann::json(*p.verified_containment) : nullptr},
         {"size_ratio", p.size_ratio ? nlohmann::json(*p.size_ratio) : nullptr},
         {"relation", to_string(p.relation)},
         {"piece", p.piece ? nlohmann::json(p.piece) : nullptr},
         {"mirrored", p.mirrored},
         {"transform", p.transform ? motion_to_json(*p.transform) : nullptr}});
  return {{"files", d.paths.size()},
          {"candidate_pairs", d.candidate_pairs},
          {"groups", groups},
          {"pairs", pairs}};
}

}  // namespace shapeprint
