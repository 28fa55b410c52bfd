#include "components/linearsolver/sparse_ldl_solver.h"

#include <cholmod.h>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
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
  Cholmod() {
    useOneBlasThreadPerCall();
    cholmod_start(&common);
    common.print = 0;  // errors are reported through the component, not printed by CHOLMOD
    common.error_handler = nullptr;
  }
  ~Cholmod() { cholmod_finish(&common); }
};

/// A CHOLMOD factor (symbolic or numeric) owned on its own: it may be shared by saved states and
/// by other instances, and outlive the solver that made it, so it is freed with a workspace of
/// its own (CHOLMOD's default allocator is the process's malloc).
struct SparseLDLSolver::Factor {
  cholmod_factor* l = nullptr;
  // The matrix values it factorises (the pattern is its analysis's); empty before it has any.
  std::vector<double> values;
  explicit Factor(cholmod_factor* factor) : l(factor) {}
  Factor(const Factor&) = delete;
  Factor& operator=(const Factor&) = delete;
  ~Factor() {
    if (!l) return;
    cholmod_common c;
    cholmod_start(&c);
    cholmod_free_factor(&l, &c);
    cholmod_finish(&c);
  }
};

/// A symbolic analysis and what it was made for; immutable once made.
struct SparseLDLSolver::Analysis {
  std::unique_ptr<Factor> symbolic;  // never factorised: numeric factors start as its copies
  std::vector<int> outer, inner;     // the pattern analysed
  bool ldlt = false;                 // simplicial LDLᵀ (else CHOLMOD's choice, LLᵀ)
  double lnz = 0, flops = 0;         // non-zeros of L, flops of a factorisation
  // A supernodal factor's tree, for forward solves of sparse right-hand sides (empty if the
  // factor is simplicial): the row of P b for each row of b, the supernode of each column of L,
  // each supernode's parent (-1: a root), and the factor entries each supernode holds.
  std::vector<int> permuted_row, supernode_of, parent;
  std::vector<double> entries;
  double total_entries = 0;

  void makeSupernodalTree(const cholmod_factor& l);

  bool fits(const Eigen::SparseMatrix<double>& m, bool use_ldlt) const {
    return ldlt == use_ldlt && outer.size() == static_cast<std::size_t>(m.outerSize() + 1) &&
           inner.size() == static_cast<std::size_t>(m.nonZeros()) &&
           std::memcmp(outer.data(), m.outerIndexPtr(), outer.size() * sizeof(int)) == 0 &&
           std::memcmp(inner.data(), m.innerIndexPtr(), inner.size() * sizeof(int)) == 0;
  }
};

SparseLDLSolver::SparseLDLSolver() : cholmod_(std::make_unique<Cholmod>()) {}
SparseLDLSolver::~SparseLDLSolver() = default;

void SparseLDLSolver::init() {
  // The analysis is a cache (kept: a re-initialised solver sees the same pattern again).
  factor_.reset();
  ready_ = false;
  use_ldlt_ = false;
  factorization_count_ = 0;
  reused_count_ = 0;
}

void SparseLDLSolver::saveState(StateArchive& out) const {
  out.save(factor_);  // shared, not copied: never modified while shared
  out.save(factor_ ? analysis_ : std::shared_ptr<const Analysis>());
  out.save(ready_);
  out.save(use_ldlt_);
  out.save(factorization_count_);
  out.save(reused_count_);
}

