#pragma once

namespace subdivkit::core {

/// Whether this CPU runs AVX2, asked once (false off x86). The kernels with an AVX2 twin of
/// their SSE2 code (raster's shading, fill and resolve, the direct sphere's last level) choose
/// by it at run time; both twins give the same bits.
inline bool cpu_has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
    static const bool has = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return has;
#else
    return false;
#endif
}

}  // namespace subdivkit::core
