#pragma once
// The scene benchmark's report: per-case rows, means by class and photon level, and the issue's
// targets checked case by case (docs/quality.md). Reads the records `stinr bench scenes` writes;
// no I/O.
#include <string>
#include <vector>

#include "core/json.hpp"

namespace stinr::quality {

// records: one object per case with "case" (case_json), "baselines" ({"fista": sweep_json,
// "fista_avg": sweep_json}) and "default" (default_json). Markdown text.
std::string summary_markdown(const std::vector<Json>& records, const std::string& variant);
// The same with a second run beside the variant (records with "beside": default_json of, say,
// `--variant st --method fista-st`): its rows, its means by class and photons against FISTA-TV's
// and averaging's best, per region, and its own targets (kBesideGain, kBesideFloor and
// kStillSceneSlack against the baselines; where the variant ran the INR, the INR against it).
std::string summary_markdown(const std::vector<Json>& records, const std::string& variant, const std::string& beside);
constexpr double kBesideGain = 0.5;    // dB: the mean over moving cases at 10-50 photons above FISTA-TV best
constexpr double kBesideFloor = -0.3;  // dB against FISTA-TV best, never below

// The median of the values (the mean of the middle two for an even count; 0 for none), as the
// summary's and `bench tradeoff`'s seconds are reported.
double median(std::vector<double> v);

// The targets, as the summary checks them (docs/quality.md, "Targets").
constexpr double kMovingMargin = 1.0;   // dB over max(FISTA-TV best, averaged best), 10-50 photons
constexpr double kMovingFloor = -0.5;   // dB against FISTA-TV best, never below
constexpr double kStillSlack = 1.0;     // dB: still pixels at least averaged's less this
constexpr double kBrightSlack = 0.2;    // dB against FISTA-TV best at 200-1000 photons
constexpr double kStillSceneSlack = 0.3; // dB against averaged best on still scenes
constexpr double kStillEpe = 1.0;       // px on the still parts of the object

}  // namespace stinr::quality
