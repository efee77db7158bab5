/*
 * Happy path of kw_subdiv_refiner: default options; a cube refined three levels with
 * Catmull–Clark, every level read back (counts, faces, holes), vertex data interpolated to
 * every level, limit positions and tangents at the last level; a descriptor using every
 * field (creases, corners, holes, a face-varying channel, left-handed winding); Loop on a
 * tetrahedron. Every handle is created and freed exactly once (run under valgrind/ASan for
 * leaks and double frees); free(NULL) is a no-op. Expected values are derived in comments.
 * Exit 0 on success.
 */
#include "kw_test.h"

#include <math.h>
#include <stdint.h>

enum { NV = 8, NF = 6, NC = 24, W = 3, LEVELS = 3 };

/* The cube [-1, 1]^3: vertex 4*ix + 2*iy + iz; faces counter-clockwise seen from outside. */
static const uint32_t COUNTS[NF] = {4, 4, 4, 4, 4, 4};
static const uint32_t FACES[NC] = {0, 1, 3, 2, /**/ 4, 6, 7, 5, /**/ 0, 4, 5, 1,
                                   2, 3, 7, 6, /**/ 0, 2, 6, 4, /**/ 1, 5, 7, 3};
static const double P[NV * W] = {-1, -1, -1, -1, -1, 1, -1, 1, -1, -1, 1, 1,
                                 1,  -1, -1, 1,  -1, 1, 1,  1, -1, 1,  1, 1};

static kw_subdiv_topology_desc cube(void) {
    kw_subdiv_topology_desc d;
    memset(&d, 0xFF, sizeof d);
    if (kw_subdiv_topology_desc_default(&d) != KW_STATUS_OK) exit(1);
    d.vertex_count = NV;
    d.face_count = NF;
    d.face_counts = COUNTS;
    d.face_vertices = FACES;
    return d;
}

/* Reads level `l` back and checks it against the expected counts; returns 1 if all is well. */
static int check_level(const kw_subdiv_refiner *r, size_t l, size_t nv, size_t nf, size_t ne,
                       size_t nc, size_t holes_expected) {
    kw_subdiv_level_info info;
    uint32_t *counts, *verts;
    uint8_t *holes;
    size_t i, sum = 0, nholes = 0;
    int ok = 1;
    if (!KWT_STATUS(kw_subdiv_refiner_level_info(r, l, &info), KW_STATUS_OK)) return 0;
    if (info.vertex_count != nv || info.face_count != nf || info.edge_count != ne ||
        info.face_vertex_count != nc || info.hole_count != holes_expected) {
        KWT_FAIL("level %zu: V %zu F %zu E %zu C %zu H %zu, expected %zu %zu %zu %zu %zu", l,
                 info.vertex_count, info.face_count, info.edge_count, info.face_vertex_count,
                 info.hole_count, nv, nf, ne, nc, holes_expected);
        return 0;
    }
    counts = malloc(nf * sizeof *counts);
    verts = malloc(nc * sizeof *verts);
    holes = malloc(nf);
    if (!counts || !verts || !holes) exit(1);
    ok &= KWT_STATUS(kw_subdiv_refiner_level_faces(r, l, counts, nf, verts, nc), KW_STATUS_OK);
    ok &= KWT_STATUS(kw_subdiv_refiner_level_holes(r, l, holes, nf), KW_STATUS_OK);
    for (i = 0; ok && i < nf; i++) {
        sum += counts[i];
        nholes += holes[i];
        if (holes[i] > 1) KWT_FAIL("level %zu: is_hole[%zu] = %u", l, i, (unsigned)holes[i]), ok = 0;
        if (l > 0 && counts[i] != 4) KWT_FAIL("level %zu: face %zu has %u vertices", l, i, counts[i]), ok = 0;
    }
    if (ok && (sum != nc || nholes != holes_expected)) KWT_FAIL("level %zu: corners %zu, holes %zu", l, sum, nholes), ok = 0;
    for (i = 0; ok && i < nc; i++)
        if (verts[i] >= nv) KWT_FAIL("level %zu: corner %zu is vertex %u of %zu", l, i, verts[i], nv), ok = 0;
    free(counts);
    free(verts);
    free(holes);
    return ok;
}

