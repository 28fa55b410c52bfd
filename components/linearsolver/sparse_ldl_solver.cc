#include "components/linearsolver/sparse_ldl_solver.h"

#include <cholmod.h>

#include <dlfcn.h>

#include <cstring>
#include <mutex>

#include "framework/node.h"
#include "framework/timing.h"

namespace haystack::components {

namespace {

// CHOLMOD's dense kernels go to the system BLAS. With OpenBLAS (threaded build, which is safe
// to call from several threads at once, unlike Debian's serial one), one BLAS thread per call:
// scene instances run in parallel on their own threads, and OpenBLAS's worker threads spin and
// wait when the other core is busy. Looked up at run time, so any BLAS links.
void useOneBlasThreadPerCall() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
  });
}

}  // namespace

struct SparseLDLSolver::Cholmod {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  Cholmod() {
    useOneBlasThreadPerCall();
    cholmod_start(&common);
    common.print = 0;  // errors are reported through the component, not printed by CHOLMOD
    common.error_handler = nullptr;
  }
  ~Cholmod() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  void freeFactor() {
    if (factor) cholmod_free_factor(&factor, &common);
    factor = nullptr;
  }
};

SparseLDLSolver::SparseLDLSolver() : cholmod_(std::make_unique<Cholmod>()) {}
SparseLDLSolver::~SparseLDLSolver() = default;

void SparseLDLSolver::init() { reset(); }

void SparseLDLSolver::reset() {
  cholmod_->freeFactor();
  pattern_outer_.clear();
  pattern_inner_.clear();
  ready_ = false;
  use_ldlt_ = false;
}

namespace {

// A view of an Eigen column-major matrix as a symmetric CHOLMOD matrix that reads its upper
// triangle (stype = 1). No copy.
cholmod_sparse viewUpper(Eigen::SparseMatrix<double>& m) {
  cholmod_sparse a{};
  a.nrow = static_cast<size_t>(m.rows());
  a.ncol = static_cast<size_t>(m.cols());
  a.nzmax = static_cast<size_t>(m.nonZeros());
  a.p = m.outerIndexPtr();
  a.i = m.innerIndexPtr();
  a.x = m.valuePtr();
  a.nz = nullptr;
  a.stype = 1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

}  // namespace

bool SparseLDLSolver::analyze() {
  ScopedTiming t(node()->timing(), "sparse LDL: symbolic analysis");
  cholmod_->freeFactor();
  auto& c = cholmod_->common;
  c.supernodal = use_ldlt_ ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
  c.final_ll = use_ldlt_ ? 0 : 1;
  cholmod_sparse a = viewUpper(matrix_);
  cholmod_->factor = cholmod_analyze(&a, &c);
  if (!cholmod_->factor || c.status < CHOLMOD_OK) {
    error("CHOLMOD could not analyse the " + std::to_string(matrix_.rows()) +
          "-row system (status " + std::to_string(c.status) + ")");
    return false;
  }
  pattern_outer_.assign(matrix_.outerIndexPtr(), matrix_.outerIndexPtr() + matrix_.outerSize() + 1);
  pattern_inner_.assign(matrix_.innerIndexPtr(), matrix_.innerIndexPtr() + matrix_.nonZeros());
  ++analysis_count_;
  return true;
}

bool SparseLDLSolver::factorize() {
  ScopedTiming t(node()->timing(), "sparse LDL: factorisation");
  auto& c = cholmod_->common;
  cholmod_sparse a = viewUpper(matrix_);
  cholmod_factorize(&a, cholmod_->factor, &c);
  ++factorization_count_;
  return c.status == CHOLMOD_OK;
}

void SparseLDLSolver::setSystem(const LinearSystem& system) {
  TimingStats& timing = node()->timing();
  {
    ScopedTiming t(timing, "sparse LDL: assembly");
    system.assemble(matrix_);
    matrix_.makeCompressed();
  }
  ready_ = false;
  const bool same_pattern =
      cholmod_->factor &&
      pattern_outer_.size() == static_cast<std::size_t>(matrix_.outerSize() + 1) &&
      pattern_inner_.size() == static_cast<std::size_t>(matrix_.nonZeros()) &&
      std::memcmp(pattern_outer_.data(), matrix_.outerIndexPtr(),
                  pattern_outer_.size() * sizeof(int)) == 0 &&
      std::memcmp(pattern_inner_.data(), matrix_.innerIndexPtr(),
                  pattern_inner_.size() * sizeof(int)) == 0;
  if (!same_pattern && !analyze()) return;
  if (factorize()) {
    ready_ = true;
    return;
  }
  if (cholmod_->common.status == CHOLMOD_NOT_POSDEF && !use_ldlt_) {
    // Not positive definite: switch to LDLᵀ for good (the next steps are likely alike).
    use_ldlt_ = true;
    info("the system matrix is not positive definite: using a simplicial LDLT factorisation");
    if (analyze() && factorize()) {
      ready_ = true;
      return;
    }
  }
  error("CHOLMOD could not factorise the " + std::to_string(matrix_.rows()) +
        "-row system (status " + std::to_string(cholmod_->common.status) +
        (cholmod_->common.status == CHOLMOD_NOT_POSDEF ? ": singular or indefinite)" : ")"));
}

bool SparseLDLSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (!ready_) return false;
  ScopedTiming t(node()->timing(), "sparse LDL: triangular solves");
  auto& c = cholmod_->common;
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(b.size());
  rhs.ncol = 1;
  rhs.nzmax = static_cast<size_t>(b.size());
  rhs.d = static_cast<size_t>(b.size());
  rhs.x = const_cast<double*>(b.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* solution = cholmod_solve(CHOLMOD_A, cholmod_->factor, &rhs, &c);
  if (!solution) {
    error("CHOLMOD could not solve (status " + std::to_string(c.status) + ")");
    return false;
  }
  x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(solution->x), b.size());
  cholmod_free_dense(&solution, &c);
  return true;
}

