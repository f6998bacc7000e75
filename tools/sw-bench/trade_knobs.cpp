// The sweep's knob table: see trade_knobs.h.

#include "sw-bench/trade_knobs.h"

#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "core/error.h"

namespace sw::bench {
namespace {

using sw::tools::oneOf;

// Where a knob value sits beside the others: every value a word or a number of its flag.
const std::vector<TradeKnob> kKnobs = {
    {"quality",
     "1",
     {"0.5", "2", "4", "8"},
     [](TradeKnobs& k, const std::string& v) {
       k.quality = sw::tools::numberIn(v, "quality", "intermediate pixels per voxel",
                                       {0.0, 16.0, true, false});
     }},
    {"interp",
     "bilinear",
     {"nearest"},
     [](TradeKnobs& k, const std::string& v) {
       k.interpolation = oneOf(v, "interp", {"nearest", "bilinear"}) == 0
                             ? compositor::Interpolation::kNearest
                             : compositor::Interpolation::kBilinear;
     }},
    {"opacity-correction",
     "ray",
     {"frame", "off"},
     [](TradeKnobs& k, const std::string& v) {
       k.opacityCorrection = sw::tools::parseOpacityCorrection(v, "opacity-correction");
     }},
    {"early-termination",
     "0.99",
     {"0.9", "0.95", "0.999", "1"},
     [](TradeKnobs& k, const std::string& v) {
       k.earlyTermination =
           sw::tools::numberIn(v, "early-termination", "an opacity", {0.0, 1.0, true, false});
     }},
    {"format",
     "none",
     {"float32", "float16"},
     [](TradeKnobs& k, const std::string& v) {
       k.format = static_cast<WireFormat>(oneOf(v, "format", {"none", "float32", "float16"}));
     }},
    {"luminance",
     "auto",
     {"off"},
     [](TradeKnobs& k, const std::string& v) {
       k.luminance = oneOf(v, "luminance", {"auto", "off"}) == 0;
     }},
    {"classification",
     "post",
     {"preintegrated"},
     [](TradeKnobs& k, const std::string& v) {
       k.classification = oneOf(v, "classification", {"post", "preintegrated"}) == 0
                              ? compositor::Classification::kPost
                              : compositor::Classification::kPreIntegrated;
     }},
    {"slice-samples",
     "auto",
     {"2", "4"},
     [](TradeKnobs& k, const std::string& v) {
       k.sliceSamples =
           v == "auto"
               ? 0
               : static_cast<int>(sw::tools::integerIn(v, "slice-samples", "a sample count or auto",
                                                       1, compositor::kMaxSliceSamples, "auto"));
     }},
};

// Combinations a user would try for speed, or to buy back what one knob cost.
const std::vector<KnobChanges> kCombinations = {
    {{"quality", "0.5"}, {"interp", "nearest"}, {"opacity-correction", "frame"}},
    {{"quality", "0.5"}, {"early-termination", "0.9"}},
    {{"quality", "2"}, {"opacity-correction", "frame"}},
    {{"quality", "2"}, {"format", "float16"}},
    // Pre-integration's accuracy for less: half the samples a slice, or the cheap correction.
    {{"quality", "0.5"}, {"classification", "preintegrated"}},
    {{"classification", "preintegrated"}, {"opacity-correction", "frame"}},
};

const TradeKnob& knobNamed(const std::string& name) {
  for (const TradeKnob& knob : kKnobs)
    if (knob.name == name) return knob;
  fail("sw-bench trade", "no knob named '" + name + "'");
}

}  // namespace

const std::vector<TradeKnob>& tradeKnobs() { return kKnobs; }

std::vector<KnobChanges> tradeSweep() {
  std::vector<KnobChanges> sweep = {{}};
  for (const TradeKnob& knob : kKnobs)
    for (const std::string& value : knob.otherValues) sweep.push_back({{knob.name, value}});
  sweep.insert(sweep.end(), kCombinations.begin(), kCombinations.end());
  return sweep;
}

std::vector<KnobChanges> quickSweep() { return {{}, {{"luminance", "off"}}}; }

TradeKnobs knobsOf(const KnobChanges& changes) {
  TradeKnobs knobs;
  for (const auto& [name, value] : changes) knobNamed(name).apply(knobs, value);
  return knobs;
}

nlohmann::json knobsJson(const KnobChanges& changes) {
  nlohmann::json j = {{"renderer", "shearwarp"}};
  for (const TradeKnob& knob : kKnobs) {
    const auto it = changes.find(knob.name);
    j[knob.name] = it == changes.end() ? knob.defaultValue : it->second;
  }
  return j;
}

}  // namespace sw::bench
