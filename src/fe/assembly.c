/* Global assembly of the element matrices (Eqs. 24-35) into band storage, root clamped. */
#include "fe/assembly.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "fe/element.h"
#include "fe/sections.h"

void rb_fe_element_dofs(int e, int dv[4], int du[2])
{
    /* left node e, right node e+1; node 0 (the root) is clamped */
    dv[0] = e == 0 ? -1 : 2 * (e - 1);
    dv[1] = e == 0 ? -1 : 2 * (e - 1) + 1;
    dv[2] = 2 * e;
    dv[3] = 2 * e + 1;
    du[0] = e == 0 ? -1 : e - 1;
    du[1] = e;
}

void rb_fe_destroy(rb_fe *fe)
{
    if (!fe) return;
    if (fe->Kv1 != fe->Mv) rb_band_destroy(fe->Kv1);
    if (fe->Kvf != fe->Kv) rb_band_destroy(fe->Kvf);
    rb_band_destroy(fe->Kvr);
    rb_band_destroy(fe->Mv);
    rb_band_destroy(fe->Kv);
    rb_band_destroy(fe->Kv2);
    rb_band_destroy(fe->Mu);
    rb_band_destroy(fe->Ku);
    free(fe->Ku2);
    free(fe->Cv);
    free(fe->x);
    free(fe->cuv);
    free(fe);
}

/*
 * Node positions: uniform, or uniform on [0, xn] and on [xn, L] when mesh_node = xn is set and
 * is not already a node of the uniform mesh (n1 = round(n xn / L) elements on the first part).
 */
static rb_status mesh_nodes(const rb_params *p, double *x, rb_error *err)
{
    const int n = p->elements;
    const double L = p->beam.length, xn = p->mesh_node;
    for (int k = 0; k <= n; k++) x[k] = L * k / n;
    x[n] = L;
    if (xn == 0.0) return RB_OK;
    if (!(xn > 0.0 && xn < L))
        return rb_error_set(err, RB_ERR_RANGE, "mesh node at %g m: accepted 0 < x < beam.length = %g m", xn, L);
    const double k = xn / L * n;
    if (fabs(k - round(k)) < 1e-9 * n && round(k) >= 1 && round(k) <= n - 1) {
        x[(int)round(k)] = xn; /* already a node */
        return RB_OK;
    }
    if (n < 2)
        return rb_error_set(err, RB_ERR_RANGE,
                            "a node at %g m (the piezo patch end) needs mesh.elements >= 2", xn);
    int n1 = (int)round(k);
    if (n1 < 1) n1 = 1;
    if (n1 > n - 1) n1 = n - 1;
    for (int j = 0; j <= n1; j++) x[j] = xn * j / n1;
    for (int j = 1; j <= n - n1; j++) x[n1 + j] = xn + (L - xn) * j / (n - n1);
    x[n1] = xn;
    x[n] = L;
    return RB_OK;
}

/*
 * mesh.at_stations: a node at every station (and at mesh_node when set); the n elements are
 * shared among the intervals in proportion to their lengths, at least one each, and each
 * interval is divided equally.
 */
static rb_status station_nodes(const rb_params *p, double *x, rb_error *err)
{
    const rb_section_table *t = &p->sections;
    const int n = p->elements;
    const double L = p->beam.length, xn = p->mesh_node;
    double b[RB_MAX_STATIONS + 1];
    int nb = 0, cnt[RB_MAX_STATIONS];
    for (int i = 0; i < t->n; i++) {
        if (xn > 0.0 && (i == 0 || t->station[i - 1] < xn) && xn < t->station[i] &&
            fabs(xn - t->station[i]) > 1e-12 * L && fabs(xn - t->station[i - 1]) > 1e-12 * L)
            b[nb++] = xn;
        b[nb++] = t->station[i];
    }
    b[nb - 1] = L;
    const int intervals = nb - 1;
    if (n < intervals)
        return rb_error_set(err, RB_ERR_RANGE,
                            "mesh.at_stations needs mesh.elements >= %d (the intervals between the "
                            "stations%s), got %d",
                            intervals, intervals > t->n - 1 ? " and the piezo patch end" : "", n);
    int sum = 0;
    for (int i = 0; i < intervals; i++) {
        cnt[i] = (int)floor(n * (b[i + 1] - b[i]) / L);
        if (cnt[i] < 1) cnt[i] = 1;
        sum += cnt[i];
    }
    while (sum != n) { /* move one element where it changes the element length the least */
        int best = -1;
        double key = 0.0;
        for (int i = 0; i < intervals; i++) {
            const double h = (b[i + 1] - b[i]) / cnt[i];
            if (sum > n ? (cnt[i] > 1 && (best < 0 || h < key)) : (best < 0 || h > key)) best = i, key = h;
        }
        cnt[best] += sum > n ? -1 : 1;
        sum += sum > n ? -1 : 1;
    }
    int k = 0;
    for (int i = 0; i < intervals; i++)
        for (int j = 0; j < cnt[i]; j++) x[k++] = b[i] + (b[i + 1] - b[i]) * j / cnt[i];
    x[n] = L;
    return RB_OK;
}

