/*
 * Random input through the subdivision C ABI: small meshes whose every field is drawn at
 * random, valid or not (face sizes 0..6, indices past the vertex count, repeated vertices,
 * creases on non-edges, NaN and negative sharpness, holes and face-varying indices out of
 * range, flags other than 0 or 1, unknown options, NaN points), then every entry point on
 * each: refinement and read-back of every level, interpolation (vertex, varying, uniform,
 * face-varying), limits, stencil tables and their application, the limit surface in both
 * modes at random and boundary parameters (NaN, outside the domain, faces out of range),
 * the modes' deviation (grids too large included), the raw stencil arrays (read by the
 * two-call functions, then spoilt and applied), and √3 / butterfly / centroid refinement;
 * buffers sometimes one short.
 *
 * What must hold: no call crashes or reports a caught panic (KW_STATUS_PANIC), an error
 * always comes with a message, a call that fails writes nothing (sentinel-filled outputs
 * stay untouched), and what succeeds is finite (positions and derivatives; only the exact
 * mode's derivatives at a vertex hit exactly may be NaN). Deterministic: argv[1] meshes
 * (default 400) from a fixed seed, argv[2] the seed.
 */
#include "kw_test.h"

#include <math.h>
#include <stdint.h>

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static uint64_t next_u64(void) {
    /* xorshift64* */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545F4914F6CDD1Dull;
}

static uint32_t below(uint32_t n) { return n ? (uint32_t)(next_u64() % n) : 0; }
static double unit(void) { return (double)(next_u64() >> 11) / 9007199254740992.0; }
static int chance(uint32_t percent) { return below(100) < percent; }

static const double SENTINEL = -12345.678;

/* A sharpness: mostly valid, sometimes NaN, negative or infinite. */
static double sharpness(void) {
    switch (below(12)) {
    case 0: return NAN;
    case 1: return -1.0;
    case 2: return INFINITY;
    case 3: return 10.0;
    default: return 4.0 * unit();
    }
}

/* A parameter: interior, on the edges and corners, just off them, or out of the domain. */
static double parameter(void) {
    switch (below(14)) {
    case 0: return 0.0;
    case 1: return 1.0;
    case 2: return 0.5;
    case 3: return 1e-300;
    case 4: return 1.0 - 1.1102230246251565e-16;
    case 5: return NAN;
    case 6: return -0.25;
    case 7: return 1.5;
    case 8: return 2.75; /* inside an n-gon's grid of sub-faces, or outside */
    default: return unit();
    }
}

/* The status of a call that must not panic; an error must carry a message. */
static kw_status checked(kw_status st, const char *what) {
    if (st == KW_STATUS_PANIC) KWT_FAIL("%s: caught panic: %s", what, kwt_last_error());
    if (st != KW_STATUS_OK && kwt_last_error()[0] == '\0') KWT_FAIL("%s: %s without a message", what, kw_status_str((int32_t)st));
    return st;
}

