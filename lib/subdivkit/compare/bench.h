#pragma once
// Run time against error (`subdivkit bench`): every scheme × base × level × normal method of a
// sweep, each stage of making and delivering a sphere timed (subdivide, normals, metrics, glTF
// export, render; the median of the repeats), and the Pareto front of total time against an
// error metric.

#include "subdivkit/compare/sweep.h"
#include "subdivkit/sweep/plan.h"

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace subdivkit::compare {

struct BenchOptions {
    SweepOptions sweep;              ///< schemes, bases, levels, normals, repeats (of every stage)
    std::string metric = "max_dev";  ///< max_dev, rms_dev, hausdorff or normal
    int render_size = 256;           ///< render stage image side; 0: no render stage
    bool export_gltf = true;         ///< time a GLB export (to a temporary file)
};

/// One configuration: scheme × base × level × normal method.
struct BenchRow {
    std::string scheme, family, base, normals;
    int level = 0;
    std::size_t vertices = 0, faces = 0;
    double max_dev = 0, rms_dev = 0, hausdorff = 0, normal_max_deg = 0, normal_interior_deg = 0;
    double t_subdivide = 0, t_normals = 0, t_metrics = 0, t_export = 0, t_render = 0;  ///< ms
    bool pareto = false;

    /// Making and delivering the sphere: everything but measuring it.
    double total() const { return t_subdivide + t_normals + t_export + t_render; }
};

/// The row's error by `metric` ("normal": the interior maximum angle, degrees).
/// \throw core::InvalidInput for an unknown metric, naming the accepted ones.
double bench_error(const BenchRow& row, std::string_view metric);

/// \throw core::InvalidInput for no normal method, repeats < 1, a render size out of
///        0..scene::max_image_side or an unknown metric.
void validate(const BenchOptions& opts);

/// Measures every row (scheme, base, level, then normal method). `pareto` is left false.
std::vector<BenchRow> run_bench(const BenchOptions& opts);

/// Marks the rows no other one beats in both total time and error.
void mark_pareto(std::vector<BenchRow>& rows, std::string_view metric);

/// The bench CSV: its columns (with or without the trailing `pareto`), and one row as a line.
std::vector<std::string> bench_csv_columns(bool with_pareto);
std::string bench_csv_row(const BenchRow& row, std::string_view metric, bool with_pareto);

/// The rows of a bench CSV (bench_csv_row's columns, found by name in its header; others are
/// ignored, and a missing `pareto` reads as false).
/// \throw core::InvalidInput for a missing column or a value that is not a number.
std::vector<BenchRow> bench_rows_from_csv(std::string_view text);

/// The bench as a sweep: one configuration per scheme × base, its rows as bench_csv_row
/// without `pareto` (which depends on every row). The plan holds a copy of `opts`.
/// \throw core::InvalidInput as validate.
sweep::Plan bench_plan(const BenchOptions& opts);

}  // namespace subdivkit::compare
