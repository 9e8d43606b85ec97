/* The block-diagonal form of the structure's state update: see state_basis.h. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "state_basis.h"

typedef double complex cplx;

/* LU with partial pivoting of the row-major n x n matrix lu, in place. Returns 0 or -1 (a zero pivot). */
static int lu_real(int n, double *lu, int *pivot) {
    for (int k = 0; k < n; k++) {
        int p = k;
        double best = fabs(lu[k * n + k]);
        for (int i = k + 1; i < n; i++)
            if (fabs(lu[i * n + k]) > best) best = fabs(lu[(p = i) * n + k]);
        pivot[k] = p;
        if (!(best > 0.0)) return -1;
        if (p != k)
            for (int j = 0; j < n; j++) {
                const double x = lu[k * n + j];
                lu[k * n + j] = lu[p * n + j];
                lu[p * n + j] = x;
            }
        const double inv = 1.0 / lu[k * n + k];
        for (int i = k + 1; i < n; i++) {
            const double factor = lu[i * n + k] * inv;
            lu[i * n + k] = factor;
            if (factor != 0.0)
                for (int j = k + 1; j < n; j++) lu[i * n + j] -= factor * lu[k * n + j];
        }
    }
    return 0;
}

int basis_invert(int n, const double *a, double *inverse, double *work, int *pivot) {
    memcpy(work, a, sizeof(double) * (size_t)n * (size_t)n);
    if (lu_real(n, work, pivot) != 0) return -1;
    for (int col = 0; col < n; col++) {
        double *x = inverse + (size_t)col * n; /* column col of the inverse, stored as a row for now */
        for (int i = 0; i < n; i++) x[i] = i == col ? 1.0 : 0.0;
        for (int k = 0; k < n; k++)
            if (pivot[k] != k) {
                const double s = x[k];
                x[k] = x[pivot[k]];
                x[pivot[k]] = s;
            }
        for (int i = 1; i < n; i++) {
            double acc = x[i];
            for (int j = 0; j < i; j++) acc -= work[i * n + j] * x[j];
            x[i] = acc;
        }
        for (int i = n - 1; i >= 0; i--) {
            double acc = x[i];
            for (int j = i + 1; j < n; j++) acc -= work[i * n + j] * x[j];
            x[i] = acc / work[i * n + i];
        }
    }
    /* the columns were written as rows: transpose in place */
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            const double s = inverse[i * n + j];
            inverse[i * n + j] = inverse[j * n + i];
            inverse[j * n + i] = s;
        }
    return 0;
}

