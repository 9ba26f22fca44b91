#pragma once
/// @file
/// MA27's published Fortran interface (HSL, "MA27: sparse symmetric indefinite linear systems",
/// analyse MA27A, factorise MA27B, solve MA27C, defaults MA27I), implemented by libhsl.so of
/// this project on a sparse LDLᵀ without pivoting (sparse_ldlt.hpp). Ipopt 3.11's run-time HSL
/// loader dlopens a library named libhsl.so and looks these symbols up when `linear_solver` is
/// ma27; since phri links this library, the loader finds it already loaded.
///
/// Differences from HSL's MA27, all within what Ipopt's Ma27TSolverInterface relies on:
/// no threshold pivoting (CNTL(1), CNTL(2) are ignored): a zero or cancellation-sized pivot
/// ends MA27B with IFLAG = −5 (singular), which Ipopt answers by perturbing the KKT matrix;
/// MAXFRT is set to N (MA27C needs W of N reals); NSTEPS is set to N; IW is not used by MA27A;
/// nothing is ever printed. INFO(1) codes: 0 success, 1 out-of-range entries ignored (INFO(2)
/// how many), −1 N < 1, −2 NZ < 0, −3 LIW too small, −4 LA too small (INFO(2) the size needed),
/// −5 singular (INFO(2) the pivot step), −7 a factorisation called without a matching analysis
/// or a bad pivot order given with IFLAG = 1. INFO(5)/INFO(6): LA/LIW needed by MA27B;
/// INFO(15): the number of negative eigenvalues.

#define PHRI_HSL_API __attribute__((visibility("default")))

#ifdef __cplusplus
extern "C" {
#endif

PHRI_HSL_API void ma27id_(int* icntl, double* cntl);
PHRI_HSL_API void ma27ad_(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1, int* nsteps,
             int* iflag, int* icntl, double* cntl, int* info, double* ops);
PHRI_HSL_API void ma27bd_(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
             int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);
/// The last argument is INFO in HSL's MA27C and CNTL in Ipopt 3.11's declaration: never touched.
PHRI_HSL_API void ma27cd_(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1,
             int* nsteps, int* icntl, void* info);

/// "phri sparse LDL^T (AMD, no pivoting)": names this backend; phri calls it so that the linker
/// keeps libhsl.so among the executable's dependencies.
PHRI_HSL_API const char* phri_hsl_backend(void);

#ifdef __cplusplus
}
#endif