static void test_defaults(void) {
    kw_subdiv_options o;
    memset(&o, 0xFF, sizeof o);
    KWT_CHECK(KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK));
    KWT_CHECK(o.struct_size == sizeof o);
    KWT_CHECK(o.scheme == KW_SUBDIV_SCHEME_CATMARK && o.vtx_boundary == KW_VTX_BOUNDARY_EDGE_ONLY &&
              o.fvar_linear == KW_FVAR_LINEAR_ALL && o.creasing == KW_CREASING_UNIFORM &&
              o.triangle_subdivision == KW_TRI_SUB_CATMARK);
}

static void test_cube(void) {
    kw_subdiv_topology_desc d = cube();
    kw_subdiv_options o;
    kw_subdiv_refiner *r = NULL;
    size_t levels = 0, l, i, k;
    size_t nv = NV, nf = NF, ne = 12, nc = NC;
    double *vals = NULL, *pos, *t1, *t2;
    (void)KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK);
    if (!KWT_STATUS(kw_subdiv_refiner_new(&d, &o, LEVELS, &r), KW_STATUS_OK)) return;
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_levels(r, &levels), KW_STATUS_OK) && levels == LEVELS);
    /* Catmull–Clark counts: V' = V + F + E, F' = C, E' = 2E + C, C' = 4C
     * (8, 6, 12, 24) -> (26, 24, 48, 96) -> (98, 96, 192, 384) -> (386, 384, 768, 1536). */
    for (l = 0; l <= LEVELS; l++) {
        double *next;
        if (!check_level(r, l, nv, nf, ne, nc, 0)) break;
        next = malloc(nv * W * sizeof *next);
        if (!next) exit(1);
        kwt_fill(next, nv * W);
        KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_interpolate(r, l, W, P, NV * W, next, nv * W), KW_STATUS_OK));
        KWT_CHECK(kwt_first_written(next, nv * W) == 0);
        if (l == 0) KWT_CHECK(memcmp(next, P, sizeof P) == 0);
        /* Level 1 corner, by the vertex rule (Q + 2R + (n-3)S)/n with n = 3: Q = (1/3)S,
         * R = (2/3)S, so (1/3 + 4/3)/3 S = (5/9)S. Vertex points come first. */
        if (l == 1)
            for (i = 0; i < NV * W; i++)
                if (next[i] != P[i] * (5.0 / 9.0)) KWT_FAIL("level 1 vertex %zu: %.17g", i / W, next[i]);
        free(vals);
        vals = next;
        if (l < LEVELS) {
            size_t v2 = nv + nf + ne, e2 = 2 * ne + nc;
            nf = nc;
            nc *= 4;
            nv = v2;
            ne = e2;
        }
    }
    if (l <= LEVELS) {
        free(vals);
        kw_subdiv_refiner_free(r);
        return;
    }
    /* Limit at the last level. The corners' limit is (1/2)(±1, ±1, ±1): Halstead's mask
     * (n^2 S + 4 sum e + sum f)/(n (n + 5)) on the base cube gives (9 + 4 - 1)/24 = 1/2 per
     * coordinate, and refinement does not move the limit surface. */
    pos = malloc(nv * W * sizeof *pos);
    t1 = malloc(nv * W * sizeof *t1);
    t2 = malloc(nv * W * sizeof *t2);
    if (!pos || !t1 || !t2) exit(1);
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_limit(r, W, vals, nv * W, pos, t1, t2, nv * W), KW_STATUS_OK));
    for (i = 0; i < NV; i++) {
        double dot1 = 0, dot2 = 0, n1 = 0, n2 = 0;
        for (k = 0; k < W; k++) {
            if (fabs(pos[i * W + k] - P[i * W + k] / 2) > 1e-15)
                KWT_FAIL("limit of corner %zu: %.17g", i, pos[i * W + k]);
            dot1 += t1[i * W + k] * P[i * W + k];
            dot2 += t2[i * W + k] * P[i * W + k];
            n1 += t1[i * W + k] * t1[i * W + k];
            n2 += t2[i * W + k] * t2[i * W + k];
        }
        /* symmetry about the diagonal: the tangent plane is orthogonal to the corner */
        if (!(n1 > 0 && n2 > 0) || fabs(dot1) > 1e-14 * sqrt(n1) || fabs(dot2) > 1e-14 * sqrt(n2))
            KWT_FAIL("limit tangents of corner %zu not in the tangent plane", i);
    }
    /* positions only gives the same positions */
    kwt_fill(t1, nv * W);
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_limit(r, W, vals, nv * W, t1, NULL, NULL, nv * W), KW_STATUS_OK));
    KWT_CHECK(memcmp(t1, pos, nv * W * sizeof *pos) == 0);
    free(pos);
    free(t1);
    free(t2);
    free(vals);
    kw_subdiv_refiner_free(r);
}

