#pragma once
// The knobs sw-bench trade sweeps (docs/speed-vs-accuracy.md, "the sweep"), as one table:
// each knob has a name, the value the default setting takes, the other values it is tried at,
// and how a value is applied to a TradeKnobs. The sweep is the default setting, then each knob
// at each of its other values with every other knob at its default (one knob at a time), then
// a few named combinations (kTradeCombinations): not the cartesian product, so a run takes
// minutes. A new knob (pre-integration, slices per sample, ...) is one entry of tradeKnobs()
// and a field of TradeKnobs.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compositor/shear_warp_renderer.h"

namespace sw::bench {

// The intermediate image's precision, as --format chooses it for the compositors: the local
// renderer composites in float32 whatever the flag; the format applies where the image is
// encoded for the wire (net/codec.h). kNone keeps the image in process; kFloat32 and kFloat16
// send it through the rle-window encoder and decoder before the warp, as a compositor reply.
enum class WireFormat { kNone, kFloat32, kFloat16 };

struct TradeKnobs {
  double quality = 1.0;
  compositor::Interpolation interpolation = compositor::Interpolation::kBilinear;
  compositor::OpacityCorrection opacityCorrection = compositor::OpacityCorrection::kPerRay;
  double earlyTermination = 0.99;
  WireFormat format = WireFormat::kNone;
  bool luminance = true;  // the luminance path where the TF has one hue (auto), else RGBA
  compositor::Classification classification = compositor::Classification::kPost;
  int sliceSamples = 0;  // 0: auto (CompositeOptions::sliceSamples)
};

struct TradeKnob {
  std::string name;  // as in the JSON's "knobs" and on the sw-render flag
  std::string defaultValue;
  std::vector<std::string> otherValues;
  void (*apply)(TradeKnobs& knobs, const std::string& value);
};

const std::vector<TradeKnob>& tradeKnobs();

// One setting of the sweep: knob name -> value, for the knobs away from their default.
using KnobChanges = std::map<std::string, std::string>;

// The default (no changes), each knob's other values one at a time, then the combinations.
std::vector<KnobChanges> tradeSweep();
// --quick: the default and luminance off, which for a grey TF draws the same image (the
// luminance path is bit-identical to RGBA for grey, docs/performance.md).
std::vector<KnobChanges> quickSweep();

TradeKnobs knobsOf(const KnobChanges& changes);  // throws sw::Error for an unknown knob or value
// Every knob's value (defaults included) plus "renderer": "shearwarp".
nlohmann::json knobsJson(const KnobChanges& changes);

}  // namespace sw::bench
