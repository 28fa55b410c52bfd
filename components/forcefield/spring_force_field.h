#pragma once

#include <vector>

#include "framework/base_force_field.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// One linear spring between node a of the first state and node b of the second.
struct Spring {
  Index a = 0;
  Index b = 0;
  double stiffness = 0;    // ks, N/m
  double damping = 0;      // kd, N·s/m, along the spring
  double rest_length = 0;  // L, m
};

/// Linear springs with damping along their axis, within one state or between two
/// (SOFA's StiffSpringForceField). The force on a is (ks (l − L) + kd (v_b − v_a)·u) u with
/// u = (x_b − x_a)/l, and the opposite on b.
///
/// Springs are given either as SOFA's `spring` list ("a b ks kd L" per spring) or by
/// `indices1`, `indices2`, `stiffness`, `damping` (one value or one per spring) and `lengths`
/// (empty: the rest distances).
/// The stiffness matrix is the exact derivative of the elastic part; the damping force's change
/// of direction with x is left out (it vanishes at rest and SOFA leaves it out too).
class SpringForceField : public BaseForceField {
 public:
  SpringForceField();
  /// Finds the states; the springs are made in bwdInit(), once every state is initialised (the
  /// objects may sit in child nodes, initialised after this one).
  void init() override;
  void bwdInit() override;
  void reinit() override {
    init();
    bwdInit();
  }
  void addForce() override;
  void addDForce(double kFactor, double bFactor) override;
  void addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) override;
  double potentialEnergy() const override;
  std::vector<BaseMechanicalState*> states() const override;
  const std::vector<Spring>& springs() const { return springs_; }

 protected:
  /// For a derived field that reads `stiffness` and `damping` in other units (per unit length).
  struct Meaning {
    const char* stiffness_unit;
    const char* stiffness_help;
    const char* damping_unit;
    const char* damping_help;
  };
  explicit SpringForceField(const Meaning& meaning);

  /// Subclasses make their springs here (called by bwdInit() after the states are found);
  /// return false after reporting an error.
  virtual bool makeSprings(std::vector<Spring>& springs);
  MechanicalState<Vec3Types>* first() const { return object1_.get(); }
  /// Whether springs were listed explicitly (`spring`, `indices1`, `indices2`, `lengths`).
  bool hasExplicitSprings() const {
    return spring_list_.isSet() || indices1_.isSet() || indices2_.isSet() || lengths_.isSet();
  }
  MechanicalState<Vec3Types>* second() const { return object2_.get(); }

  Data<std::vector<double>> stiffness_;
  Data<std::vector<double>> damping_;

 private:
  /// The 3x3 block ∂f_a/∂x_b of one spring.
  Mat3 stiffnessBlock(const Spring& s) const;

  Data<std::vector<double>> spring_list_;
  Data<std::vector<Index>> indices1_;
  Data<std::vector<Index>> indices2_;
  Data<std::vector<double>> lengths_;
  Link<MechanicalState<Vec3Types>> object1_;
  Link<MechanicalState<Vec3Types>> object2_;
  std::vector<Spring> springs_;
};

/// SpringForceField registered as StiffSpringForceField (SOFA's name).
class StiffSpringForceField : public SpringForceField {};

}  // namespace haystack::components