/* Every descriptor field in use: the cube wound clockwise (left-handed), creases, corners,
 * a hole and a face-varying channel, with every non-default option. */
static void test_every_field(void) {
    uint32_t cw[NC], fv[NC];
    static const uint32_t crease_v[4] = {0, 1, 1, 3}, corner_v[2] = {7, 6}, holes[1] = {1};
    static const double crease_s[2] = {10, 1.5}, corner_s[2] = {2, 10};
    kw_subdiv_fvar_channel ch;
    kw_subdiv_topology_desc d = cube();
    kw_subdiv_options o;
    kw_subdiv_refiner *r = NULL;
    double out[98 * W];
    size_t f, j;
    for (f = 0; f < NF; f++) {
        cw[4 * f] = FACES[4 * f];
        for (j = 1; j < 4; j++) cw[4 * f + j] = FACES[4 * f + 4 - j];
    }
    for (j = 0; j < NC; j++) fv[j] = (uint32_t)(j % 5);
    ch.value_count = 5;
    ch.value_indices = fv;
    d.face_vertices = cw;
    d.left_handed = true;
    d.crease_count = 2;
    d.crease_vertices = crease_v;
    d.crease_sharpness = crease_s;
    d.corner_count = 2;
    d.corner_vertices = corner_v;
    d.corner_sharpness = corner_s;
    d.hole_count = 1;
    d.holes = holes;
    d.fvar_channel_count = 1;
    d.fvar_channels = &ch;
    (void)KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK);
    o.vtx_boundary = KW_VTX_BOUNDARY_EDGE_AND_CORNER;
    o.fvar_linear = KW_FVAR_LINEAR_BOUNDARIES;
    o.creasing = KW_CREASING_CHAIKIN;
    o.triangle_subdivision = KW_TRI_SUB_SMOOTH;
    if (!KWT_STATUS(kw_subdiv_refiner_new(&d, &o, 2, &r), KW_STATUS_OK)) return;
    /* the hole face 1 has 4 children at level 1 and 16 at level 2 */
    KWT_CHECK(check_level(r, 0, NV, NF, 12, NC, 1));
    KWT_CHECK(check_level(r, 1, 26, 24, 48, 96, 4));
    KWT_CHECK(check_level(r, 2, 98, 96, 192, 384, 16));
    /* faces come back in the input's winding: the base level is the input */
    {
        uint32_t c[NF], v[NC];
        KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_level_faces(r, 0, c, NF, v, NC), KW_STATUS_OK));
        KWT_CHECK(memcmp(v, cw, sizeof v) == 0);
    }
    /* the infinitely sharp corner 6 does not move */
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_interpolate(r, 2, W, P, NV * W, out, 98 * W), KW_STATUS_OK));
    KWT_CHECK(memcmp(out + 6 * W, P + 6 * W, W * sizeof *out) == 0);
    kw_subdiv_refiner_free(r);
}

/* Loop on a regular tetrahedron centred at 0: beta(3) = 3/16, so the vertex rule is
 * (7/16) v + (3/16)(sum of the others) = v/4 (the vertices sum to 0); 4 + 6 vertices,
 * 16 triangles, 2*6 + 3*4 edges at level 1. */
