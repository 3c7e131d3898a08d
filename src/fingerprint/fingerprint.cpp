#include "shapeprint/fingerprint/fingerprint.h"

#include <sstream>
#include <type_traits>

#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"

namespace shapeprint {

std::vector<std::string> parameter_differences(const FingerprintParams& a,
                                               const FingerprintParams& b) {
  std::vector<std::string> out;
  auto check = [&](const char* name, auto x, auto y) {
    if (x == y) return;
    std::ostringstream s;
    if constexpr (std::is_floating_point_v<decltype(x)>) {
      // Six significant digits, as %g prints, unless that prints both alike.
      const bool alike = significant(x) == significant(y);
      s << name << " " << (alike ? shortest(x) : significant(x)) << " vs "
        << (alike ? shortest(y) : significant(y));
    } else
      s << name << " " << x << " vs " << y;
    out.push_back(s.str());
  };
  check("seed", a.seed, b.seed);
  check("delta", a.sampling.delta, b.sampling.delta);
  check("rho", a.shingles.rho, b.shingles.rho);
  check("sampler", to_string(a.sampling.method), to_string(b.sampling.method));
  check("repulsion_iterations", a.sampling.repulsion_iterations, b.sampling.repulsion_iterations);
  check("quadrature_spacing", a.measure.spacing, b.measure.spacing);
  check("patch_size", a.measure.patch_size, b.measure.patch_size);
  check("cloud_link_factor", a.measure.cloud_link_factor, b.measure.cloud_link_factor);
  check("normal_radius", a.shingles.normal_radius, b.shingles.normal_radius);
  check("alpha_bins", a.spin.alpha_bins, b.spin.alpha_bins);
  check("beta_bins", a.spin.beta_bins, b.spin.beta_bins);
  check("bits_per_bin", a.spin.bits_per_bin, b.spin.bits_per_bin);
  check("bin_step", a.spin.bin_step, b.spin.bin_step);
  check("spin_beta", to_string(a.spin.beta), to_string(b.spin.beta));
  check("signature_code", to_string(a.signature.code), to_string(b.signature.code));
  if (a.signature.code == SignatureCode::SignProjections)
    check("projection_bits", a.signature.projection_bits, b.signature.projection_bits);
  // flip_normals is recorded but not compared: a complement fingerprint against an ordinary one
  // is how complementary fragments are found (paper, Section 5).
  check("rabin_bits", a.rabin.bits, b.rabin.bits);
  check("rabin_polynomial", a.rabin.polynomial, b.rabin.polynomial);
  check("m", a.m, b.m);
  check("algorithm", a.algorithm, b.algorithm);
  return out;
}

void require_comparable(const Fingerprint& a, const Fingerprint& b) {
  const auto diff = parameter_differences(a.params, b.params);
  if (diff.empty() && a.entries.size() == b.entries.size() && a.key_bits == b.key_bits) return;
  std::string message =
      "fingerprints '" + a.name + "' and '" + b.name + "' were made with different parameters:";
  for (const auto& d : diff) message += " " + d + ";";
  if (a.key_bits != b.key_bits)
    message += " key bits " + std::to_string(a.key_bits) + " vs " + std::to_string(b.key_bits) +
               " (compare a stored fingerprint with the other's compact form);";
  throw IncompatibleError(message);
}

nlohmann::json to_json(const FingerprintParams& p) {
  return {{"seed", p.seed},
          {"delta", p.sampling.delta},
          {"rho", p.shingles.rho},
          {"sampler", to_string(p.sampling.method)},
          {"repulsion_iterations", p.sampling.repulsion_iterations},
          {"quadrature_spacing", p.measure.spacing},
          {"patch_size", p.measure.patch_size},
          {"cloud_link_factor", p.measure.cloud_link_factor},
          {"normal_radius", p.shingles.normal_radius},
          {"spin_image",
           {{"alpha_bins", p.spin.alpha_bins},
            {"beta_bins", p.spin.beta_bins},
            {"bits_per_bin", p.spin.bits_per_bin},
            {"bin_step", p.spin.bin_step},
            {"beta", to_string(p.spin.beta)}}},
          {"signature_code", to_string(p.signature.code)},
          {"projection_bits", p.signature.projection_bits},
          {"flip_normals", p.shingles.flip_normals},
          {"rabin_bits", p.rabin.bits},
          {"rabin_polynomial", p.rabin.polynomial},
          {"m", p.m},
          {"algorithm", p.algorithm}};
}

}  // namespace shapeprint
