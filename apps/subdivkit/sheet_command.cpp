// subdivkit sheet: a labelled grid of renders, one sphere (or shading mode, normals, scene …)
// per tile, for the README's gallery. Rows and columns each vary one parameter:
//   subdivkit sheet --rows shading=flat,gouraud,phong --cols level=0,1,2,3,4,5 -o levels.png

#include "commands.h"
#include "interrupt.h"
#include "preview.h"
#include "progress.h"

#include "subdivkit/core/buffers.h"
#include "subdivkit/core/error.h"
#include "subdivkit/raster/image.h"
#include "subdivkit/raster/render.h"
#include "subdivkit/shapes/solids.h"
#include "subdivkit/sphere/pipeline.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <stb_easy_font.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace subdivkit::cli {

namespace {

/// One tile's parameters; an axis of the sheet overrides one of them per row or column.
struct TileParams {
    std::string scheme = "midpoint";
    std::string base = "tetrahedron";
    std::string level = "3";
    std::string normals = "analytic";
    std::string shading;  // the scene's when empty
    std::string scene;    // scene JSON; the format's defaults when empty
    std::string open;     // drop triangles whose centroid has z above this (opens the sphere)
};

const char* const axis_names = "scheme, base, level, normals, shading, scene, open";

std::string& field(TileParams& p, const std::string& axis) {
    if (axis == "scheme") return p.scheme;
    if (axis == "base") return p.base;
    if (axis == "level") return p.level;
    if (axis == "normals") return p.normals;
    if (axis == "shading") return p.shading;
    if (axis == "scene") return p.scene;
    if (axis == "open") return p.open;
    core::fail<core::InvalidInput>("sheet: unknown axis \"", axis, "\" (one of ", axis_names, ")");
}

struct Axis {
    std::string name;                 // empty: a single row or column
    std::vector<std::string> values;  // {""} for an empty axis
};

Axis parse_axis(const std::string& spec, const char* option) {
    if (spec.empty()) return {"", {""}};
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq + 1 >= spec.size())
        core::fail<core::InvalidInput>(option, " \"", spec,
                                       "\" is not AXIS=v1,v2,… (axes: ", axis_names, ")");
    Axis a{spec.substr(0, eq), {}};
    TileParams probe;
    (void)field(probe, a.name);  // checks the name
    std::size_t start = eq + 1;
    while (start <= spec.size()) {
        const auto comma = spec.find(',', start);
        const auto end = comma == std::string::npos ? spec.size() : comma;
        if (end == start)
            core::fail<core::InvalidInput>(option, " \"", spec, "\" has an empty value");
        a.values.push_back(spec.substr(start, end - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return a;
}

int parse_level(const std::string& text) {
    std::size_t used = 0;
    int level = -1;
    try {
        level = std::stoi(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || level < 0 || level > 9)
        core::fail<core::InvalidInput>("sheet: level \"", text, "\" is not an integer in 0..9");
    return level;
}

/// The tile's sphere through the library's pipeline (the same request `subdivkit sphere`
/// runs); opened spheres take the generic path, since the cut needs the mesh.
core::MeshBuffers build_mesh(const TileParams& p) {
    sphere::Request request;
    request.scheme = subdiv::parse_scheme(p.scheme);
    request.base = shapes::parse_base(p.base);
    request.level = parse_level(p.level);
    request.normals = sphere::parse_normals(p.normals);
    if (p.open.empty()) return sphere::run(request).buffers;
    double cut = 0;
    try {
        cut = std::stod(p.open);
    } catch (const std::exception&) {
        core::fail<core::InvalidInput>("sheet: open \"", p.open, "\" is not a number");
    }
    request.force_generic = true;
    const auto plan = sphere::plan(request);
    auto mesh = sphere::refined_mesh(plan);
    mesh.request_face_status();
    mesh.request_edge_status();
    mesh.request_vertex_status();
    for (auto f : mesh.faces()) {
        OpenMesh::Vec3d c(0.0);
        for (auto v : mesh.fv_range(f)) c += mesh.point(v);
        if (c[2] / 3.0 > cut) mesh.delete_face(f, true);
    }
    mesh.garbage_collection();
    return sphere::to_buffers(mesh, plan.normals, plan.sphere());
}

/// Text in the stb_easy_font bitmap font, `scale` pixels per font unit, with a dark shadow.
void draw_label(raster::Image& img, int x0, int y0, const std::string& text, int scale) {
    std::vector<char> buffer(64 * 1024);
    std::string copy = text;
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(),
                                          static_cast<int>(buffer.size()));
    struct Vertex {
        float x, y, z;
        unsigned char rgba[4];
    };
    static_assert(sizeof(Vertex) == 16);
    std::vector<Vertex> v(static_cast<std::size_t>(quads) * 4);
    std::memcpy(v.data(), buffer.data(), v.size() * sizeof(Vertex));
    for (const auto& [offset, value] :
         {std::pair{scale, std::uint8_t{0}}, std::pair{0, std::uint8_t{255}}})
        for (int q = 0; q < quads; ++q) {
            const auto& a = v[4 * static_cast<std::size_t>(q)];
            const auto& c = v[4 * static_cast<std::size_t>(q) + 2];
            const int xa = x0 + offset + static_cast<int>(a.x) * scale,
                      xb = x0 + offset + static_cast<int>(c.x) * scale;
            const int ya = y0 + offset + static_cast<int>(a.y) * scale,
                      yb = y0 + offset + static_cast<int>(c.y) * scale;
            for (int y = std::max(ya, 0); y < std::min(yb, img.height); ++y)
                for (int x = std::max(xa, 0); x < std::min(xb, img.width); ++x) {
                    auto* p = img.at(x, y);
                    p[0] = p[1] = p[2] = value;
                }
        }
}

/// A tile's label: the values of the axes that vary, e.g. "phong  level 3".
std::string value_label(const std::string& axis, const std::string& value) {
    if (axis == "level") return "level " + value;
    if (axis == "normals") return value == "analytic" ? "true normals" : value + " normals";
    if (axis == "scene") {
        auto name = value.substr(value.find_last_of('/') + 1);
        if (name.size() > 5 && name.ends_with(".json")) name.resize(name.size() - 5);
        return name;
    }
    if (axis == "open") return "open z>" + value;
    return value;
}

std::string describe(const Axis& rows, std::size_t r, const Axis& cols, std::size_t c,
                     const TileParams& p, const scene::Scene& s) {
    std::string label;
    if (!rows.name.empty()) label = value_label(rows.name, rows.values[r]);
    if (!cols.name.empty())
        label += (label.empty() ? "" : "  ") + value_label(cols.name, cols.values[c]);
    if (label.empty()) label = fmt::format("{}  level {}", scene::to_string(s.shading), p.level);
    return label;
}

struct SheetArgs {
    TileParams defaults;
    std::string rows, cols;
    int tile = 256;
    int ssaa = 0;
    bool labels = true;
    std::string output = "sheet.png";
};

void run_sheet(const SheetArgs& args) {
    const Axis rows = parse_axis(args.rows, "--rows"), cols = parse_axis(args.cols, "--cols");
    if (args.tile < 16 || args.tile > 2048)
        core::fail<core::InvalidInput>("--tile ", args.tile, " is outside 16..2048");
    const int width = args.tile * static_cast<int>(cols.values.size());
    const int height = args.tile * static_cast<int>(rows.values.size());
    raster::Image sheet(width, height);
    double total_ms = 0;
    const std::uint64_t tiles = rows.values.size() * cols.values.size();
    Progress progress("sheet");
    progress.report("tiles", 0, tiles);
    for (std::size_t r = 0; r < rows.values.size(); ++r)
        for (std::size_t c = 0; c < cols.values.size(); ++c) {
            TileParams p = args.defaults;
            if (!rows.name.empty()) field(p, rows.name) = rows.values[r];
            if (!cols.name.empty()) field(p, cols.name) = cols.values[c];
            SceneOverrides o;
            if (!p.shading.empty()) o.shading = p.shading;
            o.size = fmt::format("{}x{}", args.tile, args.tile);
            if (args.ssaa > 0) o.ssaa = args.ssaa;
            const auto s = load_scene(p.scene, o);
            const auto mesh = build_mesh(p);
            raster::RenderStats stats;
            stage_reached("rendering");
            auto tile = raster::render(mesh, s, {.stats = &stats});
            total_ms += stats.total_ms();
            if (args.labels)
                draw_label(tile, 4, 4, describe(rows, r, cols, c, p, s),
                           std::max(1, args.tile / 160));
            for (int y = 0; y < args.tile; ++y)
                std::copy_n(tile.at(0, y), 3 * args.tile,
                            sheet.at(static_cast<int>(c) * args.tile,
                                     static_cast<int>(r) * args.tile + y));
            progress.report("tiles", r * cols.values.size() + c + 1, tiles);
        }
    progress.finish();
    const PendingOutput pending(args.output);
    raster::write_png(args.output, sheet);
    fmt::print("wrote {}: {} x {} tiles of {} px, rendered in {:.1f} ms\n", args.output,
               rows.values.size(), cols.values.size(), args.tile, total_ms);
}

}  // namespace

void add_sheet_command(CLI::App& app) {
    auto args = std::make_shared<SheetArgs>();
    auto* cmd = app.add_subcommand(
        "sheet", "Render a labelled grid of spheres (levels x shading x normals x scenes)");
    cmd->add_option("--rows", args->rows,
                    fmt::format("Row axis, AXIS=v1,v2,... (axes: {})", axis_names));
    cmd->add_option("--cols", args->cols, "Column axis, AXIS=v1,v2,...");
    cmd->add_option("--scheme", args->defaults.scheme, "Default scheme")->capture_default_str();
    cmd->add_option("--base", args->defaults.base, "Default base solid")->capture_default_str();
    cmd->add_option("--level", args->defaults.level, "Default level")->capture_default_str();
    cmd->add_option("--normals", args->defaults.normals,
                    "Default normals: analytic, uniform, area, angle, max, flat, none")
        ->capture_default_str();
    cmd->add_option("--shading", args->defaults.shading,
                    "Default shading (the scene's when omitted)");
    cmd->add_option("--scene", args->defaults.scene, "Default scene JSON");
    cmd->add_option("--open", args->defaults.open,
                    "Drop faces whose centroid has z above this value");
    cmd->add_option("--tile", args->tile, "Tile side in pixels")->capture_default_str();
    cmd->add_option("--ssaa", args->ssaa, "Override the scene's supersampling");
    cmd->add_flag("!--no-labels", args->labels, "Leave the tiles unlabelled");
    cmd->add_option("-o,--output", args->output, "Output PNG")->capture_default_str();
    cmd->callback([args] { run_sheet(*args); });
}

}  // namespace subdivkit::cli
