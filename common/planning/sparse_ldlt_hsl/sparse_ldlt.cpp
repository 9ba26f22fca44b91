#include "sparse_ldlt.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <vector>

namespace phri::sparse_ldlt {
namespace {

constexpr int kMagic = 0x4c444c27;  // "LDL'": marks an iw array that holds a factor
constexpr int kHeader = 6;
/// Numbers the analyses of this process, so that a factorisation can tell whether the
/// structure in its integer array was built for the analysis it is given.
std::atomic<unsigned> analyses{0};
/// Pivots smaller than this fraction of what was summed into them are rounding noise.
constexpr double kCancellation = 1e-13;

/// The upper triangle of P·A·Pᵀ by columns (entry (i, j) lands in column max, row min) from
/// 1-based triplets; `next` is n ints of workspace. When `src` is given, src[p] is the triplet
/// that entry p came from. Returns the number of entries outside the matrix (left out).
int permutedUpper(int n, int nz, const int* irn, const int* icn, const int* pinv, int* cp, int* ci, int* next,
                  int* src) {
  std::fill(cp, cp + n + 1, 0);
  int outside = 0;
  for (int e = 0; e < nz; ++e) {
    if (inRange(n, irn[e], icn[e])) ++cp[std::max(pinv[irn[e] - 1], pinv[icn[e] - 1]) + 1];
    else ++outside;
  }
  for (int k = 0; k < n; ++k) cp[k + 1] += cp[k];
  std::copy(cp, cp + n, next);
  for (int e = 0; e < nz; ++e) {
    if (!inRange(n, irn[e], icn[e])) continue;
    const int i = pinv[irn[e] - 1], j = pinv[icn[e] - 1];
    const int p = next[std::max(i, j)]++;
    ci[p] = std::min(i, j);
    if (src) src[p] = e;
  }
  return outside;
}

/// The pattern of A + Aᵀ (each column's row indices ascending, once each) from 1-based
/// triplets, as Eigen's AMDOrdering builds it from a matrix, without the matrix's values,
/// its transpose and their sum: the same pattern, so the same order, for a fraction of the work.
Eigen::SparseMatrix<double, Eigen::ColMajor, int> symmetricPattern(int n, int nz, const int* irn, const int* icn) {
  std::vector<int> start(n + 1, 0);
  for (int e = 0; e < nz; ++e) {
    if (!inRange(n, irn[e], icn[e])) continue;
    ++start[icn[e]];
    if (irn[e] != icn[e]) ++start[irn[e]];
  }
  for (int k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<int> rows(start[n]), next(start.begin(), start.end() - 1);
  for (int e = 0; e < nz; ++e) {
    if (!inRange(n, irn[e], icn[e])) continue;
    const int i = irn[e] - 1, j = icn[e] - 1;
    rows[next[j]++] = i;
    if (i != j) rows[next[i]++] = j;
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(n, n);
  pattern.resizeNonZeros(start[n]);
  int* outer = pattern.outerIndexPtr();
  int* inner = pattern.innerIndexPtr();
  int kept = 0;
  for (int k = 0; k < n; ++k) {
    outer[k] = kept;
    std::sort(rows.begin() + start[k], rows.begin() + start[k + 1]);
    const auto last = std::unique(rows.begin() + start[k], rows.begin() + start[k + 1]);
    for (auto it = rows.begin() + start[k]; it != last; ++it) inner[kept++] = *it;
  }
  outer[n] = kept;
  pattern.resizeNonZeros(kept);
  std::fill(pattern.valuePtr(), pattern.valuePtr() + kept, 0.0);
  return pattern;
}

/// pinv[order[k] − 1] = k; false unless `order` is a permutation of 1..n.
bool invert(int n, const int* order, int* pinv) {
  std::fill(pinv, pinv + n, -1);
  for (int k = 0; k < n; ++k) {
    const int i = order[k] - 1;
    if (i < 0 || i >= n || pinv[i] >= 0) return false;
    pinv[i] = k;
  }
  return true;
}

}  // namespace

Sizes factorSizes(int n, int nz, std::int64_t nnz_l) {
  Sizes s;
  s.integers = kHeader + n + (n + 1) + nnz_l + (n + 1) + 2 * std::int64_t{nz} + (n + 1) + nnz_l + 5 * std::int64_t{n};
  s.reals = nz + nnz_l + n + n;
  return s;
}

std::int64_t analyse(int n, int nz, const int* irn, const int* icn, bool given_order, int* order, int* parent,
                     int* counts) {
  if (!given_order) {
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern = symmetricPattern(n, nz, irn, icn);
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
    Eigen::internal::minimum_degree_ordering(pattern, perm);  // AMDOrdering's; indices()[k] = node eliminated k-th
    for (int k = 0; k < n; ++k) order[k] = perm.indices()[k] + 1;
  }
  std::vector<int> pinv(n), cp(n + 1), ci(nz), flag(n);
  if (!invert(n, order, pinv.data())) return -1;
  permutedUpper(n, nz, irn, icn, pinv.data(), cp.data(), ci.data(), flag.data(), nullptr);
  // Davis's ldl_symbolic: row k of L is the union of tree paths from the entries of column k.
  std::int64_t nnz_l = 0;
  for (int k = 0; k < n; ++k) {
    parent[k] = -1;
    flag[k] = k;
    counts[k] = 0;
    for (int p = cp[k]; p < cp[k + 1]; ++p) {
      for (int i = ci[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++counts[i];
        flag[i] = k;
      }
    }
  }
  for (int k = 0; k < n; ++k) nnz_l += counts[k];
  // The last column is always a root of the tree; its parent entry carries the analysis' stamp.
  parent[n - 1] = -1 - static_cast<int>(1 + analyses.fetch_add(1, std::memory_order_relaxed) % (INT_MAX - 1));
  return nnz_l;
}

namespace {

/// Where factorise() keeps each array in the caller's `ints` and `reals` (sparse_ldlt.hpp).
struct FactorLayout {
  FactorLayout(int n, int nz, int nl, double* reals, int* ints)
      : order(ints + kHeader), lp(order + n), li(lp + n + 1), cp(li + nl), ci(cp + n + 1), src(ci + nz),
        rp(src + nz), ri(rp + n + 1), lnz(ri + nl), pinv(lnz + n), next(pinv + n), flag(next + n),
        pattern(flag + n), lx(reals + nz), d(lx + nl), y(d + n) {}
  int* order;              // 0-based pivot order
  int* lp; int* li;        // columns of L: rows li[lp[i], lp[i+1])
  int* cp; int* ci;        // the upper triangle of P·A·Pᵀ by columns: rows ci[cp[k], cp[k+1]),
  int* src;                // and the triplet each entry came from
  int* rp; int* ri;        // row k of L below the diagonal: columns ri[rp[k], rp[k+1]), in the
                           // order the numeric solve visits them
  int* lnz;                // entries of each column of L so far
  int* pinv; int* next; int* flag; int* pattern;  // workspace while the structure is built
  double* lx; double* d;   // the factor
  double* y;               // the row being solved
};

/// The structure every factorisation after one analysis shares: the permuted pattern, L's
/// column pointers, and the pattern of each row of L as Davis's ldl_numeric finds it — the tree
/// paths from the entries of column k, each stacked in reverse so that a column comes after the
/// columns it depends on. Returns the number of triplets outside the matrix, or −1 if `order`
/// is not a permutation.
int buildStructure(int n, int nz, const int* irn, const int* icn, const int* order, const int* parent,
                   const int* counts, const FactorLayout& f) {
  if (!invert(n, order, f.pinv)) return -1;
  for (int k = 0; k < n; ++k) f.order[k] = order[k] - 1;
  const int outside = permutedUpper(n, nz, irn, icn, f.pinv, f.cp, f.ci, f.next, f.src);
  f.lp[0] = 0;
  for (int k = 0; k < n; ++k) f.lp[k + 1] = f.lp[k] + counts[k];
  f.rp[0] = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    f.flag[k] = k;
    for (int p = f.cp[k]; p < f.cp[k + 1]; ++p) {
      int len = 0;
      for (int i = f.ci[p]; f.flag[i] != k; i = parent[i]) {
        f.pattern[len++] = i;
        f.flag[i] = k;
      }
      while (len > 0) f.pattern[--top] = f.pattern[--len];
    }
    std::copy(f.pattern + top, f.pattern + n, f.ri + f.rp[k]);
    f.rp[k + 1] = f.rp[k] + (n - top);
  }
  return outside;
}

}  // namespace

FactorResult factorise(int n, int nz, const int* irn, const int* icn, const int* order, const int* parent,
                       const int* counts, std::int64_t nnz_l, double zero_pivot, double* reals, int* ints) {
  const int nl = static_cast<int>(nnz_l);
  const FactorLayout f(n, nz, nl, reals, ints);
  ints[0] = 0;  // no factor until this one is complete
  FactorResult result;
  // The structure is the same for every factorisation after one analysis (the triplets'
  // pattern and the order are): built at the first, kept in `ints` for the next.
  const int stamp = parent[n - 1];
  if (ints[1] != n || ints[2] != nz || ints[3] != nl || ints[4] != stamp || stamp >= -1) {
    ints[1] = n, ints[2] = nz, ints[3] = nl, ints[4] = 0;  // no structure until it is complete
    const int outside = buildStructure(n, nz, irn, icn, order, parent, counts, f);
    if (outside < 0) {
      result.bad_order = true;
      return result;
    }
    ints[5] = outside;
    ints[4] = stamp;
  }
  result.out_of_range = ints[5];

  // Davis's ldl_numeric: row k of L by a sparse triangular solve with the rows above it.
  const double* ax = reals;
  for (int k = 0; k < n; ++k) {
    f.y[k] = 0.0;
    f.lnz[k] = 0;
    for (int p = f.cp[k]; p < f.cp[k + 1]; ++p) f.y[f.ci[p]] += ax[f.src[p]];
    double pivot = f.y[k];
    double scale = std::abs(pivot);
    f.y[k] = 0.0;
    for (int q = f.rp[k]; q < f.rp[k + 1]; ++q) {
      const int i = f.ri[q];
      const double yi = f.y[i];
      f.y[i] = 0.0;
      const int end = f.lp[i] + f.lnz[i];
      for (int p = f.lp[i]; p < end; ++p) f.y[f.li[p]] -= f.lx[p] * yi;
      const double l_ki = yi / f.d[i];
      pivot -= l_ki * yi;
      scale += std::abs(l_ki * yi);
      f.li[end] = k;
      f.lx[end] = l_ki;
      ++f.lnz[i];
    }
    if (!(std::abs(pivot) > std::max(zero_pivot, kCancellation * scale))) {  // also NaN
      result.singular = true;
      result.pivot = k;
      return result;
    }
    f.d[k] = pivot;
    if (pivot < 0.0) ++result.negative;
  }
  ints[0] = kMagic;
  return result;
}

bool holdsFactor(const int* ints, int n) { return ints[0] == kMagic && ints[1] == n; }

void solve(const double* reals, const int* ints, double* work, double* rhs) {
  const int n = ints[1], nz = ints[2], nl = ints[3];
  const int* order = ints + kHeader;
  const int* lp = order + n;
  const int* li = lp + n + 1;
  const double* lx = reals + nz;
  const double* d = lx + nl;
  for (int k = 0; k < n; ++k) work[k] = rhs[order[k]];
  for (int j = 0; j < n; ++j) {  // L y = P b
    const double yj = work[j];
    if (yj != 0.0) {
      for (int p = lp[j]; p < lp[j + 1]; ++p) work[li[p]] -= lx[p] * yj;
    }
  }
  for (int j = 0; j < n; ++j) work[j] /= d[j];
  for (int j = n - 1; j >= 0; --j) {  // Lᵀ z = D⁻¹ y
    double s = work[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) s -= lx[p] * work[li[p]];
    work[j] = s;
  }
  for (int k = 0; k < n; ++k) rhs[order[k]] = work[k];
}

}  // namespace phri::sparse_ldlt
