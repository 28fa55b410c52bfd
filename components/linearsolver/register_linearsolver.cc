#include "components/linearsolver/cg_linear_solver.h"
#include "components/linearsolver/pcg_linear_solver.h"
#include "components/linearsolver/sparse_ldl_solver.h"
#include "components/linearsolver/warp_preconditioner.h"
#include "components/register_components.h"

namespace haystack::components {

void registerLinearSolverComponents(Factory& factory) {
  factory.add<CGLinearSolver>("CGLinearSolver", "GraphScattered",
                              "conjugate gradient, matrix-free (SOFA's stopping rules)");
  factory.add<PCGLinearSolver>(
      "PCGLinearSolver", "GraphScattered",
      "preconditioned CG, refreshing a direct solver's factor now and then");
  factory.add<SparseLDLSolver>("SparseLDLSolver", "CompressedRowSparseMatrixMat3x3d",
                               "sparse direct solver (SuiteSparse CHOLMOD)");
  factory.add<WarpPreconditioner>(
      "WarpPreconditioner", "GraphScattered",
      "preconditioner: another solver's factor, rotated with the nodes of a corotational body");
  // SOFA's scenes name the matrix type as the template; both give the same solver here.
  factory.add<SparseLDLSolver>("SparseLDLSolver", "CompressedRowSparseMatrixd");
}

}  // namespace haystack::components
