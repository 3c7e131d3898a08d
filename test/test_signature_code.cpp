// Sign-random-projection signature codes: deterministic, locality-sensitive, selectable by name.
#include <gtest/gtest.h>

#include <random>

#include "shapeprint/signatures/signature_code.h"

using namespace shapeprint;

namespace {

std::vector<double> random_image(std::mt19937_64& rng, int bins) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(bins);
  double sum = 0;
  for (double& x : v) sum += x = u(rng);
  for (double& x : v) x /= sum;
  return v;
}

std::vector<double> perturbed(const std::vector<double>& v, double amount, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, amount / v.size());
  std::vector<double> out = v;
  for (double& x : out) x = std::max(0.0, x + g(rng));
  return out;
}

}  // namespace

TEST(SignatureCode, SameSeedSameCodeOtherSeedOtherDirections) {
  std::mt19937_64 rng(1);
  const auto image = random_image(rng, 64);
  EXPECT_EQ(SignProjections(64, 24, 7)(image), SignProjections(64, 24, 7)(image));
  int differ = 0;
  for (int t = 0; t < 20; ++t) {
    const auto v = random_image(rng, 64);
    differ += SignProjections(64, 24, 7)(v) != SignProjections(64, 24, 8)(v);
  }
  EXPECT_GE(differ, 18);
  EXPECT_EQ(SignProjections(64, 24, 7)(image).size(), 3u);  // 24 bits packed in 3 bytes
}

TEST(SignatureCode, NearImagesShareCodesFarMoreOftenThanUnrelatedOnes) {
  // Locality sensitivity: a slightly perturbed image keeps its code much more often than an
  // unrelated image happens to share it.
  std::mt19937_64 rng(2);
  const SignProjections code(64, 12, 1);
  int near_same = 0, far_same = 0;
  const int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    const auto v = random_image(rng, 64);
    near_same += code(v) == code(perturbed(v, 0.05, rng));
    far_same += code(v) == code(random_image(rng, 64));
  }
  EXPECT_GT(near_same, trials / 2);
  EXPECT_LT(far_same, trials / 50);
}

TEST(SignatureCode, NamesRoundTripAndUnknownIsAnError) {
  for (auto c : {SignatureCode::Quantised, SignatureCode::SignProjections})
    EXPECT_EQ(signature_code_from_string(to_string(c)), c);
  EXPECT_THROW(signature_code_from_string("md5"), std::invalid_argument);
  EXPECT_THROW(SignProjections(64, 65, 1), std::invalid_argument);
}