double basis_block_form(int n, const double *t_inv, const double *phi_column_major, const double *t,
                        const int *row_lo, const int *row_hi, double *out, double *work) {
    /* work = phi t (row-major): phi[i][k] is phi_column_major[k * n + i] */
    memset(work, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (int k = 0; k < n; k++) {
        const double *column = phi_column_major + (size_t)k * n;
        const double *t_row = t + (size_t)k * n;
        for (int i = 0; i < n; i++) {
            const double pik = column[i];
            if (pik == 0.0) continue;
            double *w = work + (size_t)i * n;
            for (int j = 0; j < n; j++) w[j] += pik * t_row[j];
        }
    }
    memset(out, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (int i = 0; i < n; i++) {
        double *o = out + (size_t)i * n;
        for (int k = 0; k < n; k++) {
            const double tik = t_inv[i * n + k];
            if (tik == 0.0) continue;
            const double *w = work + (size_t)k * n;
            for (int j = 0; j < n; j++) o[j] += tik * w[j];
        }
    }
    double largest = 0.0, off = 0.0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const double value = fabs(out[i * n + j]);
            if (value > largest) largest = value;
            if (j < row_lo[i] || j >= row_hi[i]) {
                if (value > off) off = value;
                out[i * n + j] = 0.0;
            }
        }
    return largest > 0.0 ? off / largest : 0.0;
}

double basis_condition(int n, const double *t, const double *t_inv, double scale) {
    const int half = n / 2;
    double norm_t = 0.0, norm_inv = 0.0;
    for (int j = 0; j < n; j++) {
        double column = 0.0, column_inv = 0.0;
        for (int i = 0; i < n; i++) {
            column += fabs(t[i * n + j]) / (i < half ? 1.0 : scale);
            column_inv += fabs(t_inv[i * n + j]) * (j < half ? 1.0 : scale);
        }
        if (column > norm_t) norm_t = column;
        if (column_inv > norm_inv) norm_inv = column_inv;
    }
    return norm_t * norm_inv;
}

/* LU with partial pivoting of the complex row-major matrix lu, in place; a zero pivot becomes tiny. */
static void lu_complex(int n, cplx *lu, int *pivot) {
    double largest = 0.0;
    for (int i = 0; i < n * n; i++)
        if (cabs(lu[i]) > largest) largest = cabs(lu[i]);
    for (int k = 0; k < n; k++) {
        int p = k;
        double best = cabs(lu[k * n + k]);
        for (int i = k + 1; i < n; i++)
            if (cabs(lu[i * n + k]) > best) best = cabs(lu[(p = i) * n + k]);
        pivot[k] = p;
        if (p != k)
            for (int j = 0; j < n; j++) {
                const cplx x = lu[k * n + j];
                lu[k * n + j] = lu[p * n + j];
                lu[p * n + j] = x;
            }
        /* an exactly singular shifted matrix: inverse iteration only needs a huge, finite growth */
        if (best == 0.0) lu[k * n + k] = 1e-300 + largest * 1e-16;
        const cplx inv = 1.0 / lu[k * n + k];
        for (int i = k + 1; i < n; i++) {
            const cplx factor = lu[i * n + k] * inv;
            lu[i * n + k] = factor;
            if (factor != 0.0)
                for (int j = k + 1; j < n; j++) lu[i * n + j] -= factor * lu[k * n + j];
        }
    }
}

static void solve_complex(int n, const cplx *lu, const int *pivot, cplx *x) {
    for (int k = 0; k < n; k++)
        if (pivot[k] != k) {
            const cplx s = x[k];
            x[k] = x[pivot[k]];
            x[pivot[k]] = s;
        }
    for (int i = 1; i < n; i++) {
        cplx acc = x[i];
        for (int j = 0; j < i; j++) acc -= lu[i * n + j] * x[j];
        x[i] = acc;
    }
    for (int i = n - 1; i >= 0; i--) {
        cplx acc = x[i];
        for (int j = i + 1; j < n; j++) acc -= lu[i * n + j] * x[j];
        x[i] = acc / lu[i * n + i];
    }
}

/* Modified Gram-Schmidt of the real columns of v (n rows, k columns, column j at v + j n) in the scaled norm. */
static int orthonormalise(int n, int k, double *v, double scale) {
    const int half = n / 2;
    const double w2 = 1.0 / (scale * scale);
    for (int j = 0; j < k; j++) {
        double *a = v + (size_t)j * n;
        for (int i = 0; i < j; i++) {
            const double *b = v + (size_t)i * n;
            double dot = 0.0;
            for (int r = 0; r < n; r++) dot += a[r] * b[r] * (r < half ? 1.0 : w2);
            for (int r = 0; r < n; r++) a[r] -= dot * b[r];
        }
        double norm = 0.0;
        for (int r = 0; r < n; r++) norm += a[r] * a[r] * (r < half ? 1.0 : w2);
        norm = sqrt(norm);
        if (!(norm > 0.0) || !isfinite(norm)) return -1;
        for (int r = 0; r < n; r++) a[r] /= norm;
    }
    return 0;
}

/* Modified Gram-Schmidt of m complex vectors (x + j n), Euclidean norm. Returns 0, or -1 for a null vector. */
static int orthonormalise_complex(int n, int m, cplx *x) {
    for (int j = 0; j < m; j++) {
        cplx *a = x + (size_t)j * n;
        for (int i = 0; i < j; i++) {
            const cplx *b = x + (size_t)i * n;
            cplx dot = 0.0;
            for (int r = 0; r < n; r++) dot += conj(b[r]) * a[r];
            for (int r = 0; r < n; r++) a[r] -= dot * b[r];
        }
        double norm = 0.0;
        for (int r = 0; r < n; r++) norm += creal(a[r]) * creal(a[r]) + cimag(a[r]) * cimag(a[r]);
        norm = sqrt(norm);
        if (!(norm > 0.0) || !isfinite(norm)) return -1;
        for (int r = 0; r < n; r++) a[r] /= norm;
    }
    return 0;
}

int basis_refine(int n, const double *a, double *t, const int *bounds, int n_blocks, double scale, double *work,
                 double *complex_work, int *pivot) {
    double *t_inv = work;                       /* n * n */
    double *at = work + (size_t)n * n;          /* n * n: a t */
    double *columns = work + 2 * (size_t)n * n; /* n * n: the refined columns of a block */
    cplx *lu = (cplx *)complex_work;            /* n * n */
    cplx *x = lu + (size_t)n * n;               /* up to n complex vectors of a block */
    if (basis_invert(n, t, t_inv, columns, pivot) != 0) return -1;
    memset(at, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++) {
            const double aik = a[i * n + k];
            if (aik == 0.0) continue;
            for (int j = 0; j < n; j++) at[i * n + j] += aik * t[k * n + j];
        }
    for (int b = 0; b < n_blocks; b++) {
        const int lo = bounds[b], k = bounds[b + 1] - bounds[b];
        /* the compression B = (T^-1 A T) on the block: its trace and the trace of its square fix the shift */
        double trace = 0.0, trace2 = 0.0;
        for (int i = 0; i < k; i++)
            for (int j = 0; j < k; j++) {
                double bij = 0.0, bji = 0.0;
                for (int r = 0; r < n; r++) {
                    bij += t_inv[(lo + i) * n + r] * at[r * n + lo + j];
                    bji += t_inv[(lo + j) * n + r] * at[r * n + lo + i];
                }
                if (i == j) trace += bij;
                trace2 += bij * bji;
            }
        const double re = trace / k, im2 = re * re - trace2 / k;
        const int complex_block = k % 2 == 0 && im2 > 0.0;
        const cplx shift = (re + (complex_block ? I * sqrt(im2) : 0.0)) * (1.0 + 1e-10);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) lu[i * n + j] = a[i * n + j] - (i == j ? shift : 0.0);
        lu_complex(n, lu, pivot);
        /* inverse subspace iteration from the present columns (complex: one vector per pair) */
        const int m = complex_block ? k / 2 : k;
        for (int v = 0; v < m; v++)
            for (int r = 0; r < n; r++)
                x[(size_t)v * n + r] = complex_block ? t[r * n + lo + 2 * v] + I * t[r * n + lo + 2 * v + 1]
                                                     : t[r * n + lo + v];
        for (int iteration = 0; iteration < 3; iteration++) {
            for (int v = 0; v < m; v++) solve_complex(n, lu, pivot, x + (size_t)v * n);
            if (orthonormalise_complex(n, m, x) != 0) return -1;
        }
        for (int v = 0; v < m; v++)
            for (int r = 0; r < n; r++) {
                const cplx value = x[(size_t)v * n + r];
                if (complex_block) {
                    columns[(size_t)(2 * v) * n + r] = creal(value);
                    columns[(size_t)(2 * v + 1) * n + r] = cimag(value);
                } else {
                    columns[(size_t)v * n + r] = creal(value);
                }
            }
        if (orthonormalise(n, k, columns, scale) != 0) return -1;
        for (int j = 0; j < k; j++)
            for (int r = 0; r < n; r++) t[r * n + lo + j] = columns[(size_t)j * n + r];
    }
    return 0;
}