void SparseLDLSolver::restoreState(const StateArchive& in) {
  in.restore(factor_);
  std::shared_ptr<const Analysis> analysis;
  in.restore(analysis);
  // The factor's own analysis (equivalent to this instance's if it has one for the pattern);
  // without a factor, the kept one.
  if (analysis) analysis_ = std::move(analysis);
  in.restore(ready_);
  in.restore(use_ldlt_);
  in.restore(factorization_count_);
  in.restore(reused_count_);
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

/// CHOLMOD's options for LLᵀ (supernodal where it pays) or simplicial LDLᵀ, and the orderings
/// tried. CHOLMOD's default tries METIS only when AMD's factor looks costly (≥ 500 flops per
/// entry of L), and so keeps AMD for layer-like meshes such as the abdominal wall's, where METIS
/// gives the smaller factor (docs/architecture.md §7): both are tried and the smaller kept.
void configure(cholmod_common& c, bool ldlt) {
  c.supernodal = ldlt ? CHOLMOD_SIMPLICIAL : CHOLMOD_AUTO;
  c.final_ll = ldlt ? 0 : 1;
  c.nmethods = 2;
  c.method[0].ordering = CHOLMOD_AMD;
  c.method[1].ordering = CHOLMOD_METIS;
  c.postorder = 1;
}

/// CHOLMOD's untyped arrays, typed.
template <class T>
const T* as(const void* p) {
  return static_cast<const T*>(p);
}

}  // namespace

void SparseLDLSolver::Analysis::makeSupernodalTree(const cholmod_factor& l) {
  if (!l.is_super || l.itype != CHOLMOD_INT || !l.Perm) return;
  const auto n = static_cast<std::size_t>(l.n);
  const auto nsuper = static_cast<int>(l.nsuper);
  const int* perm = as<int>(l.Perm);
  const int* super = as<int>(l.super);
  const int* pi = as<int>(l.pi);
  const int* rows = as<int>(l.s);
  permuted_row.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    permuted_row[static_cast<std::size_t>(perm[k])] = static_cast<int>(k);
  supernode_of.assign(n, 0);
  parent.assign(static_cast<std::size_t>(nsuper), -1);
  entries.assign(static_cast<std::size_t>(nsuper), 0);
  for (int s = 0; s < nsuper; ++s)
    for (int j = super[s]; j < super[s + 1]; ++j) supernode_of[static_cast<std::size_t>(j)] = s;
  total_entries = 0;
  for (int s = 0; s < nsuper; ++s) {
    const int columns = super[s + 1] - super[s];
    const int height = pi[s + 1] - pi[s];
    // The parent holds the first row below the diagonal block.
    if (height > columns)
      parent[static_cast<std::size_t>(s)] =
          supernode_of[static_cast<std::size_t>(rows[pi[s] + columns])];
    entries[static_cast<std::size_t>(s)] = static_cast<double>(height) * columns;
    total_entries += entries[static_cast<std::size_t>(s)];
  }
}

bool SparseLDLSolver::analyze() {
  ScopedTiming t(node()->timing(), "sparse LDL: symbolic analysis");
  factor_.reset();  // of another analysis
  analysis_.reset();
  auto& c = cholmod_->common;
  configure(c, use_ldlt_);
  cholmod_sparse a = viewUpper(matrix_);
  auto analysis = std::make_shared<Analysis>();
  {
    // METIS draws from a random generator it reseeds at each call but keeps in one global state:
    // two analyses at once (scene instances on two threads) would interleave its draws and give
    // orderings, and so round-off, that depend on the timing.
    static std::mutex metis;
    const std::lock_guard<std::mutex> one_at_a_time(metis);
    analysis->symbolic = std::make_unique<Factor>(cholmod_analyze(&a, &c));
  }
  if (!analysis->symbolic->l || c.status < CHOLMOD_OK) {
    error("CHOLMOD could not analyse the " + std::to_string(matrix_.rows()) +
          "-row system (status " + std::to_string(c.status) + ")");
    return false;
  }
  analysis->outer.assign(matrix_.outerIndexPtr(),
                         matrix_.outerIndexPtr() + matrix_.outerSize() + 1);
  analysis->inner.assign(matrix_.innerIndexPtr(), matrix_.innerIndexPtr() + matrix_.nonZeros());
  analysis->ldlt = use_ldlt_;
  analysis->lnz = c.lnz;
  analysis->flops = c.fl;
  analysis->makeSupernodalTree(*analysis->symbolic->l);
  analysis_ = std::move(analysis);
  ++analysis_count_;
  return true;
}

