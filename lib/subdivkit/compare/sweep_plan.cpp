#include "subdivkit/compare/sweep_plan.h"

#include "subdivkit/compare/report.h"
#include "subdivkit/core/error.h"

#include <memory>

namespace subdivkit::compare {

namespace {

struct SchemeBase {
    const SchemeInfo* scheme;
    shapes::Base base;
};

}  // namespace

sweep::Plan sweep_plan(const SweepOptions& opts) {
    if (opts.schemes.empty()) core::fail<core::InvalidInput>("compare sweep: no scheme given");
    if (opts.bases.empty()) core::fail<core::InvalidInput>("compare sweep: no base given");
    if (opts.min_level < 0 || opts.max_level < opts.min_level)
        core::fail<core::InvalidInput>("compare sweep: levels ", opts.min_level, "-",
                                       opts.max_level, " are not 0 <= min <= max");
    if (opts.repeats < 1)
        core::fail<core::InvalidInput>("compare sweep: repeats ", opts.repeats,
                                       " must be at least 1");
    auto pairs = std::make_shared<std::vector<SchemeBase>>();
    sweep::Plan plan;
    plan.kind = "compare";
    plan.columns = csv_columns(opts.normals);
    for (const SchemeInfo* s : opts.schemes)
        for (const shapes::Base b : opts.bases) {
            pairs->push_back({s, b});
            plan.keys.push_back(std::string(s->name) + '/' + std::string(shapes::to_string(b)));
        }
    auto shared = std::make_shared<SweepOptions>(opts);
    shared->on_row = nullptr;
    plan.run = [pairs, shared](std::size_t i) {
        if (i >= pairs->size())
            core::fail<core::InvalidInput>("compare sweep: configuration ", i, " of ",
                                           pairs->size(), " does not exist");
        SweepOptions one = *shared;
        one.schemes = {(*pairs)[i].scheme};
        one.bases = {(*pairs)[i].base};
        std::vector<std::string> rows;
        for (const Row& r : run_sweep(one)) rows.push_back(csv_row(r));
        return rows;
    };
    return plan;
}

}  // namespace subdivkit::compare
