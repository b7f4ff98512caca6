// Phong and Blinn-Phong of a batch of samples, N lanes at a time: the body of shade.cpp's kernel,
// included once for each lane width (namespace sse2: two doubles, namespace avx2: eight in two
// registers), after the lane type D of that width and its operations (splat, + − · /, sqrt,
// max0, min, select, the comparisons, movemask, gather, store and the three bit-level helpers
// of vector_pow).
// Every lane runs the same IEEE operations in the same order whatever the width (no FMA), so
// the two widths give the same bits.

struct V3 {
    D x, y, z;
};
inline V3 splat(const dvec3& a) { return {splat(a.x), splat(a.y), splat(a.z)}; }
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(const V3& a, D s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(D s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 operator/(const V3& a, D s) { return {a.x / s, a.y / s, a.z / s}; }
inline V3 operator-(const V3& a) { return {-a.x, -a.y, -a.z}; }
inline D dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline D length(const V3& a) { return sqrt(dot(a, a)); }

/// safe_normalize: v / |v|, or 0 where |v| = 0.
inline V3 safe_normalize(const V3& a) {
    const D len = length(a);
    const D positive = cmpgt(len, splat(0.0));
    const V3 q = a / len;
    const D zero = splat(0.0);
    return {select(positive, q.x, zero), select(positive, q.y, zero), select(positive, q.z, zero)};
}

/// x^y for x > 0 (other lanes: anything, for the caller to mask), as exp(y · log x): log after
/// fdlibm's e_log.c (x = 2^k · m, m in [√½, √2), log(1 + f) from a degree-14 polynomial in
/// s = f / (2 + f)), exp after fdlibm's e_exp.c (y · log x = k · ln 2 + r, |r| ≤ ½ ln 2, a
/// rational approximation of e^r, times 2^k built in the exponent bits, in two steps for a
/// subnormal result, 0 below e^−746). Error against std::pow within (4 + |y · ln x|) ulp,
/// which simd_test measures.
inline D vector_pow(D x, double y) {
    // Subnormal x: scaled by 2^54 first.
    const D tiny = cmplt(x, splat(0x1p-1022));
    x = select(tiny, x * splat(0x1p54), x);
    D k = exponent_of(x) - select(tiny, splat(54.0), splat(0.0));
    D m = mantissa_of(x);  // [1, 2)
    const D high = cmpgt(m, splat(1.4142135623730951));
    m = select(high, m * splat(0.5), m);
    k = k + select(high, splat(1.0), splat(0.0));
    const D f = m - splat(1.0);
    const D s = f / (splat(2.0) + f);
    const D z = s * s;
    const D w = z * z;
    const D t1 = w * (splat(3.999999999940941908e-01) +
                      w * (splat(2.222219843214978396e-01) + w * splat(1.531383769920937332e-01)));
    const D t2 = z * (splat(6.666666666666735130e-01) +
                      w * (splat(2.857142874366239149e-01) +
                           w * (splat(1.818357216161805012e-01) + w * splat(1.479819860511658591e-01))));
    const D r_log = t2 + t1;
    const D hfsq = splat(0.5) * f * f;
    const D ln2_hi = splat(6.93147180369123816490e-01), ln2_lo = splat(1.90821492927058770002e-10);
    const D log_x = k * ln2_hi - ((hfsq - (s * (hfsq + r_log) + k * ln2_lo)) - f);

    const D t = splat(y) * log_x;
    const D underflow = cmplt(t, splat(-708.0));  // a subnormal result: 2^k in two steps
    const D vanish = cmplt(t, splat(-746.0));     // below half the least subnormal
    const D t_safe = min(select(vanish, splat(0.0), t), splat(709.0));
    // k = round(t / ln 2) to nearest even, by adding 1.5 · 2^52.
    const D shifted = t_safe * splat(1.44269504088896338700e+00) + splat(0x1.8p52);
    const D kd = shifted - splat(0x1.8p52);
    const D hi = t_safe - kd * ln2_hi;
    const D lo = kd * ln2_lo;
    const D r = hi - lo;
    const D rr = r * r;
    const D c = r - rr * (splat(1.66666666666666019037e-01) +
                          rr * (splat(-2.77777777770155933842e-03) +
                                rr * (splat(6.61375632143793436117e-05) +
                                      rr * (splat(-1.65339022054652515390e-06) +
                                            rr * splat(4.13813679705723846039e-08)))));
    const D e_r = splat(1.0) - ((lo - (r * c) / (splat(2.0) - c)) - hi);
    const D scale = power_of_two(shifted + select(underflow, splat(64.0), splat(0.0)));
    const D result = e_r * scale * select(underflow, splat(0x1p-64), splat(1.0));
    return select(vanish, splat(0.0), result);
}

/// x^n for a whole n ≥ 1 by binary powering, the exponent's bits from the highest: at most
/// 2 log2(n) products, within (n − 1) · 2^−53 relative of x^n (more exact than vector_pow for
/// the lecture's exponents, 4 and 32, and a tenth of its work: no logarithm, no division).
inline D whole_pow(D x, unsigned n) {
    int bit = 31;
    while (!(n >> bit & 1)) --bit;
    D r = x;
    while (bit-- > 0) {
        r = r * r;
        if (n >> bit & 1) r = r * x;
    }
    return r;
}

/// The kernels' power x^y for x > 0: whole_pow for a whole y in [1, max_whole_exponent],
/// vector_pow otherwise.
constexpr double max_whole_exponent = 64.0;
inline D power(D x, double y) {
    if (y >= 1.0 && y <= max_whole_exponent && y == std::floor(y))
        return whole_pow(x, static_cast<unsigned>(y));
    return vector_pow(x, y);
}

/// cond ? x^y : 0, lane by lane.
inline D pow_where(D cond, D x, double y) { return select(cond, power(x, y), splat(0.0)); }

/// One light's ambient + direct, as lighting.cpp's special_light<…> for this light's flags.
V3 light_terms(const lighting::PreparedLight& l, const lighting::LightingConstants& k, const V3& p,
               const V3& n, const V3& v) {
    V3 to_light;
    D f = splat(1.0);
    if (l.positional) {
        const V3 delta = splat(l.position) - p;
        const D d = length(delta);
        to_light = delta / d;
        if (l.attenuated)
            f = splat(1.0) / ((splat(l.attenuation.x) + splat(l.attenuation.y) * d) +
                              splat(l.attenuation.z) * d * d);
        if (l.spot) {
            const D s = dot(-to_light, splat(l.spot_direction));
            // s < cos_cutoff ? 0 : (exponent 0 ? 1 : pow(s, exponent)); "not less" keeps NaN
            const D inside = cmpnlt(s, splat(l.cos_cutoff));
            const D spot = l.spot_exponent == 0.0 ? select(inside, splat(1.0), splat(0.0))
                                                  : pow_where(inside, s, l.spot_exponent);
            f = f * spot;
        }
    } else {
        to_light = splat(l.direction);
    }
    const D n_dot_l = dot(n, to_light);
    const D zero = splat(0.0);
    V3 lit{zero, zero, zero};
    if (l.diffuse) lit = splat(l.kd_ld) * max0(n_dot_l);
    if (l.specular) {
        D base;
        if (k.halfway) {
            const V3 h = to_light + v;
            base = max0(dot(n, h * (splat(1.0) / sqrt(dot(h, h)))));
        } else {
            base = max0(dot((splat(2.0) * n_dot_l) * n - to_light, v));
        }
        D spec = pow_where(cmpgt(base, zero), base, k.shininess);
        if (k.specular_gate) spec = select(cmple(n_dot_l, zero), zero, spec);
        if (l.diffuse) lit = lit + splat(l.ks_ls) * spec;
        else lit = splat(l.ks_ls) * spec;
    }
    if (l.attenuated || l.spot) {
        const V3 ambient = k.attenuate_ambient ? splat(l.ka_la) * f : splat(l.ka_la) * splat(1.0);
        return ambient + f * lit;
    }
    return splat(l.ka_la) + lit;
}

void shade(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
           const std::uint32_t* sample, const PhongInputs& in, glm::vec3* out) {
    const V3 eye = splat(ctx.eye);
    const V3 v_infinite = splat(ctx.v_infinite);
    const V3 base = splat(program.base);
    for (std::size_t i = 0; i < count; i += lanes) {
        // The last group padded with its last sample.
        std::uint32_t at[lanes];
        for (int l = 0; l < lanes; ++l) at[l] = sample[i + l < count ? i + l : count - 1];
        const V3 p{gather(in.px, at), gather(in.py, at), gather(in.pz, at)};
        const V3 n = safe_normalize(V3{gather(in.nx, at), gather(in.ny, at), gather(in.nz, at)});
        const V3 v = ctx.local_viewer ? safe_normalize(eye - p) : v_infinite;
        V3 c = base;
        for (const auto& light : program.lights) c = c + light_terms(light, program.constants, p, n, v);
        alignas(32) double r[3][lanes];
        store(r[0], c.x);
        store(r[1], c.y);
        store(r[2], c.z);
        for (int l = 0; l < lanes && i + l < count; ++l)
            out[i + l] = glm::vec3(glm::clamp(dvec3(r[0][l], r[1][l], r[2][l]), 0.0, 1.0));
    }
}

template <bool Vector>
void pow_batch(const double* x, double y, std::size_t count, double* out) {
    for (std::size_t i = 0; i < count; i += lanes) {
        std::uint32_t at[lanes];
        for (int l = 0; l < lanes; ++l) at[l] = static_cast<std::uint32_t>(i + l < count ? i + l : count - 1);
        alignas(32) double r[lanes];
        store(r, Vector ? vector_pow(gather(x, at), y) : power(gather(x, at), y));
        for (int l = 0; l < lanes && i + l < count; ++l) out[i + l] = r[l];
    }
}

void shade_vertices(const LightingProgram& program, const DrawContext& ctx, std::size_t count,
                    const std::uint32_t* vertex, const dvec3* p_world, const dvec3* n_world,
                    bool negate, dvec3* out) {
    const V3 eye = splat(ctx.eye);
    const V3 v_infinite = splat(ctx.v_infinite);
    const V3 base = splat(program.base);
    std::uint32_t lane_index[lanes];
    for (int l = 0; l < lanes; ++l) lane_index[l] = static_cast<std::uint32_t>(l);
    for (std::size_t i = 0; i < count; i += lanes) {
        // The vertices' coordinates into lane order (the last group padded with its last vertex).
        alignas(32) double in[6][lanes];
        for (int l = 0; l < lanes; ++l) {
            const std::uint32_t at = vertex[i + l < count ? i + l : count - 1];
            for (int k = 0; k < 3; ++k) {
                in[k][l] = p_world[at][k];
                in[3 + k][l] = n_world[at][k];
            }
        }
        const V3 p{gather(in[0], lane_index), gather(in[1], lane_index), gather(in[2], lane_index)};
        const V3 n_given{gather(in[3], lane_index), gather(in[4], lane_index),
                         gather(in[5], lane_index)};
        const V3 n = negate ? -n_given : n_given;
        const V3 v = ctx.local_viewer ? safe_normalize(eye - p) : v_infinite;
        V3 c = base;
        for (const auto& light : program.lights) c = c + light_terms(light, program.constants, p, n, v);
        alignas(32) double r[3][lanes];
        store(r[0], c.x);
        store(r[1], c.y);
        store(r[2], c.z);
        for (int l = 0; l < lanes && i + l < count; ++l)
            out[vertex[i + l]] = glm::clamp(dvec3(r[0][l], r[1][l], r[2][l]), 0.0, 1.0);
    }
}