static void test_loop(void) {
    static const uint32_t counts[4] = {3, 3, 3, 3}, faces[12] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};
    static const double tp[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    kw_subdiv_topology_desc d;
    kw_subdiv_options o;
    kw_subdiv_refiner *r = NULL;
    kw_subdiv_level_info info;
    double out[10 * 3];
    size_t i;
    (void)KWT_STATUS(kw_subdiv_topology_desc_default(&d), KW_STATUS_OK);
    d.vertex_count = 4;
    d.face_count = 4;
    d.face_counts = counts;
    d.face_vertices = faces;
    (void)KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK);
    o.scheme = KW_SUBDIV_SCHEME_LOOP;
    if (!KWT_STATUS(kw_subdiv_refiner_new(&d, &o, 1, &r), KW_STATUS_OK)) return;
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_level_info(r, 1, &info), KW_STATUS_OK));
    KWT_CHECK(info.vertex_count == 10 && info.face_count == 16 && info.edge_count == 24 &&
              info.face_vertex_count == 48 && info.hole_count == 0);
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_interpolate(r, 1, 3, tp, 12, out, 30), KW_STATUS_OK));
    for (i = 0; i < 12; i++)
        if (out[i] != tp[i] / 4) KWT_FAIL("Loop vertex %zu: %.17g", i / 3, out[i]);
    kw_subdiv_refiner_free(r);
}

/* The exact limit surface of the cube: the centre of face f is the level-1 face point
 * (vertex 8 + f in OpenSubdiv's numbering), so it equals that vertex's limit after one
 * level; derivatives come back finite away from the corners and NaN at a valence-3 corner. */
static void test_surface(void) {
    kw_subdiv_topology_desc d = cube();
    kw_subdiv_options o;
    kw_subdiv_refiner *r = NULL;
    kw_subdiv_surface *s = NULL;
    double lvl1[26 * W], lim[26 * W], out[6 * 6 * W];
    uint32_t faces[6];
    double u[6], v[6];
    size_t f, k;
    (void)KWT_STATUS(kw_subdiv_options_default(&o), KW_STATUS_OK);
    if (!KWT_STATUS(kw_subdiv_refiner_new(&d, &o, 1, &r), KW_STATUS_OK)) return;
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_interpolate(r, 1, W, P, NV * W, lvl1, 26 * W), KW_STATUS_OK));
    KWT_CHECK(KWT_STATUS(kw_subdiv_refiner_limit(r, W, lvl1, 26 * W, lim, NULL, NULL, 26 * W), KW_STATUS_OK));
    kw_subdiv_refiner_free(r);
    if (!KWT_STATUS(kw_subdiv_surface_new(&d, &o, KW_SUBDIV_LIMIT_EXACT, W, P, NV * W, &s), KW_STATUS_OK)) return;
    for (f = 0; f < 6; f++) {
        faces[f] = (uint32_t)f;
        u[f] = 0.5;
        v[f] = 0.5;
    }
    KWT_CHECK(KWT_STATUS(kw_subdiv_surface_evaluate(s, 6, faces, u, v, 2, out, sizeof out / sizeof out[0]), KW_STATUS_OK));
    for (f = 0; f < 6; f++)
        for (k = 0; k < W; k++) {
            if (fabs(out[f * 6 * W + k] - lim[(8 + f) * W + k]) > 1e-14)
                KWT_FAIL("face %zu centre coordinate %zu: %.17g vs %.17g", f, k, out[f * 6 * W + k], lim[(8 + f) * W + k]);
            if (!isfinite(out[f * 6 * W + W + k])) KWT_FAIL("face %zu: du not finite", f);
        }
    u[0] = 0.0;
    v[0] = 0.0;
    KWT_CHECK(KWT_STATUS(kw_subdiv_surface_evaluate(s, 1, faces, u, v, 1, out, 3 * W), KW_STATUS_OK));
    KWT_CHECK(isnan(out[W]) && isnan(out[2 * W]));
    kw_subdiv_surface_free(s);
}

int main(void) {
    kw_subdiv_refiner_free(NULL); /* no-op */
    kw_subdiv_surface_free(NULL); /* no-op */
    test_surface();
    test_defaults();
    test_cube();
    test_every_field();
    test_loop();
    if (kwt_failures) {
        fprintf(stderr, "%d failure(s)\n", kwt_failures);
        return 1;
    }
    puts("subdiv lifecycle: ok");
    return 0;
}
