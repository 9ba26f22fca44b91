#pragma once
/// @file
/// A sparse LDLᵀ factorisation without pivoting that keeps its whole state in caller-owned
/// arrays, so that it can sit behind MA27's Fortran interface (hsl_ma27.h).
///
/// Algorithm: fill-reducing ordering by approximate minimum degree (Amestoy, Davis & Duff,
/// SIAM J. Matrix Anal. Appl. 17(4), 1996; Eigen's port of CSparse's AMD), then the up-looking
/// LDLᵀ of T. A. Davis, "Algorithm 849: A concise sparse Cholesky factorization package",
/// ACM TOMS 31(4), 2005: elimination tree and column counts once per pattern, each row of L
/// by a sparse triangular solve along the tree. The permuted pattern and each row's path
/// through the tree are built at the first factorisation after an analysis and kept for the
/// next ones (an interior-point solve factorises one pattern several times); the arithmetic,
/// and so every bit of the factor, is the same as when they are found anew. Without pivoting
/// the factorisation exists and is stable for symmetric quasi-definite matrices [H Jᵀ; J −D]
/// with H, D positive definite (R. J. Vanderbei, SIAM J. Optim. 5(1), 1995), for any symmetric
/// ordering — which is what an interior-point KKT matrix becomes once Ipopt perturbs its (2,2)
/// block. A zero or cancellation-sized pivot is reported instead of being pivoted away, so
/// Ipopt perturbs.
///
/// Layout of the factor (all offsets from the start of the arrays; nz input entries, n the
/// order, nl = nnz(L) strictly below the diagonal):
///   ints  [0] magic, [1] n, [2] nz, [3] nl, [4] the stamp of the analysis whose structure
///         follows, [5] triplets outside the matrix, then order (n), Lp (n+1), Li (nl), the
///         permuted upper triangle (n+1 + nz) with each entry's triplet (nz), the rows of L
///         (n+1 + nl), then workspace (5n);
///   reals [0, nz) the input values, then Lx (nl), D (n), then workspace (n).

#include <cstdint>

namespace phri::sparse_ldlt {

/// Integers and reals a factor of this shape needs (including the workspace).
struct Sizes {
  std::int64_t integers = 0;
  std::int64_t reals = 0;
};
Sizes factorSizes(int n, int nz, std::int64_t nnz_l);

/// True when entry e of 1-based triplets lies inside the n×n matrix (others are ignored).
inline bool inRange(int n, int row, int column) { return row >= 1 && row <= n && column >= 1 && column <= n; }

/// Symbolic analysis of the symmetric pattern of the triplets (irn[e], icn[e]), 1-based as in
/// Fortran, either triangle, duplicates summed, out-of-range entries ignored. Unless
/// `given_order`, `order` (n) receives the AMD elimination order (order[k] = the 1-based index
/// pivoted k-th). `parent` and `counts` (n each) receive the elimination tree of the permuted
/// matrix and the nonzeros per column of L; the last column's parent, always a root, is −1 − a
/// stamp that numbers the analysis. Returns nnz(L), or −1 if a given order is not a permutation.
std::int64_t analyse(int n, int nz, const int* irn, const int* icn, bool given_order, int* order, int* parent,
                     int* counts);

struct FactorResult {
  bool bad_order = false; ///< `order` is not a permutation of 1..n
  bool singular = false;  ///< a pivot was zero or lost to cancellation
  int pivot = -1;         ///< 0-based step of that pivot
  int negative = 0;       ///< negative pivots = negative eigenvalues (Sylvester's law of inertia)
  int out_of_range = 0;   ///< triplets outside the matrix, left out
};

/// Numeric factorisation of the matrix whose values a[0, nz) belong to the triplets, which must
/// be the analysed ones; `ints` and `reals` must hold factorSizes() entries, and `ints` keeps
/// the structure for the next factorisation after the same analysis. A pivot d is treated as
/// zero when |d| ≤ max(zero_pivot, 1e-13 · Σ|terms summed into d|): exact zeros of a structurally
/// zero diagonal, and pivots that are rounding noise.
FactorResult factorise(int n, int nz, const int* irn, const int* icn, const int* order, const int* parent,
                       const int* counts, std::int64_t nnz_l, double zero_pivot, double* reals, int* ints);

/// True when `ints` holds a factor of order n written by factorise().
bool holdsFactor(const int* ints, int n);

/// Overwrites rhs (n) with A⁻¹·rhs; `work` holds n reals.
void solve(const double* reals, const int* ints, double* work, double* rhs);

}  // namespace phri::sparse_ldlt