bool SparseLDLSolver::addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j,
                                 double factor, Eigen::MatrixXd& w) {
  if (!ready_) return false;
  ScopedTiming t(node()->timing(), "sparse LDL: J A^-1 J^T");
  auto& c = cholmod_->common;
  // Dense right-hand sides: a few rows, and L⁻¹ P Jᵀ fills in anyway; CHOLMOD's supernodal
  // solves then work on all the columns at once (BLAS level 3).
  Eigen::MatrixXd jt = Eigen::MatrixXd(j.transpose());  // n x rows
  auto dense = [](Eigen::MatrixXd& m) {
    cholmod_dense d{};
    d.nrow = static_cast<size_t>(m.rows());
    d.ncol = static_cast<size_t>(m.cols());
    d.nzmax = static_cast<size_t>(m.size());
    d.d = static_cast<size_t>(m.rows());
    d.x = m.data();
    d.xtype = CHOLMOD_REAL;
    d.dtype = CHOLMOD_DOUBLE;
    return d;
  };
  cholmod_dense b = dense(jt);
  cholmod_dense* pb = cholmod_solve(CHOLMOD_P, cholmod_->factor, &b, &c);
  cholmod_dense* y = pb ? cholmod_solve(CHOLMOD_L, cholmod_->factor, pb, &c) : nullptr;
  cholmod_dense* z = y ? cholmod_solve(CHOLMOD_D, cholmod_->factor, y, &c) : nullptr;
  const bool ok = z != nullptr;
  if (ok) {
    auto view = [&](cholmod_dense* m) {
      return Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(m->x), jt.rows(),
                                               jt.cols());
    };
    w.noalias() += factor * (view(y).transpose() * view(z));
  } else {
    error("CHOLMOD could not solve for the constraint rows (status " + std::to_string(c.status) +
          ")");
  }
  if (pb) cholmod_free_dense(&pb, &c);
  if (y) cholmod_free_dense(&y, &c);
  if (z) cholmod_free_dense(&z, &c);
  return ok;
}

double SparseLDLSolver::factorNonZeros() const { return cholmod_->common.lnz; }
double SparseLDLSolver::factorFlops() const { return cholmod_->common.fl; }

std::string SparseLDLSolver::lastSolveSummary() const {
  return "SparseLDL: " + std::to_string(matrix_.rows()) +
         " rows, nnz(L) = " + std::to_string(static_cast<long>(factorNonZeros())) + ", " +
         std::to_string(analysis_count_) + " analyses, " + std::to_string(factorization_count_) +
         " factorisations";
}

}  // namespace haystack::components
