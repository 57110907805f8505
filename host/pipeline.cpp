// pipeline.cpp: the table of stages (host/stages/, one file per kernel file), in launch
// order.
#include "pipeline.hpp"

#include "render/view_job.hpp"

namespace clshade {

void Pipeline::enqueue(Queue& q, const ViewJob& job, const SceneArrays& scene, ViewArrays& a) {
    const ClsView& view = job.view.params;
    const bool gathered = !job.geometry.empty();
    if (gathered) vertex.gather(q, view, job.geometry, scene, a);

    vertex.run(q, view, scene, a, gathered);
    setup.run(q, view, scene, a, job.room);
    bin.run(q, view, a, job.room);
    if (view.samples == 1) {
        raster.run(q, view, scene, a, job.room, job.want);
        shade.triangles(q, view, scene, a);
        shade.pixels(q, view, scene, a, job.want);
    } else {
        // Shading records first (every drawn triangle's), then the samples resolved.
        shade.triangles(q, view, scene, a);
        raster.run_samples(q, view, scene, a, job.room, job.want);
    }
    shade.extras(q, view, scene, a, job.want, job.view.world_from_eye);
}

}  // namespace clshade
