// The derivative registry (tests/derivative_checks.h): every force field, mass, constraint and
// mapping the factory can create has a test named Derivatives_<key> that puts it through the
// harness, and every such test names one of them. The listing is printed.

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "framework/base_constraint.h"
#include "framework/base_force_field.h"
#include "framework/base_mapping.h"
#include "framework/base_mass.h"
#include "tests/derivative_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

constexpr const char* kPrefix = "Derivatives_";

/// What the harness checks for a component, by its kind; "" for the other kinds.
std::string kindOf(const Component& component) {
  if (dynamic_cast<const BaseForceField*>(&component)) return "force field (f, K, B)";
  if (dynamic_cast<const BaseMass*>(&component)) return "mass (M, energy, weight)";
  if (dynamic_cast<const BaseConstraint*>(&component)) return "constraint (H)";
  if (dynamic_cast<const BaseMapping*>(&component)) return "mapping (J, Jᵀ)";
  return "";
}

/// Registry key → "Suite.Test" of every Derivatives_ test compiled into this program.
std::map<std::string, std::set<std::string>> derivativeTests() {
  std::map<std::string, std::set<std::string>> out;
  const auto* unit = ::testing::UnitTest::GetInstance();
  for (int s = 0; s < unit->total_test_suite_count(); ++s) {
    const auto* suite = unit->GetTestSuite(s);
    for (int t = 0; t < suite->total_test_count(); ++t) {
      const std::string name = suite->GetTestInfo(t)->name();
      if (name.rfind(kPrefix, 0) != 0) continue;
      const std::string key =
          name.substr(std::string(kPrefix).size(), name.find('/') - std::string(kPrefix).size());
      out[key].insert(std::string(suite->name()) + "." + name);
    }
  }
  return out;
}

TEST(DerivativeRegistry, EveryForceFieldMassConstraintAndMappingHasADerivativeTest) {
  const auto tests = derivativeTests();
  std::map<std::string, std::string> components;  // key → kind
  for (const auto& [name, entry] : testing::testFactory().entries()) {
    for (const auto& [template_name, creator] : entry.creators) {
      const std::unique_ptr<Component> component = creator();
      const std::string kind = kindOf(*component);
      if (!kind.empty()) components[testing::derivativeTestKey(name, template_name)] = kind;
    }
  }
  ASSERT_GE(components.size(), 15u) << "the factory has its force fields, masses, ...";
  for (const auto& [key, kind] : components) {
    const auto it = tests.find(key);
    if (it == tests.end()) {
      ADD_FAILURE() << key << " (" << kind << ") has no test named " << kPrefix << key;
      continue;
    }
    std::printf("%-36s %-26s %s", key.c_str(), kind.c_str(), it->second.begin()->c_str());
    if (it->second.size() > 1) std::printf(" (and %zu more)", it->second.size() - 1);
    std::printf("\n");
  }
  for (const auto& [key, names] : tests)
    EXPECT_TRUE(components.count(key))
        << *names.begin() << " names no force field, mass, constraint or mapping of the factory";
}

TEST(DerivativeRegistry, KeysJoinClassAndTemplate) {
  EXPECT_EQ(testing::derivativeTestKey("RigidMapping", "Rigid3d,Vec3d"),
            "RigidMapping_Rigid3d_Vec3d");
  EXPECT_EQ(testing::derivativeTestKey("NeedleInsertionConstraint", ""),
            "NeedleInsertionConstraint");
}

}  // namespace
}  // namespace haystack
