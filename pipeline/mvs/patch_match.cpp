// estimateDepthMaps: the stages of docs/mvs.md in order. (1) Photometric: random planes, then
// `iterations` red-black sweeps per view [1], [2]. (2) Geometric: `geometricIterations` more sweeps whose
// cost adds the reprojection error through the other views' photometric depth maps [3] §4.3 (all views
// read the same snapshot, so the order of the views does not matter). (3) Filtering against the final
// maps of the sources [3] §4.4.
#include "mvs_internal.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>


namespace vitrine::pipeline::mvs {

using namespace detail;

Result<DepthMaps> estimateDepthMaps(const std::vector<View>& views, const std::vector<std::vector<SourceView>>& sources,
                                    const MvsSettings& settings, const ProgressFn& progress) {
    if (auto ok = validateInput(views, sources, settings); !ok) return ok.error();
    const size_t n = views.size();
    DepthMaps result;
    result.maps.resize(n);
    tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        std::vector<WorkView> work(n);
        tbb::parallel_for(size_t(0), n, [&](size_t i) { work[i] = makeWorkView(views[i], sources[i], settings); });
        const Window window = makeWindow(settings);
        const double steps = double(n) * double(settings.iterations + settings.geometricIterations + 1);
        double done = 0;
        auto step = [&] {
            done += 1;
            if (progress) progress("mvs", done / steps);
        };
        auto makeJob = [&](size_t i) {
            SweepJob job;
            job.ref = &work[i];
            job.viewIndex = int(i);
            job.window = window;
            job.settings = &settings;
            for (int s : work[i].sources) job.pairs.push_back(makePair(work[i], work[size_t(s)], s));
            return job;
        };

        std::vector<PlaneMap> maps(n);
        for (size_t i = 0; i < n; ++i) {
            const SweepJob job = makeJob(i);
            maps[i].allocate(work[i].width, work[i].height);
            randomInitialise(job, maps[i]);
            computeCosts(job, maps[i], false);
            for (int it = 0; it < settings.iterations; ++it) {
                sweep(job, maps[i], it, false);
                step();
            }
        }

        if (settings.geometricIterations > 0) {
            std::vector<std::vector<float>> photometric(n);
            for (size_t i = 0; i < n; ++i) photometric[i] = maps[i].depth;
            for (size_t i = 0; i < n; ++i) {
                SweepJob job = makeJob(i);
                for (const Pair& p : job.pairs) job.srcDepths.push_back(&photometric[size_t(p.srcIndex)]);
                computeCosts(job, maps[i], true);
                for (int it = 0; it < settings.geometricIterations; ++it) {
                    sweep(job, maps[i], settings.iterations + it, true);
                    step();
                }
                maps[i].cost = {}; // the filter recomputes the photometric cost; release it early
                maps[i].sources = {};
            }
        }

        for (size_t i = 0; i < n; ++i) {
            SweepJob job = makeJob(i);
            for (const Pair& p : job.pairs) job.srcDepths.push_back(&maps[size_t(p.srcIndex)].depth);
            filterAndOutput(job, maps[i], result.maps[i]);
            step();
        }
    });
    return result;
}

} // namespace vitrine::pipeline::mvs
