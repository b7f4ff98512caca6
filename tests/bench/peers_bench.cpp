// Driver of the peer comparison (peers.cpp), three ways:
//   peers_bench                         Google Benchmark, warm, every contestant × level
//   peers_bench --table [--levels 6,8,9,10] [--repeats 5] [--no-cold] [--only k1,k2]
//                       [--simd sse2|avx2]  (the direct path's new vertices; default: the CPU's)
//                                       the README's table: warm medians here, cold runs in
//                                       fresh processes, ratios against the targets
//   peers_bench --cold KEY LEVEL        one cold run (what --table spawns)

#include "peers.h"

#include "subdivkit/sphere/direct.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <unistd.h>

using namespace subdivkit::bench;

namespace {

std::string self_path() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("peers_bench");
}

int table(int argc, char** argv) {
    peers::PeerOptions opts;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--no-cold") {
            opts.cold = false;
        } else if (a == "--levels" && i + 1 < argc) {
            opts.levels.clear();
            for (char* s = std::strtok(argv[++i], ","); s; s = std::strtok(nullptr, ","))
                opts.levels.push_back(std::atoi(s));
        } else if (a == "--repeats" && i + 1 < argc) {
            opts.repeats = std::atoi(argv[++i]);
        } else if (a == "--only" && i + 1 < argc) {
            opts.only = argv[++i];
        } else if (a == "--simd" && i + 1 < argc) {
            const std::string level = argv[++i];
            if (level != "sse2" && level != "avx2") {
                std::fprintf(stderr, "peers_bench: --simd is sse2 or avx2, not %s\n",
                             level.c_str());
                return 2;
            }
            subdivkit::sphere::detail::force_avx2(level == "avx2");
        } else {
            std::fprintf(stderr, "peers_bench: unknown argument %s\n", a.c_str());
            return 2;
        }
    }
    const std::string self = self_path();
    opts.cold_command = [self](const std::string& key, int level) {
        return std::vector<std::string>{self, "--cold", key, std::to_string(level)};
    };
    opts.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const auto rows = peers::run_peers(opts);
    std::fputs(peers::format_table(rows).c_str(), stdout);
    for (const auto& r : rows)
        if (!r.check.ok) return 1;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        if (argc >= 2 && std::strcmp(argv[1], "--table") == 0) return table(argc, argv);
        if (argc == 4 && std::strcmp(argv[1], "--cold") == 0)
            return peers::run_cold_child(argv[2], std::atoi(argv[3]));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "peers_bench: %s\n", e.what());
        return 2;
    }
    static const auto all = peers::contestants();
    for (const auto& c : all)
        for (int level : {6, 8, 9, 10}) {
            benchmark::RegisterBenchmark((c.key + "/" + std::to_string(level)).c_str(),
                                         [&c, level](benchmark::State& state) {
                                             for (auto _ : state) {
                                                 state.PauseTiming();
                                                 if (c.prepare) c.prepare(level);
                                                 state.ResumeTiming();
                                                 c.run(level);
                                                 state.PauseTiming();
                                                 c.release();
                                                 state.ResumeTiming();
                                             }
                                             state.SetItemsProcessed(
                                                 state.iterations() *
                                                 static_cast<std::int64_t>(c.check ? 0 : 0));
                                         })
                ->Unit(benchmark::kMillisecond)
                ->MeasureProcessCPUTime()
                ->UseRealTime();
        }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
