// subdivkit: sphere meshes by recursive subdivision, normals, glTF export, previews.

#include "commands.h"
#include "interrupt.h"

#include "subdivkit/core/error.h"
#include "subdivkit/version.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <OpenMesh/Core/System/omstream.hh>

#include <cstdio>
#include <exception>
#include <new>

int main(int argc, char** argv) {
    // Before any thread starts: an interruption removes temporary output files (interrupt.h).
    subdivkit::cli::install_interrupt_cleanup();
    // OpenMesh reports some problems on its own error stream; ours are exceptions.
    omerr().disable();
    omlog().disable();

    CLI::App app{"subdivkit " SUBDIVKIT_VERSION
                 ": sphere meshes by recursive subdivision, vertex normals, glTF export"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "subdivkit " SUBDIVKIT_VERSION);
    subdivkit::cli::add_sphere_command(app);
    subdivkit::cli::add_render_command(app);
    subdivkit::cli::add_sheet_command(app);
    subdivkit::cli::add_info_command(app);
    subdivkit::cli::add_subdivide_command(app);
    subdivkit::cli::add_stress_command(app);
    subdivkit::cli::add_compare_command(app);
    subdivkit::cli::add_bench_command(app);
    subdivkit::cli::add_radiosity_command(app);
    subdivkit::cli::add_scene_command(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const subdivkit::core::InvalidInput& e) {
        fmt::print(stderr, "subdivkit: error: {}\n", e.what());
        return 2;
    } catch (const subdivkit::core::IOError& e) {
        fmt::print(stderr, "subdivkit: error: {}\n", e.what());
        return 3;
    } catch (const std::bad_alloc&) {
        fmt::print(stderr, "subdivkit: error: out of memory\n");
        return 4;
    } catch (const std::exception& e) {
        fmt::print(stderr, "subdivkit: error: {}\n", e.what());
        return 1;
    }
    return 0;
}
