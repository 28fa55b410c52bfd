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
  // SOFA's scenes name the matrix type as the template: SOFA assembles the system in it, the
  // iterations being the same; here the CG solvers stay matrix-free (same iterates up to
  // rounding) and SparseLDLSolver assembles into CHOLMOD's format whatever the name.
  for (const char* matrix : {"CompressedRowSparseMatrixd", "CompressedRowSparseMatrixMat3x3d",
                             "FullMatrix", "SparseMatrix"}) {
    factory.add<CGLinearSolver>("CGLinearSolver", matrix);
    factory.add<PCGLinearSolver>("PCGLinearSolver", matrix);
  }
  factory.add<SparseLDLSolver>("SparseLDLSolver", "CompressedRowSparseMatrixd");
  // SOFA's templates without the scalar's suffix.
  factory.addTemplateAlias("CompressedRowSparseMatrix", "CompressedRowSparseMatrixd");
  factory.addTemplateAlias("CompressedRowSparseMatrixMat3x3", "CompressedRowSparseMatrixMat3x3d");
}

}  // namespace haystack::components
