#include "radiosity_report.h"

#include <fmt/core.h>

namespace subdivkit::cli {

void print_radiosity_stats(const radiosity::SolveStats& st) {
    const auto& f = st.form_factors;
    fmt::print(
        "  radiosity: {} patches in {} object(s), {} rays ({} front hits, {} back hits, {} misses), "
        "{} form factors ({:.1f} MiB budgeted)\n",
        st.patches, st.objects, f.rays, f.front_hits, f.back_hits, f.misses, st.nonzeros,
        static_cast<double>(st.memory_bytes) / (1024.0 * 1024.0));
    fmt::print(
        "  form factors: raw reciprocity error {:.3g}, closure error after balancing {:.3g} "
        "({} iterations)\n",
        f.raw_reciprocity_error, f.closure_error, f.balance_iterations);
    fmt::print(
        "  solve: {} iterations, residual {:.3g}; energy: emitted + direct = absorbed + escaped to {:.3g}\n",
        st.iterations, st.residual, st.energy.relative_error());
    fmt::print(
        "  time: assembly {:.3f} ms, build {:.3f} ms, direct {:.3f} ms ({} shadow rays), form factors "
        "{:.3f} ms + balance {:.3f} ms, solve {:.3f} ms; total {:.3f} ms\n",
        st.assembly_ms, st.build_ms, st.direct_ms, st.shadow_rays, f.trace_ms, f.balance_ms,
        st.solve_ms, st.total_ms());
}

}  // namespace subdivkit::cli
