// The pattern-caching accumulator gives the matrix that triplets give, whether its pattern comes
// from a recording pass or from triplets, and reuses it.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "framework/matrix_accumulator.h"

namespace haystack {
namespace {

/// Overlapping 3x3 blocks at (6i, 6j) and (6i + 3, 6j) and a few scalars, fixed seed.
void addSome(MatrixAccumulator& acc, int seed) {
  std::mt19937 random(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> value(-1, 1);
  for (int e = 0; e < 40; ++e) {
    const Index i = (e * 7) % 10, j = (e * 3) % 10;
    Mat3 block;
    for (int k = 0; k < 9; ++k) block(k / 3, k % 3) = value(random);
    acc.add(6 * i + 3 * (e % 2), 6 * j, block);
  }
  for (Index d = 0; d < 60; d += 7) acc.add(d, d, value(random));
}

Eigen::MatrixXd byTriplets(int seed) {
  TripletAccumulator triplets({});
  addSome(triplets, seed);
  Eigen::SparseMatrix<double> m;
  triplets.build(m, 60);
  return Eigen::MatrixXd(m);
}

TEST(PatternCachedAccumulatorTest, ARecordedPatternGivesTheTripletMatrix) {
  const std::unordered_map<const BaseMechanicalState*, Index> offsets;
  PatternCachedAccumulator acc;
  EXPECT_FALSE(acc.hasPattern(60));
  acc.beginPattern(&offsets, 60);
  addSome(acc, 1);
  acc.buildPattern();
  EXPECT_TRUE(acc.hasPattern(60));
  for (int seed : {1, 2}) {  // same positions, other values: written into the pattern
    acc.begin(&offsets, 60);
    addSome(acc, seed);
    const Eigen::MatrixXd m(acc.finish());
    EXPECT_LT((m - byTriplets(seed)).cwiseAbs().maxCoeff(), 1e-15) << "seed " << seed;
  }
  EXPECT_EQ(acc.patternBuilds(), 1);
  // An entry outside the pattern: that assembly goes back to triplets and makes a new pattern.
  acc.begin(&offsets, 60);
  addSome(acc, 3);
  acc.add(59, 0, 0.5);
  Eigen::MatrixXd expected = byTriplets(3);
  expected(59, 0) += 0.5;
  EXPECT_LT((Eigen::MatrixXd(acc.finish()) - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(acc.patternBuilds(), 2);
}

TEST(PatternCachedAccumulatorTest, ReplaysTheSameCallsAndCopesWithOthers) {
  const std::unordered_map<const BaseMechanicalState*, Index> offsets;
  PatternCachedAccumulator acc;
  acc.beginPattern(&offsets, 60);
  addSome(acc, 1);
  acc.buildPattern();
  auto assemble = [&](const std::function<void()>& calls) {
    acc.begin(&offsets, 60);
    calls();
    return Eigen::MatrixXd(acc.finish());
  };
  // The same calls again and again (searched, then replayed), other values each time.
  for (int seed : {1, 2, 3})
    EXPECT_LT((assemble([&] { addSome(acc, seed); }) - byTriplets(seed)).cwiseAbs().maxCoeff(),
              1e-15)
        << "seed " << seed;
  // Fewer calls (the last scalars missing), then more (an extra entry inside the pattern), then
  // the calls in another order: the matrix each time is what those calls add.
  {
    TripletAccumulator triplets({});
    auto fewer = [](MatrixAccumulator& a) {
      std::mt19937 random(7);
      std::uniform_real_distribution<double> value(-1, 1);
      for (int e = 0; e < 40; ++e) {
        Mat3 block;
        for (int k = 0; k < 9; ++k) block(k / 3, k % 3) = value(random);
        a.add(6 * ((e * 7) % 10) + 3 * (e % 2), 6 * ((e * 3) % 10), block);
      }
    };
    fewer(triplets);
    Eigen::SparseMatrix<double> expected;
    triplets.build(expected, 60);
    EXPECT_LT((assemble([&] { fewer(acc); }) - Eigen::MatrixXd(expected)).cwiseAbs().maxCoeff(),
              1e-15);
  }
  Eigen::MatrixXd more = byTriplets(4);
  more(0, 0) += 0.25;
  EXPECT_LT((assemble([&] {
               addSome(acc, 4);
               acc.add(0, 0, 0.25);
             }) -
             more)
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  Eigen::MatrixXd swapped = byTriplets(5);
  swapped(0, 0) += 0.5;
  EXPECT_LT((assemble([&] {
               acc.add(0, 0, 0.5);
               addSome(acc, 5);
             }) -
             swapped)
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT((assemble([&] { addSome(acc, 6); }) - byTriplets(6)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(acc.patternBuilds(), 1) << "every call stayed inside the first pattern";
}

}  // namespace
}  // namespace haystack
