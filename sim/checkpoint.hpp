#pragma once
// Why: a run of the paper's scene takes most of an hour on two cores and a cluster job can be
// stopped at any time, so a run must be able to stop and go on later with nothing lost. A
// checkpoint is the complete state at the end of a step, written to one HDF5 file
// (core/h5.hpp's archive: a dataset per array, readable with h5py): the SPH particles with
// their last rates and model state (sph/), the FE nodes (fe/), the tie's accounts (tie/), and
// the driver's loop, gauge rows and snapshot series (run/). A run restarted from it takes the
// same steps with the same numbers as one never stopped.
//
// Contract: stamp() records the scene as run (Scene::as_run_json) and the hvi version;
// check_scene() throws InputError naming the checkpoint file and the first scene key whose
// value differs (time.end_s excepted: a run may be continued further), or saying that it is not
// an hvi checkpoint.
#include "core/archive.hpp"
#include "sim/scene.hpp"

namespace hvi::sim {

inline constexpr const char* kCheckpointFile = "checkpoint.h5";

void stamp(io::Archive& archive, const Scene& scene);
void check_scene(const io::Archive& archive, const Scene& scene);

}  // namespace hvi::sim