int rb_fe_node_at(const rb_fe *fe, double x)
{
    for (int k = 0; k <= fe->n; k++)
        if (fabs(fe->x[k] - x) <= 1e-12 * fe->L) return k;
    return -1;
}

/* The element matrices of one element. */
typedef struct elem_mats {
    double mv[16], kv1[16], kv[16], kvf[16], kvr[16], kv2[16], mu[4], ku[4], fu[2], cv[4], cuv[8];
    double ib;
} elem_mats;

/* Uniform beam: the closed forms of Eqs. 24-35, plus the tip mass's share of the axial force. */
static void uniform_element(const rb_fe *fe, double x0, double l, elem_mats *m)
{
    rb_elem_mass_transverse(fe->rhoA, l, m->mv);
    rb_elem_stiffness_transverse(fe->EI, l, m->kv);
    rb_elem_mass_axial(fe->rhoA, l, m->mu);
    rb_elem_stiffness_axial(fe->EA, l, m->ku);
    rb_elem_coriolis_coupling(fe->rhoA, l, m->cuv);
    rb_elem_geometric_stiffness(fe->rhoA, fe->R, fe->L, x0, l, m->kv2);
    if (fe->mtip > 0.0) {
        double kt[16];
        rb_elem_axial_force_stiffness(fe->mtip * (fe->R + fe->L), l, kt);
        for (int i = 0; i < 16; i++) m->kv2[i] += kt[i];
    }
    rb_elem_centrifugal_load(fe->rhoA, fe->R, x0, l, m->fu);
    rb_elem_hub_coupling(fe->rhoA, fe->R, x0, l, m->cv);
    m->ib = rb_elem_hub_inertia(fe->rhoA, fe->R, x0, l);
    for (int i = 0; i < 16; i++) {
        m->kv1[i] = m->mv[i];
        m->kvf[i] = m->kv[i];
        m->kvr[i] = 0.0;
    }
}

/* Property table: every integral exact for the interpolated properties, from the quadrature
 * points over the pieces between stations (stiffness, axial force) and from the moments of the
 * mass and rotary inertia per length they give. */
static void table_element(const rb_fe *fe, const rb_qp *q, int nq, double x0, double l, elem_mats *m)
{
    rb_qp_mom mo;
    const double r0 = fe->R + x0, *mm = mo.mass, *jm = mo.rotary;
    rb_qp_moments(q, nq, l, &mo);
    rb_elem_mass_transverse_q(mm, l, m->kv1);
    if (fe->Kvr) { /* sections with rotary inertia */
        rb_elem_rotary_inertia_q(jm, l, m->kvr);
        for (int i = 0; i < 16; i++) m->mv[i] = m->kv1[i] + m->kvr[i];
    } else {
        memset(m->kvr, 0, sizeof m->kvr);
        memcpy(m->mv, m->kv1, sizeof m->mv);
    }
    rb_elem_stiffness_transverse_q(mo.ei_inplane, l, m->kv);
    rb_elem_stiffness_transverse_q(mo.ei_flapwise, l, m->kvf);
    rb_elem_geometric_stiffness_q(mo.force, l, m->kv2);
    rb_elem_mass_axial_q(mm, m->mu);
    rb_elem_stiffness_axial_q(mo.ea, l, m->ku);
    rb_elem_coriolis_coupling_q(mm, l, m->cuv);
    rb_elem_centrifugal_load_q(mm, r0, l, m->fu);
    rb_elem_hub_coupling_q(mm, jm, r0, l, m->cv);
    m->ib = rb_elem_hub_inertia_q(mm, jm, r0, l);
}

