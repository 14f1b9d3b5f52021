#pragma once
// The placement tool end to end (what `cellguard placement` runs): load a workcell or a
// scenario, report on its sensor layout, suggest a better one.
#include <filesystem>
#include <optional>
#include <span>

#include "placement/placement_world.hpp"
#include "placement/report.hpp"
#include "placement/suggest.hpp"

namespace cellguard::placement {

// A scenario file (it has a top-level `workcell` key), a workcell file (the static scene
// is then the floor and the frame only, robots at rest), or the embedded default scenario
// when `file` is empty. voxel_size_m overrides the workcell's voxel size.
sim::Scenario load_placement_input(const std::filesystem::path& file, std::optional<double> voxel_size_m = {});

// The report on `sensors` (the workcell's own when empty) in `world`.
PlacementReport report_for(const PlacementWorld& world, std::span<const SensorConfig> sensors = {},
                           const EvaluateOptions& options = {});

// The --suggest search on `world` for options.sensors sensors; the slots take the
// workcell's sensor models in turn (its own mix of modalities when N equals its count).
SuggestResult suggest_for(const PlacementWorld& world, const SuggestOptions& options);

// The workcell's own sensors as candidates (the comparison baseline and a search seed).
std::vector<Candidate> current_layout(const WorkcellConfig& workcell);

std::vector<SensorConfig> sensors_of(std::span<const Candidate> layout);

}  // namespace cellguard::placement
