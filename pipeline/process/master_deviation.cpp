// DIR/master_deviation.glb (process_internal.h), the restorers' view of the master: the scan (repaired,
// scaled, aligned) coloured by the master's signed distance from it, at the scale of the remesh's bound
// (saturated colour: at the bound), with the scale in asset.extras.vitrine_deviation.
#include "process_internal.h"

#include "vitrine/pipeline/derive/deviation.h"

#include <algorithm>

namespace vitrine::pipeline::process::detail {

Result<double> writeMasterDeviation(const std::filesystem::path& dir, const master::MasterResult& m) {
    const double range = m.remesh.maxDistance > 0 ? m.remesh.maxDistance : std::max({m.inputToMaster.max, m.masterToInput.max, 1e-3});
    auto map = derive::deviationColourMapOnReference(m.input, m.master, range);
    if (!map) return map.error();
    if (auto w = derive::writeModelGlb(dir / "master_deviation.glb", *map, "master_deviation", m.sourcePath, 0.0, range); !w) return w.error();
    const std::string section = format(
        R"J({"file": "master_deviation.glb", "range_mm": %.9g, "mesh": "the scan, coloured by the master's signed distance from it (blue: inside, red: outside)"})J",
        range);
    if (auto w = package::mergeReportSection(dir, "master_deviation", section); !w) return w.error();
    return range;
}

} // namespace vitrine::pipeline::process::detail
