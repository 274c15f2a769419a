// ARPACK-ng symmetric reverse-communication routines (ISO-C-binding entry points of
// libarpack2; same arguments as Fortran dsaupd/dseupd, without hidden string lengths).
#pragma once

extern "C" {
void dsaupd_c(int* ido, const char* bmat, int n, const char* which, int nev, double tol,
              double* resid, int ncv, double* v, int ldv, int* iparam, int* ipntr, double* workd,
              double* workl, int lworkl, int* info);
void dseupd_c(int rvec, const char* howmny, const int* select, double* d, double* z, int ldz,
              double sigma, const char* bmat, int n, const char* which, int nev, double tol,
              double* resid, int ncv, double* v, int ldv, int* iparam, int* ipntr, double* workd,
              double* workl, int lworkl, int* info);
}

// Non-symmetric real reverse communication (dnaupd/dneupd), same binding. dneupd returns a
// complex pair θ, θ̄ as two columns: z_j + i z_{j+1} is the vector of dr_j + i di_j (di_j > 0).
extern "C" {
void dnaupd_c(int* ido, const char* bmat, int n, const char* which, int nev, double tol,
              double* resid, int ncv, double* v, int ldv, int* iparam, int* ipntr, double* workd,
              double* workl, int lworkl, int* info);
void dneupd_c(int rvec, const char* howmny, const int* select, double* dr, double* di, double* z,
              int ldz, double sigmar, double sigmai, double* workev, const char* bmat, int n,
              const char* which, int nev, double tol, double* resid, int ncv, double* v, int ldv,
              int* iparam, int* ipntr, double* workd, double* workl, int lworkl, int* info);
}