static int all_finite(const double *x, size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

static int untouched(const double *x, size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        if (x[i] != SENTINEL) return 0;
    return 1;
}

static double *sentinels(size_t n) {
    size_t i;
    double *x = malloc((n ? n : 1) * sizeof *x);
    if (!x) exit(1);
    for (i = 0; i < n; i++) x[i] = SENTINEL;
    return x;
}

/* A buffer length: right, or now and then one short. */
static size_t len_of(size_t n) { return (n > 0 && chance(10)) ? n - 1 : n; }

struct mesh {
    kw_subdiv_topology_desc d;
    kw_subdiv_options o;
    uint32_t counts[8], verts[64], crease_v[8], corner_v[4], holes[3], fvar_idx[64];
    double crease_s[4], corner_s[4], points[16 * 3], fvar_values[20 * 2];
    kw_subdiv_fvar_channel channel;
    size_t corners; /* the sum of counts */
};

/* A random mesh: most are valid (faces of distinct vertices, tags in range), the rest have
 * one or two fields spoilt (`bad` below). */
static void random_mesh(struct mesh *m) {
    size_t i, nv = 3 + below(10), nf = 1 + below(7);
    int bad = chance(35) ? 1 + (int)below(12) : 0, bad2 = chance(30) ? 1 + (int)below(12) : 0;
#define SPOILT(k) (bad == (k) || bad2 == (k))
    uint32_t idx_range = (uint32_t)nv + (SPOILT(1) ? 2u : 0u);
    memset(m, 0, sizeof *m);
    if (kw_subdiv_topology_desc_default(&m->d) != KW_STATUS_OK) exit(1);
    if (kw_subdiv_options_default(&m->o) != KW_STATUS_OK) exit(1);
    m->o.scheme = SPOILT(2) ? 3 + below(3) : below(3);
    m->o.vtx_boundary = SPOILT(3) ? 7 : below(3);
    m->o.fvar_linear = SPOILT(3) ? 9 : below(6);
    m->o.creasing = SPOILT(3) ? 2 : below(2);
    m->o.triangle_subdivision = SPOILT(3) ? 5 : below(2);
    for (i = 0; i < nf; i++) {
        uint32_t pool[16];
        size_t k, n = m->o.scheme == KW_SUBDIV_SCHEME_LOOP && !SPOILT(4) ? 3 : 3 + below(chance(70) ? 2 : 4);
        if (SPOILT(4) && chance(30)) n = below(3);
        if (n > nv) n = nv;
        if (m->corners + n > 64) break;
        /* Distinct vertices (a partial shuffle), or with repeats. */
        for (k = 0; k < nv; k++) pool[k] = (uint32_t)k;
        for (k = 0; k < n; k++) {
            size_t j = k + below((uint32_t)(nv - k));
            uint32_t t = pool[k];
            pool[k] = pool[j];
            pool[j] = t;
            m->verts[m->corners + k] = SPOILT(5) && chance(30) ? below(idx_range) : pool[k];
        }
        if (SPOILT(1) && chance(40)) m->verts[m->corners] = idx_range - 1;
        m->counts[i] = (uint32_t)n;
        m->corners += n;
        m->d.face_count = i + 1;
    }
    m->d.vertex_count = nv;
    m->d.face_counts = m->counts;
    m->d.face_vertices = m->verts;
    m->d.crease_count = below(5);
    for (i = 0; i < m->d.crease_count; i++) {
        /* A face's own edge, else (spoilt) any pair. */
        if (m->corners && !(SPOILT(6) && chance(50))) {
            size_t c = below((uint32_t)m->corners);
            m->crease_v[2 * i] = m->verts[c];
            m->crease_v[2 * i + 1] = m->verts[c + 1 < m->corners ? c + 1 : 0];
        } else {
            m->crease_v[2 * i] = below(idx_range + 1);
            m->crease_v[2 * i + 1] = below(idx_range + 1);
        }
        m->crease_s[i] = SPOILT(7) ? sharpness() : chance(20) ? 10.0 : 3.0 * unit();
    }
    m->d.crease_vertices = m->crease_v;
    m->d.crease_sharpness = m->crease_s;
    m->d.corner_count = below(4);
    for (i = 0; i < m->d.corner_count; i++) {
        m->corner_v[i] = below(SPOILT(8) ? idx_range + 1 : (uint32_t)nv);
        m->corner_s[i] = SPOILT(7) ? sharpness() : 4.0 * unit();
    }
    m->d.corner_vertices = m->corner_v;
    m->d.corner_sharpness = m->corner_s;
    m->d.hole_count = chance(20) ? 1 + below(3) : 0;
    for (i = 0; i < m->d.hole_count; i++) m->holes[i] = below((uint32_t)m->d.face_count + (SPOILT(9) ? 1u : 0u));
    m->d.holes = m->holes;
    if (chance(25)) {
        uint32_t values = 1 + below(20);
        for (i = 0; i < m->corners; i++) m->fvar_idx[i] = below(values + (SPOILT(10) ? 1u : 0u));
        for (i = 0; i < 2 * values; i++) m->fvar_values[i] = unit();
        m->channel.value_count = values;
        m->channel.value_indices = m->fvar_idx;
        m->d.fvar_channel_count = 1;
        m->d.fvar_channels = &m->channel;
    }
    m->d.left_handed = (uint8_t)(SPOILT(11) ? 2 : below(2));
    m->d.allow_repeated_vertices = (uint8_t)(SPOILT(11) && chance(50) ? 7 : below(2));
    for (i = 0; i < 3 * nv; i++) m->points[i] = SPOILT(12) && chance(20) ? NAN : 4.0 * unit() - 2.0;
#undef SPOILT
}

static void exercise_refiner(const struct mesh *m, const kw_subdiv_refiner *r) {
    size_t levels = 0, l, w = 3;
    if (checked(kw_subdiv_refiner_levels(r, &levels), "levels") != KW_STATUS_OK) return;
    for (l = 0; l <= levels + 1; l++) {
        kw_subdiv_level_info info;
        double *out;
        uint32_t *counts, *verts;
        uint8_t *holes;
        size_t n;
        if (checked(kw_subdiv_refiner_level_info(r, l, &info), "level_info") != KW_STATUS_OK) {
            if (l <= levels) KWT_FAIL("level_info failed on level %zu of %zu", l, levels);
            continue;
        }
        counts = malloc((info.face_count + 1) * sizeof *counts);
        verts = malloc((info.face_vertex_count + 1) * sizeof *verts);
        holes = malloc(info.face_count + 1);
        if (!counts || !verts || !holes) exit(1);
        if (checked(kw_subdiv_refiner_level_faces(r, l, counts, len_of(info.face_count), verts, len_of(info.face_vertex_count)),
                    "level_faces") == KW_STATUS_OK) {
            size_t i;
            for (i = 0; i < info.face_vertex_count; i++)
                if (verts[i] >= info.vertex_count) KWT_FAIL("level %zu: corner %zu names vertex %u of %zu", l, i, verts[i], info.vertex_count);
        }
        checked(kw_subdiv_refiner_level_holes(r, l, holes, len_of(info.face_count)), "level_holes");
        n = len_of(w * info.vertex_count);
        out = sentinels(n);
        if (checked(kw_subdiv_refiner_interpolate(r, l, w, m->points, len_of(w * m->d.vertex_count), out, n), "interpolate") ==
            KW_STATUS_OK) {
            if (!all_finite(out, n)) KWT_FAIL("interpolate: non-finite output");
        } else if (!untouched(out, n)) {
            KWT_FAIL("interpolate failed but wrote its output");
        }
        free(out);
        out = sentinels(w * info.vertex_count);
        checked(kw_subdiv_refiner_interpolate_varying(r, l, w, m->points, w * m->d.vertex_count, out, w * info.vertex_count),
                "interpolate_varying");
        free(out);
        {
            double *fv = malloc((m->d.face_count + 1) * sizeof *fv);
            size_t i;
            if (!fv) exit(1);
            for (i = 0; i < m->d.face_count; i++) fv[i] = (double)i;
            out = sentinels(info.face_count);
            checked(kw_subdiv_refiner_interpolate_face_uniform(r, l, 1, fv, m->d.face_count, out, len_of(info.face_count)),
                    "interpolate_face_uniform");
            free(out);
            free(fv);
        }
        if (m->d.fvar_channel_count) {
            size_t count = 0;
            if (checked(kw_subdiv_refiner_fvar_value_count(r, 0, l, &count), "fvar_value_count") == KW_STATUS_OK) {
                uint32_t *idx = malloc((info.face_vertex_count + 1) * sizeof *idx);
                if (!idx) exit(1);
                checked(kw_subdiv_refiner_fvar_indices(r, 0, l, idx, len_of(info.face_vertex_count)), "fvar_indices");
                free(idx);
                out = sentinels(2 * count);
                if (checked(kw_subdiv_refiner_interpolate_fvar(r, 0, l, 2, m->fvar_values, 2 * m->channel.value_count, out,
                                                               len_of(2 * count)),
                            "interpolate_fvar") == KW_STATUS_OK &&
                    !all_finite(out, 2 * count))
                    KWT_FAIL("interpolate_fvar: non-finite output");
                free(out);
            }
        }
        if (l == levels) {
            double *data = sentinels(w * info.vertex_count);
            if (checked(kw_subdiv_refiner_interpolate(r, l, w, m->points, w * m->d.vertex_count, data, w * info.vertex_count),
                        "interpolate (last)") == KW_STATUS_OK) {
                double *p = sentinels(w * info.vertex_count), *t1 = sentinels(w * info.vertex_count),
                       *t2 = sentinels(w * info.vertex_count);
                size_t len = len_of(w * info.vertex_count);
                if (checked(kw_subdiv_refiner_limit(r, w, data, w * info.vertex_count, p, t1, t2, len), "limit") == KW_STATUS_OK) {
                    if (!all_finite(p, len) || !all_finite(t1, len) || !all_finite(t2, len)) KWT_FAIL("limit: non-finite output");
                } else if (!untouched(p, len) || !untouched(t1, len) || !untouched(t2, len)) {
                    KWT_FAIL("limit failed but wrote its output");
                }
                free(p);
                free(t1);
                free(t2);
            }
            free(data);
        }
        free(counts);
        free(verts);
        free(holes);
    }
    /* Stencil tables of a random level and the limit, applied to the points. */
    {
        kw_subdiv_stencil_table *t = NULL;
        size_t level = below((uint32_t)levels + 2);
        uint32_t comp = below(4);
        kw_status st = below(2) ? checked(kw_subdiv_stencil_table_new(r, level, &t), "stencil_table_new")
                                : checked(kw_subdiv_limit_stencil_table_new(r, comp, &t), "limit_stencil_table_new");
        if (st == KW_STATUS_OK) {
            size_t cv = 0, ns = 0, ne = 0;
            if (checked(kw_subdiv_stencil_table_sizes(t, &cv, &ns, &ne), "stencil_table_sizes") == KW_STATUS_OK) {
                double *out = sentinels(w * ns);
                size_t len = len_of(w * ns);
                if (checked(kw_subdiv_stencil_table_apply(t, w, m->points, w * m->d.vertex_count, out, len), "stencil_table_apply") ==
                    KW_STATUS_OK) {
                    if (!all_finite(out, len)) KWT_FAIL("stencil_table_apply: non-finite output");
                } else if (!untouched(out, len)) {
                    KWT_FAIL("stencil_table_apply failed but wrote its output");
                }
                free(out);
            }
        } else if (t != NULL) {
            KWT_FAIL("a failed stencil table call returned a handle");
        }
        kw_subdiv_stencil_table_free(t);
    }
}

static void exercise_surface(const struct mesh *m, uint32_t mode) {
    kw_subdiv_surface *s = NULL;
    enum { Q = 12 };
    uint32_t faces[Q];
    double u[Q], v[Q];
    size_t i, w = 3, derivatives = below(4), parts = derivatives == 0 ? 1 : derivatives == 1 ? 3 : 6;
    double *out;
    if (checked(kw_subdiv_surface_new(&m->d, &m->o, mode, w, m->points, w * m->d.vertex_count, &s), "surface_new") != KW_STATUS_OK) {
        if (s != NULL) KWT_FAIL("a failed surface_new returned a handle");
        return;
    }
    for (i = 0; i < Q; i++) {
        faces[i] = chance(95) ? below((uint32_t)m->d.face_count) : (uint32_t)m->d.face_count;
        u[i] = parameter();
        v[i] = parameter();
    }
    for (i = 0; i < m->d.face_count + 1; i++) {
        bool has = false;
        uint32_t kind = 0, udim = 0;
        checked(kw_subdiv_surface_has_limit(s, (uint32_t)i, &has), "has_limit");
        checked(kw_subdiv_surface_parameterization(s, (uint32_t)i, &kind, &udim), "parameterization");
    }
    /* One query at a time (a batch fails as a whole at its first bad query). */
    out = sentinels(w * 6);
    for (i = 0; i < Q; i++) {
        size_t k, len = len_of(w * parts);
        kw_status st;
        for (k = 0; k < w * 6; k++) out[k] = SENTINEL;
        st = checked(kw_subdiv_surface_evaluate(s, 1, &faces[i], &u[i], &v[i], derivatives, out, len), "surface_evaluate");
        if (st == KW_STATUS_OK) {
            int nan_derivs = mode == KW_SUBDIV_LIMIT_EXACT;
            if (!all_finite(out, w)) KWT_FAIL("evaluate (mode %u): non-finite position at face %u (%g, %g)", mode, faces[i], u[i], v[i]);
            if (!nan_derivs && !all_finite(out + w, w * (parts - 1)))
                KWT_FAIL("evaluate (mode %u): non-finite derivatives at face %u (%g, %g)", mode, faces[i], u[i], v[i]);
        } else if (!untouched(out, w * 6)) {
            KWT_FAIL("evaluate failed but wrote its output");
        }
    }
    free(out);
    kw_subdiv_surface_free(s);
}

/* The raw-array path: the two-call read of a level's (or the limit's) stencils, and the
 * arrays applied by kw_subdiv_stencils_apply, after one of them is spoilt at random (an index
 * past the control vertices, offsets out of order or not ending at the entry count, a NaN
 * weight, wrong lengths). Spoilt arrays must be refused with nothing written. */
static void exercise_raw_stencils(const struct mesh *m, const kw_subdiv_refiner *r, size_t levels) {
    size_t no = 0, ne = 0, i, w = 3;
    uint32_t comp = below(3);
    int limit = chance(30);
    size_t level = below((uint32_t)levels + 1);
    uint32_t *off, *idx;
    double *wt, *dst;
    kw_status st = limit ? checked(kw_subdiv_refiner_limit_stencils(r, comp, NULL, 0, NULL, 0, NULL, 0, &no, &ne), "limit_stencils (sizes)")
                         : checked(kw_subdiv_refiner_stencils(r, level, NULL, 0, NULL, 0, NULL, 0, &no, &ne), "stencils (sizes)");
    if (st != KW_STATUS_OK && st != KW_STATUS_BUFFER_TOO_SMALL) return;
    if (no == 0) return;
    off = malloc(no * sizeof *off);
    idx = malloc((ne + 1) * sizeof *idx);
    wt = malloc((ne + 1) * sizeof *wt);
    if (!off || !idx || !wt) exit(1);
    st = limit ? checked(kw_subdiv_refiner_limit_stencils(r, comp, off, no, idx, ne, wt, ne, &no, &ne), "limit_stencils")
               : checked(kw_subdiv_refiner_stencils(r, level, off, no, idx, ne, wt, ne, &no, &ne), "stencils");
    if (st != KW_STATUS_OK) KWT_FAIL("the stencils' second call, with the sizes the first gave: %s", kw_status_str((int32_t)st));
    if (st == KW_STATUS_OK) {
        size_t ns = no - 1, n = w * ns, nv = m->d.vertex_count, entries = ne;
        int spoilt = 0;
        switch (below(8)) {
        case 0: if (ne) idx[below((uint32_t)ne)] = (uint32_t)nv + below(3), spoilt = 1; break;
        case 1: if (ns > 1) { uint32_t t = off[1]; off[1] = off[ns]; off[ns] = t; spoilt = off[1] != off[ns]; } break;
        case 2: if (ne) wt[below((uint32_t)ne)] = NAN, spoilt = 1; break;
        case 3: entries = ne + 1, idx[ne] = 0, wt[ne] = 0.5, spoilt = 1; break; /* last offset != entry count */
        default: break;
        }
        dst = sentinels(n);
        st = checked(kw_subdiv_stencils_apply(nv, ns, off, idx, wt, entries, w, m->points, len_of(w * nv), dst, len_of(n)),
                     "stencils_apply");
        if (st == KW_STATUS_OK) {
            if (spoilt) KWT_FAIL("stencils_apply accepted spoilt arrays");
            if (!all_finite(dst, n)) KWT_FAIL("stencils_apply: non-finite output");
        } else if (!untouched(dst, n)) {
            KWT_FAIL("stencils_apply failed but wrote its output");
        }
        for (i = 0; i + 1 < no; i++)
            if (off[i] > off[i + 1] && !spoilt) KWT_FAIL("stencils: offsets out of order");
        free(dst);
    }
    free(off);
    free(idx);
    free(wt);
}

/* The two modes' deviation, sometimes over a grid too large to make. */
static void exercise_deviation(const struct mesh *m) {
    static const size_t samples[] = {0, 1, 3, (size_t)1 << 40, SIZE_MAX};
    double *out = sentinels(m->d.face_count);
    size_t n = len_of(m->d.face_count), i;
    kw_status st = checked(kw_subdiv_limit_mode_deviation(&m->d, &m->o, 3, m->points, 3 * m->d.vertex_count, samples[below(5)], out, n),
                           "limit_mode_deviation");
    if (st == KW_STATUS_OK) {
        for (i = 0; i < n; i++)
            if (out[i] == SENTINEL || out[i] < 0) KWT_FAIL("limit_mode_deviation: face %zu got %g", i, out[i]);
    } else if (!untouched(out, n)) {
        KWT_FAIL("limit_mode_deviation failed but wrote its output");
    }
    free(out);
}

static void exercise_schemes(const struct mesh *m) {
    kw_subdiv_mesh *out = NULL;
    uint32_t scheme = KW_SUBDIV_SCHEME_SQRT3 + below(3);
    kw_status st = checked(kw_subdiv_scheme_refine(&m->d, scheme, below(3), 3, m->points, 3 * m->d.vertex_count, &out), "scheme_refine");
    if (st == KW_STATUS_OK) {
        kw_subdiv_mesh_counts c;
        if (checked(kw_subdiv_mesh_info(out, &c), "mesh_info") == KW_STATUS_OK) {
            double *p = sentinels(3 * c.vertex_count);
            if (checked(kw_subdiv_mesh_points(out, p, 3 * c.vertex_count), "mesh_points") == KW_STATUS_OK &&
                !all_finite(p, 3 * c.vertex_count))
                KWT_FAIL("scheme_refine: non-finite points");
            free(p);
        }
    } else if (out != NULL) {
        KWT_FAIL("a failed scheme_refine returned a handle");
    }
    kw_subdiv_mesh_free(out);
}

int main(int argc, char **argv) {
    long n = argc > 1 ? atol(argv[1]) : 400, i, ok = 0;
    if (argc > 2) rng_state += (uint64_t)atol(argv[2]) * 0xD1B54A32D192ED03ull;
    if (rng_state == 0) rng_state = 1; /* xorshift's one fixed point */
    for (i = 0; i < n; i++) {
        struct mesh m;
        kw_subdiv_refiner *r = NULL;
        kw_status st;
        random_mesh(&m);
        st = checked(kw_subdiv_refiner_new(&m.d, &m.o, below(4), &r), "refiner_new");
        if (st == KW_STATUS_OK) {
            size_t levels = 0;
            ok++;
            exercise_refiner(&m, r);
            if (kw_subdiv_refiner_levels(r, &levels) == KW_STATUS_OK && chance(50)) exercise_raw_stencils(&m, r, levels);
        } else if (r != NULL) {
            KWT_FAIL("a failed refiner_new returned a handle");
        }
        kw_subdiv_refiner_free(r);
        exercise_surface(&m, KW_SUBDIV_LIMIT_COMPATIBLE);
        exercise_surface(&m, KW_SUBDIV_LIMIT_EXACT);
        exercise_schemes(&m);
        if (chance(20)) exercise_deviation(&m);
    }
    printf("%ld random meshes, %ld accepted by kw_subdiv_refiner_new; %d failures\n", n, ok, kwt_failures);
    return kwt_failures ? 1 : 0;
}