static void scatter(rb_fe *fe, int e, const elem_mats *m)
{
    int dv[4], du[2];
    rb_fe_element_dofs(e, dv, du);
    rb_band_scatter(fe->Mv, 4, dv, m->mv);
    rb_band_scatter(fe->Kv, 4, dv, m->kv);
    rb_band_scatter(fe->Kv2, 4, dv, m->kv2);
    if (fe->Kv1 != fe->Mv) rb_band_scatter(fe->Kv1, 4, dv, m->kv1);
    if (fe->Kvf != fe->Kv) rb_band_scatter(fe->Kvf, 4, dv, m->kvf);
    if (fe->Kvr) rb_band_scatter(fe->Kvr, 4, dv, m->kvr);
    rb_band_scatter(fe->Mu, 2, du, m->mu);
    rb_band_scatter(fe->Ku, 2, du, m->ku);
    for (int a = 0; a < 2; a++)
        if (du[a] >= 0) fe->Ku2[du[a]] += m->fu[a];
    for (int a = 0; a < 4; a++)
        if (dv[a] >= 0) fe->Cv[dv[a]] += m->cv[a];
    for (int i = 0; i < 8; i++) fe->cuv[8 * (size_t)e + i] = m->cuv[i];
    fe->Ib += m->ib;
    if (e == 0) {
        memcpy(fe->root_mv, m->mv, sizeof m->mv);
        memcpy(fe->root_kv1, m->kv1, sizeof m->kv1);
        memcpy(fe->root_kv, m->kv, sizeof m->kv);
        memcpy(fe->root_kv2, m->kv2, sizeof m->kv2);
        memcpy(fe->root_cv, m->cv, sizeof m->cv);
    }
}

/* The tip body: a point mass m with rotary inertia J at x = L (docs/equations.md). */
static void add_tip(rb_fe *fe)
{
    const double m = fe->mtip, J = fe->Jtip, r = fe->R + fe->L;
    const int vt = fe->nv - 2, tt = fe->nv - 1, ut = fe->nu - 1;
    rb_band_add(fe->Mv, vt, vt, m);
    rb_band_add(fe->Mv, tt, tt, J);
    if (fe->Kv1 != fe->Mv) rb_band_add(fe->Kv1, vt, vt, m);
    rb_band_add(fe->Mu, ut, ut, m);
    fe->cuv[8 * (size_t)(fe->n - 1) + 4 * 1 + 2] += m; /* u_tip x v_tip */
    fe->Ku2[ut] += m * r;
    fe->Cv[vt] += m * r;
    fe->Cv[tt] += J;
    fe->Ib += m * r * r + J;
}

static rb_status alloc_fe(const rb_params *p, rb_fe **out, rb_error *err)
{
    const int n = p->elements;
    rb_fe *fe = calloc(1, sizeof *fe);
    if (!fe) return rb_error_set(err, RB_ERR_NOMEM, "out of memory assembling %d elements", n);
    const rb_section_table *t = &p->sections;
    bool rotary = p->tip.inertia > 0.0, flap = false, jsec = false;
    for (int i = 0; i < t->n; i++) {
        jsec = jsec || t->rotary_inertia[i] > 0.0;
        flap = flap || t->ei_flapwise[i] != t->ei_inplane[i];
    }
    rotary = rotary || jsec;
    fe->n = n;
    fe->nv = 2 * n;
    fe->nu = n;
    fe->Mv = rb_band_create(fe->nv, 3);
    fe->Kv = rb_band_create(fe->nv, 3);
    fe->Kv2 = rb_band_create(fe->nv, 3);
    fe->Kv1 = rotary ? rb_band_create(fe->nv, 3) : fe->Mv;
    fe->Kvf = flap ? rb_band_create(fe->nv, 3) : fe->Kv;
    fe->Kvr = jsec ? rb_band_create(fe->nv, 3) : NULL;
    fe->Mu = rb_band_create(fe->nu, 1);
    fe->Ku = rb_band_create(fe->nu, 1);
    fe->Ku2 = calloc((size_t)fe->nu, sizeof *fe->Ku2);
    fe->Cv = calloc((size_t)fe->nv, sizeof *fe->Cv);
    fe->x = malloc((size_t)(n + 1) * sizeof *fe->x);
    fe->cuv = malloc((size_t)8 * n * sizeof *fe->cuv);
    *out = fe;
    if (!fe->Mv || !fe->Kv || !fe->Kv2 || !fe->Kv1 || !fe->Kvf || (jsec && !fe->Kvr) || !fe->Mu || !fe->Ku ||
        !fe->Ku2 || !fe->Cv || !fe->x || !fe->cuv)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory assembling %d elements", n);
    return RB_OK;
}