bool SparseLDLSolver::factorize() {
  ScopedTiming t(node()->timing(), "sparse LDL: factorisation");
  auto& c = cholmod_->common;
  // The analysis may come from another instance (a restored state): the same options as there.
  configure(c, analysis_->ldlt);
  if (!factor_ || factor_.use_count() > 1) {
    // Shared with a saved state (or none yet): a new factor from the symbolic analysis.
    cholmod_factor* copy = cholmod_copy_factor(analysis_->symbolic->l, &c);
    if (!copy) {
      factor_.reset();
      return false;
    }
    factor_ = std::make_shared<Factor>(copy);
  }
  cholmod_sparse a = viewUpper(matrix_);
  factor_->values.clear();
  cholmod_factorize(&a, factor_->l, &c);
  ++factorization_count_;
  if (c.status != CHOLMOD_OK) return false;
  factor_->values.assign(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros());
  return true;
}

void SparseLDLSolver::setSystem(const LinearSystem& system) {
  TimingStats& timing = node()->timing();
  {
    ScopedTiming t(timing, "sparse LDL: assembly");
    system.assemble(matrix_);
    matrix_.makeCompressed();
  }
  ready_ = false;
  if (!(analysis_ && analysis_->fits(matrix_, use_ldlt_)) && !analyze()) return;
  // The same matrix as the factor's, bit for bit (a linear body's system: constant while its
  // fixed DoFs are): the factor stands.
  if (factor_ && factor_->values.size() == static_cast<std::size_t>(matrix_.nonZeros()) &&
      analysis_->ldlt == use_ldlt_ &&
      std::memcmp(factor_->values.data(), matrix_.valuePtr(),
                  factor_->values.size() * sizeof(double)) == 0) {
    ++reused_count_;
    ready_ = true;
    return;
  }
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
  Eigen::MatrixXd solution;
  if (!solveColumns(b, solution)) return false;
  x = solution.col(0);
  return true;
}

bool SparseLDLSolver::solveColumns(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  if (!ready_) return false;
  ScopedTiming t(node()->timing(), "sparse LDL: triangular solves");
  auto& c = cholmod_->common;
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(b.rows());
  rhs.ncol = static_cast<size_t>(b.cols());
  rhs.nzmax = static_cast<size_t>(b.size());
  rhs.d = static_cast<size_t>(b.rows());
  rhs.x = const_cast<double*>(b.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* solution = cholmod_solve(CHOLMOD_A, factor_->l, &rhs, &c);
  if (!solution) {
    error("CHOLMOD could not solve (status " + std::to_string(c.status) + ")");
    return false;
  }
  x = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(solution->x), b.rows(),
                                        b.cols());
  cholmod_free_dense(&solution, &c);
  return true;
}

