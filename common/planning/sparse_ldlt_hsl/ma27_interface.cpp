// MA27's Fortran entry points (hsl_ma27.h) on phri's sparse LDLᵀ (sparse_ldlt.hpp). All state
// lives in the caller's arrays, as with HSL's MA27: IKEEP holds the analysis (pivot order,
// elimination tree, column counts), IW and A the factor. The one global is an atomic counter
// that numbers the analyses: re-entrant.
#include "hsl_ma27.h"

#include <algorithm>
#include <climits>
#include <cstdint>

#include "sparse_ldlt.hpp"

namespace {

namespace ldlt = phri::sparse_ldlt;

constexpr int kInfoLength = 20;

/// The checks MA27A and MA27B share; false (INFO(1) set) when N or NZ is out of range.
bool checkOrder(int n, int nz, int* info) {
  std::fill(info, info + kInfoLength, 0);
  if (n < 1) {
    info[0] = -1, info[1] = n;
    return false;
  }
  if (nz < 0) {
    info[0] = -2, info[1] = nz;
    return false;
  }
  return true;
}

int outOfRange(int n, int nz, const int* irn, const int* icn) {
  int count = 0;
  for (int e = 0; e < nz; ++e) count += ldlt::inRange(n, irn[e], icn[e]) ? 0 : 1;
  return count;
}

int clampToInt(std::int64_t value) { return static_cast<int>(std::min<std::int64_t>(value, INT_MAX)); }

}  // namespace

extern "C" {

const char* phri_hsl_backend(void) { return "phri sparse LDL^T (AMD, no pivoting)"; }

void ma27id_(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  icntl[0] = 6, icntl[1] = 6;  // Fortran units of HSL's messages (this backend prints nothing)
  cntl[0] = 0.1;               // HSL's pivot threshold u: no pivoting here, kept for callers
  cntl[1] = 1.0;
  cntl[2] = 0.0;               // CNTL(3): pivots of modulus ≤ this are zero
}

void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int*, int*, int* ikeep, int*,
                             int* nsteps, int* iflag, int*, double*, int* info, double* ops) {
  if (!checkOrder(*n, *nz, info)) return;
  const int order_n = *n;
  int* order = ikeep;
  int* parent = ikeep + order_n;
  int* counts = ikeep + 2 * order_n;
  const std::int64_t nnz_l = ldlt::analyse(order_n, *nz, irn, icn, *iflag == 1, order, parent, counts);
  if (nnz_l < 0) {
    info[0] = -7;
    return;
  }
  const ldlt::Sizes sizes = ldlt::factorSizes(order_n, *nz, nnz_l);
  if (sizes.integers > INT_MAX || sizes.reals > INT_MAX) {
    info[0] = sizes.integers > INT_MAX ? -3 : -4, info[1] = INT_MAX;
    return;
  }
  *nsteps = order_n;
  double flops = 0.0;
  for (int k = 0; k < order_n; ++k) flops += static_cast<double>(counts[k]) * counts[k];
  *ops = flops;
  const int bad = outOfRange(order_n, *nz, irn, icn);
  info[0] = bad > 0 ? 1 : 0, info[1] = bad;
  info[2] = info[4] = clampToInt(sizes.reals);      // NRLTOT, NRLNEC: LA for MA27B
  info[3] = info[5] = clampToInt(sizes.integers);   // NIRTOT, NIRNEC: LIW for MA27B
  info[6] = info[8] = clampToInt(nnz_l + order_n);  // reals of the factor
  info[7] = info[9] = clampToInt(sizes.integers);
}

void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw,
                             int* ikeep, int*, int* maxfrt, int*, int*, double* cntl, int* info) {
  if (!checkOrder(*n, *nz, info)) return;
  const int order_n = *n;
  const int* counts = ikeep + 2 * order_n;
  std::int64_t nnz_l = 0;
  for (int k = 0; k < order_n; ++k) nnz_l += counts[k];
  const ldlt::Sizes sizes = ldlt::factorSizes(order_n, *nz, nnz_l);
  iw[0] = 0;
  if (*liw < sizes.integers) {
    info[0] = -3, info[1] = clampToInt(sizes.integers);
    return;
  }
  if (*la < sizes.reals) {
    info[0] = -4, info[1] = clampToInt(sizes.reals);
    return;
  }
  const ldlt::FactorResult result = ldlt::factorise(order_n, *nz, irn, icn, ikeep, ikeep + order_n, counts, nnz_l,
                                                    cntl[2], a, iw);
  if (result.bad_order) {
    info[0] = -7;
    return;
  }
  if (result.singular) {
    info[0] = -5, info[1] = result.pivot + 1;
    return;
  }
  *maxfrt = order_n;
  info[0] = result.out_of_range > 0 ? 1 : 0, info[1] = result.out_of_range;
  info[8] = clampToInt(nnz_l + order_n);
  info[9] = clampToInt(sizes.integers);
  info[14] = result.negative;  // NEIG
}

void ma27cd_(int* n, double* a, int*, int* iw, int*, double* w, int* maxfrt, double* rhs, int*, int*,
                             int*, void*) {
  // Without a factor of this order (or with too small a W) there is nothing sound to return.
  if (*maxfrt < *n || !ldlt::holdsFactor(iw, *n)) return;
  ldlt::solve(a, iw, w, rhs);
}

}  // extern "C"
