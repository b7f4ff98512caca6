// Based on: the closed-form counts of subdiv::refined_counts and a table of exact errors,
// generated from the meshes subdiv::subdivide produces (closest point on a triangle: Ericson,
// Real-Time Collision Detection, 5.1.5). Level 0 is closed form: 1 − inradius of the solid
// (tetrahedron 1/3, octahedron 1/√3, icosahedron 0.7946544722917661).

#include "subdivkit/sphere/error_table.h"

#include "subdivkit/sphere/base.h"

#include "subdivkit/core/error.h"

#include <array>
#include <cmath>
#include <limits>

namespace subdivkit::sphere {

namespace {

struct Row {
    double radial, normal_deg;
};

// [scheme][base][level]: midpoint, centroid, incenter × tetrahedron, octahedron, icosahedron.
const std::array<std::array<std::vector<Row>, 3>, 3> kTable = {{
    {{
        // midpoint tetrahedron
        {{0.66666666666666674, 70.528779365509308},
         {0.42264973081037438, 54.735610317245346},
         {0.18350341907227408, 35.264389682754654},
         {0.057190958417936644, 19.471220634490695},
         {0.015268072165338098, 10.024987862075838},
         {0.003883509816495323, 5.0511525280180471},
         {0.00097513431285989327, 2.5304930399591345},
         {0.00024405125439708186, 1.265863813894412},
         {6.1029568882986496e-05, 0.6330091534282859},
         {1.5258439825527326e-05, 0.31651423517703864}},
        // midpoint octahedron
        {{0.42264973081037416, 54.735610317245346},
         {0.18350341907227408, 35.264389682754654},
         {0.057190958417936644, 19.471220634490695},
         {0.015268072165337987, 10.024987862075729},
         {0.003883509816495323, 5.0511525280179024},
         {0.00097513431285978225, 2.5304930399592784},
         {0.00024405125439697084, 1.2658638138938361},
         {6.1029568882764451e-05, 0.63300915342713426},
         {1.5258439825527326e-05, 0.31651423517588717},
         {3.8146754377521574e-06, 0.15825832497800138}},
        // midpoint icosahedron
        {{0.20534552770823389, 37.3773681406497},
         {0.065827641037284335, 20.905157447889284},
         {0.017753053623153936, 10.81231696357173},
         {0.0045283676094556302, 5.4547203615635169},
         {0.0011378832703590191, 2.7335541181042071},
         {0.00028483535416568007, 1.3675552657155545},
         {7.1231662644555271e-05, 0.68387503337465316},
         {1.7809342802821426e-05, 0.34194969565687328},
         {4.4524249069866073e-06, 0.17097637032092503},
         {1.1131118025087261e-06, 0.085488375475607573}},
    }},
    {{
        // centroid tetrahedron
        {{0.66666666666666674, 70.528779365509308},
         {0.42264973081037427, 54.735610317245353},
         {0.42264973081037427, 62.738931375358902},
         {0.42264973081037427, 74.925606062325556},
         {0.42264973081037427, 82.681482192174371},
         {0.42264973081037427, 86.568755586967953},
         {0.42264973081037427, 88.404025985070305},
         {0.42264973081037427, 89.25895193525605},
         {0.42264973081037427, 89.659812552747226},
         {0.42264973081037427, 89.870796693601946},
         {0.42264973081037427, 89.950929031628917},
         {0.42264973081037427, 89.981363043014284}},
        // centroid octahedron
        {{0.42264973081037416, 54.735610317245346},
         {0.29289321881345243, 45.992972804363717},
         {0.29289321881345243, 60.678931573680948},
         {0.29289321881345243, 76.005585442136351},
         {0.29289321881345243, 84.034173272495835},
         {0.29289321881345243, 87.516225233946201},
         {0.29289321881345243, 88.97027977071059},
         {0.29289321881345243, 89.57341135421774},
         {0.29289321881345243, 89.823296607902094},
         {0.29289321881345243, 89.926806732297848},
         {0.29289321881345243, 89.96968233266243},
         {0.29289321881345243, 89.987442009361857}},
        // centroid icosahedron
        {{0.20534552770823389, 37.3773681406497},
         {0.14934919164796012, 34.07923284596297},
         {0.14934919164796012, 53.991980833062449},
         {0.14934919164796012, 74.277821219152472},
         {0.14934919164796012, 84.012966074474889},
         {0.14934919164796012, 87.774720841627328},
         {0.14934919164796012, 89.175763296640397},
         {0.14934919164796012, 89.694851065533868},
         {0.14934919164796012, 89.887035157723261},
         {0.14934919164796012, 89.958181269823228},
         {0.14934919164796012, 89.984519041452444},
         {0.14934919164796012, 89.994269074261624}},
    }},
    {{
        // incenter tetrahedron
        {{0.66666666666666674, 70.528779365509308},
         {0.42264973081037427, 54.735610317245353},
         {0.42264973081037427, 59.821368026813701},
         {0.42264973081037427, 68.567204247918212},
         {0.42264973081037427, 76.103740188336474},
         {0.42264973081037427, 81.351697145064477},
         {0.42264973081037427, 84.706063843790304},
         {0.42264973081037427, 86.779793022536026},
         {0.42264973081037427, 88.045810667066291},
         {0.42264973081037427, 88.815126463190012},
         {0.42264973081037427, 89.281811504148223},
         {0.42264973081037427, 89.56473491459559}},
        // incenter octahedron
        {{0.42264973081037416, 54.735610317245346},
         {0.29289321881345243, 45.992972804363717},
         {0.29289321881345243, 55.853477702117466},
         {0.29289321881345243, 67.680426490543709},
         {0.29289321881345243, 76.640174110168743},
         {0.29289321881345243, 82.286936038779942},
         {0.29289321881345243, 85.603469763296943},
         {0.29289321881345243, 87.50451769450622},
         {0.29289321881345243, 88.585501620054742},
         {0.29289321881345243, 89.198583377818224},
         {0.29289321881345243, 89.54600346502184},
         {0.29289321881345243, 89.742826079313218}},
        // incenter icosahedron
        {{0.20534552770823389, 37.3773681406497},
         {0.14934919164796012, 34.07923284596297},
         {0.14934919164796012, 47.080728961933154},
         {0.14934919164796012, 62.670807415130653},
         {0.14934919164796012, 74.474317663101687},
         {0.14934919164796012, 81.583265426151158},
         {0.14934919164796012, 85.505505800343414},
         {0.14934919164796012, 87.610575854371874},
         {0.14934919164796012, 88.731305617715691},
         {0.14934919164796012, 89.326611440908493},
         {0.14934919164796012, 89.6426195931911},
         {0.14934919164796012, 89.810336644360859}},
    }},
}};

}  // namespace

LevelError level_error(subdiv::Scheme scheme, shapes::Base base, int level) {
    if (level < 0) core::fail<core::InvalidInput>("level_error: level ", level, " is negative");
    const auto& rows = kTable[static_cast<int>(scheme)][static_cast<int>(base)];
    const int last = static_cast<int>(rows.size()) - 1;
    if (level <= last) return {rows[level].radial, rows[level].normal_deg, false};
    if (scheme == subdiv::Scheme::midpoint) {
        const int beyond = level - last;
        return {std::ldexp(rows[last].radial, -2 * beyond),
                std::ldexp(rows[last].normal_deg, -beyond), true};
    }
    return {rows[last].radial, 90.0, true};
}

Choice choose_refinement(const ErrorTarget& target, const std::vector<shapes::Base>& bases,
                         const std::vector<subdiv::Scheme>& schemes, int max_level) {
    const auto positive = [](const std::optional<double>& v, const char* what) {
        if (v && !(*v > 0.0 && std::isfinite(*v)))
            core::fail<core::InvalidInput>(what, " ", *v, " is not a positive number");
    };
    positive(target.max_radial, "max radial error");
    positive(target.max_normal_deg, "max normal angle");
    positive(target.pixels, "pixel size");
    if (bases.empty() || schemes.empty())
        core::fail<core::InvalidInput>("choose_refinement: no base or no scheme to choose from");
    double radial = std::numeric_limits<double>::infinity();
    if (target.max_radial) radial = *target.max_radial;
    if (target.pixels) radial = std::min(radial, 1.0 / *target.pixels);
    const double angle = target.max_normal_deg ? *target.max_normal_deg
                                               : std::numeric_limits<double>::infinity();

    std::optional<Choice> best;
    double closest_radial = std::numeric_limits<double>::infinity();
    double closest_angle = std::numeric_limits<double>::infinity();
    for (auto base : bases)
        for (auto scheme : schemes) {
            for (int level = 0; level <= max_level; ++level) {
                const LevelError e = level_error(scheme, base, level);
                closest_radial = std::min(closest_radial, e.radial);
                closest_angle = std::min(closest_angle, e.normal_deg);
                // Strictly under the target (half a pixel must not be reached).
                if (!(e.radial < radial && e.normal_deg < angle)) continue;
                const std::uint64_t faces = level_counts(scheme, base, level).faces;
                if (!best || faces < best->faces) best = Choice{base, scheme, level, faces, e};
                break;  // deeper levels of this base and scheme only cost more
            }
        }
    if (!best)
        core::fail<core::InvalidInput>("no sphere up to level ", max_level,
                                       " meets the target (best reachable: radial error ",
                                       closest_radial, " of the radius, facet angle ",
                                       closest_angle, " degrees)");
    return *best;
}

}  // namespace subdivkit::sphere