rb_status rb_fe_create(const rb_params *p, rb_fe **out, rb_error *err)
{
    *out = NULL;
    rb_status st = rb_params_check(p, err);
    if (st != RB_OK) return st;
    rb_fe *fe = NULL;
    st = alloc_fe(p, &fe, err);
    rb_qp *q = NULL;
    const int cap = rb_quad_capacity(p);
    if (st == RB_OK && p->sections.n > 0 && !(q = malloc((size_t)cap * sizeof *q)))
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory assembling %d elements", p->elements);
    if (st == RB_OK)
        st = p->mesh_at_stations && p->sections.n > 0 ? station_nodes(p, fe->x, err) : mesh_nodes(p, fe->x, err);
    if (st != RB_OK) {
        free(q);
        rb_fe_destroy(fe);
        return st;
    }
    fe->L = p->beam.length;
    fe->R = p->hub.radius;
    fe->Ih = p->hub.inertia;
    fe->mtip = p->tip.mass;
    fe->Jtip = p->tip.inertia;
    fe->damping_mass = p->damping_mass;
    fe->damping_stiffness = p->damping_stiffness;
    /* uniform values; for a table the span means (time scale only) */
    rb_section_means(p, &fe->rhoA, &fe->EI, &fe->EA);
    elem_mats m;
    double F = fe->mtip * (fe->R + fe->L);
    for (int e = fe->n - 1; e >= 0; e--) { /* from the tip: the axial force accumulates */
        const double x0 = fe->x[e], l = fe->x[e + 1] - fe->x[e];
        if (q) {
            const int nq = rb_quad_element(p, x0, fe->x[e + 1], F, &F, q, cap);
            table_element(fe, q, nq, x0, l, &m);
        } else {
            uniform_element(fe, x0, l, &m);
        }
        scatter(fe, e, &m);
    }
    add_tip(fe);
    free(q);
    *out = fe;
    return RB_OK;
}

void rb_fe_cuv_apply(const rb_fe *fe, const double *v, double *out_u)
{
    for (int i = 0; i < fe->nu; i++) out_u[i] = 0.0;
    for (int e = 0; e < fe->n; e++) {
        int dv[4], du[2];
        rb_fe_element_dofs(e, dv, du);
        for (int a = 0; a < 2; a++) {
            if (du[a] < 0) continue;
            double s = 0.0;
            for (int b = 0; b < 4; b++)
                if (dv[b] >= 0) s += fe->cuv[8 * (size_t)e + 4 * a + b] * v[dv[b]];
            out_u[du[a]] += s;
        }
    }
}

void rb_fe_cvu_apply(const rb_fe *fe, const double *u, double *out_v)
{
    for (int i = 0; i < fe->nv; i++) out_v[i] = 0.0;
    for (int e = 0; e < fe->n; e++) {
        int dv[4], du[2];
        rb_fe_element_dofs(e, dv, du);
        for (int b = 0; b < 4; b++) {
            if (dv[b] < 0) continue;
            double s = 0.0;
            for (int a = 0; a < 2; a++)
                if (du[a] >= 0) s += fe->cuv[8 * (size_t)e + 4 * a + b] * u[du[a]];
            out_v[dv[b]] += s;
        }
    }
}

rb_status rb_fe_patch_params(const rb_params *p, double lp, rb_params *out, rb_error *err)
{
    if (!(lp > 0 && lp < p->beam.length))
        return rb_error_set(err, RB_ERR_RANGE, "ppf.patch_length = %g m: accepted 0 < l_p < beam.length = %g m", lp,
                            p->beam.length);
    *out = *p;
    out->mesh_node = lp;
    return RB_OK;
}

void rb_fe_cuv_forms(const rb_fe *fe, const double *const *p, const double *const *r, int npairs, double *f)
{
    /* the DOFs of rb_fe_element_dofs: element e >= 1 couples u[e-1], u[e] with v[2e-2 .. 2e+1];
       the root element (its left node clamped) u[0] with v[0], v[1] */
    for (int k = 0; k < npairs; k++) {
        const double *c = fe->cuv, *pu = p[k], *rv = r[k];
        double sum = pu[0] * (c[6] * rv[0] + c[7] * rv[1]);
        for (int e = 1; e < fe->n; e++) {
            c = fe->cuv + 8 * (size_t)e;
            const double *x = rv + 2 * e - 2, *y = pu + e - 1;
            sum += y[0] * (c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3]) +
                   y[1] * (c[4] * x[0] + c[5] * x[1] + c[6] * x[2] + c[7] * x[3]);
        }
        f[k] = sum;
    }
}