bool SparseLDLSolver::addJMInvJt(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j,
                                 double factor, Eigen::MatrixXd& w) {
  if (!ready_) return false;
  ScopedTiming t(node()->timing(), "sparse LDL: J A^-1 J^T");
  if (!analysis_->parent.empty() && factor_->l->is_super && factor_->l->is_ll)
    return addJMInvJtSparse(j, factor, w);
  auto& c = cholmod_->common;
  // A simplicial factor: dense right-hand sides, all of J's rows at once.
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
  cholmod_dense* pb = cholmod_solve(CHOLMOD_P, factor_->l, &b, &c);
  cholmod_dense* y = pb ? cholmod_solve(CHOLMOD_L, factor_->l, pb, &c) : nullptr;
  cholmod_dense* z = y ? cholmod_solve(CHOLMOD_D, factor_->l, y, &c) : nullptr;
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

bool SparseLDLSolver::addJMInvJtSparse(const Eigen::SparseMatrix<double, Eigen::RowMajor>& j,
                                       double factor, Eigen::MatrixXd& w) {
  // With A = Pᵀ L Lᵀ P: J A⁻¹ Jᵀ = Yᵀ Y, Y = L⁻¹ P Jᵀ. Y's non-zero rows are the columns of the
  // supernodes that P Jᵀ's non-zero rows reach going up the elimination tree: the forward solve
  // visits those only, a child before its parent (supernodes are numbered so).
  const cholmod_factor& l = *factor_->l;
  const Analysis& a = *analysis_;
  const int* super = as<int>(l.super);
  const int* pi = as<int>(l.pi);
  const int* px = as<int>(l.px);
  const int* rows = as<int>(l.s);
  const double* lx = as<double>(l.x);
  const auto m = static_cast<Eigen::Index>(j.rows());
  y_.setZero(static_cast<Eigen::Index>(l.n), m);
  reached_.assign(a.parent.size(), 0);
  std::vector<int> reach;
  for (int r = 0; r < j.outerSize(); ++r)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(j, r); it; ++it) {
      const int k = a.permuted_row[static_cast<std::size_t>(it.col())];
      y_(k, r) += it.value();
      for (int s = a.supernode_of[static_cast<std::size_t>(k)]; s >= 0 && !reached_[s];
           s = a.parent[static_cast<std::size_t>(s)]) {
        reached_[static_cast<std::size_t>(s)] = 1;
        reach.push_back(s);
      }
    }
  std::sort(reach.begin(), reach.end());
  Eigen::MatrixXd below;
  double entries = 0;
  for (const int s : reach) {
    const int first = super[s], columns = super[s + 1] - super[s], height = pi[s + 1] - pi[s];
    const Eigen::Map<const Eigen::MatrixXd> block(lx + px[s], height, columns);
    auto ys = y_.middleRows(first, columns);
    block.topRows(columns).triangularView<Eigen::Lower>().solveInPlace(ys);
    if (height > columns) {
      below.noalias() = block.bottomRows(height - columns) * ys;
      const int* below_rows = rows + pi[s] + columns;
      for (int i = 0; i < height - columns; ++i) y_.row(below_rows[i]) -= below.row(i);
    }
    w.noalias() += factor * (ys.transpose() * ys);
    entries += a.entries[static_cast<std::size_t>(s)];
  }
  reached_entries_ += entries;
  offered_entries_ += a.total_entries;
  return true;
}

bool SparseLDLSolver::supernodal() const { return factor_ && factor_->l->is_super; }

double SparseLDLSolver::factorNonZeros() const { return analysis_ ? analysis_->lnz : 0; }
double SparseLDLSolver::factorFlops() const { return analysis_ ? analysis_->flops : 0; }

std::size_t SparseLDLSolver::factorBytes() const {
  if (!factor_) return 0;
  const cholmod_factor& l = *factor_->l;
  if (l.is_super)
    return l.xsize * sizeof(double) + l.ssize * sizeof(int) + (l.nsuper + 1) * 3 * sizeof(int) +
           l.n * sizeof(int);
  return l.nzmax * (sizeof(double) + sizeof(int)) + l.n * 5 * sizeof(int);
}

std::string SparseLDLSolver::lastSolveSummary() const {
  const long rows = analysis_ ? static_cast<long>(analysis_->outer.size()) - 1 : 0;
  return "SparseLDL: " + std::to_string(rows) +
         " rows, nnz(L) = " + std::to_string(static_cast<long>(factorNonZeros())) + ", " +
         std::to_string(analysis_count_) + " analyses, " + std::to_string(factorization_count_) +
         " factorisations, " + std::to_string(reused_count_) + " reused for an unchanged matrix" +
         (offered_entries_ > 0 ? ", J A^-1 J^T solves on " +
                                     std::to_string(static_cast<int>(
                                         std::lround(100 * reached_entries_ / offered_entries_))) +
                                     "% of the factor"
                               : "");
}

}  // namespace haystack::components
